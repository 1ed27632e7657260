// NeighbourInbox: an agent keeps neighbour states of its
// current step k and of k + 1 only, so a forged far-future state can never
// displace one it still needs, and a second, different state for a kept
// (sender, step) is rejected instead of silently replacing the first.
#include "flocktrack/agent/neighbour_inbox.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace {

using flocktrack::agent::NeighbourInbox;
using flocktrack::agent::Offer;
using flocktrack::transport::NeighbourState;

constexpr std::int32_t kSelf = 3;
constexpr std::int32_t kFlock = 20;

NeighbourState state(std::int32_t id, std::uint32_t step, double x = 1.0) {
  return {id, step, {x, 2.0, 0.0}, {0.5, -0.25, 0.0}};
}

NeighbourInbox inbox_at(std::uint32_t k) {
  NeighbourInbox inbox(kSelf, kFlock);
  inbox.set_step(k);
  return inbox;
}

TEST(NeighbourInbox, KeepsCurrentStepStatesByAscendingSender) {
  NeighbourInbox inbox = inbox_at(5);
  EXPECT_EQ(inbox.offer(state(7, 5)), Offer::Kept);
  EXPECT_EQ(inbox.offer(state(1, 5)), Offer::Kept);
  ASSERT_EQ(inbox.current().size(), 2u);
  EXPECT_EQ(inbox.current().begin()->first, 1);
  EXPECT_EQ(inbox.current().rbegin()->first, 7);
  EXPECT_EQ(inbox.current().at(7).q[0], 1.0);
}

TEST(NeighbourInbox, KeepsNextStepStatesOutOfTheCurrentSet) {
  NeighbourInbox inbox = inbox_at(5);
  EXPECT_EQ(inbox.offer(state(7, 6)), Offer::Kept);
  EXPECT_TRUE(inbox.current().empty());
}

TEST(NeighbourInbox, OlderStepsAreLateRepeatsAndIgnored) {
  NeighbourInbox inbox = inbox_at(5);
  EXPECT_EQ(inbox.offer(state(7, 4)), Offer::Repeat);
  EXPECT_EQ(inbox.offer(state(7, 0)), Offer::Repeat);
  EXPECT_TRUE(inbox.current().empty());
}

TEST(NeighbourInbox, RejectsEveryStepBeyondTheNext) {
  NeighbourInbox inbox = inbox_at(5);
  EXPECT_EQ(inbox.offer(state(7, 7)), Offer::OutOfStep);
  EXPECT_EQ(inbox.offer(state(7, 105)), Offer::OutOfStep);
  EXPECT_EQ(inbox.offer(state(7, std::numeric_limits<std::uint32_t>::max())), Offer::OutOfStep);
  // Nothing of it survives into the steps the agent will compute.
  EXPECT_EQ(inbox.offer(state(7, 5)), Offer::Kept);
  inbox.set_step(6);
  EXPECT_TRUE(inbox.current().empty());
  inbox.set_step(7);
  EXPECT_TRUE(inbox.current().empty());
}

TEST(NeighbourInbox, AFarFutureStateDoesNotDisplaceTheCurrentOne) {
  // A regression test: a forged step far ahead used to take the newest-state slot and stall the run.
  NeighbourInbox inbox = inbox_at(5);
  EXPECT_EQ(inbox.offer(state(7, 105)), Offer::OutOfStep);
  EXPECT_EQ(inbox.offer(state(7, 5)), Offer::Kept);
  ASSERT_EQ(inbox.current().count(7), 1u);
  EXPECT_EQ(inbox.current().at(7).step, 5u);
}

TEST(NeighbourInbox, RejectsImplausibleValues) {
  NeighbourInbox inbox = inbox_at(0);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  NeighbourState s = state(7, 0);
  s.q[0] = nan;
  EXPECT_EQ(inbox.offer(s), Offer::Implausible);
  s = state(7, 0);
  s.p[1] = -inf;
  EXPECT_EQ(inbox.offer(s), Offer::Implausible);
  s = state(7, 0);
  s.q[2] = 1e300;
  EXPECT_EQ(inbox.offer(s), Offer::Implausible);
  s = state(7, 0);
  s.p[0] = -1e10;
  EXPECT_EQ(inbox.offer(s), Offer::Implausible);
  EXPECT_TRUE(inbox.current().empty());
  // An implausible state does not take the sender's slot: the true one still gets in.
  EXPECT_EQ(inbox.offer(state(7, 0)), Offer::Kept);
}

TEST(NeighbourInbox, RejectsItsOwnIdAndIdsOutsideTheFlock) {
  NeighbourInbox inbox = inbox_at(0);
  EXPECT_EQ(inbox.offer(state(kSelf, 0)), Offer::Implausible);
  EXPECT_EQ(inbox.offer(state(-1, 0)), Offer::Implausible);
  EXPECT_EQ(inbox.offer(state(kFlock, 0)), Offer::Implausible);  // invented: ids are 0..n-1
  EXPECT_EQ(inbox.offer(state(std::numeric_limits<std::int32_t>::max(), 0)), Offer::Implausible);
  EXPECT_TRUE(inbox.current().empty());
  EXPECT_EQ(inbox.offer(state(kFlock - 1, 0)), Offer::Kept);
}

