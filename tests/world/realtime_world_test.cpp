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

