// measure_flock and GapCounter on states small enough to check by hand.
#include "flocktrack/common/flock_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace flocktrack {
namespace {

TEST(FlockMetrics, ByHand) {
  // Three agents: 0 at (0,0), 1 at (3,4) (5 from 0), 2 at (50,0) (isolated, r = 9).
  const AgentState agents[] = {{0, Vec(0, 0, 0), Vec::Zero()}, {1, Vec(3, 4, 0), Vec::Zero()},
                               {2, Vec(50, 0, 0), Vec::Zero()}};
  const NeighbourLists lists = brute_force_neighbours(agents, 9.0);
  // obstacle centre (0,−20), R = 10: clearances 20 − 10 = 10, sqrt(9 + 576) − 10, sqrt(2500 + 400) − 10
  const Obstacle obs[] = {{Vec(0, -20, 0), 10.0}};
  const FlockMetrics m = measure_flock(agents, lists, obs, Vec(10, 1, 0));
  // CoM = (53/3, 4/3); err = ||(53/3 − 10, 4/3 − 1)|| = ||(23/3, 1/3)|| = sqrt(530)/3
  EXPECT_NEAR(m.com.x(), 53.0 / 3, 1e-12);
  EXPECT_NEAR(m.com.y(), 4.0 / 3, 1e-12);
  EXPECT_NEAR(m.err, std::sqrt(530.0) / 3, 1e-12);
  EXPECT_DOUBLE_EQ(m.min_pair_dist, 5.0);
  EXPECT_EQ(m.components, 2);
  EXPECT_EQ(m.largest_component, 2);
  EXPECT_DOUBLE_EQ(m.min_obstacle_clearance, 10.0);
}

TEST(FlockMetrics, NoNeighboursFallsBackToAllPairs) {
  // Nobody within r: min pair distance still over all pairs: ||(30,40)|| = 50
  const AgentState agents[] = {{0, Vec(0, 0, 0), Vec::Zero()}, {1, Vec(30, 40, 0), Vec::Zero()},
                               {2, Vec(100, 0, 0), Vec::Zero()}};
  const NeighbourLists lists = brute_force_neighbours(agents, 9.0);
  const FlockMetrics m = measure_flock(agents, lists, {}, Vec::Zero());
  EXPECT_DOUBLE_EQ(m.min_pair_dist, 50.0);
  EXPECT_EQ(m.components, 3);
  EXPECT_EQ(m.largest_component, 1);
  EXPECT_TRUE(std::isnan(m.min_obstacle_clearance));  // no obstacles
}

TEST(FlockMetrics, OneAgent) {
  const AgentState agents[] = {{0, Vec(1, 2, 0), Vec::Zero()}};
  const NeighbourLists lists = brute_force_neighbours(agents, 9.0);
  const FlockMetrics m = measure_flock(agents, lists, {}, Vec(1, 2, 0));
  EXPECT_EQ(m.err, 0.0);
  EXPECT_EQ(m.min_pair_dist, std::numeric_limits<double>::infinity());
  EXPECT_EQ(m.components, 1);
  EXPECT_EQ(m.largest_component, 1);
}

TEST(FlockMetrics, ChainIsOneComponent) {
  // 0–1–2–3 each 8 apart (< r), 0 and 3 are 24 apart: one component of 4.
  AgentState agents[4];
  for (int i = 0; i < 4; ++i) agents[i] = {i, Vec(8.0 * i, 0, 0), Vec::Zero()};
  const FlockMetrics m = measure_flock(agents, brute_force_neighbours(agents, 9.0), {}, Vec::Zero());
  EXPECT_EQ(m.components, 1);
  EXPECT_EQ(m.largest_component, 4);
  EXPECT_DOUBLE_EQ(m.min_pair_dist, 8.0);
}

TEST(GapCounter, CountsCrossingsUntilGapTime) {
  // Obstacles at (0,0) and (10,0), R = 2: the gap segment is (2,0)–(8,0).
  const Obstacle obs[] = {{Vec(0, 0, 0), 2.0}, {Vec(10, 0, 0), 2.0}};
  GapCounter gap(obs, 2, 1.0, 3);
  ASSERT_TRUE(gap.enabled());
  const AgentState before[] = {{0, Vec(5, -1, 0), Vec::Zero()}, {1, Vec(1, -1, 0), Vec::Zero()}, {2, Vec(5, -3, 0), Vec::Zero()}};
  // agent 0 crosses the gap; agent 1 passes through the obstacle side (x = 1, outside
  // the segment); agent 2 stays below
  const AgentState after[] = {{0, Vec(5, 1, 0), Vec::Zero()}, {1, Vec(1, 1, 0), Vec::Zero()}, {2, Vec(5, -2, 0), Vec::Zero()}};
  gap.observe(before, after, 0.5);
  EXPECT_EQ(gap.count(), 1);
  // crossing back is not counted twice
  gap.observe(after, before, 0.6);
  EXPECT_EQ(gap.count(), 1);
  // after gap_time nothing counts
  const AgentState late_before[] = {{0, Vec(5, -1, 0), Vec::Zero()}, {1, Vec(1, -1, 0), Vec::Zero()}, {2, Vec(5, -1, 0), Vec::Zero()}};
  const AgentState late_after[] = {{0, Vec(5, 1, 0), Vec::Zero()}, {1, Vec(1, 1, 0), Vec::Zero()}, {2, Vec(5, 1, 0), Vec::Zero()}};
  gap.observe(late_before, late_after, 1.5);
  EXPECT_EQ(gap.count(), 1);
}

TEST(GapCounter, DisabledUnlessTwoObstacles2DAndGapTime) {
  const Obstacle two[] = {{Vec(0, 0, 0), 2.0}, {Vec(10, 0, 0), 2.0}};
  EXPECT_FALSE(GapCounter(two, 3, 1.0, 3).enabled());
  EXPECT_FALSE(GapCounter(two, 2, std::nullopt, 3).enabled());
  EXPECT_FALSE(GapCounter(std::span<const Obstacle>(two, 1), 2, 1.0, 3).enabled());
  EXPECT_EQ(GapCounter(two, 2, std::nullopt, 3).count(), std::nullopt);
}

}  // namespace
}  // namespace flocktrack
