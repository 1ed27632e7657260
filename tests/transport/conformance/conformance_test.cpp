// One suite, every backend the build has: the in-process one always, Fast DDS
// and Cyclone DDS when built. Each case checks a semantic the nodes rely on
// through the neutral interface only, and for every Topic expects what
// topic_qos() says at run time. On real DDS two (or three) participants share
// one process on loopback (ParticipantConfig defaults), so a case waits for
// matches and arrivals within bounds; on the in-process bus everything holds
// at once, and the same case checks that it does without waiting.
//
// DDS domain: 74 + the vendor's place in built_backends() (74 Fast DDS, 75
// Cyclone DDS in a build with both); no other test in tests/ uses 74..76, and
// with the default 130 participants a domain must be below 83 (RTPS ports).
// The cases of one vendor share its domain, so ctest runs them one at a time
// (RESOURCE_LOCK in CMakeLists.txt), and each holds a DomainLease on it, so
// a launcher that looks for a free domain meanwhile does not take it.
// Every endpoint is on a subtopic named after this process (ft_state_p<pid>,
// ...), so tests of other builds on the same domain are never matched.
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <unistd.h>
#include <vector>

#include "flocktrack/inprocess/inprocess_participant.hpp"
#include "flocktrack/transport/backend.hpp"
#include "flocktrack/transport/domain_lease.hpp"
#include "flocktrack/transport/participant.hpp"
#include "flocktrack/transport/serialized_size.hpp"
#include "topic_samples.hpp"

namespace fi = flocktrack::inprocess;
namespace ft = flocktrack::transport;
using flocktrack::testing::for_each_topic;
using flocktrack::testing::key_seqs;
using flocktrack::testing::name_of;
using flocktrack::testing::qos_of;
using flocktrack::testing::sample;
using KeySeq = std::pair<std::uint64_t, std::uint32_t>;
using namespace std::chrono_literals;

