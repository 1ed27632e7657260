// FreshStates (real-time mode): an agent keeps the newest state of each
// neighbour whatever its step; late or repeated samples never replace a
// newer one, and absurd ones are rejected.
#include "flocktrack/agent/fresh_states.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace {

using flocktrack::agent::Fresh;
using flocktrack::agent::FreshStates;
using flocktrack::transport::NeighbourState;

constexpr std::int32_t kSelf = 3;

NeighbourState state(std::int32_t id, std::uint32_t step, double x = 1.0) {
  return {id, step, {x, 2.0, 0.0}, {0.5, -0.25, 0.0}};
}

TEST(FreshStates, KeepsTheNewestStateOfEachSenderByAscendingId) {
  FreshStates fresh(kSelf);
  EXPECT_EQ(fresh.offer(state(7, 10)), Fresh::Newer);
  EXPECT_EQ(fresh.offer(state(1, 30)), Fresh::Newer);
  EXPECT_EQ(fresh.offer(state(7, 20, 9.0)), Fresh::Newer);
  ASSERT_EQ(fresh.newest().size(), 2u);
  EXPECT_EQ(fresh.newest().begin()->first, 1);
  EXPECT_EQ(fresh.newest().at(7).step, 20u);
  EXPECT_EQ(fresh.newest().at(7).q[0], 9.0);
}

TEST(FreshStates, ALateOrRepeatedSampleDoesNotReplaceANewerOne) {
  FreshStates fresh(kSelf);
  fresh.offer(state(7, 20, 9.0));
  EXPECT_EQ(fresh.offer(state(7, 10, 5.0)), Fresh::Stale);
  EXPECT_EQ(fresh.offer(state(7, 20, 6.0)), Fresh::Stale);
  EXPECT_EQ(fresh.newest().at(7).q[0], 9.0);
}

TEST(FreshStates, RejectsOwnIdNegativeIdsAndAbsurdValues) {
  FreshStates fresh(kSelf);
  EXPECT_EQ(fresh.offer(state(kSelf, 1)), Fresh::Implausible);
  EXPECT_EQ(fresh.offer(state(-1, 1)), Fresh::Implausible);
  EXPECT_EQ(fresh.offer(state(4, 1, std::numeric_limits<double>::quiet_NaN())), Fresh::Implausible);
  EXPECT_EQ(fresh.offer(state(4, 1, 1e300)), Fresh::Implausible);
  EXPECT_TRUE(fresh.newest().empty());
}

TEST(FreshStates, ForgetsStatesOlderThanTheGivenStep) {
  FreshStates fresh(kSelf);
  fresh.offer(state(1, 5));
  fresh.offer(state(2, 10));
  fresh.offer(state(4, 11));
  fresh.forget_before(10);
  ASSERT_EQ(fresh.newest().size(), 2u);
  EXPECT_EQ(fresh.newest().count(1), 0u);
  // A forgotten sender's next state is new again.
  EXPECT_EQ(fresh.offer(state(1, 12)), Fresh::Newer);
}

}  // namespace
