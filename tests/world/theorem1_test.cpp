// Theorem 1 (Sec. III-B) in the discrete engine. Averaging eq. (13) over all
// agents in free space, the α terms cancel pairwise (φ_α(·)n_ij is odd in
// i↔j, a_ij symmetric), leaving eq. (18):
//   ū = −(c1_mt + c1_sc)(q̄ − q_mt) − (c2_mt + c2_sc)(p̄ − p_mt)
// (No-CoM, eq. 9: the same with c_sc = 0). With semi-implicit Euler the
// simulated CoM must then follow exactly
//   p̄_{k+1} = p̄_k + dt·ū_k,  q̄_{k+1} = q̄_k + dt·p̄_{k+1},  ū_k at t_k = k·dt,
// up to rounding. We iterate that recursion from the initial CoM and compare
// with the simulated CoM after every step of the whole run.
// For Multi-CoM (eq. 14) the local CoMs do not average to the global one, so
// the recursion is only approximate there: its gap is reported, not asserted.
#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>

#include "flocktrack/common/initial_state.hpp"
#include "flocktrack/common/run_model.hpp"
#include "flocktrack/io/scenario.hpp"
#include "flocktrack/target/motion.hpp"
#include "flocktrack/world/simulation.hpp"
#include "test_files.hpp"

namespace flocktrack::world {
namespace {

using namespace flocktrack::testing_files;

struct Gap {
  double q = 0, p = 0;  // max over all steps of ||q̄_sim − q̄_rec||, ||p̄_sim − p̄_rec||
  double final_err = 0;  // ||q̄ − q_mt|| at the end (the tracking error itself)
  double initial_err = 0;
};

Gap theorem1_gap(const std::string& scenario_name, Law law, double c1_com, double c2_com) {
  const RunModel s = io::load_scenario_file(scenario_path(scenario_name));
  EXPECT_TRUE(s.obstacles.empty()) << "Theorem 1 is about free space";
  Simulation sim(s, law, random_initial_state(s.agents, s.dimensions, s.seed, s.box_lo, s.box_hi));
  const CentreOfMass start = flock_centre_of_mass(sim.agents());
  Vec qbar = start.q, pbar = start.p;
  const double c1 = s.gains.c1_mt + c1_com, c2 = s.gains.c2_mt + c2_com;
  Gap gap;
  gap.initial_err = (qbar - s.target->position(0)).norm();
  for (int k = 0; k < s.steps; ++k) {
    const TargetState mt = target::state_at(*s.target, k * s.dt, s.dt);
    const Vec ubar = -c1 * (qbar - mt.q) - c2 * (pbar - mt.p);  // eq. (18)
    pbar = pbar + s.dt * ubar;
    qbar = qbar + s.dt * pbar;
    sim.step();
    const CentreOfMass com = flock_centre_of_mass(sim.agents());
    gap.q = std::max(gap.q, (com.q - qbar).norm());
    gap.p = std::max(gap.p, (com.p - pbar).norm());
  }
  EXPECT_EQ(sim.step_index(), s.steps);
  gap.final_err = (flock_centre_of_mass(sim.agents()).q - s.target->position(sim.time())).norm();
  return gap;
}

void report(const std::string& key, const Gap& g) {
  ::testing::Test::RecordProperty(key + "_q_gap", std::to_string(g.q));
  ::testing::Test::RecordProperty(key + "_p_gap", std::to_string(g.p));
  std::cout << "[theorem 1] " << key << ": max |q̄_sim − q̄_rec| = " << g.q << ", max |p̄_sim − p̄_rec| = " << g.p
            << ", CoM error " << g.initial_err << " → " << g.final_err << "\n";
}

class Theorem1 : public ::testing::TestWithParam<std::string> {};

TEST_P(Theorem1, SingleComFollowsTheAveragedLaw) {
  const RunModel s = io::load_scenario_file(scenario_path(GetParam()));
  const Gap g = theorem1_gap(GetParam(), Law::SingleCom, s.gains.c1_sc, s.gains.c2_sc);
  report(GetParam() + "_single", g);
  EXPECT_LT(g.q, 1e-9);
  EXPECT_LT(g.p, 1e-9);
  // and the CoM converges to the target: what is left is the lag behind the
  // target's acceleration (≈ |q̈_mt| / (c1_mt + c1_sc), up to 160/11.1 m on the circle)
  EXPECT_LT(g.final_err, 0.1 * g.initial_err);
}

TEST_P(Theorem1, NoComFollowsTheAveragedLaw) {
  const Gap g = theorem1_gap(GetParam(), Law::NoCom, 0.0, 0.0);
  report(GetParam() + "_nocom", g);
  EXPECT_LT(g.q, 1e-9);
  EXPECT_LT(g.p, 1e-9);
}

TEST_P(Theorem1, MultiComGapReported) {
  const RunModel s = io::load_scenario_file(scenario_path(GetParam()));
  // The closest linear model: the Multi-CoM term as if every local CoM were q̄.
  const Gap g = theorem1_gap(GetParam(), Law::MultiCom, s.gains.c1_mc, s.gains.c2_mc);
  report(GetParam() + "_multi", g);
  SUCCEED();
}

INSTANTIATE_TEST_SUITE_P(FreeScenarios, Theorem1, ::testing::Values("sine_free", "circle_free"));

}  // namespace
}  // namespace flocktrack::world
