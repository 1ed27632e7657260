// The in-process backend on its own: what the conformance suite
// (tests/transport/conformance, run over every backend) does not check, and
// what only holds exactly here because delivery is synchronous: the bus's
// inspection and loss model, lifetimes and threads, and the exact outcome of
// partition moves, matches and wake-ups. Every QoS-dependent test runs over
// every Topic and expects what topic_qos() says at run time, so a change of
// topics.hpp changes the expectation, not the test.
#include "flocktrack/inprocess/inprocess_participant.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <map>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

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

template <class T>
std::vector<T> take(ft::Reader<T>& r) {
  std::vector<T> got;
  r.take(got);
  return got;
}

std::uint64_t events(const ft::Participant& p) { return p.counters().snapshot().discovery_events; }

// What a reader keeps of `arrivals` (in arrival order) under keep-last
// `depth`: the last `depth` per key when keyed, the last `depth` when not.
template <class T>
std::vector<KeySeq> keep_last(const std::vector<KeySeq>& arrivals) {
  const ft::TopicQos q = qos_of<T>();
  std::map<std::uint64_t, int> later;  // per instance, arrivals after this one
  std::vector<KeySeq> kept;
  for (auto it = arrivals.rbegin(); it != arrivals.rend(); ++it)
    if (later[q.keyed ? it->first : 0]++ < q.depth) kept.insert(kept.begin(), *it);
  return kept;
}

// Runs f.template operator()<T>() for the first topic whose QoS satisfies
// pred; returns false if there is none.
template <class Pred, class F>
bool with_first_topic(Pred pred, F&& f) {
  bool done = false;
  for_each_topic([&]<class T>() {
    if (done || !pred(qos_of<T>())) return;
    done = true;
    f.template operator()<T>();
  });
  return done;
}

}  // namespace

TEST(InProcessParticipant, VendorAndName) {
  fi::Bus bus;
  fi::InProcessParticipant p(bus, "world");
  EXPECT_EQ(p.vendor(), "inprocess");
  EXPECT_EQ(p.name(), "world");
  ft::ParticipantConfig c;
  c.name = "agent-7";
  auto q = fi::create_inprocess_participant(bus, c);
  auto w = q->create_writer<ft::RunStatus>();
  ASSERT_EQ(bus.writers().size(), 1u);
  EXPECT_EQ(bus.writers()[0].participant, "agent-7");
}

TEST(InProcessParticipant, EveryTopicArrivesWholeAtOtherParticipantsAndItsOwn) {
  fi::Bus bus;
  fi::InProcessParticipant a(bus, "a"), b(bus, "b");
  for_each_topic([&]<class T>() {
    auto w = a.create_writer<T>();
    auto ra = a.create_reader<T>();
    auto rb = b.create_reader<T>();
    const T sent = flocktrack::testing::rich_sample<T>();
    w->write(sent);
    for (ft::Reader<T>* r : {ra.get(), rb.get()}) {
      const auto got = take(*r);
      ASSERT_EQ(got.size(), 1u) << name_of<T>();
      EXPECT_TRUE(flocktrack::testing::equal(got[0], sent)) << name_of<T>();
    }
  });
}

TEST(InProcessParticipant, PartitionsMeetWhenTheyIntersectAndEmptyIsTheDefaultPartition) {
  fi::Bus bus;
  fi::InProcessParticipant a(bus, "a"), b(bus, "b");
  auto w = a.create_writer<ft::RunStatus>({"c1", "c2"});
  auto r2 = b.create_reader<ft::RunStatus>({"c2", "c3"});
  auto r3 = b.create_reader<ft::RunStatus>({"c3"});
  auto rdefault = b.create_reader<ft::RunStatus>();
  auto rnamed_default = b.create_reader<ft::RunStatus>({""});
  auto wdefault = a.create_writer<ft::RunStatus>();
  EXPECT_EQ(w->matched_readers(), 1);
  EXPECT_EQ(wdefault->matched_readers(), 2);  // {} and {""}
  EXPECT_EQ(r3->matched_writers(), 0);
  w->write(sample<ft::RunStatus>(1, 1));
  EXPECT_EQ(take(*r2).size(), 1u);
  EXPECT_TRUE(take(*r3).empty());
  EXPECT_TRUE(take(*rdefault).empty());
  wdefault->write(sample<ft::RunStatus>(1, 2));
  EXPECT_EQ(take(*rdefault).size(), 1u);
  EXPECT_EQ(take(*rnamed_default).size(), 1u);
  EXPECT_TRUE(take(*r2).empty());
}

