// Cyclone DDS backend against real DDS, where it is Cyclone's own: the
// configuration XML (loopback pinning, ports, container mode), the bound
// sockets, the domain plan, the wire path to a child process (this binary
// re-executed as an echo peer), partition changes by recreating the reader
// (Cyclone 0.10 cannot change them live) and writer, and many instances held
// at once. What every backend must do alike (round trips, partitions,
// keep-last depth, transient-local, counters, matches, wake-ups) is the
// conformance suite's (tests/transport/conformance).
//
// The tests read topic_qos(): a sample on a best-effort topic is written
// until the reader has it (bounded), as the nodes repeat what a step lacks.
//
// Every test case has its own domain id (9..20) so that test cases run in
// parallel by ctest, and concurrent tests of other backends (Fast DDS 21..35,
// process tests 40..66), never meet; each holds a DomainLease on it
// (TestDomain) so that launchers claiming a free domain pass it by.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <dirent.h>
#include <fstream>
#include <functional>
#include <set>
#include <stdexcept>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <type_traits>
#include <unistd.h>
#include <vector>

#include "flocktrack/cyclonedds/cyclonedds_participant.hpp"
#include "flocktrack/transport/domain_lease.hpp"
#include "flocktrack/transport/participant.hpp"

namespace ft = flocktrack::transport;
using namespace std::chrono_literals;

namespace {

std::string g_self;  // path of this test binary, for the echo child

ft::ParticipantConfig config(int domain, const std::string& name) {
  ft::ParticipantConfig c;
  c.domain_id = domain;
  c.name = name;
  c.max_participants = 8;  // few participant indices to probe: quick discovery
  return c;
}

std::unique_ptr<ft::Participant> make(int domain, const std::string& name) {
  return ft::create_cyclonedds_participant(config(domain, name));
}

// A test's domain, claimed for the test's lifetime as a launcher claims one
// (DomainLease): a `flocktrack run` started meanwhile picks another, and a
// run (or a second copy of this suite) already on it is named, instead of
// failing discovery in a confusing way.
class TestDomain {
 public:
  explicit TestDomain(int domain) : lease_(ft::DomainLease::claim(domain)) {}
  operator int() const { return lease_.domain(); }

 private:
  ft::DomainLease lease_;
};

// Polls pred, waking on data, until it holds or timeout passes.
bool wait_until(ft::Participant& p, const std::function<bool()>& pred, std::chrono::milliseconds timeout = 10s) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!pred()) {
    if (std::chrono::steady_clock::now() >= deadline) return pred();
    p.wait_for_data(20ms);
  }
  return true;
}

template <class T>
bool wait_matched(ft::Participant& p, ft::Writer<T>& w, int n, std::chrono::milliseconds timeout = 10s) {
  return wait_until(p, [&] { return w.matched_readers() >= n; }, timeout);
}
template <class T>
bool wait_matched(ft::Participant& p, ft::Reader<T>& r, int n, std::chrono::milliseconds timeout = 10s) {
  return wait_until(p, [&] { return r.matched_writers() >= n; }, timeout);
}

// Takes until at least n samples are in out (or timeout).
template <class T>
bool take_at_least(ft::Participant& p, ft::Reader<T>& r, std::vector<T>& out, std::size_t n,
                   std::chrono::milliseconds timeout = 10s) {
  return wait_until(p, [&] {
    r.take(out);
    return out.size() >= n;
  }, timeout);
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
  const auto found = [&] {
    r.take(got);
    return std::any_of(got.begin(), got.end(), is_it);
  };
  for (int write = 0; write < (repeat ? 50 : 1); ++write) {
    w.write(sample);
    if (wait_until(p, found, repeat ? 100ms : 10000ms)) return true;
  }
  return false;
}

// Exact bitwise double comparison.
bool same(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }
bool same(const ft::Vec3& a, const ft::Vec3& b) { return same(a[0], b[0]) && same(a[1], b[1]) && same(a[2], b[2]); }

