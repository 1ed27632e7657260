// Theorem 1 (Sec. III-B) in 3-D free space, with only flocktrack::common:
// the flock of the 3-D reference scenarios sine3d_free / circle3d_free
// (scenarios/*3d_free.pbtxt: n = 120 in [0, 90]³, seed 20090512, the
// reference lattice and gains, the target's 2-D motion at z = 45).
// Averaging eq. (13) over all agents, the α terms cancel pairwise in every
// axis (φ_α(·)n_ij is odd in i↔j, a_ij symmetric), leaving eq. (18):
//   ū = −(c1_mt + c1_sc)(q̄ − q_mt) − (c2_mt + c2_sc)(p̄ − p_mt)
// (No-CoM: the same with c_sc = 0). With semi-implicit Euler the CoM must
// follow  p̄ ← p̄ + dt·ū,  q̄ ← q̄ + dt·p̄  up to rounding; we iterate that
// recursion and compare with the simulated CoM after every step.
// The parameters are written out here (tests/common may not read scenario
// files); tests/io checks the scenario files parse to the same values.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>
#include <ostream>
#include <vector>

#include "flocktrack/common/flock.hpp"
#include "flocktrack/common/initial_state.hpp"
#include "flocktrack/common/neighbour_grid.hpp"

namespace flocktrack {
namespace {

constexpr int kAgents = 120;
constexpr std::uint64_t kSeed = 20090512;
constexpr double kDt = 0.002;

FlockModel reference_model(Law law) {
  FlockModel m;
  m.law = law;
  m.params = FlockParams::make(0.1, 5, 5, 7.5, 9, 0.2, 0.9, 10.8);
  m.gains = {30, 10.954451150103322, 1500, 77.45966692414834, 1.1, 2.0976176963403033,
             10, 6.324555320336759, 1, 2.0};
  m.dimensions = 3;
  return m;  // free space: no obstacles
}

using TargetPath = std::function<Vec(double)>;

// q_mt of sine3d_free and circle3d_free.
Vec sine3d(double t) { return {50 + 35 * t, 295 - 35 * std::sin(t), 45}; }
Vec circle3d(double t) { return {310 - 160 * std::cos(t), 255 + 160 * std::sin(t), 45}; }

struct Gap {
  double q = 0, p = 0;           // max over steps of ‖q̄_sim − q̄_rec‖, ‖p̄_sim − p̄_rec‖
  double z_spread_final = 0;     // max − min of the agents' z at the end: the flock is 3-D
  double max_alpha_z = 0;        // largest |u_z| of one agent: the z terms do not vanish one by one
  double initial_err = 0, final_err = 0;
};

Gap theorem1_gap(const TargetPath& path, int steps, Law law) {
  const FlockModel model = reference_model(law);
  const double c1 = model.gains.c1_mt + (law == Law::SingleCom ? model.gains.c1_sc : 0.0);
  const double c2 = model.gains.c2_mt + (law == Law::SingleCom ? model.gains.c2_sc : 0.0);
  std::vector<AgentState> agents = random_initial_state(kAgents, 3, kSeed, 0, 90);
  NeighbourGrid grid;
  NeighbourLists neighbours;
  std::vector<Vec> u;
  std::vector<AgentState> scratch;
  const CentreOfMass start = flock_centre_of_mass(agents);
  Vec qbar = start.q, pbar = start.p;
  Gap gap;
  gap.initial_err = (qbar - path(0)).norm();
  for (int k = 0; k < steps; ++k) {
    const double t = k * kDt;
    const TargetState mt{path(t), (path(t) - path(t - kDt)) / kDt};  // backward difference
    grid.find(agents, model.params.r, 3, neighbours);
    compute_controls(model, agents, neighbours, mt, u, scratch);
    for (int i = 0; i < kAgents; ++i) {
      gap.max_alpha_z = std::max(gap.max_alpha_z, std::abs(u[i].z()));
      integrate(agents[i], u[i], kDt);
    }
    const Vec ubar = -c1 * (qbar - mt.q) - c2 * (pbar - mt.p);  // eq. (18)
    pbar = pbar + kDt * ubar;
    qbar = qbar + kDt * pbar;
    const CentreOfMass com = flock_centre_of_mass(agents);
    gap.q = std::max(gap.q, (com.q - qbar).norm());
    gap.p = std::max(gap.p, (com.p - pbar).norm());
  }
  const auto [lo, hi] = std::minmax_element(agents.begin(), agents.end(),
                                            [](const AgentState& a, const AgentState& b) { return a.q.z() < b.q.z(); });
  gap.z_spread_final = hi->q.z() - lo->q.z();
  gap.final_err = (flock_centre_of_mass(agents).q - path(steps * kDt)).norm();
  std::cout << "[theorem 1, 3-D] max |q̄_sim − q̄_rec| = " << gap.q << ", max |p̄_sim − p̄_rec| = " << gap.p
            << ", CoM error " << gap.initial_err << " → " << gap.final_err << ", final z spread "
            << gap.z_spread_final << " m\n";
  return gap;
}

struct Case {
  const char* name;
  TargetPath path;
  int steps;
};
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }  // not its bytes in test names

class Theorem1In3D : public ::testing::TestWithParam<Case> {};

TEST_P(Theorem1In3D, SingleComFollowsTheAveragedLaw) {
  const Gap g = theorem1_gap(GetParam().path, GetParam().steps, Law::SingleCom);
  EXPECT_LT(g.q, 1e-9);
  EXPECT_LT(g.p, 1e-9);
  EXPECT_LT(g.final_err, 0.1 * g.initial_err);  // and the CoM converges to the target
  // Not a planar flock in disguise: it keeps a 3-D shape and its agents feel z forces.
  EXPECT_GT(g.z_spread_final, 2 * 7.5);
  EXPECT_GT(g.max_alpha_z, 1.0);
}

TEST_P(Theorem1In3D, NoComFollowsTheAveragedLaw) {
  const Gap g = theorem1_gap(GetParam().path, GetParam().steps, Law::NoCom);
  EXPECT_LT(g.q, 1e-9);
  EXPECT_LT(g.p, 1e-9);
  EXPECT_GT(g.z_spread_final, 2 * 7.5);
}

// The recursion is a real check: a wrong CoM gain breaks it (the test would
// pass for no flock if it compared the simulation with itself).
TEST(Theorem1In3DCheck, AWrongGainIsSeen) {
  const FlockModel model = reference_model(Law::NoCom);
  std::vector<AgentState> agents = random_initial_state(kAgents, 3, kSeed, 0, 90);
  NeighbourGrid grid;
  NeighbourLists neighbours;
  std::vector<Vec> u;
  std::vector<AgentState> scratch;
  const CentreOfMass start = flock_centre_of_mass(agents);
  Vec qbar = start.q, pbar = start.p;
  const double c1 = 1.01 * model.gains.c1_mt, c2 = model.gains.c2_mt;  // 1 % off
  double gap = 0;
  for (int k = 0; k < 500; ++k) {
    const TargetState mt{sine3d(k * kDt), (sine3d(k * kDt) - sine3d((k - 1) * kDt)) / kDt};
    grid.find(agents, model.params.r, 3, neighbours);
    compute_controls(model, agents, neighbours, mt, u, scratch);
    for (int i = 0; i < kAgents; ++i) integrate(agents[i], u[i], kDt);
    pbar += kDt * (-c1 * (qbar - mt.q) - c2 * (pbar - mt.p));
    qbar += kDt * pbar;
    gap = std::max(gap, (flock_centre_of_mass(agents).q - qbar).norm());
  }
  EXPECT_GT(gap, 1e-3);
}

INSTANTIATE_TEST_SUITE_P(FreeScenarios3D, Theorem1In3D,
                         ::testing::Values(Case{"sine3d_free", sine3d, 4250}, Case{"circle3d_free", circle3d, 2500}),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace flocktrack
