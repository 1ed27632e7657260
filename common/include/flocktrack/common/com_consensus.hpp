// The flock's centre of mass (q̄, p̄) estimated by each agent with its
// α-neighbours only: first-order discrete-time dynamic average consensus
// (Zhu & Martínez, "Discrete-time dynamic average consensus", Automatica
// 46(2):322–329, 2010; the form "FODAC" in Kia, Van Scoy, Cortés, Freeman,
// Lynch & Martínez, "Tutorial on dynamic average consensus", IEEE Control
// Systems Magazine 39(3):40–72, 2019), with Metropolis weights (Xiao, Boyd &
// Lall, IPSN 2005). The law `consensus` uses the estimate in eq. (13) in
// place of the true mean.
//
// Agent i tracks the mean of the signals r_j(k) = (q_j(k), p_j(k)). At step k
//   z_i(k) = r_i(k) + (x_i(k−1) − r_i(k−1))         (z_i(0) = r_i(0))
//   x_i(k) = z_i(k) + Σ_{j∈N_i(k)} w_ij(k) (z_j(k) − z_i(k)),
//   w_ij(k) = 1 / (1 + max(d_i(k), d_j(k))),  d_i = |N_i(k)|,
// where z_i(k) (with d_i(k)) is what i sends its neighbours in its state
// sample, so one exchange per step suffices. x_i(k) is the estimate used at k.
//
// Invariant: w is symmetric, so Σ_i x_i(k) = Σ_i z_i(k) = Σ_i r_i(k) for every
// k and every graph: the estimates' mean is the true mean (to rounding).
// Assumptions for tracking: the α-graph connected (or jointly connected over
// a window) and the signals' differential changes r_i(k) − r_i(k−1) − (common
// part) bounded by θ; then the error is ultimately bounded by O(θ / (1 − λ₂(W))).
// No step size to tune: Metropolis weights make W doubly stochastic with a
// positive diagonal on any graph. The estimator is not robust to
// initialisation (x_i(0) must be r_i(0)) nor to lost mass: an agent that
// leaves the run takes its offset x_i − r_i with it. An agent isolated from
// the start keeps x_i = r_i exactly.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "flocktrack/common/control_law.hpp"
#include "flocktrack/common/neighbour_grid.hpp"

namespace flocktrack {

// What an agent sends its neighbours for the estimator: z_i(k) and d_i(k).
struct ConsensusShare {
  CentreOfMass z;
  std::int32_t degree = 0;
};

// z_i(k): the state plus the offset carried from the previous step.
CentreOfMass consensus_prediction(const AgentState& now, const AgentState& before, const CentreOfMass& estimate_before);
// z_i(0) = r_i(0).
CentreOfMass consensus_start(const AgentState& now);

// w_ij, the same bits seen from i and from j.
double metropolis_weight(std::int32_t degree_i, std::int32_t degree_j);

// x_i(k) from i's share and its α-neighbours' shares, in ascending id order.
CentreOfMass consensus_refine(const ConsensusShare& own, std::span<const ConsensusShare> neighbours);

// Every agent's estimator, as the engine and the world run them: the same
// functions, the same order, so the same bits as the agent processes.
class FlockConsensus {
 public:
  // One step: `agents` in ascending id order with their α-neighbour lists.
  // An agent not seen at the previous step starts (z = r); one gone is forgotten.
  void update(std::span<const AgentState> agents, const NeighbourLists& neighbours);
  // Drops an agent (a process gone mid-step) from the last update's arrays,
  // so they stay aligned with the flock; its offset leaves with it.
  void forget(std::int32_t id);
  // x_i(k) of agents[i] of the last update.
  std::span<const CentreOfMass> estimates() const { return estimates_; }
  // z_i(k) of agents[i] of the last update (what each sends).
  std::span<const ConsensusShare> shares() const { return shares_; }

 private:
  std::vector<AgentState> states_;  // r_i of the last update
  std::vector<CentreOfMass> estimates_;
  std::vector<ConsensusShare> shares_;
  std::vector<ConsensusShare> gathered_;  // scratch
};

}  // namespace flocktrack
