// The Fast DDS backend where it is Fast DDS's own: its configuration (the
// loopback-only binding, FLOCKTRACK_FASTDDS_TUNING and its recreate=1 mode,
// the participant index lock files, the discovery server, the domain plan),
// samples crossing processes serialized (in one process Fast DDS skips
// serialization), and more keyed instances than Fast DDS's default 10. What
// every backend must do alike (round trips, partitions, keep-last depth,
// transient-local, counters, matches, wake-ups) is the conformance suite's
// (tests/transport/conformance).
//
// The tests read topic_qos(): a sample on a best-effort topic is written
// until the reader has it (bounded), as the nodes repeat what a step lacks.
//
// Each test uses its own DDS domain (21 + n, n = 0..14; FLOCKTRACK_TEST_DOMAIN_BASE
// moves the block) so concurrently running suites do not see each other
// (the process tests use 40..66, the Cyclone DDS tests 9..20, the
// conformance suite 74..75, process.isolation.* 80..82), and holds a
// DomainLease on it (TestDomain) so that launchers claiming a free domain
// pass it by.
// Everything stays on 127.0.0.1 (the backend's default configuration).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sched.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <set>
#include <sys/stat.h>
#include <filesystem>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include "flocktrack/fastdds/fastdds_participant.hpp"
#include "flocktrack/transport/domain_lease.hpp"
#include "flocktrack/transport/domain_ports.hpp"
#include "flocktrack/transport/participant.hpp"

namespace ft = flocktrack::transport;
using namespace std::chrono_literals;

