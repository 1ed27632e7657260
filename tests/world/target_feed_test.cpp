// The world's side of a target from outside (target_feed.hpp): which samples
// it accepts, from which run, and that a bad one is a clear error.
#include "flocktrack/world/target_feed.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "flocktrack/inprocess/bus.hpp"
#include "flocktrack/inprocess/inprocess_participant.hpp"

namespace flocktrack::world {
namespace {

constexpr double kDt = 0.02;

transport::TargetSample sample(std::uint64_t run, std::uint32_t step) {
  return {run, step, step * kDt, {50.0 + step, 295.0, 0.0}, {35.0, -1.5, 0.0}};
}

TEST(TargetSampleProblem, APlausibleSampleHasNone) {
  EXPECT_EQ(target_sample_problem(sample(1, 7), 2, kDt), "");
  auto s = sample(1, 7);
  s.q[2] = 45.0;
  EXPECT_EQ(target_sample_problem(s, 3, kDt), "");
}

TEST(TargetSampleProblem, NamesTheBadValue) {
  auto s = sample(1, 3);
  s.p[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(target_sample_problem(s, 2, kDt).find("step 3: py = nan is not finite"), std::string::npos)
      << target_sample_problem(s, 2, kDt);
  s = sample(1, 3);
  s.q[0] = 2e9;
  EXPECT_NE(target_sample_problem(s, 2, kDt).find("qx = 2000000000 is beyond its bound"), std::string::npos);
  s = sample(1, 3);
  s.q[2] = 1.0;
  EXPECT_NE(target_sample_problem(s, 2, kDt).find("qz = 1 is not 0 in a 2-D run"), std::string::npos);
  s = sample(1, 3);
  s.t = 4 * kDt;
  EXPECT_NE(target_sample_problem(s, 2, kDt).find("is not step * dt"), std::string::npos);
}

TEST(TargetFeed, KeepsThisRunsSamplesByStepAndIgnoresOtherRuns) {
  inprocess::Bus bus;
  inprocess::InProcessParticipant world(bus, "world"), source(bus, "source");
  TargetFeed feed(world, 42, 2, kDt);
  auto writer = source.create_writer<transport::TargetSample>();
  writer->write(sample(42, 0));
  writer->write(sample(99, 1));  // another run's
  writer->write(sample(42, 2));
  feed.poll();
  ASSERT_TRUE(feed.at(0));
  EXPECT_EQ(feed.at(0)->q.x(), 50.0);
  EXPECT_EQ(feed.at(0)->p.y(), -1.5);
  EXPECT_FALSE(feed.at(1));
  ASSERT_TRUE(feed.at(2));
  EXPECT_EQ(feed.at(2)->q.x(), 52.0);
  EXPECT_EQ(feed.foreign_samples(), 1u);
  feed.forget_before(2);
  EXPECT_FALSE(feed.at(0));
  EXPECT_TRUE(feed.at(2));
}

TEST(TargetFeed, ABadSampleIsAClearError) {
  inprocess::Bus bus;
  inprocess::InProcessParticipant world(bus, "world"), source(bus, "source");
  TargetFeed feed(world, 42, 2, kDt);
  auto writer = source.create_writer<transport::TargetSample>();
  auto s = sample(42, 5);
  s.q[0] = std::numeric_limits<double>::infinity();
  writer->write(s);
  try {
    feed.poll();
    FAIL() << "no error";
  } catch (const BadTargetSample& e) {
    EXPECT_NE(std::string(e.what()).find("step 5: qx = inf is not finite"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace flocktrack::world
