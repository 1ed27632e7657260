// The Fast DDS backend through the neutral interface: every topic type
// round-trips field by field, partitions filter and can be changed live,
// transient-local late joiners get the last sample per key, counters count,
// and a keyed topic keeps (many) more than Fast DDS's default 10 instances.
//
// Each test uses its own DDS domain (21 + n; FLOCKTRACK_TEST_DOMAIN_BASE
// moves the block) so concurrently running suites do not see each other
// (the process tests use 40..66, the Cyclone DDS tests 10..20, the
// conformance suite 74..75, process.isolation.* 80..82).
// Everything stays on 127.0.0.1 (the backend's default configuration).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <sys/stat.h>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "flocktrack/fastdds/fastdds_participant.hpp"
#include "flocktrack/transport/domain_ports.hpp"
#include "flocktrack/transport/participant.hpp"
#include "flocktrack/transport/serialized_size.hpp"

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

// --child-writer <domain>: writes one big RunConfig and 60 keyed Body samples
// (ids 1..60, transient-local) and then idles until killed.
int child_writer(int domain) {
  auto a = make_participant_for_child(domain);
  auto wc = a->create_writer<ft::RunConfig>();
  auto wb = a->create_writer<ft::Body>();
  ft::RunConfig c;
  c.run_id = 9;
  c.law = "single";
  for (int i = 0; i < 200000; ++i) c.scenario_text.push_back(static_cast<char>('a' + i % 26));
  wc->write(c);
  for (int id = 1; id <= 60; ++id) {
    ft::Body b;
    b.id = id;
    b.q = {0, id * 0.5, 0};
    b.target_p = {0, 0, -1.0 / id};
    wb->write(b);
  }
  std::this_thread::sleep_for(30s);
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

int test_domain(int n) {
  int base = 21;
  if (const char* v = std::getenv("FLOCKTRACK_TEST_DOMAIN_BASE")) base = std::atoi(v);
  return base + n;
}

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
void expect_round_trip(int domain, const T& sent, const std::function<void(const T&, const T&)>& compare) {
  auto a = make(domain, "test-a");
  auto b = make(domain, "test-b");
  auto w = a->create_writer<T>();
  auto r = b->create_reader<T>();
  ASSERT_TRUE(eventually([&] { return w->matched_readers() == 1 && r->matched_writers() == 1; }))
      << "no match on " << ft::TopicTraits<T>::name;
  w->write(sent);
  const auto got = take_until(*b, *r, 1);
  ASSERT_EQ(got.size(), 1u) << ft::TopicTraits<T>::name;
  compare(sent, got[0]);
}

}  // namespace

TEST(FastddsParticipant, VendorName) {
  auto a = make(test_domain(0), "vendor");
  EXPECT_EQ(a->vendor(), "fastdds");
}

