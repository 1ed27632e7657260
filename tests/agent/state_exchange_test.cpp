// StateExchange over the in-process transport: which topics and partitions an
// agent writes and reads as it moves, that nothing is lost on the way, and
// that it hands out a state only from the participant its id belongs to.
#include "flocktrack/agent/state_exchange.hpp"

#include <gtest/gtest.h>

#include <optional>

#include "flocktrack/inprocess/inprocess_participant.hpp"

namespace fa = flocktrack::agent;
namespace ft = flocktrack::transport;
using flocktrack::Vec;
using flocktrack::inprocess::Bus;
using flocktrack::inprocess::EndpointInfo;
using flocktrack::inprocess::InProcessParticipant;

namespace {

fa::CellScheme scheme() {
  fa::CellScheme s;
  s.side = 3.0;
  s.margin = 0.0;
  s.slack = 1.0;
  s.region_cells = 6;  // 18 m regions
  s.dimensions = 2;
  return s;
}

ft::NeighbourState state(int id, std::uint32_t step, const Vec& q) {
  return {id, step, {q.x(), q.y(), q.z()}, {0, 0, 0}};
}

// The state writer, when there is exactly one.
std::optional<EndpointInfo> only_writer(const Bus& bus) {
  std::vector<EndpointInfo> writers;
  for (const EndpointInfo& w : bus.writers())
    if (w.dds_topic.rfind("ft_state", 0) == 0) writers.push_back(w);
  return writers.size() == 1 ? std::optional<EndpointInfo>(writers[0]) : std::nullopt;
}

constexpr std::uint64_t kRun = 42;

// A world that gives id i to agents[i] and sends the roster.
struct World {
  World(Bus& bus, std::vector<const InProcessParticipant*> agents) : p(bus, "world") {
    for (std::size_t i = 0; i < agents.size(); ++i) owners.assign(static_cast<int>(i), agents[i]->key());
    roster = p.create_writer<ft::Roster>();
    roster->write(owners.to_roster(kRun));
  }
  InProcessParticipant p;
  ft::IdOwners owners;
  std::unique_ptr<ft::Writer<ft::Roster>> roster;
};

fa::StateExchange exchange(InProcessParticipant& p, const World& w, bool everyone = false) {
  return fa::StateExchange(p, 9.0, scheme(), everyone, w.p.key(), kRun, 10);
}

// What the exchange hands out, after taking the roster.
std::vector<ft::NeighbourState> take(fa::StateExchange& x) {
  EXPECT_TRUE(x.update_roster());
  std::vector<ft::NeighbourState> got;
  std::vector<fa::RefusedState> refused;
  x.take(got, refused);
  EXPECT_TRUE(refused.empty());
  return got;
}

}  // namespace

TEST(StateExchange, WritesInItsCellOnItsRegionTopic) {
  Bus bus;
  InProcessParticipant p(bus, "a");
  const World world(bus, {&p});
  fa::StateExchange x = exchange(p, world);
  x.follow(Vec(1, 1, 0));
  const auto w = only_writer(bus);
  ASSERT_TRUE(w.has_value());
  EXPECT_EQ(w->dds_topic, "ft_state_r0_0");
  EXPECT_EQ(w->partitions, ft::Partitions{"c0_0"});
  // A ball of 10 m around (1, 1) reaches the regions west and south of r0_0 too.
  EXPECT_EQ(x.reader_count(), 4u);
  EXPECT_EQ(bus.readers_on("ft_state_rm1_m1").size(), 1u);
}

TEST(StateExchange, CellChangeInsideARegionIsAPartitionChangeAcrossARegionANewWriter) {
  Bus bus;
  InProcessParticipant p(bus, "a");
  const World world(bus, {&p});
  fa::StateExchange x = exchange(p, world);
  x.follow(Vec(1, 1, 0));
  x.follow(Vec(4, 1, 0));  // next cell, same region
  EXPECT_EQ(bus.stats().writers_created, 2);  // the world's roster writer and ours
  EXPECT_EQ(only_writer(bus)->partitions, ft::Partitions{"c1_0"});
  x.follow(Vec(19, 1, 0));  // region r1_0
  EXPECT_EQ(bus.stats().writers_created, 3);
  EXPECT_EQ(only_writer(bus)->dds_topic, "ft_state_r1_0");
  EXPECT_EQ(only_writer(bus)->partitions, ft::Partitions{"c6_0"});
}

