// Whole-flock operations shared by the in-process engine and the world:
// the controls of every agent, and the double-integrator step (eq. 2).
#pragma once

#include <span>
#include <vector>

#include "flocktrack/common/control_law.hpp"
#include "flocktrack/common/neighbour_grid.hpp"

namespace flocktrack {

struct FlockModel {
  Law law = Law::MultiCom;
  FlockParams params;
  Gains gains;
  std::vector<Obstacle> obstacles;
  int dimensions = 2;
};

// u for every agent. `agents` sorted by ascending id; `neighbours` from
// NeighbourGrid::find on the same array. Bit-identical to control() for each
// agent. `scratch` is reused between calls (it holds the per-agent α sums).
// `com_estimates` (Consensus only, else ignored): each agent's estimate of
// the flock's CoM, by index (FlockConsensus::estimates()); throws
// std::invalid_argument if its size is not the agents'.
void compute_controls(const FlockModel& model, std::span<const AgentState> agents, const NeighbourLists& neighbours,
                      const TargetState& target, std::vector<Vec>& u, std::vector<AgentState>& scratch,
                      std::span<const CentreOfMass> com_estimates = {});

// Semi-implicit Euler: p ← p + u·dt, then q ← q + p·dt.
inline void integrate(AgentState& agent, const Vec& u, double dt) {
  agent.p += u * dt;
  agent.q += agent.p * dt;
}

}  // namespace flocktrack
