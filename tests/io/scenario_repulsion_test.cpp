// The opt-in repulsion of a scenario (README "The collision the model
// allows"): the field parses, its bad values are ScenarioErrors naming them,
// it is off in every scenario file but the *_repulsion ones, and with it on
// the reference sine run (Multi-CoM, 120 agents, 4250 steps) keeps every pair
// apart by the distance the README states.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <limits>
#include <vector>

#include "flocktrack/common/flock.hpp"
#include "flocktrack/common/flock_metrics.hpp"
#include "flocktrack/common/initial_state.hpp"
#include "flocktrack/common/neighbour_grid.hpp"
#include "flocktrack/common/repulsion.hpp"
#include "flocktrack/common/run_model.hpp"
#include "flocktrack/io/scenario.hpp"
#include "test_files.hpp"

namespace flocktrack::io {
namespace {

using namespace flocktrack::testing_files;

std::string error_of(const std::string& text) {
  try {
    parse_scenario(text, source_dir() / "scenarios");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ScenarioError";
  return "";
}

const std::string kBlock = "repulsion { distance: 3 gain: 3000 }";

std::string with_repulsion(const std::string& block) {
  return replaced(read_text(scenario_path("sine_repulsion")), kBlock, block);
}

TEST(ScenarioRepulsion, Parses) {
  const RunModel s = load_scenario_file(scenario_path("sine_repulsion"));
  EXPECT_TRUE(s.params.repulsion.enabled());
  EXPECT_EQ(s.params.repulsion.distance, 3.0);
  EXPECT_EQ(s.params.repulsion.gain, 3000.0);
  const RunModel c = load_scenario_file(scenario_path("circle_repulsion"));
  EXPECT_EQ(c.params.repulsion.distance, 3.0);
  EXPECT_EQ(c.params.repulsion.gain, 3000.0);
  // the rest is the paper's scenario, value for value
  const RunModel paper = load_scenario_file(scenario_path("sine"));
  EXPECT_EQ(s.params.d_alpha, paper.params.d_alpha);
  EXPECT_EQ(s.gains.c1_beta, paper.gains.c1_beta);
  EXPECT_EQ(s.steps, paper.steps);
}

TEST(ScenarioRepulsion, OffInEveryOtherScenarioFile) {
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(source_dir() / "scenarios")) {
    if (entry.path().extension() != ".pbtxt") continue;
    const std::string stem = entry.path().stem().string();
    const bool opted_in = stem.size() > 10 && stem.ends_with("_repulsion");
    const RunModel s = load_scenario_file(entry.path());
    EXPECT_EQ(s.params.repulsion.enabled(), opted_in) << entry.path();
    if (!opted_in) {
      EXPECT_EQ(s.params.repulsion.distance, 0.0) << entry.path();
      EXPECT_EQ(s.params.repulsion.gain, 0.0) << entry.path();
    }
    ++files;
  }
  EXPECT_GE(files, 10);
}

TEST(ScenarioRepulsion, BadValuesNameTheField) {
  EXPECT_HAS(error_of(with_repulsion("repulsion { gain: 1000 }")), "repulsion.distance is required");
  EXPECT_HAS(error_of(with_repulsion("repulsion { distance: 3 }")), "repulsion.gain is required");
  EXPECT_HAS(error_of(with_repulsion("repulsion { }")), "repulsion.distance is required");
  EXPECT_HAS(error_of(with_repulsion("repulsion { distance: 0 gain: 1000 }")),
             "repulsion.distance must be > 0 and <= lattice.d (7.5), got 0");
  EXPECT_HAS(error_of(with_repulsion("repulsion { distance: -1 gain: 1000 }")),
             "repulsion.distance must be > 0 and <= lattice.d (7.5), got -1");
  EXPECT_HAS(error_of(with_repulsion("repulsion { distance: 7.6 gain: 1000 }")),
             "repulsion.distance must be > 0 and <= lattice.d (7.5), got 7.5999999999999996");
  EXPECT_HAS(error_of(with_repulsion("repulsion { distance: 3 gain: 0 }")),
             "repulsion.gain must be > 0 (omit repulsion to turn it off), got 0");
  EXPECT_HAS(error_of(with_repulsion("repulsion { distance: 3 gain: -5 }")), "repulsion.gain must be > 0");
  EXPECT_HAS(error_of(with_repulsion("repulsion { distance: nan gain: 1000 }")),
             "repulsion.distance must be a finite number, got nan");
  EXPECT_HAS(error_of(with_repulsion("repulsion { distance: 3 gain: inf }")),
             "repulsion.gain must be a finite number, got inf");
  EXPECT_HAS(error_of(with_repulsion("repulsion { distance: 3 gain: 1000 range: 2 }")), "parse error");
  // the largest allowed distance is d itself
  const RunModel at_d = parse_scenario(with_repulsion("repulsion { distance: 7.5 gain: 1 }"), source_dir());
  EXPECT_EQ(at_d.params.repulsion.distance, 7.5);
}

struct RunResult {
  double min_pair_dist = std::numeric_limits<double>::infinity();
  double min_pair_dist_after_1s = std::numeric_limits<double>::infinity();
  // after 1 s, over pairs closer than D: the largest closing speed, and the
  // largest norm of the rest of either agent's control (u without repulsion)
  double max_closing_speed = 0.0, max_other_accel = 0.0;
};

// The engine's loop (world::Simulation::step, which io may not link):
// neighbours, compute_controls, semi-implicit Euler, over the whole run.
RunResult run(const RunModel& s, Law law) {
  std::vector<AgentState> agents = random_initial_state(s.agents, s.dimensions, s.seed, s.box_lo, s.box_hi);
  const FlockModel model = s.model(law);
  NeighbourGrid grid;
  NeighbourLists lists;
  std::vector<Vec> u;
  std::vector<AgentState> scratch;
  FlockModel without = model;
  without.params.repulsion = Repulsion{};
  std::vector<Vec> u_without;
  const Repulsion& rep = model.params.repulsion;
  RunResult result;
  const int one_second = static_cast<int>(std::lround(1.0 / s.dt));
  for (int k = 0; k <= s.steps; ++k) {
    grid.find(agents, model.params.r, s.dimensions, lists);
    const FlockMetrics m = measure_flock(agents, lists, model.obstacles, s.target->position(k * s.dt));
    result.min_pair_dist = std::min(result.min_pair_dist, m.min_pair_dist);
    if (k >= one_second) result.min_pair_dist_after_1s = std::min(result.min_pair_dist_after_1s, m.min_pair_dist);
    if (k == s.steps) break;
    const TargetState mt = target::state_at(*s.target, k * s.dt, s.dt);
    compute_controls(model, agents, lists, mt, u, scratch);
    if (rep.enabled() && k >= one_second) {
      compute_controls(without, agents, lists, mt, u_without, scratch);
      for (std::size_t i = 0; i < agents.size(); ++i)
        for (const int j : lists.of(static_cast<int>(i))) {
          const Vec x = agents[j].q - agents[i].q;
          if (x.norm() >= rep.distance) continue;
          result.max_closing_speed = std::max(result.max_closing_speed, -x.normalized().dot(agents[j].p - agents[i].p));
          result.max_other_accel = std::max(result.max_other_accel, u_without[i].norm());
        }
    }
    for (std::size_t i = 0; i < agents.size(); ++i) integrate(agents[i], u[i], s.dt);
  }
  return result;
}

// The distance the README states for the *_repulsion scenarios (D = 3 m,
// c = 3000): measured, not proven (repulsion.hpp says what is proven).
constexpr double kStatedSeparation = 1.5;

void expect_pairs_apart(const std::string& name) {
  const RunModel s = load_scenario_file(scenario_path(name + "_repulsion"));
  const RunResult on = run(s, Law::MultiCom);
  const RunResult off = run(load_scenario_file(scenario_path(name)), Law::MultiCom);
  EXPECT_GT(on.min_pair_dist_after_1s, kStatedSeparation) << name;
  // without it the paper's flock does merge pairs: the test can fail
  EXPECT_LT(off.min_pair_dist_after_1s, kStatedSeparation) << name;
  // the one-step bound of repulsion.hpp with the measured v_c and A
  const double bound = one_step_separation(s.params.repulsion, s.dt, on.max_closing_speed, on.max_other_accel);
  std::cout << name << " multi: min pair dist after 1 s " << on.min_pair_dist_after_1s << " m (off "
            << off.min_pair_dist_after_1s << " m); inside D: max closing speed " << on.max_closing_speed
            << " m/s, max other control " << on.max_other_accel << " m/s^2, one-step bound " << bound << " m\n";
}

TEST(ScenarioRepulsion, SineMultiComKeepsPairsApart) { expect_pairs_apart("sine"); }
TEST(ScenarioRepulsion, CircleMultiComKeepsPairsApart) { expect_pairs_apart("circle"); }

}  // namespace
}  // namespace flocktrack::io