TEST(FastddsParticipant, EveryTopicRoundTripsFieldByField) {
  const int d = test_domain(1);
  {
    ft::JoinRequest m{0xFEDCBA9876543210ull, -12345, "host-\xc3\xa9-name"};
    expect_round_trip<ft::JoinRequest>(d, m, [](const auto& s, const auto& g) {
      EXPECT_EQ(g.token, s.token);
      EXPECT_EQ(g.pid, s.pid);
      EXPECT_EQ(g.host, s.host);
    });
  }
  {
    ft::Assignment m{0x8000000000000001ull, 119};
    expect_round_trip<ft::Assignment>(d, m, [](const auto& s, const auto& g) {
      EXPECT_EQ(g.token, s.token);
      EXPECT_EQ(g.id, s.id);
    });
  }
  {
    ft::RunConfig m;
    m.run_id = 42;
    m.scenario_text = std::string(100000, 'x') + "end";  // far beyond fastddsgen's 255-char string bound
    m.law = "multi";
    m.agents = 120;
    expect_round_trip<ft::RunConfig>(d, m, [](const auto& s, const auto& g) {
      EXPECT_EQ(g.run_id, s.run_id);
      EXPECT_EQ(g.scenario_text, s.scenario_text);
      EXPECT_EQ(g.law, s.law);
      EXPECT_EQ(g.agents, s.agents);
    });
  }
  {
    ft::RunStatus m{7, ft::RunPhase::Aborted, 4000000000u, "agent 3 stalled"};
    expect_round_trip<ft::RunStatus>(d, m, [](const auto& s, const auto& g) {
      EXPECT_EQ(g.run_id, s.run_id);
      EXPECT_EQ(g.phase, s.phase);
      EXPECT_EQ(g.step, s.step);
      EXPECT_EQ(g.reason, s.reason);
    });
  }
  {
    ft::Body m;
    m.id = 17;
    m.step = 123456;
    m.t = 1.0 / 3.0;
    m.q = {1.5, -2.25, 1e-300};
    m.p = {-0.0, 3.141592653589793, -1e300};
    m.target_q = {10, 20, 30};
    m.target_p = {0.1, 0.2, 0.3};
    m.expected_neighbours = 9;
    m.alive = 118;
    expect_round_trip<ft::Body>(d, m, [](const auto& s, const auto& g) {
      EXPECT_EQ(g.id, s.id);
      EXPECT_EQ(g.step, s.step);
      EXPECT_EQ(g.t, s.t);
      EXPECT_EQ(g.q, s.q);
      EXPECT_EQ(g.p, s.p);
      EXPECT_TRUE(std::signbit(g.p[0]));
      EXPECT_EQ(g.target_q, s.target_q);
      EXPECT_EQ(g.target_p, s.target_p);
      EXPECT_EQ(g.expected_neighbours, s.expected_neighbours);
      EXPECT_EQ(g.alive, s.alive);
    });
  }
  {
    ft::NeighborState m{5, 99, {1, 2, 3}, {4, 5, 6}};
    expect_round_trip<ft::NeighborState>(d, m, [](const auto& s, const auto& g) {
      EXPECT_EQ(g.id, s.id);
      EXPECT_EQ(g.step, s.step);
      EXPECT_EQ(g.q, s.q);
      EXPECT_EQ(g.p, s.p);
    });
  }
  {
    ft::Control m;
    m.id = 3;
    m.step = 77;
    m.u = {-1.25, 2.5, 0.125};
    m.neighbour_count = 11;
    m.neighbour_checksum = 0xDEADBEEFCAFEF00Dull;
    m.load = {1, 2, 3ull << 40, 4, 5ull << 33, 6, 7};
    expect_round_trip<ft::Control>(d, m, [](const auto& s, const auto& g) {
      EXPECT_EQ(g.id, s.id);
      EXPECT_EQ(g.step, s.step);
      EXPECT_EQ(g.u, s.u);
      EXPECT_EQ(g.neighbour_count, s.neighbour_count);
      EXPECT_EQ(g.neighbour_checksum, s.neighbour_checksum);
      EXPECT_EQ(g.load.state_rx_samples, s.load.state_rx_samples);
      EXPECT_EQ(g.load.state_rx_in_range, s.load.state_rx_in_range);
      EXPECT_EQ(g.load.rx_bytes, s.load.rx_bytes);
      EXPECT_EQ(g.load.tx_samples, s.load.tx_samples);
      EXPECT_EQ(g.load.tx_bytes, s.load.tx_bytes);
      EXPECT_EQ(g.load.discovery_events, s.load.discovery_events);
      EXPECT_EQ(g.load.rejected_samples, s.load.rejected_samples);
    });
  }
}

TEST(FastddsParticipant, PartitionsFilterAndChangeLive) {
  const int d = test_domain(2);
  auto a = make(d, "part-a");
  auto b = make(d, "part-b");
  auto w = a->create_writer<ft::NeighborState>({"c2"});
  auto r = b->create_reader<ft::NeighborState>({"c1"});
  // Give discovery time to (not) match.
  std::this_thread::sleep_for(1s);
  EXPECT_EQ(w->matched_readers(), 0);
  EXPECT_EQ(r->matched_writers(), 0);
  w->write({1, 10, {1, 1, 1}, {0, 0, 0}});
  std::vector<ft::NeighborState> got;
  b->wait_for_data(300ms);
  r->take(got);
  EXPECT_TRUE(got.empty()) << "a reader in c1 got a sample written in c2";

  r->set_partitions({"c2"});
  // Transient-local: the sample written before the switch arrives too.
  got = take_until(*b, *r, 1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].step, 10u);
  EXPECT_EQ(r->matched_writers(), 1);
  w->write({1, 11, {2, 2, 2}, {0, 0, 0}});
  got = take_until(*b, *r, 1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].step, 11u);

  // Writer side: move the writer away, the reader stops getting samples.
  w->set_partitions({"c3"});
  ASSERT_TRUE(eventually([&] { return r->matched_writers() == 0; }));
  w->write({1, 12, {3, 3, 3}, {0, 0, 0}});
  got.clear();
  b->wait_for_data(300ms);
  r->take(got);
  EXPECT_TRUE(got.empty());
  EXPECT_EQ(a->counters().snapshot().partition_changes, 1u);
  EXPECT_EQ(b->counters().snapshot().partition_changes, 1u);
}

