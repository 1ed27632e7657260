// Scenario loading: the reference files load with the values the README
// states, and every broken rule is a ScenarioError naming field and value.
#include "flocktrack/io/scenario.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "flocktrack/common/run_model.hpp"
#include "test_files.hpp"

namespace flocktrack::io {
namespace {

using namespace flocktrack::testing_files;

std::string sine_text() { return read_text(scenario_path("sine")); }

// The message of the ScenarioError parse_scenario throws for `text`.
std::string error_of(const std::string& text) {
  try {
    parse_scenario(text, source_dir() / "scenarios");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ScenarioError";
  return "";
}

TEST(Scenario, ReferenceSineLoads) {
  const RunModel s = load_scenario_file(scenario_path("sine"));
  EXPECT_EQ(s.name, "sine");
  EXPECT_EQ(s.dimensions, 2);
  EXPECT_EQ(s.agents, 120);
  EXPECT_EQ(s.seed, 20090512u);
  EXPECT_EQ(s.box_lo, 0.0);
  EXPECT_EQ(s.box_hi, 90.0);
  EXPECT_EQ(s.dt, 0.002);
  EXPECT_EQ(s.steps, 4250);  // 8.5 / 0.002
  EXPECT_EQ(s.params.epsilon, 0.1);
  EXPECT_EQ(s.params.a, 5.0);
  EXPECT_EQ(s.params.r, 9.0);
  EXPECT_EQ(s.params.r_prime, 10.8);
  EXPECT_EQ(s.params.h_alpha, 0.2);
  EXPECT_EQ(s.params.h_beta, 0.9);
  EXPECT_NEAR(s.params.r_alpha, 20.166206257996713, 1e-12);
  EXPECT_EQ(s.gains.c1_beta, 1500.0);
  EXPECT_NEAR(s.gains.c2_beta, 2 * std::sqrt(1500.0), 1e-12);
  EXPECT_NEAR(s.gains.c2_mt, 2 * std::sqrt(1.1), 1e-12);
  EXPECT_NEAR(s.gains.c2_sc, 2 * std::sqrt(10.0), 1e-12);
  ASSERT_EQ(s.obstacles.size(), 2u);
  EXPECT_EQ(s.obstacles[0].centre, Vec(267.9408, 355.5933, 0));
  EXPECT_EQ(s.obstacles[1].radius, 24.0);
  ASSERT_TRUE(s.gap_time.has_value());
  EXPECT_EQ(*s.gap_time, 6.5);
  ASSERT_NE(s.target, nullptr);
  EXPECT_NEAR(s.target->position(1.0).y(), 295.0 - 35.0 * std::sin(1.0), 1e-12);
  EXPECT_EQ(s.text, sine_text());
  const FlockModel m = s.model(Law::SingleCom);
  EXPECT_EQ(m.law, Law::SingleCom);
  EXPECT_EQ(m.obstacles.size(), 2u);
}

TEST(Scenario, OtherReferenceFilesLoad) {
  const RunModel c = load_scenario_file(scenario_path("circle"));
  EXPECT_EQ(c.steps, 2500);  // 5 / 0.002
  EXPECT_NEAR(c.target->position(0.0).x(), 150.0, 1e-12);
  EXPECT_EQ(*c.gap_time, 3.5);
  const RunModel sf = load_scenario_file(scenario_path("sine_free"));
  EXPECT_TRUE(sf.obstacles.empty());
  EXPECT_FALSE(sf.gap_time.has_value());
  const RunModel cf = load_scenario_file(scenario_path("circle_free"));
  EXPECT_TRUE(cf.obstacles.empty());
  EXPECT_EQ(cf.steps, 2500);
}

// The 3-D variants (scenarios/sine3d*.pbtxt, circle3d*.pbtxt): the 2-D scenario's values
// with m = 3, spheres at z = 45, the target's 2-D motion at z = 45, no gap
// count; their free variants without obstacles. tests/common's Theorem 1 in
// 3-D writes these values out, so this pins them.
TEST(Scenario, ThreeDReferenceFilesLoad) {
  for (const char* base : {"sine", "circle"}) {
    const RunModel flat = load_scenario_file(scenario_path(base));
    for (const std::string suffix : {"3d", "3d_free"}) {
      const std::string name = base + suffix;
      SCOPED_TRACE(name);
      const RunModel s = load_scenario_file(scenario_path(name));
      EXPECT_EQ(s.name, name);
      EXPECT_EQ(s.dimensions, 3);
      EXPECT_EQ(s.agents, 120);
      EXPECT_EQ(s.seed, 20090512u);
      EXPECT_EQ(s.box_lo, 0.0);
      EXPECT_EQ(s.box_hi, 90.0);
      EXPECT_EQ(s.dt, flat.dt);
      EXPECT_EQ(s.steps, flat.steps);
      EXPECT_EQ(s.params.epsilon, flat.params.epsilon);
      EXPECT_EQ(s.params.a, flat.params.a);
      EXPECT_EQ(s.params.b, flat.params.b);
      EXPECT_EQ(s.params.d, flat.params.d);
      EXPECT_EQ(s.params.r, flat.params.r);
      EXPECT_EQ(s.params.h_alpha, flat.params.h_alpha);
      EXPECT_EQ(s.params.h_beta, flat.params.h_beta);
      EXPECT_EQ(s.params.r_prime, flat.params.r_prime);
      const double g3[] = {s.gains.c1_alpha, s.gains.c2_alpha, s.gains.c1_beta, s.gains.c2_beta, s.gains.c1_mt,
                           s.gains.c2_mt,    s.gains.c1_sc,    s.gains.c2_sc,   s.gains.c1_mc,   s.gains.c2_mc};
      const double g2[] = {flat.gains.c1_alpha, flat.gains.c2_alpha, flat.gains.c1_beta, flat.gains.c2_beta,
                           flat.gains.c1_mt,    flat.gains.c2_mt,    flat.gains.c1_sc,   flat.gains.c2_sc,
                           flat.gains.c1_mc,    flat.gains.c2_mc};
      for (int i = 0; i < 10; ++i) EXPECT_EQ(g3[i], g2[i]) << "gain " << i;
      EXPECT_FALSE(s.gap_time.has_value());  // the gap count is a 2-D notion
      ASSERT_NE(s.target, nullptr);
      for (double t : {0.0, 1.0, 2.5, 4.0}) {
        const Vec q3 = s.target->position(t), q2 = flat.target->position(t);
        EXPECT_EQ(q3.x(), q2.x());
        EXPECT_EQ(q3.y(), q2.y());
        EXPECT_EQ(q3.z(), 45.0);
      }
      if (suffix == "3d_free") {
        EXPECT_TRUE(s.obstacles.empty());
        continue;
      }
      ASSERT_EQ(s.obstacles.size(), flat.obstacles.size());
      for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
        EXPECT_EQ(s.obstacles[i].centre, Vec(flat.obstacles[i].centre.x(), flat.obstacles[i].centre.y(), 45));
        EXPECT_EQ(s.obstacles[i].radius, 24.0);
      }
    }
  }
}

TEST(Scenario, JoinPlacementIsRearUnlessTheScenarioSaysFront) {
  EXPECT_EQ(parse_scenario(sine_text(), source_dir() / "scenarios").join_placement, JoinPlacement::Rear);
  const std::string front = sine_text() + "\njoin_placement: \"front\"\n";
  EXPECT_EQ(parse_scenario(front, source_dir() / "scenarios").join_placement, JoinPlacement::Front);
  const std::string rear = sine_text() + "\njoin_placement: \"rear\"\n";
  EXPECT_EQ(parse_scenario(rear, source_dir() / "scenarios").join_placement, JoinPlacement::Rear);
  EXPECT_EQ(error_of(sine_text() + "\njoin_placement: \"middle\"\n"),
            "join_placement must be \"rear\" or \"front\", got \"middle\"");
}

TEST(Scenario, SkipTarget) {
  const RunModel s = parse_scenario(sine_text(), source_dir(), TargetLoading::Skip);
  EXPECT_EQ(s.target, nullptr);
}

TEST(ScenarioErrors, MissingFile) {
  try {
    load_scenario_file("/nonexistent/dir/nope.pbtxt");
    FAIL() << "no ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_HAS(e.what(), "cannot open scenario file");
    EXPECT_HAS(e.what(), "/nonexistent/dir/nope.pbtxt");
  }
}

TEST(ScenarioErrors, ParseError) {
  const std::string msg = error_of(replaced(sine_text(), "dt: 0.002", "dt: 0.002 }"));
  EXPECT_HAS(msg, "parse error");
  EXPECT_HAS(msg, "line 8");  // dt is on line 8 of sine.pbtxt
  const std::string bad_number = error_of(replaced(sine_text(), "dt: 0.002", "dt: fast"));
  EXPECT_HAS(bad_number, "parse error");
}

TEST(ScenarioErrors, UnknownField) {
  const std::string msg = error_of(replaced(sine_text(), "dt: 0.002", "dt: 0.002\nspeed: 3"));
  EXPECT_HAS(msg, "parse error");
  EXPECT_HAS(msg, "speed");
  const std::string nested = error_of(replaced(sine_text(), "lattice { a: 5", "lattice { alpha: 1 a: 5"));
  EXPECT_HAS(nested, "alpha");
}

TEST(ScenarioErrors, FileErrorNamesFileAndField) {
  const auto dir = scratch_dir();
  const auto path = dir / "bad.pbtxt";
  write_text(path, replaced(sine_text(), "dt: 0.002", "dt: -0.002"));
  try {
    load_scenario_file(path);
    FAIL() << "no ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_HAS(e.what(), path.string());
    EXPECT_HAS(e.what(), "dt must be > 0, got -0.002");
  }
}

TEST(ScenarioErrors, NaNValues) {
  EXPECT_HAS(error_of(replaced(sine_text(), "dt: 0.002", "dt: nan")), "dt must be a finite number, got nan");
  EXPECT_HAS(error_of(replaced(sine_text(), "epsilon: 0.1", "epsilon: inf")),
             "epsilon must be a finite number, got inf");
  EXPECT_HAS(error_of(replaced(sine_text(), "c1_beta: 1500", "c1_beta: nan")),
             "gains.c1_beta must be a finite number, got nan");
  EXPECT_HAS(error_of(replaced(sine_text(), "radius: 24", "radius: nan")),
             "obstacles[0].radius must be a finite number, got nan");
  EXPECT_HAS(error_of(replaced(sine_text(), "origin { x: 50", "origin { x: nan")),
             "target.sine.origin.x must be a finite number, got nan");
}

TEST(ScenarioErrors, NegativeObstacleRadius) {
  EXPECT_HAS(error_of(replaced(sine_text(), "radius: 24", "radius: -24")),
             "obstacles[0].radius must be > 0, got -24");
  const std::string second =
      replaced(sine_text(), "centre { x: 217.0592 y: 283.7945 } radius: 24", "centre { x: 217.0592 y: 283.7945 } radius: 0");
  EXPECT_HAS(error_of(second), "obstacles[1].radius must be > 0, got 0");
}

TEST(ScenarioErrors, NonPositiveDt) {
  EXPECT_HAS(error_of(replaced(sine_text(), "dt: 0.002", "dt: 0")), "dt must be > 0, got 0");
  EXPECT_HAS(error_of(replaced(sine_text(), "dt: 0.002", "dt: -0.002")), "dt must be > 0, got -0.002");
  EXPECT_HAS(error_of(replaced(sine_text(), "dt: 0.002", "")), "dt is required");
  EXPECT_HAS(error_of(replaced(sine_text(), "dt: 0.002", "dt: 0.003")),
             "duration must be a whole number of dt steps, got duration=8.5 dt=0.0030000000000000001");
}

TEST(ScenarioErrors, AgentCount) {
  EXPECT_HAS(error_of(replaced(sine_text(), "agents: 120", "agents: 0")), "agents must be >= 1");
  EXPECT_HAS(error_of(replaced(sine_text(), "agents: 120", "agents: 0")), "got 0");
  EXPECT_HAS(error_of(replaced(sine_text(), "agents: 120", "agents: 2000000")), "got 2000000");
  // agents is unsigned: a negative count does not even parse
  EXPECT_HAS(error_of(replaced(sine_text(), "agents: 120", "agents: -5")), "parse error");
  EXPECT_HAS(error_of(replaced(sine_text(), "agents: 120", "")), "agents is required");
}

TEST(ScenarioErrors, Lattice) {
  EXPECT_HAS(error_of(replaced(sine_text(), "a: 5 b: 5", "a: 6 b: 5")),
             "lattice.a must be > 0 and <= lattice.b, got a=6 b=5");
  EXPECT_HAS(error_of(replaced(sine_text(), "a: 5 b: 5", "a: 0 b: 5")),
             "lattice.a must be > 0 and <= lattice.b, got a=0 b=5");
  EXPECT_HAS(error_of(replaced(sine_text(), "d: 7.5 r: 9", "d: 9 r: 9")),
             "lattice.d must be > 0 and < lattice.r, got d=9 r=9");
}

TEST(ScenarioErrors, OtherRules) {
  EXPECT_HAS(error_of(replaced(sine_text(), "dimensions: 2", "dimensions: 4")), "dimensions must be 2 or 3, got 4");
  EXPECT_HAS(error_of(replaced(sine_text(), "h_alpha: 0.2", "h_alpha: 1")), "bump.h_alpha must be in (0, 1), got 1");
  EXPECT_HAS(error_of(replaced(sine_text(), "h_beta: 0.9", "h_beta: 0")), "bump.h_beta must be in (0, 1), got 0");
  EXPECT_HAS(error_of(replaced(sine_text(), "r_prime: 10.8", "r_prime: -1")), "r_prime must be > 0, got -1");
  EXPECT_HAS(error_of(replaced(sine_text(), "epsilon: 0.1", "epsilon: 0")), "epsilon must be > 0, got 0");
  EXPECT_HAS(error_of(replaced(sine_text(), "c1_mt: 1.1", "c1_mt: -1.1")), "gains.c1_mt must be >= 0, got -1.1");
  EXPECT_HAS(error_of(replaced(sine_text(), "lo: 0 hi: 90", "lo: 90 hi: 90")),
             "initial_box.lo must be < initial_box.hi, got lo=90 hi=90");
  EXPECT_HAS(error_of(replaced(sine_text(), "gap_time: 6.5", "gap_time: 9")), "gap_time must be in [0, duration], got 9");
  EXPECT_HAS(error_of(replaced(sine_text(), "origin { x: 50 y: 295 }", "origin { x: 50 y: 295 z: 1 }")),
             "target.sine.origin.z must be absent in a 2-D scenario, got 1");
  EXPECT_HAS(error_of(replaced(sine_text(), "name: \"sine\"", "")), "name is required");
}

TEST(ScenarioErrors, Waypoints) {
  const std::string target_line =
      "target { sine { origin { x: 50 y: 295 } velocity { x: 35 y: 0 } amplitude { x: 0 y: -35 } omega: 1 phase: 0 } }";
  const std::string ok = replaced(sine_text(), target_line,
                                  "target { waypoints { points { t: 0 q { x: 0 y: 0 } } points { t: 1 q { x: 10 y: 0 } } } }");
  const RunModel s = parse_scenario(ok, source_dir());
  EXPECT_NEAR(s.target->position(0.5).x(), 5.0, 1e-12);
  const std::string bad = replaced(sine_text(), target_line,
                                   "target { waypoints { points { t: 1 q { x: 0 y: 0 } } points { t: 1 q { x: 10 y: 0 } } } }");
  EXPECT_HAS(error_of(bad), "target.waypoints: t must increase strictly");
}

}  // namespace
}  // namespace flocktrack::io
