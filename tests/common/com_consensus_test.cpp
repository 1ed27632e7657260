// The consensus estimator of the flock's CoM (com_consensus.hpp): convergence
// on a fixed connected graph, the invariant Σ x_i = Σ r_i on changing graphs,
// an isolated agent, and the per-agent functions against FlockConsensus and
// control() against compute_controls() for law Consensus, bit for bit.
#include "flocktrack/common/com_consensus.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "flocktrack/common/flock.hpp"

namespace flocktrack {
namespace {

constexpr double kRange = 9.0;

// n agents on the x axis 7 m apart (within r = 9 of the next only: a path,
// the slowest-mixing connected graph of its size), velocities all different.
std::vector<AgentState> path_flock(int n) {
  std::vector<AgentState> a;
  for (int i = 0; i < n; ++i) a.push_back({i, Vec(7.0 * i, 0.5 * (i % 3), 0), Vec(0.3 * i - 1.0, 2.0 - 0.1 * i * i, 0)});
  return a;
}

CentreOfMass sum_of_states(const std::vector<AgentState>& a) {
  CentreOfMass s;
  for (const AgentState& x : a) s.q += x.q, s.p += x.p;
  return s;
}

double largest_error(std::span<const CentreOfMass> estimates, const CentreOfMass& truth) {
  double e = 0.0;
  for (const CentreOfMass& x : estimates) e = std::max({e, (x.q - truth.q).norm(), (x.p - truth.p).norm()});
  return e;
}

TEST(ComConsensus, ConvergesToTheTrueMeanOnAFixedConnectedGraph) {
  const std::vector<AgentState> flock = path_flock(12);
  const NeighbourLists graph = brute_force_neighbours(flock, kRange);
  ASSERT_EQ(graph.count(0), 1);  // a path: the ends have one neighbour
  ASSERT_EQ(graph.count(5), 2);
  const CentreOfMass truth = flock_centre_of_mass(flock);
  FlockConsensus c;
  c.update(flock, graph);
  const double first = largest_error(c.estimates(), truth);
  for (int k = 0; k < 2000; ++k) c.update(flock, graph);
  EXPECT_GT(first, 1.0);
  EXPECT_LT(largest_error(c.estimates(), truth), 1e-9);
}

TEST(ComConsensus, TracksAFlockMovingInFormation) {
  // Every signal changes by the same amount each step: the estimator follows
  // a common motion without lag, so the error decays as for constant signals.
  std::vector<AgentState> flock = path_flock(12);
  const NeighbourLists graph = brute_force_neighbours(flock, kRange);
  FlockConsensus c;
  for (int k = 0; k < 2000; ++k) {
    c.update(flock, graph);
    for (AgentState& a : flock) a.q += Vec(0.01, -0.02, 0), a.p += Vec(0.001, 0.0, 0);
  }
  flock = path_flock(12);
  for (AgentState& a : flock) a.q += 1999 * Vec(0.01, -0.02, 0), a.p += 1999 * Vec(0.001, 0.0, 0);
  EXPECT_LT(largest_error(c.estimates(), flock_centre_of_mass(flock)), 1e-9);
}

TEST(ComConsensus, SumOfEstimatesIsSumOfStatesEveryStep) {
  // Random walks on a graph that changes every step (pairs within r of the
  // moment), with components forming and splitting.
  std::mt19937_64 rng(7);
  std::normal_distribution<double> step(0.0, 0.5);
  std::uniform_real_distribution<double> box(0.0, 30.0);
  std::vector<AgentState> flock;
  for (int i = 0; i < 25; ++i) flock.push_back({i, Vec(box(rng), box(rng), 0), Vec(step(rng), step(rng), 0)});
  FlockConsensus c;
  for (int k = 0; k < 500; ++k) {
    const NeighbourLists graph = brute_force_neighbours(flock, kRange);
    c.update(flock, graph);
    CentreOfMass sum;
    for (const CentreOfMass& x : c.estimates()) sum.q += x.q, sum.p += x.p;
    const CentreOfMass truth = sum_of_states(flock);
    ASSERT_LT((sum.q - truth.q).norm(), 1e-9 * (1.0 + truth.q.norm())) << "step " << k;
    ASSERT_LT((sum.p - truth.p).norm(), 1e-9 * (1.0 + truth.p.norm())) << "step " << k;
    for (AgentState& a : flock) {
      a.p += Vec(step(rng), step(rng), 0);
      a.q += 0.1 * a.p;
    }
  }
}

TEST(ComConsensus, AnAgentIsolatedFromTheStartEstimatesItsOwnState) {
  std::vector<AgentState> flock = path_flock(6);
  flock.push_back({6, Vec(500.0, 500.0, 0), Vec(0.3, -0.7, 0)});  // far from the rest
  FlockConsensus c;
  for (int k = 0; k < 300; ++k) {
    const NeighbourLists graph = brute_force_neighbours(flock, kRange);
    ASSERT_EQ(graph.count(6), 0);
    c.update(flock, graph);
    EXPECT_EQ(c.shares()[6].degree, 0);
    ASSERT_EQ(c.estimates()[6].q, flock[6].q) << "step " << k;  // bit for bit
    ASSERT_EQ(c.estimates()[6].p, flock[6].p) << "step " << k;
    for (AgentState& a : flock) {
      a.p += Vec(0.01 * a.id, -0.003, 0);
      a.q += 0.01 * a.p;
    }
  }
}

TEST(ComConsensus, MetropolisWeightsAreSymmetricAndLeaveAPositiveDiagonal) {
  EXPECT_EQ(metropolis_weight(3, 5), metropolis_weight(5, 3));
  EXPECT_EQ(metropolis_weight(0, 0), 1.0);
  EXPECT_EQ(metropolis_weight(2, 4), 0.2);
  // d_i weights of at most 1/(1 + d_i) each: self weight >= 1/(1 + d_i).
  for (int d = 1; d < 20; ++d) EXPECT_GT(1.0 - d * metropolis_weight(d, 0), 0.0);
}

TEST(ComConsensus, PerAgentFunctionsGiveFlockConsensusBits) {
  // What each agent process computes from its own past and its neighbours'
  // shares, against the whole-flock estimator, over changing graphs.
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, 0.4);
  std::vector<AgentState> flock = path_flock(10);
  FlockConsensus c;
  std::vector<AgentState> before;
  std::vector<CentreOfMass> estimate_before;
  for (int k = 0; k < 100; ++k) {
    const NeighbourLists graph = brute_force_neighbours(flock, kRange);
    c.update(flock, graph);
    std::vector<ConsensusShare> shares(flock.size());
    for (std::size_t i = 0; i < flock.size(); ++i) {
      shares[i].z = k == 0 ? consensus_start(flock[i]) : consensus_prediction(flock[i], before[i], estimate_before[i]);
      shares[i].degree = graph.count(static_cast<int>(i));
    }
    estimate_before.assign(flock.size(), {});
    for (std::size_t i = 0; i < flock.size(); ++i) {
      std::vector<ConsensusShare> heard;
      for (int j : graph.of(static_cast<int>(i))) heard.push_back(shares[j]);
      estimate_before[i] = consensus_refine(shares[i], heard);
      ASSERT_EQ(estimate_before[i].q, c.estimates()[i].q);
      ASSERT_EQ(estimate_before[i].p, c.estimates()[i].p);
    }
    before = flock;
    for (AgentState& a : flock) a.p += Vec(noise(rng), noise(rng), 0), a.q += 0.05 * a.p;
  }
}

TEST(ComConsensus, ControlOfOneAgentIsComputeControlsBits) {
  FlockModel model;
  model.law = Law::Consensus;
  model.params = FlockParams::make(0.1, 5, 5, 7.5, 9, 0.2, 0.9, 10.8);
  model.gains.c2_sc = 2 * std::sqrt(10.0);
  model.obstacles.push_back({Vec(40, 3, 0), 5.0});
  const std::vector<AgentState> flock = path_flock(8);
  const NeighbourLists graph = brute_force_neighbours(flock, kRange);
  FlockConsensus c;
  for (int k = 0; k < 5; ++k) c.update(flock, graph);
  const TargetState target{Vec(20, 20, 0), Vec(1, 0, 0)};
  std::vector<Vec> u;
  std::vector<AgentState> scratch;
  compute_controls(model, flock, graph, target, u, scratch, c.estimates());
  for (std::size_t i = 0; i < flock.size(); ++i) {
    std::vector<AgentState> nbs;
    for (int j : graph.of(static_cast<int>(i))) nbs.push_back(flock[j]);
    ControlInput in{flock[i], nbs, model.obstacles, target};
    in.com_estimate = &c.estimates()[i];
    EXPECT_EQ(control(Law::Consensus, in, model.params, model.gains), u[i]) << "agent " << i;
    // eq. (13): the estimate enters with Single-CoM's gains, exactly.
    in.flock_com = in.com_estimate;
    EXPECT_EQ(control(Law::SingleCom, in, model.params, model.gains), u[i]) << "agent " << i;
  }
  EXPECT_THROW(compute_controls(model, flock, graph, target, u, scratch, {}), std::invalid_argument);
  ControlInput bare{flock[0], {}, {}, target};
  EXPECT_THROW(control(Law::Consensus, bare, model.params, model.gains), std::invalid_argument);
}

TEST(ComConsensus, InFreeSpaceTheCoMMovesExactlyAsWithSingleCom) {
  // Σ_i x_i = Σ_i r_i makes the tracking terms sum to Single-CoM's, and the
  // α-terms cancel in pairs: the CoM follows Theorem 1's recursion under
  // either law, though each agent's control differs.
  FlockModel single;
  single.law = Law::SingleCom;
  single.params = FlockParams::make(0.1, 5, 5, 7.5, 9, 0.2, 0.9, 10.8);
  single.gains.c2_alpha = 2 * std::sqrt(30.0), single.gains.c2_mt = 2 * std::sqrt(1.1);
  single.gains.c2_sc = 2 * std::sqrt(10.0);
  FlockModel consensus = single;
  consensus.law = Law::Consensus;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> box(0.0, 40.0);
  std::vector<AgentState> a, b;
  for (int i = 0; i < 30; ++i) a.push_back({i, Vec(box(rng), box(rng), 0), Vec::Zero()});
  b = a;
  NeighbourGrid grid;
  NeighbourLists na, nb;
  FlockConsensus estimator;
  std::vector<Vec> ua, ub;
  std::vector<AgentState> scratch;
  double largest_gap = 0.0, largest_control_gap = 0.0;
  for (int k = 0; k < 300; ++k) {
    const TargetState target{Vec(60 + 0.02 * k, 50, 0), Vec(2, 0, 0)};
    grid.find(a, 9.0, 2, na);
    grid.find(b, 9.0, 2, nb);
    estimator.update(b, nb);
    compute_controls(single, a, na, target, ua, scratch);
    compute_controls(consensus, b, nb, target, ub, scratch, estimator.estimates());
    for (std::size_t i = 0; i < a.size(); ++i) {
      largest_control_gap = std::max(largest_control_gap, (ua[i] - ub[i]).norm());
      integrate(a[i], ua[i], 0.002);
      integrate(b[i], ub[i], 0.002);
    }
    const CentreOfMass ca = flock_centre_of_mass(a), cb = flock_centre_of_mass(b);
    largest_gap = std::max({largest_gap, (ca.q - cb.q).norm(), (ca.p - cb.p).norm()});
  }
  EXPECT_GT(largest_control_gap, 1.0);  // the agents do move differently
  EXPECT_LT(largest_gap, 1e-9) << largest_gap;
}

TEST(ComConsensus, LawNameRoundTrips) {
  EXPECT_EQ(law_name(Law::Consensus), "consensus");
  EXPECT_EQ(parse_law("consensus"), Law::Consensus);
}

}  // namespace
}  // namespace flocktrack