// recreate=1 (set by the launcher for runs with Cyclone DDS agents): a
// partition change deletes and recreates the endpoint, and what the reader had
// received before is still handed out.
TEST(FastddsParticipant, PartitionChangeByRecreationKeepsReceivedSamples) {
  ::setenv("FLOCKTRACK_FASTDDS_TUNING", "recreate=1", 1);
  const int d = test_domain(9);
  auto a = make(d, "recreate-a");
  auto b = make(d, "recreate-b");
  ::unsetenv("FLOCKTRACK_FASTDDS_TUNING");
  auto w = a->create_writer<ft::NeighborState>({"c1"});
  auto r = b->create_reader<ft::NeighborState>({"c1"});
  ASSERT_TRUE(eventually([&] { return r->matched_writers() == 1; }));
  w->write({1, 20, {1, 1, 1}, {0, 0, 0}});
  ASSERT_TRUE(eventually([&] { return b->wait_for_data(50ms); }));
  w->set_partitions({"c2"});  // a new writer: step 20 is gone from every history but r's
  w->write({1, 21, {2, 2, 2}, {0, 0, 0}});
  r->set_partitions({"c2"});  // a new reader: step 20, received and not taken, must survive
  std::vector<ft::NeighborState> got;
  ASSERT_TRUE(eventually([&] {
    r->take(got);
    return std::any_of(got.begin(), got.end(), [](const ft::NeighborState& s) { return s.step == 21u; });
  }));
  EXPECT_TRUE(std::any_of(got.begin(), got.end(), [](const ft::NeighborState& s) { return s.step == 20u; }))
      << "the sample received before the recreation was lost";
  EXPECT_EQ(a->counters().snapshot().partition_changes, 1u);
}

TEST(FastddsParticipant, TransientLocalLateJoinerGetsLastSamplePerKey) {
  const int d = test_domain(3);
  auto a = make(d, "tl-a");
  auto w = a->create_writer<ft::Assignment>();  // depth 1, keyed by token
  w->write({1, 100});
  w->write({1, 101});
  w->write({2, 200});
  w->write({2, 201});
  w->write({3, 300});
  auto cw = a->create_writer<ft::RunConfig>();  // depth 1, unkeyed
  cw->write({1, "first", "nocom", 3});
  cw->write({2, "second", "multi", 4});

  auto b = make(d, "tl-b");  // joins after everything was written
  auto r = b->create_reader<ft::Assignment>();
  auto cr = b->create_reader<ft::RunConfig>();
  auto got = take_until(*b, *r, 3);
  std::this_thread::sleep_for(200ms);
  r->take(got);
  std::map<std::uint64_t, std::int32_t> last;
  for (const auto& s : got) last[s.token] = s.id;
  EXPECT_EQ(got.size(), 3u);
  EXPECT_EQ(last, (std::map<std::uint64_t, std::int32_t>{{1, 101}, {2, 201}, {3, 300}}));

  auto cfg = take_until(*b, *cr, 1);
  std::this_thread::sleep_for(200ms);
  cr->take(cfg);
  ASSERT_EQ(cfg.size(), 1u);
  EXPECT_EQ(cfg[0].run_id, 2u);
  EXPECT_EQ(cfg[0].scenario_text, "second");
}

TEST(FastddsParticipant, CountersCountSentAndReceived) {
  const int d = test_domain(4);
  auto a = make(d, "cnt-a");
  auto b = make(d, "cnt-b");
  auto w = a->create_writer<ft::Control>();
  auto r = b->create_reader<ft::Control>();
  ASSERT_TRUE(eventually([&] { return w->matched_readers() == 1 && r->matched_writers() == 1; }));
  const auto before_a = a->counters().snapshot();
  const auto before_b = b->counters().snapshot();
  EXPECT_GE(before_a.discovery_events, 1u);
  EXPECT_GE(before_b.discovery_events, 1u);
  ft::Control c;
  c.id = 1;
  for (std::uint32_t k = 0; k < 3; ++k) {  // depth 4: all three stay in the history
    c.step = k;
    w->write(c);
  }
  const auto got = take_until(*b, *r, 3);
  ASSERT_EQ(got.size(), 3u);
  const auto da = a->counters().snapshot() - before_a;
  const auto db = b->counters().snapshot() - before_b;
  EXPECT_EQ(da[ft::Topic::Control].samples_sent, 3u);
  EXPECT_EQ(da[ft::Topic::Control].bytes_sent, 3 * ft::serialized_size(c));
  EXPECT_EQ(db[ft::Topic::Control].samples_received, 3u);
  EXPECT_EQ(db[ft::Topic::Control].bytes_received, 3 * ft::serialized_size(c));
  EXPECT_EQ(da.total().samples_received, 0u);
  EXPECT_EQ(db.total().samples_sent, 0u);
}

