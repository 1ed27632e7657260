// body_every_steps: the real-time world sends bodies every whole number of
// steps; a control rate that does not divide the step rate is refused, never
// rounded.
#include "flocktrack/world/realtime_world.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace {

using flocktrack::world::body_every_steps;

TEST(BodyEverySteps, WholeDivisorsOfTheStepRate) {
  EXPECT_EQ(body_every_steps(50.0, 0.002), 10);
  EXPECT_EQ(body_every_steps(500.0, 0.002), 1);
  EXPECT_EQ(body_every_steps(100.0, 0.01), 1);
  EXPECT_EQ(body_every_steps(1.0, 0.002), 500);
}

TEST(BodyEverySteps, RefusesRatesThatAreNotWholeDivisors) {
  EXPECT_THROW(body_every_steps(30.0, 0.002), std::invalid_argument);    // 16.67 steps
  EXPECT_THROW(body_every_steps(1000.0, 0.002), std::invalid_argument);  // half a step
  EXPECT_THROW(body_every_steps(0.0, 0.002), std::invalid_argument);
  EXPECT_THROW(body_every_steps(-50.0, 0.002), std::invalid_argument);
}

}  // namespace

// rear_join_state: a late joiner starts behind the rearmost agent along the
// flock's heading, by the spacing, side by side with the others of its step.
namespace {

using flocktrack::AgentState;
using flocktrack::TargetState;
using flocktrack::Vec;
using flocktrack::world::rear_join_state;

std::vector<AgentState> moving_east() {  // centre (1, 0), heading +x, rearmost at x = -1
  return {{0, Vec(-1.0, 0.0, 0.0), Vec(2.0, 0.0, 0.0)},
          {1, Vec(3.0, 1.0, 0.0), Vec(2.0, 0.0, 0.0)},
          {2, Vec(1.0, -1.0, 0.0), Vec(2.0, 0.0, 0.0)}};
}

TEST(RearJoinState, BehindTheRearmostAgentWithTheFlocksVelocity) {
  const AgentState s = rear_join_state(moving_east(), TargetState{}, 7.5, 3, 0);
  EXPECT_EQ(s.id, 3);
  EXPECT_DOUBLE_EQ(s.q.x(), -1.0 - 7.5);
  EXPECT_DOUBLE_EQ(s.q.y(), 0.0);
  EXPECT_DOUBLE_EQ(s.q.z(), 0.0);
  EXPECT_DOUBLE_EQ(s.p.x(), 2.0);
  EXPECT_DOUBLE_EQ(s.p.y(), 0.0);
}

TEST(RearJoinState, JoinersOfOneStepStandSideBySide) {
  const auto flock = moving_east();
  const double y1 = rear_join_state(flock, TargetState{}, 7.5, 4, 1).q.y();
  const double y2 = rear_join_state(flock, TargetState{}, 7.5, 5, 2).q.y();
  const double y3 = rear_join_state(flock, TargetState{}, 7.5, 6, 3).q.y();
  EXPECT_DOUBLE_EQ(y1, 7.5);   // left of the heading
  EXPECT_DOUBLE_EQ(y2, -7.5);  // right
  EXPECT_DOUBLE_EQ(y3, 15.0);
  EXPECT_DOUBLE_EQ(rear_join_state(flock, TargetState{}, 7.5, 4, 1).q.x(), -8.5);
}

TEST(RearJoinState, AFlockAtRestFacesTheTargetsVelocity) {
  std::vector<AgentState> still = {{0, Vec(0.0, 0.0, 0.0), Vec::Zero()}, {1, Vec(0.0, 4.0, 0.0), Vec::Zero()}};
  TargetState target;
  target.p = Vec(0.0, 3.0, 0.0);  // north: the rear is south of the southmost agent
  const AgentState s = rear_join_state(still, target, 2.0, 2, 0);
  EXPECT_DOUBLE_EQ(s.q.x(), 0.0);
  EXPECT_DOUBLE_EQ(s.q.y(), -2.0);
  EXPECT_DOUBLE_EQ(s.p.norm(), 0.0);
}

TEST(RearJoinState, AnEmptyFlockHasNoRear) {
  EXPECT_THROW(rear_join_state({}, TargetState{}, 7.5, 0, 0), std::invalid_argument);
}

}  // namespace