namespace {

std::unique_ptr<ft::Participant> make_participant_for_child(int domain) {
  ft::ParticipantConfig c;
  c.domain_id = domain;
  c.name = "xproc-writer";
  c.max_participants = 4;
  return ft::create_fastdds_participant(c);
}

std::string g_self;  // path of this binary, for the child-writer mode

// --child-writer <domain>: writes one big RunConfig (reliable,
// transient-local) once, and 60 keyed Body samples (ids 1..60, best-effort,
// volatile) every 100 ms, until killed (at most 30 s).
int child_writer(int domain) {
  auto a = make_participant_for_child(domain);
  auto wc = a->create_writer<ft::RunConfig>();
  auto wb = a->create_writer<ft::Body>();
  ft::RunConfig c;
  c.run_id = 9;
  c.law = "single";
  for (int i = 0; i < 200000; ++i) c.scenario_text.push_back(static_cast<char>('a' + i % 26));
  wc->write(c);
  for (int round = 0; round < 300; ++round) {
    for (int id = 1; id <= 60; ++id) {
      ft::Body b;
      b.id = id;
      b.q = {0, id * 0.5, 0};
      b.target_p = {0, 0, -1.0 / id};
      wb->write(b);
    }
    std::this_thread::sleep_for(100ms);
  }
  return 0;
}

// --child-status-writer <domain>: writes a RunStatus (reliable,
// transient-local, depth 1) every 2 ms until killed (at most 30 s), faster
// than a lost one is repaired (a repair waits out two 5 ms response delays).
int child_status_writer(int domain) {
  auto a = make_participant_for_child(domain);
  auto w = a->create_writer<ft::RunStatus>();
  const auto until = std::chrono::steady_clock::now() + 30s;
  for (std::uint32_t step = 0; std::chrono::steady_clock::now() < until; ++step) {
    w->write({9, ft::RunPhase::Running, step, ""});
    std::this_thread::sleep_for(2ms);
  }
  return 0;
}

// --child-prober <domain>: a RunConfig writer sized like a hand-started
// agent (max participants 130, so it probes 138 participant indices), idle
// until killed.
int child_prober(int domain) {
  ft::ParticipantConfig c;
  c.domain_id = domain;
  c.name = "prober";
  c.max_participants = 130;
  auto a = ft::create_fastdds_participant(c);
  auto w = a->create_writer<ft::RunConfig>();
  std::this_thread::sleep_for(30s);
  return 0;
}

// This binary again as a child in `mode` (--child-writer, ...) on `domain`;
// -1 if fork failed. The caller kills and reaps it.
pid_t start_child(const char* mode, int domain) {
  const pid_t child = ::fork();
  if (child == 0) {
    const std::string dom = std::to_string(domain);
    ::execl(g_self.c_str(), g_self.c_str(), mode, dom.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return child;
}

int test_domain(int n) {
  int base = 21;
  if (const char* v = std::getenv("FLOCKTRACK_TEST_DOMAIN_BASE")) base = std::atoi(v);
  return base + n;
}

// Domain test_domain(n), claimed for the test's lifetime as a launcher claims
// one (DomainLease): a `flocktrack run` started meanwhile picks another, and
// a run (or a second copy of this suite) already on it is named, instead of
// failing discovery in a confusing way.
class TestDomain {
 public:
  explicit TestDomain(int n) : lease_(ft::DomainLease::claim(test_domain(n))) {}
  operator int() const { return lease_.domain(); }

 private:
  ft::DomainLease lease_;
};

std::unique_ptr<ft::Participant> make(int domain, const std::string& name) {
  ft::ParticipantConfig c;
  c.domain_id = domain;
  c.name = name;
  c.max_participants = 4;
  return ft::create_fastdds_participant(c);
}

// Polls `done` until it holds or `timeout` passes; returns its last value.
bool eventually(const std::function<bool()>& done, std::chrono::milliseconds timeout = 5s) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (done()) return true;
    std::this_thread::sleep_for(5ms);
  }
  return done();
}

template <class T>
std::vector<T> take_until(ft::Participant& p, ft::Reader<T>& r, std::size_t count,
                          std::chrono::milliseconds timeout = 5s) {
  std::vector<T> got;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (got.size() < count && std::chrono::steady_clock::now() < deadline) {
    p.wait_for_data(20ms);
    r.take(got);
  }
  return got;
}

template <class T>
ft::TopicQos qos_of() {
  return ft::topic_qos(ft::TopicTraits<T>::id);
}

// Writes `sample` until `r` has handed out a sample `is_it` accepts (all it
// takes is appended to `got`). On a reliable topic one write must do. A
// best-effort one may lose it (as the nodes repeat what a step lacks): it is
// written again every 100 ms, at most 50 times.
template <class T>
bool write_until_taken(ft::Participant& p, ft::Writer<T>& w, ft::Reader<T>& r, const T& sample,
                       std::vector<T>& got, const std::type_identity_t<std::function<bool(const T&)>>& is_it) {
  const bool repeat = !qos_of<T>().reliable;
  const auto found = [&] { return std::any_of(got.begin(), got.end(), is_it); };
  for (int write = 0; write < (repeat ? 50 : 1); ++write) {
    w.write(sample);
    const auto deadline = std::chrono::steady_clock::now() + (repeat ? 100ms : 5000ms);
    while (std::chrono::steady_clock::now() < deadline) {
      p.wait_for_data(20ms);
      r.take(got);
      if (found()) return true;
    }
  }
  return found();
}

// Writes `sample` until `p` has data, without taking it (best-effort: again
// every 100 ms, at most 50 times).
template <class T>
bool write_until_data(ft::Participant& p, ft::Writer<T>& w, const T& sample) {
  const bool repeat = !qos_of<T>().reliable;
  for (int write = 0; write < (repeat ? 50 : 1); ++write) {
    w.write(sample);
    if (p.wait_for_data(repeat ? 100ms : 5000ms)) return true;
  }
  return false;
}

// A keyed sample carrying a number, for the tests that run alike on a
// reliable transient-local topic (Assignment) and on a best-effort volatile
// one (NeighbourState).
template <class T>
T numbered(int key, std::uint32_t n);
template <>
ft::Assignment numbered<ft::Assignment>(int key, std::uint32_t n) {
  return {static_cast<std::uint64_t>(key), static_cast<std::int32_t>(n)};
}
template <>
ft::NeighbourState numbered<ft::NeighbourState>(int key, std::uint32_t n) {
  return {key, n, {double(n), 0, 0}, {0, 0, 0}};
}
std::uint32_t number_of(const ft::Assignment& s) { return static_cast<std::uint32_t>(s.id); }
std::uint32_t number_of(const ft::NeighbourState& s) { return s.step; }
template <class T>
std::function<bool(const T&)> numbered_as(std::uint32_t n) {
  return [n](const T& s) { return number_of(s) == n; };
}
template <class T>
bool has_number(const std::vector<T>& got, std::uint32_t n) {
  return std::any_of(got.begin(), got.end(), numbered_as<T>(n));
}

template <class T>
std::size_t distinct_ids(const std::vector<T>& got) {
  std::set<long long> ids;
  for (const T& s : got) ids.insert(s.id);
  return ids.size();
}

// recreate=1: what the reader received before its recreation is still
// handed out. On a transient-local topic the new writer's history (written
// before the new reader existed) reaches the new reader too; on a volatile
// one only what is written after the match does.
template <class T>
void check_recreation_keeps_received_samples(int d) {
  SCOPED_TRACE(ft::TopicTraits<T>::name);
  ::setenv("FLOCKTRACK_FASTDDS_TUNING", "recreate=1", 1);
  auto a = make(d, "recreate-a");
  auto b = make(d, "recreate-b");
  ::unsetenv("FLOCKTRACK_FASTDDS_TUNING");
  auto w = a->create_writer<T>({"c1"});
  auto r = b->create_reader<T>({"c1"});
  ASSERT_TRUE(eventually([&] { return r->matched_writers() == 1 && w->matched_readers() == 1; }));
  ASSERT_TRUE(write_until_data(*b, *w, numbered<T>(1, 20)));
  w->set_partitions({"c2"});  // a new writer: 20 is gone from every history but r's
  w->write(numbered<T>(1, 21));
  r->set_partitions({"c2"});  // a new reader: 20, received and not taken, must survive
  std::vector<T> got;
  if (qos_of<T>().transient_local) {
    ASSERT_TRUE(eventually([&] {
      r->take(got);
      return has_number(got, 21);
    }));
  } else {
    ASSERT_TRUE(write_until_taken(*b, *w, *r, numbered<T>(1, 21), got, numbered_as<T>(21)));
  }
  EXPECT_TRUE(has_number(got, 20)) << "the sample received before the recreation was lost";
  EXPECT_EQ(a->counters().snapshot().partition_changes, 1u);
}

}  // namespace

