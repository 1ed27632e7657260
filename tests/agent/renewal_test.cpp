#include "flocktrack/agent/renewal.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace flocktrack::agent {
namespace {

using std::chrono::seconds;

// The seconds after `start` at which the schedule is due, polled every 100 ms up to `horizon`.
std::vector<double> due_times(Renewal r, Renewal::Clock::time_point start, seconds horizon) {
  std::vector<double> out;
  for (auto t = start; t <= start + horizon; t += std::chrono::milliseconds(100))
    if (r.due(t)) out.push_back(std::chrono::duration<double>(t - start).count());
  return out;
}

TEST(Renewal, StepZeroWaitsFiveMinutesBetweenRenewals) {
  const auto t0 = Renewal::Clock::time_point{} + seconds(1000);
  // The old schedule renewed at 30 s and then every 32 s: a slow step 0 never finished under it.
  EXPECT_EQ(due_times(Renewal::for_states(0, t0), t0, seconds(900)), (std::vector<double>{300, 600, 900}));
}

TEST(Renewal, LaterStepsRenewAfterTwoSecondsThenDoubleUpToThirtyTwo) {
  const auto t0 = Renewal::Clock::time_point{} + seconds(1000);
  EXPECT_EQ(due_times(Renewal::for_states(7, t0), t0, seconds(130)),
            (std::vector<double>{2, 4, 8, 16, 32, 64, 96, 128}));
}

TEST(Renewal, IsDueOncePerDueTime) {
  const auto t0 = Renewal::Clock::time_point{} + seconds(10);
  Renewal r(t0, seconds(3), seconds(3));
  EXPECT_FALSE(r.due(t0 + seconds(2)));
  EXPECT_TRUE(r.due(t0 + seconds(3)));
  EXPECT_FALSE(r.due(t0 + seconds(3)));
  EXPECT_TRUE(r.due(t0 + seconds(6)));
}

}  // namespace
}  // namespace flocktrack::agent