TEST(InProcessParticipant, WildcardPartitionsAreRefusedNotMisread) {
  fi::Bus bus;
  fi::InProcessParticipant a(bus, "a");
  EXPECT_THROW(a.create_reader<ft::RunStatus>({"c*"}), std::invalid_argument);
  auto w = a.create_writer<ft::RunStatus>({"c1"});
  EXPECT_THROW(w->set_partitions({"c?"}), std::invalid_argument);
}

// A reader that moves into a writer's partition gets its history (on
// transient-local topics), but never a sample twice from the same writer.
TEST(InProcessParticipant, AReaderMovingPartitionsGetsEachWritersHistoryOnce) {
  fi::Bus bus;
  fi::InProcessParticipant a(bus, "a"), b(bus, "b");
  for_each_topic([&]<class T>() {
    const bool tl = qos_of<T>().transient_local;
    auto w1 = a.create_writer<T>({"c1"});
    auto w2 = a.create_writer<T>({"c2"});
    auto r = b.create_reader<T>({"c1"});
    w1->write(sample<T>(1, 1));
    w2->write(sample<T>(2, 1));
    r->set_partitions({"c2"});
    EXPECT_EQ(r->matched_writers(), 1);
    // c1's sample, received before the move, and c2's history.
    const std::vector<KeySeq> arrived = tl ? std::vector<KeySeq>{{1, 1}, {2, 1}} : std::vector<KeySeq>{{1, 1}};
    EXPECT_EQ(key_seqs(take(*r)), keep_last<T>(arrived)) << name_of<T>();

    w1->write(sample<T>(1, 2));  // not heard in c2
    w2->write(sample<T>(2, 2));
    EXPECT_EQ(key_seqs(take(*r)), (std::vector<KeySeq>{{2, 2}})) << name_of<T>();

    // Back into c1 too: of w1's history, only what this reader has not had
    // from w1 yet: (1, 2), not (1, 1) again.
    r->set_partitions({"c1", "c2"});
    EXPECT_EQ(r->matched_writers(), 2);
    const std::vector<KeySeq> replayed = tl ? std::vector<KeySeq>{{1, 2}} : std::vector<KeySeq>{};
    EXPECT_EQ(key_seqs(take(*r)), replayed) << name_of<T>();

    // Out and in again with nothing new written: nothing new to hand out.
    r->set_partitions({"c3"});
    r->set_partitions({"c1", "c2"});
    EXPECT_TRUE(take(*r).empty()) << name_of<T>();
  });
}

TEST(InProcessParticipant, AWriterMovingPartitionsKeepsItsHistoryForItsNewReaders) {
  fi::Bus bus;
  fi::InProcessParticipant a(bus, "a"), b(bus, "b");
  for_each_topic([&]<class T>() {
    auto w = a.create_writer<T>({"a1"});
    auto r1 = b.create_reader<T>({"a1"});
    auto r2 = b.create_reader<T>({"a2"});
    w->write(sample<T>(1, 1));
    w->set_partitions({"a2"});
    EXPECT_EQ(w->matched_readers(), 1);
    EXPECT_EQ(r1->matched_writers(), 0);
    const std::vector<KeySeq> history = qos_of<T>().transient_local ? std::vector<KeySeq>{{1, 1}} : std::vector<KeySeq>{};
    EXPECT_EQ(key_seqs(take(*r2)), history) << name_of<T>();
    w->write(sample<T>(1, 2));
    EXPECT_EQ(key_seqs(take(*r2)), (std::vector<KeySeq>{{1, 2}})) << name_of<T>();
    EXPECT_EQ(key_seqs(take(*r1)), (std::vector<KeySeq>{{1, 1}})) << name_of<T>();
  });
}