// recreate=1 (set by the launcher for runs with Cyclone DDS agents): a
// partition change deletes and recreates the endpoint.
TEST(FastddsParticipant, PartitionChangeByRecreationKeepsReceivedSamples) {
  const TestDomain d(9);
  check_recreation_keeps_received_samples<ft::Assignment>(d);
  check_recreation_keeps_received_samples<ft::NeighbourState>(d);
}

TEST(FastddsParticipant, KeyedTopicKeepsFiftyInstances) {
  const TestDomain d(5);
  auto a = make(d, "keys-a");
  auto b = make(d, "keys-b");
  // The per-step topics (best-effort): 50 writers, one key each (agents'
  // state writers) ...
  std::vector<std::unique_ptr<ft::Writer<ft::NeighbourState>>> writers;
  for (int i = 0; i < 50; ++i) writers.push_back(a->create_writer<ft::NeighbourState>());
  // ... and one writer with 50 keys (the world's pattern).
  auto multi = a->create_writer<ft::Control>();
  auto r = b->create_reader<ft::NeighbourState>();
  auto rc = b->create_reader<ft::Control>();
  ASSERT_TRUE(eventually([&] { return r->matched_writers() == 50 && rc->matched_writers() == 1; }, 10s));
  // The reader must hold all 50 instances at once: a round writes every key,
  // lets the samples land and takes once, so a reader that keeps fewer
  // instances cannot pass by being emptied in between. A round that lost a
  // sample is repeated (at most 20 rounds).
  std::size_t most = 0, most_c = 0;
  for (int round = 0; round < 20 && (most < 50 || most_c < 50); ++round) {
    for (int i = 0; i < 50; ++i) writers[i]->write({i, 1, {double(i), 0, 0}, {0, 0, 0}});
    for (int i = 0; i < 50; ++i) {
      ft::Control c;
      c.id = i;
      c.step = 1;
      multi->write(c);
    }
    b->wait_for_data(1s);
    std::this_thread::sleep_for(300ms);
    std::vector<ft::NeighbourState> got;
    std::vector<ft::Control> gotc;
    r->take(got);
    rc->take(gotc);
    most = std::max(most, distinct_ids(got));
    most_c = std::max(most_c, distinct_ids(gotc));
  }
  EXPECT_EQ(most, 50u);
  EXPECT_EQ(most_c, 50u);

  // The transient-local topics: 50 writers of one key each (the agents' join
  // requests) and one writer of 50 keys (the world's assignments). A late
  // joiner sees all 50 instances of each.
  std::vector<std::unique_ptr<ft::Writer<ft::JoinRequest>>> joins;
  for (int i = 0; i < 50; ++i) joins.push_back(a->create_writer<ft::JoinRequest>());
  auto assign = a->create_writer<ft::Assignment>();
  for (int i = 0; i < 50; ++i) joins[i]->write({static_cast<std::uint64_t>(1000 + i), i, "h"});
  for (int i = 0; i < 50; ++i) assign->write({static_cast<std::uint64_t>(1000 + i), i});
  auto c = make(d, "keys-c");
  auto late_j = c->create_reader<ft::JoinRequest>();
  auto late_a = c->create_reader<ft::Assignment>();
  const auto got_j = take_until(*c, *late_j, 50, 10s);
  const auto got_a = take_until(*c, *late_a, 50, 10s);
  std::set<std::uint64_t> tokens_j, tokens_a;
  for (const auto& s : got_j) tokens_j.insert(s.token);
  for (const auto& s : got_a) tokens_a.insert(s.token);
  EXPECT_EQ(tokens_j.size(), 50u);
  EXPECT_EQ(tokens_a.size(), 50u);
}