TEST(NeighbourInbox, TheSameStateAgainIsADuplicateKeptOnce) {
  NeighbourInbox inbox = inbox_at(2);
  EXPECT_EQ(inbox.offer(state(7, 2)), Offer::Kept);
  EXPECT_EQ(inbox.offer(state(7, 2)), Offer::Duplicate);
  EXPECT_EQ(inbox.current().size(), 1u);
}

TEST(NeighbourInbox, AConflictingSecondStateIsRejectedAndTheFirstStays) {
  NeighbourInbox inbox = inbox_at(2);
  EXPECT_EQ(inbox.offer(state(7, 2, 1.0)), Offer::Kept);
  EXPECT_EQ(inbox.offer(state(7, 2, 1.5)), Offer::Conflicting);
  NeighbourState other_p = state(7, 2, 1.0);
  other_p.p[2] = 1e-300;  // the smallest difference counts too
  EXPECT_EQ(inbox.offer(other_p), Offer::Conflicting);
  EXPECT_EQ(inbox.current().at(7).q[0], 1.0);
  EXPECT_EQ(inbox.current().at(7).p[2], 0.0);
}

TEST(NeighbourInbox, AConflictingNextStepStateIsRejectedToo) {
  NeighbourInbox inbox = inbox_at(2);
  EXPECT_EQ(inbox.offer(state(7, 3, 1.0)), Offer::Kept);
  EXPECT_EQ(inbox.offer(state(7, 3, 1.5)), Offer::Conflicting);
  inbox.set_step(3);
  EXPECT_EQ(inbox.current().at(7).q[0], 1.0);
}

TEST(NeighbourInbox, MovingForwardByOneKeepsTheNextStepsStates) {
  NeighbourInbox inbox = inbox_at(2);
  EXPECT_EQ(inbox.offer(state(7, 2)), Offer::Kept);
  EXPECT_EQ(inbox.offer(state(8, 3, 4.0)), Offer::Kept);
  EXPECT_EQ(inbox.offer(state(9, 3, 5.0)), Offer::Kept);
  inbox.set_step(3);
  EXPECT_EQ(inbox.step(), 3u);
  ASSERT_EQ(inbox.current().size(), 2u);
  EXPECT_EQ(inbox.current().at(8).q[0], 4.0);
  EXPECT_EQ(inbox.current().at(9).q[0], 5.0);
  EXPECT_EQ(inbox.current().count(7), 0u);
  // What was step 2 is now a repeat, and step 4 the next one.
  EXPECT_EQ(inbox.offer(state(7, 2)), Offer::Repeat);
  EXPECT_EQ(inbox.offer(state(7, 4)), Offer::Kept);
  EXPECT_EQ(inbox.offer(state(7, 5)), Offer::OutOfStep);
}

TEST(NeighbourInbox, SettingTheSameStepAgainChangesNothing) {
  NeighbourInbox inbox = inbox_at(2);
  EXPECT_EQ(inbox.offer(state(7, 2)), Offer::Kept);
  EXPECT_EQ(inbox.offer(state(8, 3)), Offer::Kept);
  inbox.set_step(2);
  EXPECT_EQ(inbox.current().size(), 1u);
  inbox.set_step(3);
  EXPECT_EQ(inbox.current().count(8), 1u);
}

TEST(NeighbourInbox, JumpingAheadClearsEverything) {
  NeighbourInbox inbox = inbox_at(2);
  EXPECT_EQ(inbox.offer(state(7, 2)), Offer::Kept);
  EXPECT_EQ(inbox.offer(state(8, 3)), Offer::Kept);
  inbox.set_step(4);
  EXPECT_EQ(inbox.step(), 4u);
  EXPECT_TRUE(inbox.current().empty());
  inbox.set_step(5);  // nothing of step 3 or 5 was held for the new window
  EXPECT_TRUE(inbox.current().empty());
}

TEST(NeighbourInbox, JumpingBackClearsEverything) {
  NeighbourInbox inbox = inbox_at(4);
  EXPECT_EQ(inbox.offer(state(7, 4)), Offer::Kept);
  EXPECT_EQ(inbox.offer(state(8, 5)), Offer::Kept);
  inbox.set_step(1);
  EXPECT_TRUE(inbox.current().empty());
  inbox.set_step(2);
  EXPECT_TRUE(inbox.current().empty());
}

TEST(NeighbourInbox, PlausibleAcceptsOrdinaryAndRejectsAbsurdVectors) {
  using flocktrack::agent::plausible;
  EXPECT_TRUE(plausible({0.0, -120.0, 3.5}));
  EXPECT_TRUE(plausible({1e8, -1e8, 0.0}));
  EXPECT_FALSE(plausible({1e9, 0.0, 0.0}));
  EXPECT_FALSE(plausible({0.0, std::numeric_limits<double>::quiet_NaN(), 0.0}));
  EXPECT_FALSE(plausible({0.0, 0.0, std::numeric_limits<double>::infinity()}));
}

}  // namespace