bool equal(const ft::JoinRequest& a, const ft::JoinRequest& b) {
  return a.token == b.token && a.pid == b.pid && a.host == b.host;
}
bool equal(const ft::Assignment& a, const ft::Assignment& b) { return a.token == b.token && a.id == b.id; }
bool equal(const ft::RunConfig& a, const ft::RunConfig& b) {
  return a.run_id == b.run_id && a.scenario_text == b.scenario_text && a.law == b.law && a.agents == b.agents;
}
bool equal(const ft::RunStatus& a, const ft::RunStatus& b) {
  return a.run_id == b.run_id && a.phase == b.phase && a.step == b.step && a.reason == b.reason;
}
bool equal(const ft::Body& a, const ft::Body& b) {
  return a.id == b.id && a.step == b.step && same(a.t, b.t) && same(a.q, b.q) && same(a.p, b.p) &&
         same(a.target_q, b.target_q) && same(a.target_p, b.target_p) &&
         a.expected_neighbours == b.expected_neighbours && a.alive == b.alive;
}
bool equal(const ft::NeighbourState& a, const ft::NeighbourState& b) {
  return a.id == b.id && a.step == b.step && same(a.q, b.q) && same(a.p, b.p);
}
bool equal(const ft::Control& a, const ft::Control& b) {
  const ft::StepLoad &x = a.load, &y = b.load;
  return a.id == b.id && a.step == b.step && same(a.u, b.u) && a.neighbour_count == b.neighbour_count &&
         a.neighbour_checksum == b.neighbour_checksum && x.state_rx_samples == y.state_rx_samples &&
         x.state_rx_in_range == y.state_rx_in_range && x.rx_bytes == y.rx_bytes && x.tx_samples == y.tx_samples &&
         x.tx_bytes == y.tx_bytes && x.discovery_events == y.discovery_events &&
         x.rejected_samples == y.rejected_samples;
}

// Sample values that exercise every field: extremes, signs, odd doubles,
// empty, non-ASCII and long (fragmented, > 64 KiB) strings.
std::vector<ft::JoinRequest> join_samples() {
  return {{0xFEDCBA9876543210ull, 4242, "host-ä-λ"}, {1, -7, ""}, {~0ull, 2147483647, std::string(300, 'h')}};
}
std::vector<ft::Assignment> assignment_samples() { return {{0x0123456789ABCDEFull, 119}, {7, -1}, {~0ull - 1, 0}}; }
std::vector<ft::RunConfig> config_samples() {
  std::string big;
  for (int i = 0; big.size() < 200000; ++i) big += "agents: " + std::to_string(i) + " # \"quoted\" <x>&\n";
  return {{0xAAAABBBBCCCCDDDDull, big, "multi", 120}, {0, "", "", 0}, {5, "gain: 1.5", "single", -3}};
}
std::vector<ft::RunStatus> status_samples() {
  return {{77, ft::RunPhase::Running, 0, ""},
          {78, ft::RunPhase::Done, 4294967295u, "finished"},
          {79, ft::RunPhase::Aborted, 123, "agent 17 missed the deadline: ünïcode"}};
}
std::vector<ft::Body> body_samples() {
  ft::Body a{3, 99, 0.1 * 99, {1.0 / 3, -2.5e-300, 1e300}, {-0.0, 4.9e-324, -1.7976931348623157e308},
             {10.5, -10.25, 0}, {0.125, 3.14159265358979, -2.718281828459045}, 9, 120};
  ft::Body b{-1, 0, -0.0, {}, {}, {}, {}, 0, 0};
  ft::Body c{2147483647, 4294967295u, 1e-9, {1, 2, 3}, {4, 5, 6}, {7, 8, 9}, {10, 11, 12}, -5, 2147483647};
  return {a, b, c};
}
std::vector<ft::NeighbourState> state_samples() {
  return {{5, 1000, {1.0 / 7, -1.0 / 9, 1e-310}, {123456.789, -0.5, 2.0}},
          {0, 0, {}, {}},
          {-9, 4294967295u, {-1e308, 1e308, 0.1}, {0.2, 0.3, 0.4}}};
}
std::vector<ft::Control> control_samples() {
  ft::Control a{12, 345, {-0.001, 0.002, 1.0 / 3}, 8, 0x9E3779B97F4A7C15ull,
                {11, 9, 0xFFFFFFFFFFull, 4, 1ull << 40, 2, 3}};
  ft::Control b{0, 0, {}, 0, 0, {}};
  ft::Control c{-4, 4294967295u, {1e300, -1e-300, 5e-324}, -1, ~0ull,
                {4294967295u, 4294967295u, ~0ull, 4294967295u, ~0ull, 4294967295u, 4294967295u}};
  return {a, b, c};
}

// ---- echo child: reads each topic in partition "ping", writes it back to "pong"

