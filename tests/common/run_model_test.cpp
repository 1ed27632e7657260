// RunModel (run_model.hpp): the run's model as a plain value. model(law)
// hands the engine exactly the model's parameters; a copy owns its own
// data. This file includes no target header: it also checks that common's
// users can build, copy and destroy a RunModel with target::Motion only
// declared.
#include "flocktrack/common/run_model.hpp"

#include <gtest/gtest.h>

#include <utility>

namespace flocktrack {
namespace {

RunModel example() {
  RunModel m;
  m.name = "example";
  m.dimensions = 3;
  m.agents = 4;
  m.dt = 0.002;
  m.steps = 500;
  m.params = FlockParams::make(0.1, 5, 5, 7.5, 9, 0.2, 0.9, 10.8);
  m.params.repulsion = Repulsion{3.0, 100.0};
  m.gains.c1_alpha = 42.0;
  m.gains.c2_mc = 2.5;
  m.obstacles = {{Vec(100, 20, 0), 10.0}, {Vec(-5, 0, 7), 2.0}};
  return m;
}

TEST(RunModel, ModelCarriesLawParamsGainsObstaclesDimensions) {
  const RunModel m = example();
  for (const Law law : {Law::NoCom, Law::SingleCom, Law::MultiCom, Law::Consensus}) {
    const FlockModel f = m.model(law);
    EXPECT_EQ(f.law, law);
    EXPECT_EQ(f.dimensions, 3);
    EXPECT_EQ(f.params.d, 7.5);
    EXPECT_EQ(f.params.r_alpha, m.params.r_alpha);
    EXPECT_GT(f.params.r_alpha, 0.0);  // the derived values came along, not defaults
    EXPECT_EQ(f.params.repulsion.distance, 3.0);
    EXPECT_EQ(f.gains.c1_alpha, 42.0);
    EXPECT_EQ(f.gains.c2_mc, 2.5);
    ASSERT_EQ(f.obstacles.size(), 2u);
    EXPECT_EQ(f.obstacles[0].centre, Vec(100, 20, 0));
    EXPECT_EQ(f.obstacles[1].radius, 2.0);
  }
}

TEST(RunModel, ModelIsACopyOfTheObstacles) {
  RunModel m = example();
  const FlockModel f = m.model(Law::MultiCom);
  m.obstacles.clear();
  EXPECT_EQ(f.obstacles.size(), 2u);
}

TEST(RunModel, CopyIsIndependentOfItsSource) {
  const RunModel source = example();
  RunModel copy = source;
  copy.obstacles[0].radius = 99.0;
  copy.obstacles.push_back({Vec(1, 2, 3), 4.0});
  copy.gains.c1_alpha = 1.0;
  copy.params.d = 8.0;
  copy.name = "changed";
  ASSERT_EQ(source.obstacles.size(), 2u);
  EXPECT_EQ(source.obstacles[0].radius, 10.0);
  EXPECT_EQ(source.gains.c1_alpha, 42.0);
  EXPECT_EQ(source.params.d, 7.5);
  EXPECT_EQ(source.name, "example");
  EXPECT_EQ(source.model(Law::MultiCom).obstacles.size(), 2u);
}

TEST(RunModel, WithoutTargetCopiesAndMovesWithMotionOnlyDeclared) {
  RunModel m = example();
  EXPECT_EQ(m.target, nullptr);  // a default model has no target (TargetLoading::Skip's case)
  const RunModel copy = m;
  const RunModel moved = std::move(m);
  EXPECT_EQ(copy.target, nullptr);
  EXPECT_EQ(moved.obstacles.size(), 2u);
  EXPECT_EQ(moved.steps, 500);
}

}  // namespace
}  // namespace flocktrack
