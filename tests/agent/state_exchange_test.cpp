// StateExchange over the in-process transport: which topics and partitions an
// agent writes and reads as it moves, and that nothing is lost on the way.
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

ft::NeighborState state(int id, std::uint32_t step, const Vec& q) {
  return {id, step, {q.x(), q.y(), q.z()}, {0, 0, 0}};
}

std::optional<EndpointInfo> only_writer(const Bus& bus) {
  const auto writers = bus.writers();
  return writers.size() == 1 ? std::optional<EndpointInfo>(writers[0]) : std::nullopt;
}

}  // namespace

TEST(StateExchange, WritesInItsCellOnItsRegionTopic) {
  Bus bus;
  InProcessParticipant p(bus, "a");
  fa::StateExchange x(p, 9.0, scheme(), false);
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
  fa::StateExchange x(p, 9.0, scheme(), false);
  x.follow(Vec(1, 1, 0));
  x.follow(Vec(4, 1, 0));  // next cell, same region
  EXPECT_EQ(bus.stats().writers_created, 1);
  EXPECT_EQ(only_writer(bus)->partitions, ft::Partitions{"c1_0"});
  x.follow(Vec(19, 1, 0));  // region r1_0
  EXPECT_EQ(bus.stats().writers_created, 2);
  EXPECT_EQ(only_writer(bus)->dds_topic, "ft_state_r1_0");
  EXPECT_EQ(only_writer(bus)->partitions, ft::Partitions{"c6_0"});
}

TEST(StateExchange, HearsANeighbourInRangeAndNotOneFarAway) {
  Bus bus;
  InProcessParticipant pa(bus, "a"), pb(bus, "b"), pc(bus, "c");
  fa::StateExchange a(pa, 9.0, scheme(), false), b(pb, 9.0, scheme(), false), c(pc, 9.0, scheme(), false);
  const Vec qa(17, 0, 0), qb(25, 0, 0), qc(40, 0, 0);  // a-b 8 m apart across a region edge; c 15 m from b
  a.follow(qa);
  b.follow(qb);
  c.follow(qc);
  a.publish(state(0, 0, qa));
  b.publish(state(1, 0, qb));
  c.publish(state(2, 0, qc));
  std::vector<ft::NeighborState> got;
  a.take(got);
  ASSERT_EQ(got.size(), 2u);  // its own sample and b's
  EXPECT_EQ(got[0].id + got[1].id, 1);
  got.clear();
  c.take(got);
  for (const auto& s : got) EXPECT_NE(s.id, 0);  // a is 23 m away from c
}

TEST(StateExchange, SamplesOfAClosedReaderAreKept) {
  Bus bus;
  InProcessParticipant pa(bus, "a"), pb(bus, "b");
  fa::StateExchange a(pa, 9.0, scheme(), false), b(pb, 9.0, scheme(), false);
  a.follow(Vec(1, 1, 0));
  b.follow(Vec(-5, 1, 0));  // region rm1_0
  b.publish(state(1, 3, Vec(-5, 1, 0)));
  a.follow(Vec(30, 1, 0));  // far east: the reader on rm1_0 closes
  EXPECT_EQ(bus.readers_on("ft_state_rm1_0").size(), 1u);  // b's own; a's closed
  std::vector<ft::NeighborState> got;
  a.take(got);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].id, 1);
  EXPECT_EQ(got[0].step, 3u);
}

TEST(StateExchange, SingleComHearsEveryoneInOnePartition) {
  Bus bus;
  InProcessParticipant pa(bus, "a"), pb(bus, "b");
  fa::StateExchange a(pa, 9.0, scheme(), true), b(pb, 9.0, scheme(), true);
  a.follow(Vec(0, 0, 0));
  b.follow(Vec(500, 0, 0));
  a.follow(Vec(100, 0, 0));  // moving changes nothing
  EXPECT_EQ(bus.stats().writers_created, 2);
  EXPECT_EQ(bus.stats().partition_changes, 0);
  b.publish(state(1, 0, Vec(500, 0, 0)));
  std::vector<ft::NeighborState> got;
  a.take(got);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_FALSE(only_writer(bus).has_value());  // two writers
  EXPECT_EQ(bus.readers_on("ft_state").size(), 2u);
}

TEST(StateExchange, RenewRecreatesTheReadersAndKeepsWhatArrived) {
  Bus bus;
  InProcessParticipant pa(bus, "a"), pb(bus, "b");
  fa::StateExchange a(pa, 9.0, scheme(), false), b(pb, 9.0, scheme(), false);
  a.follow(Vec(1, 1, 0));
  b.follow(Vec(5, 1, 0));
  b.publish(state(1, 7, Vec(5, 1, 0)));
  const int created = bus.stats().readers_created;
  a.renew();
  EXPECT_EQ(bus.stats().readers_created, created + static_cast<int>(a.reader_count()));
  b.publish(state(1, 8, Vec(5, 1, 0)));  // the renewed readers hear b
  std::vector<ft::NeighborState> got;
  a.take(got);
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