template <class T>
struct Echo {
  std::unique_ptr<ft::Reader<T>> in;
  std::unique_ptr<ft::Writer<T>> out;
  Echo(ft::Participant& p) : in(p.create_reader<T>({"ping"})), out(p.create_writer<T>({"pong"})) {}
  void pump() {
    std::vector<T> got;
    in->take(got);
    for (const T& m : got) out->write(m);
  }
};

int run_echo_child(int domain, int lifetime_s) {
  auto p = make(domain, "echo-child");
  Echo<ft::JoinRequest> e1(*p);
  Echo<ft::Assignment> e2(*p);
  Echo<ft::RunConfig> e3(*p);
  Echo<ft::RunStatus> e4(*p);
  Echo<ft::Body> e5(*p);
  Echo<ft::NeighbourState> e6(*p);
  Echo<ft::Control> e7(*p);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(lifetime_s);
  while (std::chrono::steady_clock::now() < deadline && getppid() != 1) {
    p->wait_for_data(50ms);
    e1.pump(), e2.pump(), e3.pump(), e4.pump(), e5.pump(), e6.pump(), e7.pump();
  }
  return 0;
}

class Child {
 public:
  Child(int domain) {
    pid_ = fork();
    if (pid_ == 0) {
      const std::string d = std::to_string(domain);
      execl(g_self.c_str(), g_self.c_str(), "--echo-child", d.c_str(), "40", static_cast<char*>(nullptr));
      _exit(127);
    }
  }
  ~Child() {
    if (pid_ <= 0) return;
    kill(pid_, SIGTERM);
    for (int i = 0; i < 50; ++i) {
      if (waitpid(pid_, nullptr, WNOHANG) == pid_) return;
      std::this_thread::sleep_for(20ms);
    }
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
};

// One round trip per message type through the child process. A reliable
// topic echoes each sample exactly once; a best-effort one is written until
// the echo comes back, and every echo (repeats too) is a sample sent.
template <class T>
void round_trip(ft::Participant& p, const std::vector<T>& samples) {
  const std::string name(ft::topic_name(ft::TopicTraits<T>::id));
  auto w = p.create_writer<T>({"ping"});
  auto r = p.create_reader<T>({"pong"});
  ASSERT_TRUE(wait_matched(p, *w, 1, 20s)) << name;
  ASSERT_TRUE(wait_matched(p, *r, 1, 20s)) << name;
  std::vector<T> got;
  if (qos_of<T>().reliable) {
    for (const T& s : samples) {
      w->write(s);
      ASSERT_TRUE(take_at_least(p, *r, got, got.size() + 1)) << name;
      EXPECT_TRUE(equal(got.back(), s)) << name << " sample " << got.size();
    }
    EXPECT_EQ(got.size(), samples.size()) << name;
    return;
  }
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const T& s = samples[i];
    ASSERT_TRUE(write_until_taken(p, *w, *r, s, got, [&](const T& g) { return equal(g, s); }))
        << name << " sample " << i + 1;
  }
  for (const T& g : got)
    EXPECT_TRUE(std::any_of(samples.begin(), samples.end(), [&](const T& s) { return equal(g, s); }))
        << name << ": an echo that was never sent";
}

}  // namespace

TEST(CycloneDdsConfig, DefaultConfigPinsLoopbackWithoutMulticast) {
  const std::string xml = ft::cyclonedds_config_xml(config(10, "x"));
  EXPECT_NE(xml.find("<NetworkInterface address=\"127.0.0.1\"/>"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<AllowMulticast>false</AllowMulticast>"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<Peer address=\"127.0.0.1\"/>"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<ParticipantIndex>auto</ParticipantIndex>"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<SharedMemory><Enable>false</Enable></SharedMemory>"), std::string::npos) << xml;
  ft::ParticipantConfig c = config(10, "x");
  c.max_participants = 130;
  // The same indices as the Fast DDS backend probes (domain_ports::index_count).
  EXPECT_NE(ft::cyclonedds_config_xml(c).find("<MaxAutoParticipantIndex>137<"), std::string::npos);
}

