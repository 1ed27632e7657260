// The opt-in short-range repulsion (repulsion.hpp): the term itself, its
// hooks in control() and compute_controls(), the CoM dynamics it leaves
// unchanged, and its continuous-time separation bound on a two-agent run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "flocktrack/common/flock.hpp"
#include "flocktrack/common/initial_state.hpp"
#include "flocktrack/common/neighbour_grid.hpp"
#include "flocktrack/common/repulsion.hpp"

namespace flocktrack {
namespace {

const Repulsion kRep{3.0, 100.0};  // D = 3 m, c = 100 m/s²

FlockModel reference_model(Law law, Repulsion rep) {
  FlockModel m;
  m.law = law;
  m.params = FlockParams::make(0.1, 5, 5, 7.5, 9, 0.2, 0.9, 10.8);
  m.params.repulsion = rep;
  m.gains = {30, 10.954451150103322, 1500, 77.45966692414834, 1.1, 2.0976176963403033,
             10, 6.324555320336759, 1, 2.0};
  return m;
}

TEST(Repulsion, OffUnlessBothPositive) {
  EXPECT_FALSE(Repulsion{}.enabled());
  EXPECT_FALSE((Repulsion{3.0, 0.0}.enabled()));
  EXPECT_FALSE((Repulsion{0.0, 100.0}.enabled()));
  EXPECT_TRUE(kRep.enabled());
}

TEST(Repulsion, ZeroAtAndBeyondD) {
  for (const double s : {3.0, 3.0000001, 4.0, 7.5, 9.0, 1e6}) {
    EXPECT_EQ(repulsion_term(Vec(s, 0, 0), kRep), Vec::Zero()) << s;
    EXPECT_EQ(repulsion_term(Vec(0, -s, 0), kRep), Vec::Zero()) << s;
    EXPECT_EQ(repulsion_magnitude(s, kRep), 0.0) << s;
    EXPECT_EQ(repulsion_potential(s, kRep), 0.0) << s;
  }
  // continuous at D: just inside, the term is tiny
  EXPECT_LT(repulsion_term(Vec(3.0 - 1e-9, 0, 0), kRep).norm(), 1e-6);
  EXPECT_EQ(repulsion_term(Vec::Zero(), kRep), Vec::Zero());  // no direction: documented zero
}

TEST(Repulsion, PointsAwayFromTheNeighbourWithMagnitudeG) {
  const Vec diff(1.0, 2.0, -0.5);  // q_j − q_i, ‖diff‖ = 2.29 < 3
  const double s = diff.norm();
  const Vec f = repulsion_term(diff, kRep);
  EXPECT_LT(f.dot(diff), 0.0);  // pushes i away from j
  EXPECT_NEAR(f.norm(), 100.0 * ((3.0 / s) * (3.0 / s) - 1.0), 1e-12 * f.norm());
  EXPECT_NEAR(f.norm(), repulsion_magnitude(s, kRep), 1e-12 * f.norm());
  EXPECT_NEAR((f.normalized() + diff.normalized()).norm(), 0.0, 1e-15);
}

TEST(Repulsion, AntisymmetricBitForBit) {
  const Vec qs[] = {{10.1, 20.2, 0}, {11.3, 19.05, 0}, {10.0, 21.9, 0}, {12.0, 20.0, 1.1}};
  for (const Vec& qi : qs)
    for (const Vec& qj : qs) {
      const Vec fij = repulsion_term(qj - qi, kRep), fji = repulsion_term(qi - qj, kRep);
      EXPECT_EQ(fij, -fji) << qi.transpose() << " / " << qj.transpose();
    }
}

TEST(Repulsion, GrowsWithoutBoundAsTheDistanceShrinks) {
  double previous = 0.0;
  for (double s = 2.99; s > 1e-4; s *= 0.8) {
    const double g = repulsion_magnitude(s, kRep);
    EXPECT_GT(g, previous) << s;
    EXPECT_GT(repulsion_potential(s, kRep), 0.0) << s;
    previous = g;
  }
  EXPECT_GT(previous, 1e10);
  EXPECT_GT(repulsion_potential(1e-4, kRep), 1e6);
}

TEST(Repulsion, IsMinusTheGradientOfItsPotential) {
  for (const double s : {0.3, 1.0, 2.0, 2.9}) {
    const double h = 1e-6;
    const double dpsi = (repulsion_potential(s + h, kRep) - repulsion_potential(s - h, kRep)) / (2 * h);
    EXPECT_NEAR(-dpsi, repulsion_magnitude(s, kRep), 1e-5 * repulsion_magnitude(s, kRep)) << s;
  }
}

TEST(Repulsion, ControlAddsTheSumOverNeighboursAndNothingWhenOff) {
  const AgentState self{0, {10, 10, 0}, {1, 0, 0}};
  const std::vector<AgentState> nbs = {{1, {11, 10.5, 0}, {0, 1, 0}}, {2, {8.2, 9.0, 0}, {0, 0, 0}},
                                       {3, {16, 10, 0}, {0, 0, 0}}};  // the last beyond D, within r
  const TargetState mt{{50, 50, 0}, {1, 1, 0}};
  const ControlInput in{self, nbs, {}, mt};
  const FlockModel off = reference_model(Law::NoCom, {});
  const FlockModel on = reference_model(Law::NoCom, kRep);
  const Vec u_off = control(Law::NoCom, in, off.params, off.gains);
  const Vec u_on = control(Law::NoCom, in, on.params, on.gains);
  const Vec expected = repulsion_term(nbs[0].q - self.q, kRep) + repulsion_term(nbs[1].q - self.q, kRep);
  EXPECT_GT(expected.norm(), 10.0);
  EXPECT_NEAR((u_on - u_off - expected).norm(), 0.0, 1e-12 * expected.norm());
  // a neighbour beyond D changes nothing
  const ControlInput far{self, std::span(nbs).subspan(2), {}, mt};
  EXPECT_EQ(control(Law::NoCom, far, on.params, on.gains), control(Law::NoCom, far, off.params, off.gains));
}

// A packed flock (many pairs inside D): the engine's compute_controls gives
// control()'s bits for every agent, for every law, with the repulsion on.
TEST(Repulsion, EngineMatchesControlBitForBit) {
  std::vector<AgentState> agents = random_initial_state(40, 2, 7, 0, 12);
  NeighbourGrid grid;
  NeighbourLists lists;
  const TargetState mt{{30, 30, 0}, {2, 0, 0}};
  for (const Law law : {Law::NoCom, Law::SingleCom, Law::MultiCom}) {
    const FlockModel model = reference_model(law, kRep);
    grid.find(agents, model.params.r, 2, lists);
    std::vector<Vec> u;
    std::vector<AgentState> scratch;
    compute_controls(model, agents, lists, mt, u, scratch);
    const CentreOfMass com = flock_centre_of_mass(agents);
    int close_pairs = 0;
    for (std::size_t i = 0; i < agents.size(); ++i) {
      std::vector<AgentState> nbs;
      for (const int j : lists.of(static_cast<int>(i))) {
        nbs.push_back(agents[j]);
        close_pairs += (agents[j].q - agents[i].q).norm() < kRep.distance;
      }
      ControlInput in{agents[i], nbs, {}, mt};
      in.flock_com = &com;
      EXPECT_EQ(control(law, in, model.params, model.gains), u[i]) << law_name(law) << " agent " << i;
    }
    EXPECT_GT(close_pairs, 20);
  }
}

// Theorem 1's CoM dynamics (free space): the pairwise terms cancel in Σ u_i,
// so the flock's mean control is the same with and without repulsion, to the
// rounding of the sum, while single agents' controls change a lot.
TEST(Repulsion, LeavesTheMeanControlUnchangedInFreeSpace) {
  const std::vector<AgentState> agents = random_initial_state(60, 2, 11, 0, 15);
  NeighbourGrid grid;
  NeighbourLists lists;
  const TargetState mt{{40, 20, 0}, {1, -1, 0}};
  for (const Law law : {Law::NoCom, Law::SingleCom}) {
    std::vector<Vec> u_off, u_on;
    std::vector<AgentState> scratch;
    const FlockModel off = reference_model(law, {}), on = reference_model(law, kRep);
    grid.find(agents, off.params.r, 2, lists);
    compute_controls(off, agents, lists, mt, u_off, scratch);
    compute_controls(on, agents, lists, mt, u_on, scratch);
    Vec sum_off = Vec::Zero(), sum_on = Vec::Zero();
    double largest_change = 0, scale = 0;
    for (std::size_t i = 0; i < agents.size(); ++i) {
      sum_off += u_off[i];
      sum_on += u_on[i];
      largest_change = std::max(largest_change, (u_on[i] - u_off[i]).norm());
      scale += (u_on[i] - u_off[i]).norm();
    }
    EXPECT_GT(largest_change, 100.0);
    EXPECT_NEAR((sum_on - sum_off).norm(), 0.0, 1e-12 * scale) << law_name(law);
  }
}

// The bound of repulsion.hpp on the case it covers: two agents, each pushed
// towards the other by a constant A, entering D at closing speed v0,
// integrated finely (dt = 1e-6 s, near continuous time).
TEST(Repulsion, TwoAgentsStayFartherThanTheGuaranteedSeparation) {
  for (const double v0 : {0.0, 5.0, 20.0, 60.0})
    for (const double a : {0.0, 50.0, 500.0}) {
      AgentState i{0, {0, 0, 0}, {v0 / 2, 0, 0}}, j{1, {kRep.distance, 0, 0}, {-v0 / 2, 0, 0}};
      const double bound = guaranteed_separation(kRep, v0, a);
      double closest = kRep.distance;
      for (int k = 0; k < 400000; ++k) {
        const Vec f = repulsion_term(j.q - i.q, kRep);
        integrate(i, f + Vec(a, 0, 0), 1e-6);
        integrate(j, -f - Vec(a, 0, 0), 1e-6);
        closest = std::min(closest, (j.q - i.q).norm());
      }
      EXPECT_GT(closest, bound) << "v0=" << v0 << " A=" << a;
      EXPECT_GT(bound, 0.0);
      if (v0 > 0 || a > 0) {
        EXPECT_LT(closest, kRep.distance);
      }
    }
}

// The discrete-time one-step bound on the engine's integrator at sine's dt:
// random pairs (any distance inside D, any velocities, any other terms within
// A) end one step farther apart than one_step_separation, and the worst case
// (s = s*, closing at v_c, both pushed inwards by A) meets it.
TEST(Repulsion, OneStepOfTheIntegratorKeepsTheDiscreteBound) {
  const Repulsion rep{3.0, 3000.0};
  const double dt = 0.002, speed = 40.0, a = 5000.0;
  std::mt19937_64 rng(15);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), fraction(1e-3, 1.0);
  const auto random_vector = [&](double bound) {
    Vec v(unit(rng), unit(rng), 0.0);
    return v.norm() > 1.0 ? Vec(v / v.norm() * bound) : Vec(v * bound);
  };
  double smallest_margin = 1e9;
  for (int trial = 0; trial < 20000; ++trial) {
    AgentState i{0, random_vector(10.0), random_vector(speed)};
    AgentState j{1, i.q + random_vector(1.0).normalized() * (rep.distance * fraction(rng)), random_vector(speed)};
    const Vec x = j.q - i.q;
    const double closing = std::max(0.0, -x.normalized().dot(j.p - i.p));
    const Vec f = repulsion_term(x, rep);
    integrate(i, f + random_vector(a), dt);
    integrate(j, -f + random_vector(a), dt);
    const double margin = (j.q - i.q).norm() - one_step_separation(rep, dt, closing, a);
    ASSERT_GE(margin, -1e-12) << "trial " << trial << " from s = " << x.norm();
    smallest_margin = std::min(smallest_margin, margin);
  }
  EXPECT_GT(one_step_separation(rep, dt, speed, a), 0.9);  // 1.5·0.756 − 0.064 − 0.08 = 0.99 m
  // the worst case meets the bound
  const double s_star = std::cbrt(4.0 * rep.gain * 9.0 * dt * dt);
  AgentState i{0, Vec::Zero(), Vec(speed / 2, 0, 0)}, j{1, Vec(s_star, 0, 0), Vec(-speed / 2, 0, 0)};
  const Vec f = repulsion_term(j.q - i.q, rep);
  integrate(i, f + Vec(a, 0, 0), dt);
  integrate(j, -f - Vec(a, 0, 0), dt);
  EXPECT_NEAR((j.q - i.q).norm(), one_step_separation(rep, dt, speed, a), 1e-12);
  // a weak barrier guarantees little; one so stiff that s* ≥ D (c ≥ D/(4dt²))
  // guarantees what a pair starting at D without it would keep
  EXPECT_LT(one_step_separation(Repulsion{3.0, 1.0}, dt, speed, a), 0.0);
  EXPECT_NEAR(one_step_separation(Repulsion{3.0, 2e5}, dt, speed, a), 3.0 - 2 * a * dt * dt - speed * dt, 1e-12);
}

}  // namespace
}  // namespace flocktrack
