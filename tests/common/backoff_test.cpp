// When the lock-step repair repeats a sample (backoff.hpp).
#include "flocktrack/common/backoff.hpp"

#include <gtest/gtest.h>

namespace flocktrack {
namespace {

using std::chrono::milliseconds;

TEST(Backoff, FirstRepeatThenDoublingUpToTheCap) {
  Backoff b(milliseconds(30), milliseconds(250));
  const auto t0 = Backoff::Clock::time_point{} + std::chrono::hours(1);
  b.restart(t0);
  EXPECT_FALSE(b.due(t0 + milliseconds(29)));
  EXPECT_TRUE(b.due(t0 + milliseconds(30)));
  auto t = t0 + milliseconds(30);
  std::vector<long> gaps;
  for (int i = 0; i < 6; ++i) {
    b.sent(t);
    gaps.push_back(std::chrono::duration_cast<milliseconds>(b.next_due() - t).count());
    t = b.next_due();
  }
  EXPECT_EQ(gaps, (std::vector<long>{60, 120, 240, 250, 250, 250}));
  b.restart(t);  // a new step starts over
  EXPECT_EQ(std::chrono::duration_cast<milliseconds>(b.next_due() - t).count(), 30);
}

TEST(Backoff, FirstRepeatIsTwiceTheStepTimeWithinFloorAndCap) {
  const auto floor = milliseconds(30), cap = milliseconds(250);
  EXPECT_EQ(Backoff::first_repeat(milliseconds(0), floor, cap), floor);
  EXPECT_EQ(Backoff::first_repeat(milliseconds(40), floor, cap), milliseconds(80));
  // A slow step must not push the first repeat beyond the cap: repeats
  // slow a step down, and an uncapped first repeat fed on itself.
  EXPECT_EQ(Backoff::first_repeat(milliseconds(5000), floor, cap), cap);
}

TEST(LateMatchResend, NowThenFourAndEightMsLaterThenNoMore) {
  const auto t0 = Backoff::Clock::time_point{} + std::chrono::hours(1);
  LateMatchResend r;
  EXPECT_FALSE(r.due(t0));  // nothing to re-send before a late match
  EXPECT_EQ(r.next_due(), Backoff::Clock::time_point::max());
  r.start(t0);
  std::vector<long> sent_at;
  for (auto t = t0; t < t0 + std::chrono::seconds(1); t += milliseconds(1))
    if (r.due(t)) {
      sent_at.push_back(std::chrono::duration_cast<milliseconds>(t - t0).count());
      r.sent(t);
    }
  EXPECT_EQ(sent_at, (std::vector<long>{0, 4, 12}));
  EXPECT_EQ(r.next_due(), Backoff::Clock::time_point::max());
  r.start(t0 + std::chrono::seconds(2));  // another late match starts a new burst
  EXPECT_TRUE(r.due(t0 + std::chrono::seconds(2)));
}

TEST(HealthyStepTime, IsTheMedianOfTheLast32Steps) {
  HealthyStepTime t;
  EXPECT_EQ(t.get(), milliseconds(0));
  t.record(milliseconds(40), false);
  EXPECT_EQ(t.get(), milliseconds(40));
  for (int i = 0; i < 10; ++i) t.record(milliseconds(60), false);
  for (int i = 0; i < 5; ++i) t.record(milliseconds(900), false);  // a few slow steps do not raise it
  EXPECT_EQ(t.get(), milliseconds(60));
  t.record(milliseconds(10), false);  // nor does one unusually quick step lower it
  EXPECT_EQ(t.get(), milliseconds(60));
  for (int i = 0; i < 32; ++i) t.record(milliseconds(90), false);
  EXPECT_EQ(t.get(), milliseconds(90));  // the older steps have left the window
}

// Karn's rule: under steady loss every step lasts its first repeat; were
// those steps counted, the median would follow them to the cap.
TEST(HealthyStepTime, LeavesOutTheStepsATimedRepeatCompleted) {
  HealthyStepTime t;
  for (int i = 0; i < 8; ++i) t.record(milliseconds(20), false);
  for (int i = 0; i < 100; ++i) t.record(milliseconds(500), true);
  EXPECT_EQ(t.get(), milliseconds(20));
  t.record(milliseconds(200), false);  // a slow step without a repair (a loaded machine) counts
  for (int i = 0; i < 8; ++i) t.record(milliseconds(200), false);
  EXPECT_EQ(t.get(), milliseconds(200));
}

}  // namespace
}  // namespace flocktrack