TEST(InProcessParticipant, MatchesAndUnmatchesAreCountedAndAreDiscoveryEvents) {
  fi::Bus bus;
  fi::InProcessParticipant a(bus, "a"), b(bus, "b");
  auto w = a.create_writer<ft::Control>({"p"});
  EXPECT_EQ(w->matched_readers(), 0);
  EXPECT_EQ(events(a), 0u);
  auto r1 = b.create_reader<ft::Control>({"p"});
  EXPECT_EQ(w->matched_readers(), 1);
  EXPECT_EQ(r1->matched_writers(), 1);
  EXPECT_EQ(events(a), 1u);  // one per endpoint per match, as the vendors' matched listeners
  EXPECT_EQ(events(b), 1u);
  auto r2 = b.create_reader<ft::Control>({"p"});
  EXPECT_EQ(w->matched_readers(), 2);
  EXPECT_EQ(events(a), 2u);
  EXPECT_EQ(events(b), 2u);

  r2->set_partitions({"q"});  // unmatch: both sides hear it
  EXPECT_EQ(w->matched_readers(), 1);
  EXPECT_EQ(r2->matched_writers(), 0);
  EXPECT_EQ(events(a), 3u);
  EXPECT_EQ(events(b), 3u);

  r1.reset();  // a destroyed endpoint hears nothing more; its peer does
  EXPECT_EQ(w->matched_readers(), 0);
  EXPECT_EQ(events(a), 4u);
  EXPECT_EQ(events(b), 3u);

  r2->set_partitions({"p"});
  w.reset();
  EXPECT_EQ(r2->matched_writers(), 0);
  EXPECT_EQ(events(a), 5u);
  EXPECT_EQ(events(b), 5u);  // the match (4) and the writer's going (5)
}

TEST(InProcessParticipant, AMatchInsideOneParticipantIsTwoEventsThere) {
  fi::Bus bus;
  fi::InProcessParticipant a(bus, "a");
  auto w = a.create_writer<ft::NeighbourState>();
  auto r = a.create_reader<ft::NeighbourState>();
  EXPECT_EQ(events(a), 2u);
  EXPECT_EQ(w->matched_readers(), 1);
}

TEST(InProcessParticipant, ADeliveryWakesTheReadersParticipantOnly) {
  fi::Bus bus;
  fi::InProcessParticipant a(bus, "a"), b(bus, "b");
  auto w = a.create_writer<ft::RunStatus>();
  auto r = b.create_reader<ft::RunStatus>();
  EXPECT_FALSE(b.wait_for_data(0ms));
  w->write(sample<ft::RunStatus>(1, 1));
  EXPECT_TRUE(b.wait_for_data(0ms));
  EXPECT_FALSE(b.wait_for_data(0ms));  // consumed
  EXPECT_FALSE(a.wait_for_data(0ms));  // a has no reader

  // A node waiting in its own thread is woken by the write (the long
  // timeout only bounds the test if the wake-up were missing).
  std::atomic<bool> woke{false};
  std::thread waiter([&] { woke = b.wait_for_data(60s); });
  w->write(sample<ft::RunStatus>(1, 2));
  waiter.join();
  EXPECT_TRUE(woke);
}