TEST(FastddsParticipant, DefaultConfigBindsOnlyLoopback) {
  const TestDomain d(6);
  auto a = make(d, "bind-check");
  auto w = a->create_writer<ft::NeighbourState>();
  // Every UDP socket of this process must be bound to 127.0.0.1.
  FILE* f = std::fopen("/proc/net/udp", "r");
  ASSERT_NE(f, nullptr);
  char line[512];
  std::fgets(line, sizeof line, f);  // header
  std::set<unsigned long> inodes_bad;
  std::vector<std::string> offenders;
  // Collect our socket inodes from /proc/self/fd.
  std::set<std::string> mine;
  for (int fd = 0; fd < 4096; ++fd) {
    char path[64], target[256];
    std::snprintf(path, sizeof path, "/proc/self/fd/%d", fd);
    const ssize_t n = ::readlink(path, target, sizeof target - 1);
    if (n <= 0) continue;
    target[n] = '\0';
    std::string t = target;
    if (t.rfind("socket:[", 0) == 0) mine.insert(t.substr(8, t.size() - 9));
  }
  while (std::fgets(line, sizeof line, f)) {
    char local[64];
    unsigned long inode = 0;
    // sl local_address rem_address st tx:rx tr:tm retrnsmt uid timeout inode
    if (std::sscanf(line, "%*s %63s %*s %*s %*s %*s %*s %*s %*s %lu", local, &inode) != 2) continue;
    if (!mine.count(std::to_string(inode))) continue;
    const std::string addr = std::string(local).substr(0, 8);
    if (addr != "0100007F") offenders.push_back(local);
  }
  std::fclose(f);
  EXPECT_FALSE(mine.empty());
  EXPECT_TRUE(offenders.empty()) << "non-loopback UDP socket, e.g. " << (offenders.empty() ? "" : offenders[0]);
}

// Same process = Fast DDS intra-process delivery, which skips serialization.
// This test forks+execs a writer process so the samples cross UDP for real.
TEST(FastddsParticipant, SamplesCrossProcessesSerialized) {
  const TestDomain d(8);
  auto b = make(d, "xproc-reader");
  auto rc = b->create_reader<ft::RunConfig>();
  auto rb = b->create_reader<ft::Body>();
  const pid_t child = start_child("--child-writer", d);
  ASSERT_GE(child, 0);
  auto cfg = take_until(*b, *rc, 1, 10s);
  // Body is best-effort and volatile: the child repeats its 60 samples.
  std::vector<ft::Body> bodies;
  eventually([&] {
    b->wait_for_data(20ms);
    rb->take(bodies);
    return distinct_ids(bodies) == 60;
  }, 10s);
  ::kill(child, SIGKILL);
  ::waitpid(child, nullptr, 0);
  ASSERT_EQ(cfg.size(), 1u);
  EXPECT_EQ(cfg[0].scenario_text.size(), 200000u);
  EXPECT_EQ(cfg[0].scenario_text.substr(0, 5), "abcde");
  EXPECT_EQ(cfg[0].law, "single");
  std::set<int> ids;
  for (const auto& m : bodies) {
    ids.insert(m.id);
    EXPECT_EQ(m.q[1], m.id * 0.5);
    EXPECT_EQ(m.target_p[2], -1.0 / m.id);
  }
  EXPECT_EQ(ids.size(), 60u) << "keyed Body instances across processes";
}