TEST(StateExchange, HearsANeighbourInRangeAndNotOneFarAway) {
  Bus bus;
  InProcessParticipant pa(bus, "a"), pb(bus, "b"), pc(bus, "c");
  const World world(bus, {&pa, &pb, &pc});
  fa::StateExchange a = exchange(pa, world), b = exchange(pb, world), c = exchange(pc, world);
  const Vec qa(17, 0, 0), qb(25, 0, 0), qc(40, 0, 0);  // a-b 8 m apart across a region edge; c 15 m from b
  a.follow(qa);
  b.follow(qb);
  c.follow(qc);
  a.publish(state(0, 0, qa));
  b.publish(state(1, 0, qb));
  c.publish(state(2, 0, qc));
  std::vector<ft::NeighbourState> got = take(a);
  ASSERT_EQ(got.size(), 2u);  // its own sample and b's
  EXPECT_EQ(got[0].id + got[1].id, 1);
  got = take(c);
  for (const auto& s : got) EXPECT_NE(s.id, 0);  // a is 23 m away from c
}

TEST(StateExchange, SamplesOfAClosedReaderAreKept) {
  Bus bus;
  InProcessParticipant pa(bus, "a"), pb(bus, "b");
  const World world(bus, {&pa, &pb});
  fa::StateExchange a = exchange(pa, world), b = exchange(pb, world);
  a.follow(Vec(1, 1, 0));
  b.follow(Vec(-5, 1, 0));  // region rm1_0
  b.publish(state(1, 3, Vec(-5, 1, 0)));
  a.follow(Vec(30, 1, 0));  // far east: the reader on rm1_0 closes
  EXPECT_EQ(bus.readers_on("ft_state_rm1_0").size(), 1u);  // b's own; a's closed
  const std::vector<ft::NeighbourState> got = take(a);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].id, 1);
  EXPECT_EQ(got[0].step, 3u);
}

TEST(StateExchange, SingleComHearsEveryoneInOnePartition) {
  Bus bus;
  InProcessParticipant pa(bus, "a"), pb(bus, "b");
  const World world(bus, {&pa, &pb});
  fa::StateExchange a = exchange(pa, world, true), b = exchange(pb, world, true);
  a.follow(Vec(0, 0, 0));
  b.follow(Vec(500, 0, 0));
  a.follow(Vec(100, 0, 0));  // moving changes nothing
  EXPECT_EQ(bus.stats().writers_created, 3);  // the roster's and two state writers
  EXPECT_EQ(bus.stats().partition_changes, 0);
  b.publish(state(1, 0, Vec(500, 0, 0)));
  const std::vector<ft::NeighbourState> got = take(a);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_FALSE(only_writer(bus).has_value());  // two writers
  EXPECT_EQ(bus.readers_on("ft_state").size(), 2u);
}

TEST(StateExchange, RenewRecreatesTheReadersAndKeepsWhatArrived) {
  Bus bus;
  InProcessParticipant pa(bus, "a"), pb(bus, "b");
  const World world(bus, {&pa, &pb});
  fa::StateExchange a = exchange(pa, world), b = exchange(pb, world);
  a.follow(Vec(1, 1, 0));
  b.follow(Vec(5, 1, 0));
  b.publish(state(1, 7, Vec(5, 1, 0)));
  const int created = bus.stats().readers_created;
  a.renew();
  EXPECT_EQ(bus.stats().readers_created, created + static_cast<int>(a.reader_count()));
  b.publish(state(1, 8, Vec(5, 1, 0)));  // the renewed readers hear b
  const std::vector<ft::NeighbourState> got = take(a);
  // On a transient-local State topic a renewed reader is a new reader, so it
  // gets b's step 7 from b's history once more (as on DDS); step 7 first, as
  // received before the renewal, step 8 last.
  const bool history = ft::topic_qos(ft::Topic::State).transient_local;
  ASSERT_EQ(got.size(), history ? 3u : 2u);
  EXPECT_EQ(got.front().step, 7u);
  if (history) {
    EXPECT_EQ(got[1].step, 7u);
  }
  EXPECT_EQ(got.back().step, 8u);
}

TEST(StateExchange, AStateForAnotherParticipantsIdIsRefusedAsAnImpostors) {
  Bus bus;
  InProcessParticipant pa(bus, "a"), pb(bus, "b"), rogue(bus, "rogue");
  const World world(bus, {&pa, &pb});  // id 1 is b's
  fa::StateExchange a = exchange(pa, world), b = exchange(pb, world), r = exchange(rogue, world);
  a.follow(Vec(1, 1, 0));
  b.follow(Vec(5, 1, 0));
  r.follow(Vec(5, 1, 0));
  r.publish(state(1, 0, Vec(6, 1, 0)));  // claims to be id 1
  r.publish(state(12, 0, Vec(6, 1, 0)));  // an id past the flock's (max_ids 10)
  b.publish(state(1, 0, Vec(5, 1, 0)));
  ASSERT_TRUE(a.update_roster());
  std::vector<ft::NeighbourState> got;
  std::vector<fa::RefusedState> refused;
  a.take(got, refused);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].q[0], 5.0);  // b's own
  ASSERT_EQ(refused.size(), 2u);
  EXPECT_EQ(refused[0].why, ft::Ownership::Impostor);
  EXPECT_EQ(refused[0].sender, rogue.key());
  EXPECT_EQ(refused[1].why, ft::Ownership::Unknown);
}