TEST(InProcessParticipant, AHistoryReplayWakesTheReader) {
  fi::Bus bus;
  fi::InProcessParticipant a(bus, "a"), b(bus, "b");
  const bool ran = with_first_topic([](const ft::TopicQos& q) { return q.transient_local; }, [&]<class T>() {
    auto w = a.create_writer<T>();
    w->write(sample<T>(1, 1));
    auto r = b.create_reader<T>();
    EXPECT_TRUE(b.wait_for_data(0ms)) << name_of<T>();
    EXPECT_EQ(take(*r).size(), 1u) << name_of<T>();
  });
  if (!ran) GTEST_SKIP() << "no transient-local topic in topics.hpp";
}

TEST(InProcessParticipant, CountersCountSamplesBytesAndPartitionChanges) {
  fi::Bus bus;
  fi::InProcessParticipant a(bus, "a"), b(bus, "b");
  auto w = a.create_writer<ft::Control>({"p"});
  auto r = b.create_reader<ft::Control>({"p"});
  ft::Control c = sample<ft::Control>(1, 1);
  w->write(c);
  w->write(sample<ft::Control>(2, 1));
  EXPECT_EQ(take(*r).size(), 2u);
  const auto sa = a.counters().snapshot(), sb = b.counters().snapshot();
  EXPECT_EQ(sa[ft::Topic::Control].samples_sent, 2u);
  EXPECT_EQ(sa[ft::Topic::Control].bytes_sent, 2 * ft::serialized_size(c));
  EXPECT_EQ(sb[ft::Topic::Control].samples_received, 2u);
  EXPECT_EQ(sb[ft::Topic::Control].bytes_received, 2 * ft::serialized_size(c));
  EXPECT_EQ(sa.total().samples_received, 0u);
  w->set_partitions({"q"});
  r->set_partitions({"q"});
  r->set_partitions({"p", "q"});
  EXPECT_EQ(a.counters().snapshot().partition_changes, 1u);
  EXPECT_EQ(b.counters().snapshot().partition_changes, 2u);
  EXPECT_EQ(bus.stats().partition_changes, 3);
}

TEST(InProcessParticipant, ManyInstancesAreAllKept) {
  fi::Bus bus;
  fi::InProcessParticipant a(bus, "a"), b(bus, "b");
  auto w = a.create_writer<ft::JoinRequest>();
  auto r = b.create_reader<ft::JoinRequest>();
  for (std::uint64_t token = 0; token < 3000; ++token) w->write(sample<ft::JoinRequest>(token, 1));
  const auto live = take(*r);
  auto late = b.create_reader<ft::JoinRequest>();
  const auto history = take(*late);
  EXPECT_EQ(live.size(), qos_of<ft::JoinRequest>().keyed ? 3000u : std::size_t(qos_of<ft::JoinRequest>().depth));
  EXPECT_EQ(history.size(), qos_of<ft::JoinRequest>().transient_local ? live.size() : 0u);
}

// ---- the loss model -------------------------------------------------------------

