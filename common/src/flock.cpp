#include "flocktrack/common/flock.hpp"

namespace flocktrack {

void compute_controls(const FlockModel& model, std::span<const AgentState> agents, const NeighbourLists& neighbours,
                      const TargetState& target, std::vector<Vec>& u, std::vector<AgentState>& scratch) {
  const std::size_t n = agents.size();
  u.resize(n);
  CentreOfMass com;
  if (model.law == Law::SingleCom) com = flock_centre_of_mass(agents);
  for (std::size_t i = 0; i < n; ++i) {
    scratch.clear();
    for (int j : neighbours.of(static_cast<int>(i))) scratch.push_back(agents[j]);
    const ControlInput in{agents[i], scratch, model.obstacles, target,
                          model.law == Law::SingleCom ? &com : nullptr};
    u[i] = control(model.law, in, model.params, model.gains);
  }
}

}  // namespace flocktrack