TEST(StateExchange, BeforeTheRosterNothingIsHandedOutAndARosterFromAnyoneButTheWorldIsIgnored) {
  Bus bus;
  InProcessParticipant pa(bus, "a"), pb(bus, "b"), world(bus, "world"), rogue(bus, "rogue");
  fa::StateExchange a(pa, 9.0, scheme(), false, world.key(), kRun, 10), b(pb, 9.0, scheme(), false, world.key(), kRun, 10);
  a.follow(Vec(1, 1, 0));
  b.follow(Vec(5, 1, 0));
  // The rogue names itself the holder of id 1 in a roster of this run.
  ft::IdOwners forged;
  forged.assign(1, rogue.key());
  auto rogue_roster = rogue.create_writer<ft::Roster>();
  rogue_roster->write(forged.to_roster(kRun));
  b.publish(state(1, 0, Vec(5, 1, 0)));
  EXPECT_FALSE(a.update_roster());
  EXPECT_EQ(a.foreign_rosters(), 1u);
  std::vector<ft::NeighbourState> got;
  std::vector<fa::RefusedState> refused;
  a.take(got, refused);
  EXPECT_TRUE(got.empty());
  EXPECT_TRUE(refused.empty());  // held: no roster names id 1 yet
  // The world's roster: b's next state counts.
  ft::IdOwners owners;
  owners.assign(0, pa.key());
  owners.assign(1, pb.key());
  auto roster = world.create_writer<ft::Roster>();
  roster->write(owners.to_roster(kRun));
  b.publish(state(1, 1, Vec(5, 1, 0)));
  ASSERT_TRUE(a.update_roster());
  a.take(got, refused);
  ASSERT_EQ(got.size(), 2u);  // the held state of step 0, then step 1
  EXPECT_EQ(got[0].step, 0u);
  EXPECT_EQ(got[1].step, 1u);
  EXPECT_TRUE(refused.empty());
}

// A late joiner's state can come before the roster that names it: it is
// held, and judged once the roster does (handed out if from the joiner).
TEST(StateExchange, AJoinersStateWaitsForTheRosterThatNamesIt) {
  Bus bus;
  InProcessParticipant pa(bus, "a"), joiner(bus, "joiner"), rogue(bus, "rogue");
  World world(bus, {&pa});  // only id 0 so far
  fa::StateExchange a = exchange(pa, world), j = exchange(joiner, world), r = exchange(rogue, world);
  a.follow(Vec(1, 1, 0));
  j.follow(Vec(5, 1, 0));
  r.follow(Vec(5, 1, 0));
  j.publish(state(1, 4, Vec(5, 1, 0)));
  r.publish(state(1, 4, Vec(6, 1, 0)));  // the rogue got there first, under the same id
  ASSERT_TRUE(a.update_roster());
  std::vector<ft::NeighbourState> got;
  std::vector<fa::RefusedState> refused;
  a.take(got, refused);
  EXPECT_TRUE(got.empty());
  EXPECT_TRUE(refused.empty());
  world.owners.assign(1, joiner.key());
  world.roster->write(world.owners.to_roster(kRun));
  ASSERT_TRUE(a.update_roster());
  a.take(got, refused);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].q[0], 5.0);
  ASSERT_EQ(refused.size(), 1u);
  EXPECT_EQ(refused[0].why, ft::Ownership::Impostor);
  EXPECT_EQ(refused[0].sender, rogue.key());
}

TEST(StateExchange, ARosterOfTheWorldsThatDoesNotParseIsAnError) {
  Bus bus;
  InProcessParticipant pa(bus, "a"), world(bus, "world");
  fa::StateExchange a(pa, 9.0, scheme(), false, world.key(), kRun, 10);
  auto roster = world.create_writer<ft::Roster>();
  ft::Roster bad;
  bad.run_id = kRun;
  bad.participants.assign(5, 1);  // not a whole key
  roster->write(bad);
  EXPECT_THROW(a.update_roster(), std::runtime_error);
}