TEST(InProcessLoss, APredicateDropsExactlyTheDeliveriesItNames) {
  std::vector<fi::DeliveryInfo> asked;
  fi::LossModel loss;
  loss.drop = [&](const fi::DeliveryInfo& d) {
    asked.push_back(d);
    return d.reader_participant == "b" && d.sample_index == 1;
  };
  fi::Bus bus(loss);
  fi::InProcessParticipant a(bus, "a"), b(bus, "b"), c(bus, "c");
  int best_effort = 0;
  for_each_topic([&]<class T>() {
    asked.clear();
    auto w = a.create_writer<T>({}, "sub");
    auto rb = b.create_reader<T>({}, "sub");
    auto rc = c.create_reader<T>({}, "sub");
    for (std::uint32_t seq = 0; seq < 3; ++seq) w->write(sample<T>(seq, seq));  // three keys: depth never bites
    const auto gb = key_seqs(take(*rb)), gc = key_seqs(take(*rc));
    const std::vector<KeySeq> all{{0, 0}, {1, 1}, {2, 2}};
    if (qos_of<T>().reliable) {
      EXPECT_TRUE(asked.empty()) << name_of<T>() << ": a reliable topic consulted the loss model";
      EXPECT_EQ(gb, keep_last<T>(all)) << name_of<T>();
      return;
    }
    ++best_effort;
    ASSERT_EQ(asked.size(), 6u) << name_of<T>();
    EXPECT_EQ(asked[0].topic, ft::TopicTraits<T>::id);
    EXPECT_EQ(asked[0].dds_topic, name_of<T>() + "_sub");
    EXPECT_EQ(asked[0].writer_participant, "a");
    EXPECT_EQ(asked[0].reader_participant, "b");
    EXPECT_EQ(asked[1].reader_participant, "c");
    EXPECT_EQ(asked[5].sample_index, 2u);
    EXPECT_EQ(gb, keep_last<T>({{0, 0}, {2, 2}})) << name_of<T>();
    EXPECT_EQ(gc, keep_last<T>(all)) << name_of<T>();
  });
  if (best_effort == 0) GTEST_SKIP() << "no best-effort topic in topics.hpp: only the reliable half ran";
  EXPECT_EQ(bus.stats().samples_lost, static_cast<std::uint64_t>(best_effort));
}

// The generator is seeded, so a run loses the same samples every time.
TEST(InProcessLoss, ADropProbabilityLosesASeededShareOfBestEffortSamples) {
  const bool ran = with_first_topic([](const ft::TopicQos& q) { return !q.reliable && q.keyed; }, [&]<class T>() {
    auto run = [](double p, std::uint64_t seed) {
      fi::Bus bus(fi::LossModel{p, seed, {}});
      fi::InProcessParticipant a(bus, "a"), b(bus, "b");
      auto w = a.create_writer<T>();
      auto r = b.create_reader<T>();
      for (std::uint32_t i = 0; i < 400; ++i) w->write(sample<T>(i, i));  // a key each: depth never bites
      return key_seqs(take(*r));
    };
    const auto once = run(0.5, 7), again = run(0.5, 7), other = run(0.5, 8);
    EXPECT_EQ(once, again) << name_of<T>();
    EXPECT_NE(once, other) << name_of<T>();
    // Binomial(400, 0.5) outside (100, 300) is impossible in practice, and
    // the seed makes it the same count every run.
    EXPECT_GT(once.size(), 100u);
    EXPECT_LT(once.size(), 300u);
    EXPECT_EQ(run(0.0, 1).size(), 400u);
    EXPECT_TRUE(run(1.0, 1).empty());
  });
  if (!ran) GTEST_SKIP() << "no keyed best-effort topic in topics.hpp";
}

TEST(InProcessLoss, AProbabilityOutsideZeroToOneIsRefused) {
  EXPECT_THROW(fi::Bus(fi::LossModel{1.5, 1, {}}), std::invalid_argument);
  fi::Bus bus;
  EXPECT_THROW(bus.set_loss(fi::LossModel{-0.1, 1, {}}), std::invalid_argument);
}

// ---- lifetimes and threads --------------------------------------------------------

TEST(InProcessParticipant, EndpointsOutlivingTheirParticipantAreDetached) {
  fi::Bus bus;
  auto a = std::make_unique<fi::InProcessParticipant>(bus, "a");
  fi::InProcessParticipant b(bus, "b");
  auto w = a->create_writer<ft::RunStatus>();
  auto r = b.create_reader<ft::RunStatus>();
  auto own = a->create_reader<ft::RunStatus>();
  const auto before = events(b);
  a.reset();
  EXPECT_EQ(r->matched_writers(), 0);
  EXPECT_EQ(events(b), before + 1);
  EXPECT_EQ(w->matched_readers(), 0);
  EXPECT_TRUE(bus.writers().empty());
  EXPECT_EQ(bus.readers().size(), 1u);
  std::vector<ft::RunStatus> got;
  EXPECT_THROW(own->take(got), std::logic_error);
  w.reset();  // destroying them afterwards is fine
  own.reset();
}

