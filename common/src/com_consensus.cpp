#include "flocktrack/common/com_consensus.hpp"

#include <algorithm>

namespace flocktrack {

CentreOfMass consensus_prediction(const AgentState& now, const AgentState& before, const CentreOfMass& estimate_before) {
  // r(k) + (x(k−1) − r(k−1)), not x(k−1) + (r(k) − r(k−1)): a zero offset
  // then gives exactly r(k), so an agent alone from the start estimates itself.
  return {now.q + (estimate_before.q - before.q), now.p + (estimate_before.p - before.p)};
}

CentreOfMass consensus_start(const AgentState& now) { return {now.q, now.p}; }

double metropolis_weight(std::int32_t degree_i, std::int32_t degree_j) {
  return 1.0 / (1.0 + static_cast<double>(std::max(degree_i, degree_j)));
}

CentreOfMass consensus_refine(const ConsensusShare& own, std::span<const ConsensusShare> neighbours) {
  CentreOfMass step;
  for (const ConsensusShare& nb : neighbours) {
    const double w = metropolis_weight(own.degree, nb.degree);
    step.q += w * (nb.z.q - own.z.q);
    step.p += w * (nb.z.p - own.z.p);
  }
  return {own.z.q + step.q, own.z.p + step.p};
}

void FlockConsensus::update(std::span<const AgentState> agents, const NeighbourLists& neighbours) {
  const std::size_t n = agents.size();
  shares_.resize(n);
  // Both arrays ascend by id: walk them together to find each agent's past.
  std::size_t before = 0;
  for (std::size_t i = 0; i < n; ++i) {
    while (before < states_.size() && states_[before].id < agents[i].id) ++before;
    const bool known = before < states_.size() && states_[before].id == agents[i].id;
    shares_[i].z = known ? consensus_prediction(agents[i], states_[before], estimates_[before]) : consensus_start(agents[i]);
    shares_[i].degree = neighbours.count(static_cast<int>(i));
  }
  estimates_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    gathered_.clear();
    for (int j : neighbours.of(static_cast<int>(i))) gathered_.push_back(shares_[j]);
    estimates_[i] = consensus_refine(shares_[i], gathered_);
  }
  states_.assign(agents.begin(), agents.end());
}

void FlockConsensus::forget(std::int32_t id) {
  for (std::size_t i = 0; i < states_.size(); ++i) {
    if (states_[i].id != id) continue;
    states_.erase(states_.begin() + static_cast<std::ptrdiff_t>(i));
    estimates_.erase(estimates_.begin() + static_cast<std::ptrdiff_t>(i));
    shares_.erase(shares_.begin() + static_cast<std::ptrdiff_t>(i));
    return;
  }
}

}  // namespace flocktrack
