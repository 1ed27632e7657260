// The vendor-neutral isolation pieces of the transport layer, which keep
// concurrent runs apart: the domain port plan both backends configure, the
// lock files that claim participant indices and domains, and DomainLease.
// Pure or file-system only: no DDS here.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "flocktrack/transport/domain_lease.hpp"
#include "flocktrack/transport/domain_ports.hpp"
#include "flocktrack/transport/lock_file.hpp"

namespace ft = flocktrack::transport;
namespace dp = flocktrack::transport::domain_ports;
namespace fs = std::filesystem;

namespace {

// A fresh folder per test, removed at the end.
class TempDir {
 public:
  TempDir() {
    std::string t = (fs::temp_directory_path() / "flocktrack-plan-test-XXXXXX").string();
    path_ = ::mkdtemp(t.data());
  }
  ~TempDir() { fs::remove_all(path_); }
  const std::string& path() const { return path_; }
  int files() const { return static_cast<int>(std::distance(fs::directory_iterator(path_), fs::directory_iterator())); }

 private:
  std::string path_;
};

}  // namespace

TEST(DomainPorts, EveryIndexOfTheLargestRunStaysInItsDomainsSlice) {
  const auto range = dp::valid_domain_range();
  EXPECT_EQ(range.first, 0);
  EXPECT_EQ(range.last, 82);
  // The launcher asks for n + 10 participants; each backend probes index_count of them.
  const int indices = dp::index_count(dp::kMaxParticipants);
  for (int d = range.first; d <= range.last; ++d) {
    const int top = dp::user_unicast_port(d, indices - 1);
    EXPECT_LT(top, dp::discovery_server_port(d)) << "domain " << d;
    EXPECT_LT(dp::discovery_server_port(d) + 1, dp::kPortBase + dp::kDomainGain * (d + 1)) << "domain " << d;
    EXPECT_GE(dp::metatraffic_multicast_port(d), dp::first_port(d));
  }
  EXPECT_LE(long{dp::last_port(range.last)}, 65535L);
  EXPECT_GE(dp::kMaxParticipants, 300 + 10) << "room for a few hundred agents";
}

TEST(DomainPorts, PlanErrorsNameTheValues) {
  EXPECT_EQ(dp::plan_error(0, 130), "");
  EXPECT_EQ(dp::plan_error(82, dp::kMaxParticipants), "");
  const std::string high = dp::plan_error(83, 130);
  EXPECT_NE(high.find("83"), std::string::npos) << high;
  EXPECT_NE(high.find("0..82"), std::string::npos) << high;
  EXPECT_NE(high.find("65535"), std::string::npos) << high;
  EXPECT_NE(dp::plan_error(-1, 130), "");
  const std::string many = dp::plan_error(5, dp::kMaxParticipants + 1);
  EXPECT_NE(many.find(std::to_string(dp::kMaxParticipants + 1)), std::string::npos) << many;
  EXPECT_NE(many.find(std::to_string(dp::kMaxParticipants)), std::string::npos) << many;
  EXPECT_NE(dp::plan_error(5, 0), "");
  EXPECT_THROW(dp::check_plan(83, 130), std::invalid_argument);
  EXPECT_NO_THROW(dp::check_plan(40, 130));
  EXPECT_EQ(dp::index_count_error(dp::kMaxIndices), "");
  EXPECT_NE(dp::index_count_error(dp::kMaxIndices + 1), "");
}

TEST(LockFile, IsExclusiveNotWorldWritableAndRemovedOnRelease) {
  TempDir dir;
  const mode_t old_umask = ::umask(0);  // the mode must be safe whatever the umask
  const std::string path = dir.path() + "/x.lock";
  {
    ft::LockFile a, b;
    ASSERT_TRUE(a.try_claim(path));
    EXPECT_FALSE(b.try_claim(path)) << "a second claim while the first holds";
    struct stat st{};
    ASSERT_EQ(::stat(path.c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 0777, 0644u);
    a.release();
    EXPECT_FALSE(fs::exists(path)) << "released lock file left behind";
    EXPECT_TRUE(b.try_claim(path)) << "free again after release";
  }
  EXPECT_EQ(dir.files(), 0) << "destruction removes the file";
  ::umask(old_umask);
}

TEST(LockFile, RefusesASymlink) {
  TempDir dir;
  const std::string target = dir.path() + "/target", link = dir.path() + "/x.lock";
  fs::create_symlink(target, link);
  ft::LockFile a;
  EXPECT_FALSE(a.try_claim(link));
  EXPECT_FALSE(fs::exists(target));
}

TEST(DomainLease, TwoLeasesNeverShareADomain) {
  TempDir dir;
  const ft::DomainLease first = ft::DomainLease::claim(7, dir.path());
  EXPECT_EQ(first.domain(), 7);
  EXPECT_THROW(ft::DomainLease::claim(7, dir.path()), ft::DomainTaken);
  try {
    ft::DomainLease::claim(7, dir.path());
  } catch (const ft::DomainTaken& e) {
    EXPECT_NE(std::string(e.what()).find("domain 7"), std::string::npos) << e.what();
  }
  // A launch that derives the same first guess gets the next free domain.
  const ft::DomainLease second = ft::DomainLease::claim_free(7, dir.path());
  EXPECT_EQ(second.domain(), 8);
  EXPECT_THROW(ft::DomainLease::claim(8, dir.path()), ft::DomainTaken);
}

TEST(DomainLease, ReleaseFreesTheDomainAndRemovesItsFile) {
  TempDir dir;
  {
    const ft::DomainLease lease = ft::DomainLease::claim(12, dir.path());
    EXPECT_TRUE(fs::exists(lease.lock_path()));
    EXPECT_EQ(dir.files(), 1);
  }
  EXPECT_EQ(dir.files(), 0);
  EXPECT_EQ(ft::DomainLease::claim(12, dir.path()).domain(), 12);
}

TEST(DomainLease, FreeSearchWrapsAndSkipsDomainZero) {
  TempDir dir;
  const int last = dp::valid_domain_range().last;
  const ft::DomainLease top = ft::DomainLease::claim(last, dir.path());
  EXPECT_EQ(ft::DomainLease::claim_free(last, dir.path()).domain(), 1);
  for (long pid : {1L, 2L, 81L, 82L, 12345L, 4194304L}) {
    const int g = ft::DomainLease::guess_for(pid);
    EXPECT_GE(g, 1) << pid;
    EXPECT_LE(g, last) << pid;
  }
}

TEST(DomainLease, OutOfRangeIsRejected) {
  TempDir dir;
  EXPECT_THROW(ft::DomainLease::claim(83, dir.path()), std::invalid_argument);
  EXPECT_THROW(ft::DomainLease::claim(-1, dir.path()), std::invalid_argument);
  EXPECT_THROW(ft::DomainLease::claim_free(0, dir.path()), std::invalid_argument);
}