TEST(InProcessParticipant, TheBusMayGoBeforeItsParticipants) {
  auto bus = std::make_unique<fi::Bus>();
  fi::InProcessParticipant a(*bus, "a");
  auto w = a.create_writer<ft::RunStatus>();
  auto r = a.create_reader<ft::RunStatus>();
  bus.reset();
  w->write(sample<ft::RunStatus>(1, 1));
  EXPECT_EQ(take(*r).size(), 1u);
}

// Nodes in threads of their own: four writers and a reader at once, on a
// reliable keyed topic with a key per sample, so nothing may be missing.
TEST(InProcessParticipant, ConcurrentWritersAndAReaderLoseNothingReliable) {
  if (!(qos_of<ft::JoinRequest>().reliable && qos_of<ft::JoinRequest>().keyed))
    GTEST_SKIP() << "JoinRequest is no longer reliable and keyed";
  fi::Bus bus;
  fi::InProcessParticipant reader_side(bus, "world");
  auto r = reader_side.create_reader<ft::JoinRequest>();
  constexpr int kThreads = 4, kEach = 500;
  std::atomic<int> finished{0};
  std::vector<std::thread> writers;
  for (int t = 0; t < kThreads; ++t)
    writers.emplace_back([&bus, &finished, t] {
      fi::InProcessParticipant p(bus, "agent-" + std::to_string(t));
      auto w = p.create_writer<ft::JoinRequest>();
      for (int i = 0; i < kEach; ++i) w->write(sample<ft::JoinRequest>(t * kEach + i, i));
      ++finished;
    });
  std::set<std::uint64_t> tokens;
  std::vector<ft::JoinRequest> got;
  auto drain = [&] {
    got.clear();
    r->take(got);
    for (const auto& j : got) tokens.insert(j.token);
  };
  while (finished < kThreads) {  // ends with the writers, whatever arrived
    reader_side.wait_for_data(10ms);
    drain();
  }
  for (auto& t : writers) t.join();
  drain();
  EXPECT_EQ(tokens.size(), static_cast<std::size_t>(kThreads * kEach));
}

// ---- inspection ---------------------------------------------------------------------

TEST(InProcessBus, ListsTheEndpointsAsTheyAreNow) {
  fi::Bus bus;
  fi::InProcessParticipant a(bus, "a"), b(bus, "b");
  auto w = a.create_writer<ft::NeighbourState>({"c0_0"}, "r0_0");
  auto r = b.create_reader<ft::NeighbourState>({"c0_0", "c1_0"}, "r0_0");
  auto other = b.create_reader<ft::NeighbourState>({}, "r1_0");
  w->set_partitions({"c1_0"});
  ASSERT_EQ(bus.writers().size(), 1u);
  const fi::EndpointInfo wi = bus.writers()[0];
  EXPECT_EQ(wi.participant, "a");
  EXPECT_EQ(wi.topic, ft::Topic::State);
  EXPECT_EQ(wi.dds_topic, "ft_state_r0_0");
  EXPECT_EQ(wi.partitions, ft::Partitions{"c1_0"});
  EXPECT_EQ(wi.matched, 1);
  ASSERT_EQ(bus.readers_on("ft_state_r0_0").size(), 1u);
  EXPECT_EQ(bus.readers_on("ft_state_r0_0")[0].partitions, (ft::Partitions{"c0_0", "c1_0"}));
  EXPECT_EQ(bus.readers().size(), 2u);
  EXPECT_TRUE(bus.writers_on("ft_state_r1_0").empty());
  other.reset();
  const fi::BusStats s = bus.stats();
  EXPECT_EQ(s.writers_created, 1);
  EXPECT_EQ(s.readers_created, 2);
  EXPECT_EQ(s.partition_changes, 1);
  EXPECT_EQ(bus.readers().size(), 1u);
}