// This thread in a network namespace of its own, with lo up and `loss` of
// the UDP datagrams into it dropped (iptables statistic), for the object's
// lifetime; what the thread creates or forks meanwhile stays in it. Needs
// root; ok() says whether it worked.
class LossyNetwork {
 public:
  explicit LossyNetwork(double loss) {
    home_ = ::open("/proc/self/ns/net", O_RDONLY | O_CLOEXEC);
    if (home_ < 0 || ::unshare(CLONE_NEWNET) != 0) return;
    entered_ = true;
    const std::string rule = "iptables -A INPUT -i lo -p udp -m statistic --mode random --probability " +
                             std::to_string(loss) + " -j DROP";
    ok_ = std::system("ip link set lo up") == 0 && std::system(rule.c_str()) == 0;
  }
  ~LossyNetwork() {
    if (entered_) (void)::setns(home_, CLONE_NEWNET);
    if (home_ >= 0) ::close(home_);
  }
  LossyNetwork(const LossyNetwork&) = delete;
  LossyNetwork& operator=(const LossyNetwork&) = delete;
  bool ok() const { return ok_; }

 private:
  int home_ = -1;
  bool entered_ = false, ok_ = false;
};

// Fast DDS 2.9 refuses a reliable sample while the changes missing below it
// would not fit in max_samples too. At max_samples = depth = 1 (RunStatus,
// Roster) a reader that lost one status refused the next, and as the next
// write always came before the repair, every one after it: under --delay at
// n = 120, where a round trip outlasts the world's 500 ms status period, no
// agent got a status in a whole run. Here the writer is faster than a repair
// and 20 % of datagrams are lost; another process, as intra-process delivery
// would skip the network.
TEST(FastddsParticipant, AStatusWrittenFasterThanARepairStillArrivesUnderLoss) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root for a network namespace of its own";
  LossyNetwork network(0.2);
  ASSERT_TRUE(network.ok()) << "could not set up the namespace (ip, iptables)";
  const TestDomain d(13);
  auto b = make(d, "lossy-reader");
  auto r = b->create_reader<ft::RunStatus>();
  const pid_t child = start_child("--child-status-writer", d);
  ASSERT_GE(child, 0);
  // From the first status on: under loss both sides' discovery may take a while.
  std::vector<ft::RunStatus> got;
  const bool first = eventually(
      [&] {
        b->wait_for_data(20ms);
        r->take(got);
        return !got.empty();
      },
      20s);
  got.clear();
  const auto until = std::chrono::steady_clock::now() + 3s;
  while (first && std::chrono::steady_clock::now() < until) {
    b->wait_for_data(20ms);
    r->take(got);
  }
  ::kill(child, SIGKILL);
  ::waitpid(child, nullptr, 0);
  ASSERT_TRUE(first) << "no status from the child in 20 s";
  // Taken only when the reader wakes (keep-last 1), so fewer than the ~1,500
  // written; refused after the first loss, next to none.
  std::cout << got.size() << " statuses taken in the 3 s after the first\n";
  EXPECT_GE(got.size(), 50u);
}

TEST(FastddsParticipant, BadTuningIsRejected) {
  ::setenv("FLOCKTRACK_FASTDDS_TUNING", "nonsense=1", 1);
  EXPECT_THROW(make(test_domain(7), "bad"), std::invalid_argument);
  ::unsetenv("FLOCKTRACK_FASTDDS_TUNING");
}

