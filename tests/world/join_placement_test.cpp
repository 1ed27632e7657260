// Where and when agents join a running flock (join_placement.hpp): the
// rear and front rules, and the step a join at time T happens.
#include "flocktrack/world/join_placement.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

// rear_join_state: a late joiner starts behind the rearmost agent along the
// flock's heading, by the spacing, side by side with the others of its step.
namespace {

using flocktrack::AgentState;
using flocktrack::TargetState;
using flocktrack::Vec;
using flocktrack::world::first_step_at;
using flocktrack::world::front_join_state;
using flocktrack::world::join_state;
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

TEST(FrontJoinState, AheadOfTheForemostAgentAndSideBySide) {
  const auto flock = moving_east();  // foremost at x = 3
  const AgentState s = front_join_state(flock, TargetState{}, 7.5, 3, 0);
  EXPECT_DOUBLE_EQ(s.q.x(), 3.0 + 7.5);
  EXPECT_DOUBLE_EQ(s.q.y(), 0.0);
  EXPECT_DOUBLE_EQ(s.p.x(), 2.0);
  EXPECT_DOUBLE_EQ(front_join_state(flock, TargetState{}, 7.5, 4, 1).q.y(), 7.5);
  EXPECT_DOUBLE_EQ(front_join_state(flock, TargetState{}, 7.5, 5, 2).q.y(), -7.5);
}

TEST(JoinState, FollowsTheScenariosRule) {
  const auto flock = moving_east();
  EXPECT_EQ(join_state(flocktrack::JoinPlacement::Rear, flock, TargetState{}, 7.5, 3, 1).q,
            rear_join_state(flock, TargetState{}, 7.5, 3, 1).q);
  EXPECT_EQ(join_state(flocktrack::JoinPlacement::Front, flock, TargetState{}, 7.5, 3, 1).q,
            front_join_state(flock, TargetState{}, 7.5, 3, 1).q);
  EXPECT_STREQ(flocktrack::world::join_placement_name(flocktrack::JoinPlacement::Front), "front");
  EXPECT_STREQ(flocktrack::world::join_placement_name(flocktrack::JoinPlacement::Rear), "rear");
}

// The step a join (or any launcher fault) at time t happens: the first k with k·dt >= t.
TEST(FirstStepAt, IsTheFirstStepAtOrAfterT) {
  EXPECT_EQ(first_step_at(0.3, 0.002), 150);
  EXPECT_EQ(first_step_at(0.3001, 0.002), 151);
  EXPECT_EQ(first_step_at(0.0, 0.002), 0);
  EXPECT_EQ(first_step_at(-1.0, 0.002), 0);
  for (const double t : {0.1, 0.2, 0.25, 0.7, 1.234, 8.5}) {
    const int k = first_step_at(t, 0.002);
    EXPECT_GE(k * 0.002, t) << t;  // the launcher's own comparison
    EXPECT_LT((k - 1) * 0.002, t) << t;
  }
  EXPECT_THROW(first_step_at(1.0, 0.0), std::invalid_argument);
}

}  // namespace