// Both vendors map a domain to the same ports, and with the
// project's domain gain (700, not the spec's 250) every index of a large run
// stays inside its own domain's ports.
TEST(CycloneDdsConfig, UsesTheProjectsPortPlan) {
  const std::string xml = ft::cyclonedds_config_xml(config(10, "x"));
  EXPECT_NE(xml.find("<Ports><Base>7400</Base><DomainGain>700</DomainGain><ParticipantGain>2</ParticipantGain>"
                     "<MulticastMetaOffset>0</MulticastMetaOffset><UnicastMetaOffset>10</UnicastMetaOffset>"
                     "<MulticastDataOffset>1</MulticastDataOffset><UnicastDataOffset>11</UnicastDataOffset></Ports>"),
            std::string::npos)
      << xml;
}

TEST(CycloneDdsParticipant, DomainPlanIsEnforced) {
  try {
    make(83, "x");
    ADD_FAILURE() << "domain 83 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("83"), std::string::npos) << e.what();
  }
  ft::ParticipantConfig c = config(11, "x");
  c.max_participants = 337;
  EXPECT_THROW(ft::create_cyclonedds_participant(c), std::invalid_argument);
}

TEST(CycloneDdsConfig, ContainerModeUsesGivenPeersAndInterface) {
  ft::ParticipantConfig c = config(10, "x");
  c.interface_address = "";
  c.peers = {"world", "10.5.0.3"};
  c.multicast = true;
  const std::string xml = ft::cyclonedds_config_xml(c);
  EXPECT_EQ(xml.find("NetworkInterface"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<Peer address=\"world\"/><Peer address=\"10.5.0.3\"/>"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<AllowMulticast>true</AllowMulticast>"), std::string::npos) << xml;
  c.interface_address = "eth1";
  EXPECT_NE(ft::cyclonedds_config_xml(c).find("<NetworkInterface name=\"eth1\"/>"), std::string::npos);
}

// Network hygiene (no packet may leave loopback by default): in the default
// configuration every UDP socket of this process is bound to 127.0.0.1 (Cyclone
// 0.10 binds its receive sockets to the wildcard by itself: bind_pin.hpp),
// none IPv6, and discovery still works over loopback.
TEST(CycloneDdsParticipant, DefaultModeBindsOnlyLoopback) {
  const TestDomain d(11);
  auto a = make(d, "a");
  auto b = make(d, "b");
  auto w = a->create_writer<ft::NeighbourState>();
  auto r = b->create_reader<ft::NeighbourState>();
  ASSERT_TRUE(wait_matched(*a, *w, 1));

  std::set<std::string> inodes;
  if (DIR* d = opendir("/proc/self/fd")) {
    while (dirent* e = readdir(d)) {
      char target[256] = {};
      const std::string path = std::string("/proc/self/fd/") + e->d_name;
      const ssize_t n = readlink(path.c_str(), target, sizeof target - 1);
      if (n > 0 && std::strncmp(target, "socket:[", 8) == 0)
        inodes.insert(std::string(target + 8, target + n - 1));
    }
    closedir(d);
  }
  auto sockets = [&](const char* table) {
    std::vector<std::string> local;
    std::ifstream f(table);
    std::string line;
    std::getline(f, line);  // header
    while (std::getline(f, line)) {
      std::istringstream s(line);
      std::string sl, loc, rem, st, q, tr, rt, uid, to, inode;
      s >> sl >> loc >> rem >> st >> q >> tr >> rt >> uid >> to >> inode;
      if (inodes.count(inode)) local.push_back(loc);
    }
    return local;
  };
  const auto v4 = sockets("/proc/net/udp");
  const auto v6 = sockets("/proc/net/udp6");
  EXPECT_TRUE(v6.empty());
  ASSERT_FALSE(v4.empty());
  EXPECT_GE(v4.size(), 3u);  // discovery and data receive sockets, the transmit socket
  for (const std::string& loc : v4) EXPECT_EQ(loc.substr(0, loc.find(':')), "0100007F") << "socket bound to " << loc;
}

TEST(CycloneDdsParticipant, EveryTopicRoundTripsThroughAnotherProcess) {
  const TestDomain domain(12);
  Child child(domain);
  ASSERT_GT(child.pid(), 0);
  auto p = make(domain, "test");
  round_trip(*p, join_samples());
  round_trip(*p, assignment_samples());
  round_trip(*p, config_samples());
  round_trip(*p, status_samples());
  round_trip(*p, body_samples());
  round_trip(*p, state_samples());
  round_trip(*p, control_samples());
}

// (token, id) of each Assignment, to compare what a reader got.
std::multiset<std::pair<std::uint64_t, std::int32_t>> pairs(const std::vector<ft::Assignment>& got) {
  std::multiset<std::pair<std::uint64_t, std::int32_t>> out;
  for (const auto& s : got) out.insert({s.token, s.id});
  return out;
}

// On a transient-local topic (Assignment: keyed by token): the recreated
// reader keeps what it received, gets the new partitions' histories, and
// never anything twice.
TEST(CycloneDdsParticipant, ReaderSetPartitionsSwitchesAndKeepsWhatItReceived) {
  using Pairs = std::multiset<std::pair<std::uint64_t, std::int32_t>>;
  ASSERT_TRUE(qos_of<ft::Assignment>().transient_local);
  const TestDomain d(14);
  auto a = make(d, "a");
  auto b = make(d, "b");
  auto w1 = a->create_writer<ft::Assignment>({"c1"});
  auto w2 = a->create_writer<ft::Assignment>({"c2"});
  auto r = b->create_reader<ft::Assignment>({"c1"});
  ASSERT_TRUE(wait_matched(*b, *r, 1));
  w1->write({1, 1});
  w2->write({2, 1});
  // Received by the reader, not yet taken.
  ASSERT_TRUE(wait_until(*b, [&] { return w1->matched_readers() == 1; }));
  std::this_thread::sleep_for(300ms);

  r->set_partitions({"c2"});  // recreates the reader on Cyclone
  EXPECT_EQ(b->counters().snapshot().partition_changes, 1u);
  std::vector<ft::Assignment> got;
  // c1's sample received before the switch + c2's history (transient-local).
  ASSERT_TRUE(take_at_least(*b, *r, got, 2));
  ASSERT_TRUE(wait_until(*b, [&] { return r->matched_writers() == 1 && w1->matched_readers() == 0; }));
  std::this_thread::sleep_for(200ms);
  r->take(got);
  EXPECT_EQ(pairs(got), (Pairs{{1, 1}, {2, 1}}));

  // Only c2 is heard now. New keys, so that each writer's history holds an
  // instance this reader delivered and one it did not.
  w1->write({3, 2});
  w2->write({4, 2});
  got.clear();
  ASSERT_TRUE(take_at_least(*b, *r, got, 1));
  std::this_thread::sleep_for(200ms);
  r->take(got);
  EXPECT_EQ(pairs(got), (Pairs{{4, 2}}));

  // Widening to {c1, c2}: c1's history arrives, but only the part this
  // reader has not delivered yet: (1, 1) came before the first switch, and
  // c2's history (2, 1), (4, 2) was delivered too. Nothing twice.
  r->set_partitions({"c1", "c2"});
  got.clear();
  ASSERT_TRUE(take_at_least(*b, *r, got, 1));
  std::this_thread::sleep_for(300ms);
  r->take(got);
  EXPECT_EQ(pairs(got), (Pairs{{3, 2}})) << "history delivered twice?";
  EXPECT_EQ(r->matched_writers(), 2);

  // New samples from both partitions flow.
  w1->write({1, 3});
  w2->write({2, 3});
  got.clear();
  ASSERT_TRUE(take_at_least(*b, *r, got, 2));
  EXPECT_EQ(pairs(got), (Pairs{{1, 3}, {2, 3}}));
}

TEST(CycloneDdsParticipant, WriterSetPartitionsMovesItsSamples) {
  const TestDomain d(15);
  auto a = make(d, "a");
  auto b = make(d, "b");
  auto w = a->create_writer<ft::Body>({"a1"});
  auto r1 = b->create_reader<ft::Body>({"a1"});
  auto r2 = b->create_reader<ft::Body>({"a2"});
  ASSERT_TRUE(wait_matched(*a, *w, 1));
  w->write(body_samples()[0]);
  std::vector<ft::Body> g1, g2;
  ASSERT_TRUE(take_at_least(*b, *r1, g1, 1));
  w->set_partitions({"a2"});
  EXPECT_EQ(a->counters().snapshot().partition_changes, 1u);
  ASSERT_TRUE(wait_until(*a, [&] { return w->matched_readers() == 1 && r2->matched_writers() == 1; }));
  w->write(body_samples()[2]);
  ASSERT_TRUE(take_at_least(*b, *r2, g2, 1));
  EXPECT_TRUE(equal(g2[0], body_samples()[2]));
  std::this_thread::sleep_for(200ms);
  r1->take(g1);
  EXPECT_EQ(g1.size(), 1u);
}

TEST(CycloneDdsParticipant, FiftyKeysKept) {
  const TestDomain d(17);
  auto a = make(d, "a");
  auto b = make(d, "b");
  // A reliable transient-local topic, one writer with 50 keys (the world's
  // assignments): the live reader gets each once, a late joiner all 50.
  auto w = a->create_writer<ft::Assignment>();
  auto live = b->create_reader<ft::Assignment>();
  ASSERT_TRUE(wait_matched(*a, *w, 1));
  for (int id = 0; id < 50; ++id) w->write({static_cast<std::uint64_t>(1000 + id), id});
  std::vector<ft::Assignment> got;
  ASSERT_TRUE(take_at_least(*b, *live, got, 50));
  std::set<std::uint64_t> tokens;
  for (const auto& s : got) tokens.insert(s.token);
  EXPECT_EQ(tokens.size(), 50u);
  EXPECT_EQ(got.size(), 50u);
  // ... and a late joiner gets all 50 instances too.
  auto late = b->create_reader<ft::Assignment>();
  got.clear();
  ASSERT_TRUE(take_at_least(*b, *late, got, 50));
  tokens.clear();
  for (const auto& s : got) tokens.insert(s.token);
  EXPECT_EQ(tokens.size(), 50u);
  // The best-effort per-step topics: 50 keys written faster than they are
  // taken are all held at once. A round writes every key, lets the samples
  // land and takes once, so a reader that keeps fewer instances cannot pass
  // by being emptied in between; a round that lost a sample is repeated (at
  // most 20 rounds).
  auto sw = a->create_writer<ft::NeighbourState>();
  auto sr = b->create_reader<ft::NeighbourState>();
  auto ctl_w = a->create_writer<ft::Control>();
  auto ctl_r = b->create_reader<ft::Control>();
  ASSERT_TRUE(wait_matched(*a, *sw, 1));
  ASSERT_TRUE(wait_matched(*a, *ctl_w, 1));
  std::size_t most_s = 0, most_c = 0;
  for (int round = 0; round < 20 && (most_s < 50 || most_c < 50); ++round) {
    for (int id = 0; id < 50; ++id) sw->write({id, 7, {double(id), 0, 0}, {}});
    for (int id = 0; id < 50; ++id) ctl_w->write({id, 1, {}, 0, 0, {}});
    b->wait_for_data(1s);
    std::this_thread::sleep_for(300ms);
    std::vector<ft::NeighbourState> states;
    std::vector<ft::Control> ctl;
    sr->take(states);
    ctl_r->take(ctl);
    std::set<int> ids_s, ids_c;
    for (const auto& s : states) ids_s.insert(s.id);
    for (const auto& c : ctl) ids_c.insert(c.id);
    most_s = std::max(most_s, ids_s.size());
    most_c = std::max(most_c, ids_c.size());
  }
  EXPECT_EQ(most_s, 50u);
  EXPECT_EQ(most_c, 50u);
}

TEST(CycloneDdsParticipant, WaitForDataTimesOutWithoutData) {
  const TestDomain d(19);
  auto a = make(d, "a");
  auto r = a->create_reader<ft::RunStatus>();
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(a->wait_for_data(100ms));
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 90ms);
  std::vector<ft::RunStatus> got;
  EXPECT_EQ(r->take(got), 0u);
}

TEST(CycloneDdsParticipant, TwoParticipantsAcrossProcessesMatchForEveryEndpointKind) {
  // matched_readers()/matched_writers() through the wire, with partitions.
  const TestDomain domain(20);
  Child child(domain);
  auto p = make(domain, "test");
  auto w = p->create_writer<ft::Body>({"ping"});
  auto r = p->create_reader<ft::Body>({"pong"});
  auto stray = p->create_reader<ft::Body>({"elsewhere"});
  ASSERT_TRUE(wait_matched(*p, *w, 1, 20s));
  ASSERT_TRUE(wait_matched(*p, *r, 1, 20s));
  EXPECT_EQ(stray->matched_writers(), 0);
  EXPECT_EQ(w->matched_readers(), 1);
}

int main(int argc, char** argv) {
  char self[4096] = {};
  const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  g_self = n > 0 ? std::string(self, n) : std::string(argv[0]);
  if (argc >= 4 && std::string(argv[1]) == "--echo-child")
    return run_echo_child(std::atoi(argv[2]), std::atoi(argv[3]));
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