namespace {

constexpr const char* kInProcess = "inprocess";

std::vector<std::string> backends() {
  std::vector<std::string> names{kInProcess};
  for (const std::string& b : ft::built_backends()) names.push_back(b);
  return names;
}

int dds_domain(const std::string& vendor) {
  const auto built = ft::built_backends();
  return 74 + static_cast<int>(std::find(built.begin(), built.end(), vendor) - built.begin());
}

// What a reader keeps of `arrivals` under keep-last depth (per key when keyed), sorted:
// vendors hand out different instances in different orders.
template <class T>
std::vector<KeySeq> kept(const std::vector<KeySeq>& arrivals) {
  const ft::TopicQos q = qos_of<T>();
  std::map<std::uint64_t, int> later;
  std::vector<KeySeq> out;
  for (auto it = arrivals.rbegin(); it != arrivals.rend(); ++it)
    if (later[q.keyed ? it->first : 0]++ < q.depth) out.push_back(*it);
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<KeySeq> sorted(std::vector<KeySeq> v) {
  std::sort(v.begin(), v.end());
  return v;
}

// Rounds of samples: seq 1..per_key, keys 1..keys within each.
std::vector<KeySeq> rounds(int keys, int per_key) {
  std::vector<KeySeq> all;
  for (int seq = 1; seq <= per_key; ++seq)
    for (int key = 1; key <= keys; ++key) all.emplace_back(key, seq);
  return all;
}

template <class T>
void write_all(ft::Writer<T>& w, const std::vector<KeySeq>& samples) {
  for (const auto& [key, seq] : samples) w.write(sample<T>(key, seq));
}

// The descriptors of this process's open sockets.
std::set<int> open_sockets() {
  std::set<int> fds;
  for (const auto& entry : std::filesystem::directory_iterator("/proc/self/fd")) {
    struct stat st {};
    const int fd = std::stoi(entry.path().filename().string());
    if (::fstat(fd, &st) == 0 && S_ISSOCK(st.st_mode)) fds.insert(fd);
  }
  return fds;
}

int int_sysctl(const std::string& path) {
  std::ifstream in(path);
  int v = 0;
  in >> v;
  return v;
}

// What the kernel makes of SO_RCVBUF = asked: capped at the sysctl maximum,
// then doubled for its bookkeeping.
int kernel_buffer(int asked, const std::string& max_sysctl) { return 2 * std::min(asked, int_sysctl(max_sysctl)); }

// The largest SO_RCVBUF among `fds`.
int largest_receive_buffer(const std::set<int>& fds) {
  int largest = 0;
  for (int fd : fds) {
    int v = 0;
    socklen_t len = sizeof v;
    if (::getsockopt(fd, SOL_SOCKET, SO_RCVBUF, &v, &len) == 0) largest = std::max(largest, v);
  }
  return largest;
}

class Conformance : public ::testing::TestWithParam<std::string> {
 protected:
  bool dds() const { return GetParam() != kInProcess; }

  // Fast DDS as mixed-vendor runs configure it: endpoints recreated on a partition change.
  bool fastdds_recreates() const {
    const char* tuning = std::getenv("FLOCKTRACK_FASTDDS_TUNING");
    return GetParam() == "fastdds" && tuning != nullptr && std::string(tuning).find("recreate=1") != std::string::npos;
  }

  std::unique_ptr<ft::Participant> make(const std::string& name, ft::ParticipantConfig config = {}) {
    // config defaults: loopback only, no multicast
    config.name = "conformance-" + name;
    if (!dds()) return fi::create_inprocess_participant(bus_, config);
    config.domain_id = dds_domain(GetParam());
    if (!lease_) lease_ = ft::DomainLease::claim(config.domain_id);
    return ft::create_participant(GetParam(), config);
  }

  // Endpoints on a subtopic of this process's own, so that no other process
  // on the same DDS domain (another build's tests, say) is ever matched.
  std::string isolated(const std::string& subtopic) const {
    std::string name = "p";
    name.append(std::to_string(::getpid()));
    if (!subtopic.empty()) name.append("_").append(subtopic);
    return name;
  }
  template <class T>
  std::unique_ptr<ft::Writer<T>> writer(ft::Participant& p, const ft::Partitions& partitions = {},
                                        const std::string& subtopic = {}) const {
    return p.create_writer<T>(partitions, isolated(subtopic));
  }
  template <class T>
  std::unique_ptr<ft::Reader<T>> reader(ft::Participant& p, const ft::Partitions& partitions = {},
                                        const std::string& subtopic = {}) const {
    return p.create_reader<T>(partitions, isolated(subtopic));
  }

  // In process `done` must hold at once; on DDS it may take up to `timeout`
  // (generous: the machine may be busy with other runs).
  bool eventually(const std::function<bool()>& done, std::chrono::milliseconds timeout = 20s) const {
    if (!dds()) return done();
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!done()) {
      if (std::chrono::steady_clock::now() >= deadline) return done();
      std::this_thread::sleep_for(5ms);
    }
    return true;
  }

  // Time for what should not arrive to arrive all the same (DDS only).
  void settle() const {
    if (dds()) std::this_thread::sleep_for(300ms);
  }

  template <class T>
  bool matched(ft::Writer<T>& w, int readers) const {
    return eventually([&] { return w.matched_readers() == readers; });
  }
  template <class T>
  bool matched(ft::Reader<T>& r, int writers) const {
    return eventually([&] { return r.matched_writers() == writers; });
  }

  // Takes until `count` samples arrived, then settles and takes what else comes.
  template <class T>
  std::vector<T> take(ft::Participant& p, ft::Reader<T>& r, std::size_t count) const {
    std::vector<T> got;
    eventually([&] {
      p.wait_for_data(dds() ? 10ms : 0ms);
      r.take(got);
      return got.size() >= count;
    });
    settle();
    r.take(got);
    return got;
  }

  // Waits until a reader, which the caller does not take from, has received
  // what `probe` (a reader of the same participant and partitions) shows.
  template <class T>
  bool arrived(ft::Participant& p, ft::Reader<T>& probe, std::size_t count) const {
    return take(p, probe, count).size() >= count;
  }

  fi::Bus bus_;
  std::optional<ft::DomainLease> lease_;  // DDS only; released after the test body's participants
};

TEST_P(Conformance, VendorIsTheBackend) {
  auto a = make("a");
  EXPECT_EQ(a->vendor(), GetParam());
}

TEST_P(Conformance, EveryTopicRoundTripsFieldByField) {
  auto a = make("a"), b = make("b");
  for_each_topic([&]<class T>() {
    auto w = writer<T>(*a);
    auto r = reader<T>(*b);
    ASSERT_TRUE(matched(*w, 1) && matched(*r, 1)) << name_of<T>();
    const T sent = flocktrack::testing::rich_sample<T>();
    w->write(sent);
    const auto got = take(*b, *r, 1);
    ASSERT_EQ(got.size(), 1u) << name_of<T>();
    EXPECT_TRUE(flocktrack::testing::equal(got[0], sent)) << name_of<T>();
  });
}

TEST_P(Conformance, ReadersOfTheWritersOwnParticipantReceiveToo) {
  auto a = make("a"), b = make("b");
  auto w = writer<ft::NeighbourState>(*a);
  auto own = reader<ft::NeighbourState>(*a);
  auto other = reader<ft::NeighbourState>(*b);
  ASSERT_TRUE(matched(*w, 2) && matched(*own, 1) && matched(*other, 1));
  w->write(sample<ft::NeighbourState>(1, 1));
  EXPECT_EQ(take(*a, *own, 1).size(), 1u);
  EXPECT_EQ(take(*b, *other, 1).size(), 1u);
}

// The identity checks (id_owners.hpp) rest on this: every sample names the
// participant that wrote it, whichever of its writers, and a participant's
// key is what the others see. Across a partition change too (Cyclone makes
// a new reader then; Fast DDS may recreate the writer).
TEST_P(Conformance, EverySampleNamesTheParticipantThatWroteIt) {
  auto a = make("a"), b = make("b"), c = make("c");
  const ft::ParticipantKey none{};
  EXPECT_NE(a->key(), none);
  EXPECT_NE(a->key(), b->key());
  EXPECT_EQ(a->key(), a->key());
  for_each_topic([&]<class T>() {
    auto wa = writer<T>(*a, {"x"}), wb = writer<T>(*b, {"x"});
    auto r = reader<T>(*c, {"x"});
    ASSERT_TRUE(matched(*r, 2)) << name_of<T>();
    std::vector<T> got;
    std::vector<ft::ParticipantKey> senders;
    // One at a time: an unkeyed topic of depth 1 keeps only the newest.
    const auto take_until = [&](std::size_t count) {
      eventually([&] {
        c->wait_for_data(dds() ? 10ms : 0ms);
        r->take(got, &senders);
        return got.size() >= count;
      });
    };
    wa->write(sample<T>(1, 1));
    take_until(1);
    wb->write(sample<T>(2, 2));
    take_until(2);
    r->set_partitions({"x", "y"});  // Cyclone makes a new reader: the senders must follow
    wa->write(sample<T>(3, 3));
    take_until(3);
    ASSERT_EQ(senders.size(), got.size()) << name_of<T>();
    ASSERT_GE(got.size(), 3u) << name_of<T>();
    for (std::size_t i = 0; i < got.size(); ++i) {
      const std::uint32_t seq = flocktrack::testing::key_seq(got[i]).second;
      EXPECT_EQ(senders[i], seq == 2 ? b->key() : a->key()) << name_of<T>() << " seq " << seq;
    }
  });
}

TEST_P(Conformance, PartitionsFilterAndEmptyIsTheDefaultPartition) {
  auto a = make("a"), b = make("b");
  auto w = writer<ft::NeighbourState>(*a, {"c1"});
  auto r1 = reader<ft::NeighbourState>(*b, {"c1"});
  auto r012 = reader<ft::NeighbourState>(*b, {"c0", "c1", "c2"});
  auto r2 = reader<ft::NeighbourState>(*b, {"c2"});
  auto rdefault = reader<ft::NeighbourState>(*b);
  auto wdefault = writer<ft::NeighbourState>(*a);
  ASSERT_TRUE(matched(*w, 2) && matched(*r1, 1) && matched(*r012, 1));
  ASSERT_TRUE(matched(*wdefault, 1) && matched(*rdefault, 1));
  settle();
  EXPECT_EQ(w->matched_readers(), 2);
  EXPECT_EQ(r2->matched_writers(), 0);
  EXPECT_EQ(rdefault->matched_writers(), 1);
  w->write(sample<ft::NeighbourState>(1, 1));
  wdefault->write(sample<ft::NeighbourState>(2, 1));
  EXPECT_EQ(key_seqs(take(*b, *r1, 1)), (std::vector<KeySeq>{{1, 1}}));
  EXPECT_EQ(key_seqs(take(*b, *r012, 1)), (std::vector<KeySeq>{{1, 1}}));
  EXPECT_EQ(key_seqs(take(*b, *rdefault, 1)), (std::vector<KeySeq>{{2, 1}}));
  std::vector<ft::NeighbourState> none;
  r2->take(none);
  EXPECT_TRUE(none.empty());
}

TEST_P(Conformance, SubtopicsAreSeparateTopics) {
  auto a = make("a"), b = make("b");
  auto w = writer<ft::NeighbourState>(*a, {}, "r0_0");
  auto same = reader<ft::NeighbourState>(*b, {}, "r0_0");
  auto other = reader<ft::NeighbourState>(*b, {}, "r1_0");
  auto base = reader<ft::NeighbourState>(*b);
  ASSERT_TRUE(matched(*w, 1) && matched(*same, 1));
  settle();
  EXPECT_EQ(w->matched_readers(), 1);
  EXPECT_EQ(other->matched_writers(), 0);
  EXPECT_EQ(base->matched_writers(), 0);
  w->write(sample<ft::NeighbourState>(1, 1));
  EXPECT_EQ(take(*b, *same, 1).size(), 1u);
  std::vector<ft::NeighbourState> none;
  other->take(none);
  base->take(none);
  EXPECT_TRUE(none.empty());
}

TEST_P(Conformance, AReaderKeepsTheLastDepthSamplesPerInstanceForEveryTopic) {
  auto a = make("a"), b = make("b");
  for_each_topic([&]<class T>() {
    auto w = writer<T>(*a);
    auto r = reader<T>(*b);
    auto probe = reader<T>(*b);
    ASSERT_TRUE(matched(*w, 2) && matched(*r, 1) && matched(*probe, 1)) << name_of<T>();
    const auto written = rounds(3, qos_of<T>().depth + 2);
    write_all(*w, written);
    ASSERT_TRUE(arrived(*b, *probe, kept<T>(written).size())) << name_of<T>();
    std::vector<T> got;
    r->take(got);
    EXPECT_EQ(sorted(key_seqs(got)), kept<T>(written)) << name_of<T>();
  });
}

TEST_P(Conformance, ALateReaderGetsTheHistoryOnlyOnTransientLocalTopics) {
  auto a = make("a"), b = make("b");
  for_each_topic([&]<class T>() {
    const ft::TopicQos q = qos_of<T>();
    if (dds() && q.transient_local && !q.reliable) {
      std::cout << name_of<T>() << ": best-effort transient-local history is not checked on DDS\n";
      return;
    }
    auto w = writer<T>(*a);
    const auto written = rounds(3, q.depth + 2);
    write_all(*w, written);
    auto late = reader<T>(*b);
    ASSERT_TRUE(matched(*late, 1)) << name_of<T>();
    const auto want = q.transient_local ? kept<T>(written) : std::vector<KeySeq>{};
    EXPECT_EQ(sorted(key_seqs(take(*b, *late, want.size()))), want) << name_of<T>();
    w->write(sample<T>(9, 100));  // and then what is written live
    EXPECT_EQ(key_seqs(take(*b, *late, 1)), (std::vector<KeySeq>{{9, 100}})) << name_of<T>();
  });
}

// What the state exchange relies on when an agent changes region: the old
// writer goes, and what its readers received and did not take yet stays.
TEST_P(Conformance, ADestroyedWriterTakesItsHistoryButNotWhatReadersHold) {
  auto a = make("a"), b = make("b");
  for_each_topic([&]<class T>() {
    auto w = writer<T>(*a);
    auto early = reader<T>(*b);
    auto probe = reader<T>(*b);
    ASSERT_TRUE(matched(*w, 2) && matched(*early, 1) && matched(*probe, 1)) << name_of<T>();
    w->write(sample<T>(1, 1));
    ASSERT_TRUE(arrived(*b, *probe, 1)) << name_of<T>();
    w.reset();
    ASSERT_TRUE(matched(*early, 0)) << name_of<T>();
    auto late = reader<T>(*b);
    settle();
    std::vector<T> got;
    late->take(got);
    EXPECT_TRUE(got.empty()) << name_of<T>();
    early->take(got);
    EXPECT_EQ(key_seqs(got), (std::vector<KeySeq>{{1, 1}})) << name_of<T>();
  });
}

// A reader that moves into a writer's partition gets its history (the
// lock-step barrier relies on it for a neighbour matched late), and never a
// sample twice from the same writer. Keyed topics only: on an unkeyed one
// the two writers' samples are one instance, which keep-last lets hold one.
TEST_P(Conformance, AReaderMovingPartitionsGetsEachWritersHistoryOnce) {
  // Known divergence, see the end of this test.
  const bool redelivers = fastdds_recreates();
  auto a = make("a"), b = make("b");
  for_each_topic([&]<class T>() {
    const ft::TopicQos q = qos_of<T>();
    if (!q.keyed || (dds() && q.transient_local && !q.reliable)) return;
    const bool tl = q.transient_local;
    auto w1 = writer<T>(*a, {"c1"});
    auto w2 = writer<T>(*a, {"c2"});
    auto r = reader<T>(*b, {"c1"});
    auto probe = reader<T>(*b, {"c1"});
    ASSERT_TRUE(matched(*w1, 2) && matched(*r, 1) && matched(*probe, 1)) << name_of<T>();
    w1->write(sample<T>(1, 1));
    w2->write(sample<T>(2, 1));
    ASSERT_TRUE(arrived(*b, *probe, 1)) << name_of<T>();

    r->set_partitions({"c2"});
    ASSERT_TRUE(matched(*r, 1) && matched(*w1, 1)) << name_of<T>();
    // c1's sample, received before the move, and c2's history.
    const auto want = tl ? std::vector<KeySeq>{{1, 1}, {2, 1}} : std::vector<KeySeq>{{1, 1}};
    EXPECT_EQ(sorted(key_seqs(take(*b, *r, want.size()))), want) << name_of<T>();

    w1->write(sample<T>(1, 2));  // not heard in c2
    w2->write(sample<T>(2, 2));
    EXPECT_EQ(key_seqs(take(*b, *r, 1)), (std::vector<KeySeq>{{2, 2}})) << name_of<T>();

    // Back into c1 too: of w1's history only what this reader has not had.
    r->set_partitions({"c1", "c2"});
    ASSERT_TRUE(matched(*r, 2)) << name_of<T>();
    const auto replayed = tl ? std::vector<KeySeq>{{1, 2}} : std::vector<KeySeq>{};
    auto got = sorted(key_seqs(take(*b, *r, replayed.size())));
    if (redelivers && tl) got.erase(std::remove(got.begin(), got.end(), KeySeq{2, 2}), got.end());
    EXPECT_EQ(got, replayed) << name_of<T>();
  });
  if (redelivers)
    GTEST_SKIP() << "not checked: with recreate=1 the Fast DDS backend hands a recreated reader the history it "
                    "already delivered ((2, 2) again); the Cyclone backend filters it by writer and source "
                    "timestamp, the Fast DDS one does not yet";
}

TEST_P(Conformance, AWriterMovingPartitionsReachesItsNewReadersOnly) {
  auto a = make("a"), b = make("b");
  for_each_topic([&]<class T>() {
    auto w = writer<T>(*a, {"a1"});
    auto r1 = reader<T>(*b, {"a1"});
    auto r2 = reader<T>(*b, {"a2"});
    ASSERT_TRUE(matched(*w, 1) && matched(*r1, 1)) << name_of<T>();
    w->write(sample<T>(1, 1));
    std::vector<T> got1 = take(*b, *r1, 1);
    w->set_partitions({"a2"});
    ASSERT_TRUE(matched(*w, 1) && matched(*r2, 1) && matched(*r1, 0)) << name_of<T>();
    w->write(sample<T>(1, 2));
    const auto got2 = key_seqs(take(*b, *r2, 1));
    ASSERT_FALSE(got2.empty()) << name_of<T>();
    EXPECT_EQ(got2.back(), (KeySeq{1, 2})) << name_of<T>();
    r1->take(got1);
    EXPECT_EQ(key_seqs(got1), (std::vector<KeySeq>{{1, 1}})) << name_of<T>();
  });
}

// DDS's live partition change keeps the writer, and with it its history.
TEST_P(Conformance, AWriterMovingPartitionsKeepsItsHistoryForItsNewReaders) {
  if (GetParam() == "cyclonedds")
    GTEST_SKIP() << "Cyclone DDS 0.10 cannot change a live publisher's partitions: the backend recreates the "
                    "writer, whose history starts empty (transport/cyclonedds)";
  if (fastdds_recreates())
    GTEST_SKIP() << "FLOCKTRACK_FASTDDS_TUNING recreate=1 recreates the writer on a partition change";
  auto a = make("a"), b = make("b");
  int checked = 0;
  for_each_topic([&]<class T>() {
    if (!(qos_of<T>().transient_local && qos_of<T>().reliable)) return;
    ++checked;
    auto w = writer<T>(*a, {"a1"});
    auto r2 = reader<T>(*b, {"a2"});
    w->write(sample<T>(1, 1));
    w->set_partitions({"a2"});
    ASSERT_TRUE(matched(*r2, 1)) << name_of<T>();
    EXPECT_EQ(key_seqs(take(*b, *r2, 1)), (std::vector<KeySeq>{{1, 1}})) << name_of<T>();
  });
  if (checked == 0) GTEST_SKIP() << "no reliable transient-local topic in topics.hpp";
}

TEST_P(Conformance, MatchesAreCountedAndEachIsOneDiscoveryEventPerSide) {
  auto a = make("a"), b = make("b");
  auto events = [](const ft::Participant& p) { return p.counters().snapshot().discovery_events; };
  auto w = writer<ft::Control>(*a);
  auto r1 = reader<ft::Control>(*b);
  ASSERT_TRUE(matched(*w, 1) && matched(*r1, 1));
  ASSERT_TRUE(eventually([&] { return events(*a) >= 1 && events(*b) >= 1; }));
  settle();
  EXPECT_EQ(events(*a), 1u);
  EXPECT_EQ(events(*b), 1u);
  auto r2 = reader<ft::Control>(*b);
  ASSERT_TRUE(matched(*w, 2) && matched(*r2, 1));
  ASSERT_TRUE(eventually([&] { return events(*a) >= 2 && events(*b) >= 2; }));
  r1.reset();  // the writer's side sees the unmatch
  ASSERT_TRUE(matched(*w, 1));
  ASSERT_TRUE(eventually([&] { return events(*a) >= 3; }));
  settle();
  EXPECT_EQ(events(*a), 3u);
}

TEST_P(Conformance, CountersCountSamplesBytesAndPartitionChanges) {
  auto a = make("a"), b = make("b");
  auto w = writer<ft::Control>(*a);
  auto r = reader<ft::Control>(*b);
  ASSERT_TRUE(matched(*w, 1) && matched(*r, 1));
  const auto before_a = a->counters().snapshot(), before_b = b->counters().snapshot();
  std::uint64_t bytes = 0;
  for (int id = 0; id < 3; ++id) {  // three keys: no depth can drop one
    const ft::Control c = sample<ft::Control>(id, 1);
    bytes += ft::serialized_size(c);
    w->write(c);
  }
  ASSERT_EQ(take(*b, *r, 3).size(), 3u);
  const auto da = a->counters().snapshot() - before_a, db = b->counters().snapshot() - before_b;
  EXPECT_EQ(da[ft::Topic::Control].samples_sent, 3u);
  EXPECT_EQ(da[ft::Topic::Control].bytes_sent, bytes);
  EXPECT_EQ(db[ft::Topic::Control].samples_received, 3u);
  EXPECT_EQ(db[ft::Topic::Control].bytes_received, bytes);
  EXPECT_EQ(da.total().samples_received, 0u);
  EXPECT_EQ(db.total().samples_sent, 0u);
  w->set_partitions({"p"});
  r->set_partitions({"p"});
  r->set_partitions({"p", "q"});
  EXPECT_EQ(a->counters().snapshot().partition_changes, 1u);
  EXPECT_EQ(b->counters().snapshot().partition_changes, 2u);
}

TEST_P(Conformance, ADeliveryWakesTheReadersParticipant) {
  auto a = make("a"), b = make("b");
  auto w = writer<ft::RunStatus>(*a);
  auto r = reader<ft::RunStatus>(*b);
  ASSERT_TRUE(matched(*w, 1) && matched(*r, 1));
  if (!dds()) {
    EXPECT_FALSE(b->wait_for_data(0ms));  // DDS may wake spuriously (the interface allows it)
  }
  for (int i = 0; i < 100 && b->wait_for_data(0ms); ++i) {
  }  // consume what discovery may have signalled
  w->write(sample<ft::RunStatus>(1, 1));
  EXPECT_TRUE(b->wait_for_data(10s));
  std::vector<ft::RunStatus> got;
  EXPECT_EQ(r->take(got), 1u);
}

// The wake hint: a caller that needs k samples is woken by the k-th, not
// before it (each wake is a context switch), and still on its timeout.
TEST_P(Conformance, AWaitForSeveralSamplesWakesOnTheLastOfThem) {
  auto a = make("a"), b = make("b");
  auto w = writer<ft::NeighbourState>(*a);
  auto r = reader<ft::NeighbourState>(*b);
  ASSERT_TRUE(matched(*w, 1) && matched(*r, 1));
  for (int i = 0; i < 100 && b->wait_for_data(0ms); ++i) {
  }  // consume what discovery may have signalled
  w->write(sample<ft::NeighbourState>(1, 1));
  std::vector<ft::NeighbourState> got;
  ASSERT_TRUE(eventually([&] { return r->take(got) > 0 || !got.empty(); }));
  // One of the three samples asked for is here: the wait ends on its timeout.
  EXPECT_FALSE(b->wait_for_data(dds() ? 300ms : 0ms, 3));
  w->write(sample<ft::NeighbourState>(2, 1));
  w->write(sample<ft::NeighbourState>(3, 1));
  EXPECT_TRUE(b->wait_for_data(10s, 2));
  EXPECT_TRUE(eventually([&] {
    r->take(got);
    return got.size() == 3;
  }));
}

TEST_P(Conformance, FiftyInstancesOfEveryKeyedTopicAreKept) {
  auto a = make("a"), b = make("b");
  for_each_topic([&]<class T>() {
    const ft::TopicQos q = qos_of<T>();
    if (!q.keyed) return;
    auto w = writer<T>(*a);
    auto live = reader<T>(*b);
    ASSERT_TRUE(matched(*w, 1) && matched(*live, 1)) << name_of<T>();
    const auto written = rounds(50, 1);
    write_all(*w, written);
    EXPECT_EQ(sorted(key_seqs(take(*b, *live, 50))), written) << name_of<T>();
    if (!q.transient_local || (dds() && !q.reliable)) return;
    auto late = reader<T>(*b);
    EXPECT_EQ(sorted(key_seqs(take(*b, *late, 50))), written) << name_of<T>();
  });
}

TEST_P(Conformance, TheReceiveBufferAskedForIsWhatTheSocketsGet) {
  if (!dds()) GTEST_SKIP() << "the in-process bus has no sockets";
  // 3 MiB, or what net.core.rmem_max allows: either way above the OS default
  // (208 KiB) where the maximum is, so a backend that ignores the field is caught.
  const int asked = 3 << 20;
  const int want = kernel_buffer(asked, "/proc/sys/net/core/rmem_max");
  if (want <= int_sysctl("/proc/sys/net/core/rmem_default") * 2)
    GTEST_SKIP() << "net.core.rmem_max is not above the default here";
  const std::set<int> before = open_sockets();
  ft::ParticipantConfig config;
  config.receive_buffer_bytes = asked;
  auto a = make("a", config);
  std::set<int> opened;
  for (int fd : open_sockets())
    if (!before.contains(fd)) opened.insert(fd);
  ASSERT_FALSE(opened.empty());
  EXPECT_EQ(largest_receive_buffer(opened), want);
}

TEST_P(Conformance, BestEffortTopicsLoseWhatTheLossModelSaysAndReliableOnesNothing) {
  if (dds()) GTEST_SKIP() << "a DDS vendor cannot be told which samples to lose";
  bus_.set_loss(fi::LossModel{0.0, 1, [](const fi::DeliveryInfo& d) { return d.sample_index % 2 == 0; }});
  auto a = make("a"), b = make("b");
  for_each_topic([&]<class T>() {
    auto w = writer<T>(*a);
    auto r = reader<T>(*b);
    const auto written = rounds(4, 1);  // four keys, indices 0..3
    write_all(*w, written);
    const auto want = qos_of<T>().reliable ? kept<T>(written) : kept<T>({{2, 1}, {4, 1}});
    EXPECT_EQ(sorted(key_seqs(take(*b, *r, want.size()))), want) << name_of<T>();
  });
}

INSTANTIATE_TEST_SUITE_P(Backends, Conformance, ::testing::ValuesIn(backends()),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

}  // namespace