TEST(FastddsParticipant, KeyedTopicKeepsFiftyInstances) {
  const int d = test_domain(5);
  auto a = make(d, "keys-a");
  auto b = make(d, "keys-b");
  // 50 writers, one key each (agents' state writers) ...
  std::vector<std::unique_ptr<ft::Writer<ft::NeighborState>>> writers;
  for (int i = 0; i < 50; ++i) writers.push_back(a->create_writer<ft::NeighborState>());
  // ... and one writer with 50 keys (the world's pattern).
  auto multi = a->create_writer<ft::Control>();
  auto r = b->create_reader<ft::NeighborState>();
  auto rc = b->create_reader<ft::Control>();
  ASSERT_TRUE(eventually([&] { return r->matched_writers() == 50 && rc->matched_writers() == 1; }, 10s));
  for (int i = 0; i < 50; ++i) writers[i]->write({i, 1, {double(i), 0, 0}, {0, 0, 0}});
  for (int i = 0; i < 50; ++i) {
    ft::Control c;
    c.id = i;
    c.step = 1;
    multi->write(c);
  }
  auto got = take_until(*b, *r, 50);
  auto gotc = take_until(*b, *rc, 50);
  std::set<int> ids, idsc;
  for (const auto& s : got) ids.insert(s.id);
  for (const auto& s : gotc) idsc.insert(s.id);
  EXPECT_EQ(ids.size(), 50u);
  EXPECT_EQ(idsc.size(), 50u);

  // A late joiner sees all 50 instances of the transient-local topic.
  auto c = make(d, "keys-c");
  auto late = c->create_reader<ft::NeighborState>();
  auto got_late = take_until(*c, *late, 50, 10s);
  std::set<int> ids_late;
  for (const auto& s : got_late) ids_late.insert(s.id);
  EXPECT_EQ(ids_late.size(), 50u);
}

TEST(FastddsParticipant, DefaultConfigBindsOnlyLoopback) {
  auto a = make(test_domain(6), "bind-check");
  auto w = a->create_writer<ft::NeighborState>();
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
  const int d = test_domain(8);
  auto b = make(d, "xproc-reader");
  auto rc = b->create_reader<ft::RunConfig>();
  auto rb = b->create_reader<ft::Body>();
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const std::string dom = std::to_string(d);
    ::execl(g_self.c_str(), g_self.c_str(), "--child-writer", dom.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  auto cfg = take_until(*b, *rc, 1, 10s);
  auto bodies = take_until(*b, *rb, 60, 10s);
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

// Issue 17, item 15: the participant index lock file is not world-writable
// (whatever the umask) and is gone once the participant is.
TEST(FastddsParticipant, IndexLockFileIsSafeAndRemoved) {
  TempDir dir;
  ::setenv("FLOCKTRACK_FASTDDS_TUNING", ("id_dir=" + dir.path()).c_str(), 1);
  const mode_t old_umask = ::umask(0);
  const int d = test_domain(10);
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

// Issue 17, item 15: the discovery server's XML does not outlive its start
// (so nothing is left in the temp folder however the run ends).
TEST(FastddsDiscoveryServer, LeavesNoXmlBehind) {
  TempDir dir;
  const char* old_tmp = std::getenv("TMPDIR");
  const std::string saved = old_tmp ? old_tmp : "";
  ::setenv("TMPDIR", dir.path().c_str(), 1);
  const int d = test_domain(11);
  const pid_t server = ft::fastdds::start_discovery_server("127.0.0.1", ft::domain_ports::discovery_server_port(d));
  const auto while_running = dir.files("flocktrack-fastdds-server-");
  ft::fastdds::stop_discovery_server(server);
  if (old_tmp) ::setenv("TMPDIR", saved.c_str(), 1); else ::unsetenv("TMPDIR");
  EXPECT_GT(server, 0);
  EXPECT_TRUE(while_running.empty()) << "XML still there while the server runs: " << while_running[0];
  EXPECT_TRUE(dir.files("flocktrack-fastdds-server-").empty());
}

// Issue 17, item 8: ids or sizes whose ports would leave the domain's slice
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

// Issue 17, item 8: a participant that probes the indices of a large run
// (max participants 130, the agent's default) on domain d - 1 never meets
// one on domain d. With the spec's domain gain of 250 its probes reached d's
// first indices and the two matched. The prober is a child process (Fast DDS
// allows one participant id per process, whatever the domain).
TEST(FastddsParticipant, AdjacentDomainsNeverMeet) {
  const int d = test_domain(12);
  auto here = make(d, "here");
  auto r = here->create_reader<ft::RunConfig>();
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const std::string dom = std::to_string(d - 1);
    ::execl(g_self.c_str(), g_self.c_str(), "--child-prober", dom.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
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
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