namespace {

// A fresh folder, removed at the end; lists the files whose name starts with `prefix`.
class TempDir {
 public:
  TempDir() {
    std::string t = (std::filesystem::temp_directory_path() / "flocktrack-fastdds-test-XXXXXX").string();
    path_ = ::mkdtemp(t.data());
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  const std::string& path() const { return path_; }
  std::vector<std::string> files(const std::string& prefix) const {
    std::vector<std::string> out;
    for (const auto& e : std::filesystem::directory_iterator(path_))
      if (e.path().filename().string().rfind(prefix, 0) == 0) out.push_back(e.path().string());
    return out;
  }

 private:
  std::string path_;
};

}  // namespace

// The participant index lock file is not world-writable (whatever the umask)
// and is gone once the participant is (they were 0666 and piled up in the
// temp folder).
TEST(FastddsParticipant, IndexLockFileIsSafeAndRemoved) {
  TempDir dir;
  ::setenv("FLOCKTRACK_FASTDDS_TUNING", ("id_dir=" + dir.path()).c_str(), 1);
  const mode_t old_umask = ::umask(0);
  const TestDomain d(10);
  {
    auto a = make(d, "lock-a");
    auto b = make(d, "lock-b");
    const auto locks = dir.files("flocktrack-fastdds-d" + std::to_string(d) + "-p");
    ASSERT_EQ(locks.size(), 2u) << "one lock file per participant";
    for (const std::string& f : locks) {
      struct stat st{};
      ASSERT_EQ(::stat(f.c_str(), &st), 0);
      EXPECT_EQ(st.st_mode & 0777, 0644u) << f;
    }
  }
  EXPECT_TRUE(dir.files("flocktrack-fastdds-").empty()) << "lock files left after the participants are gone";
  ::umask(old_umask);
  ::unsetenv("FLOCKTRACK_FASTDDS_TUNING");
}

// The discovery server's XML does not outlive its start
// (so nothing is left in the temp folder however the run ends).
TEST(FastddsDiscoveryServer, LeavesNoXmlBehind) {
  TempDir dir;
  const char* old_tmp = std::getenv("TMPDIR");
  const std::string saved = old_tmp ? old_tmp : "";
  ::setenv("TMPDIR", dir.path().c_str(), 1);
  const TestDomain d(14);
  const pid_t server = ft::fastdds::start_discovery_server("127.0.0.1", ft::domain_ports::discovery_server_port(d));
  const auto while_running = dir.files("flocktrack-fastdds-server-");
  ft::fastdds::stop_discovery_server(server);
  if (old_tmp) ::setenv("TMPDIR", saved.c_str(), 1); else ::unsetenv("TMPDIR");
  EXPECT_GT(server, 0);
  EXPECT_TRUE(while_running.empty()) << "XML still there while the server runs: " << while_running[0];
  EXPECT_TRUE(dir.files("flocktrack-fastdds-server-").empty());
}

// Ids or sizes whose ports would leave the domain's slice
// are refused, naming the values.
TEST(FastddsParticipant, DomainPlanIsEnforced) {
  ft::ParticipantConfig c;
  c.domain_id = 83;
  c.max_participants = 130;
  try {
    ft::create_fastdds_participant(c);
    ADD_FAILURE() << "domain 83 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("83"), std::string::npos) << e.what();
  }
  c.domain_id = test_domain(0);
  c.max_participants = ft::domain_ports::kMaxParticipants + 1;
  EXPECT_THROW(ft::create_fastdds_participant(c), std::invalid_argument);
}

// A participant that probes the indices of a large run
// (max participants 130, the agent's default) on domain d - 1 never meets
// one on domain d. With the spec's domain gain of 250 its probes reached d's
// first indices and the two matched. The prober is a child process (Fast DDS
// allows one participant id per process, whatever the domain).
TEST(FastddsParticipant, AdjacentDomainsNeverMeet) {
  const TestDomain d(12);
  const TestDomain below(11);  // the prober's: d - 1
  ASSERT_EQ(below, d - 1);
  auto here = make(d, "here");
  auto r = here->create_reader<ft::RunConfig>();
  const pid_t child = start_child("--child-prober", d - 1);
  ASSERT_GE(child, 0);
  // Absence cannot be awaited: give discovery as long as a same-domain match
  // takes on a busy machine (a second here).
  const bool met = eventually([&] { return r->matched_writers() > 0; }, 5s);
  ::kill(child, SIGKILL);
  ::waitpid(child, nullptr, 0);
  EXPECT_FALSE(met) << "participants on domains " << d - 1 << " and " << d << " matched";
}

int main(int argc, char** argv) {
  g_self = "/proc/self/exe";
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n > 0) g_self.assign(buf, static_cast<std::size_t>(n));
  if (argc == 3 && std::string(argv[1]) == "--child-writer") return child_writer(std::atoi(argv[2]));
  if (argc == 3 && std::string(argv[1]) == "--child-prober") return child_prober(std::atoi(argv[2]));
  if (argc == 3 && std::string(argv[1]) == "--child-status-writer") return child_status_writer(std::atoi(argv[2]));
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
