#include "flocktrack/world/control_check.hpp"

#include <algorithm>
#include <cmath>

#include "flocktrack/common/control_law.hpp"

namespace flocktrack::world {

StepTruth step_truth(const FlockModel& model, std::span<const AgentState> agents, const NeighbourLists& neighbours,
                     const TargetState& target, std::span<const CentreOfMass> com_estimates) {
  StepTruth t;
  std::vector<AgentState> scratch;
  compute_controls(model, agents, neighbours, target, t.u, scratch, com_estimates);
  const std::size_t n = agents.size();
  t.neighbour_count.resize(n);
  t.neighbour_checksum.resize(n);
  double largest = 0.0;
  std::vector<AgentState> used;
  for (std::size_t i = 0; i < n; ++i) {
    used.clear();
    for (int j : neighbours.of(static_cast<int>(i))) used.push_back(agents[j]);
    t.neighbour_count[i] = static_cast<int>(used.size());
    t.neighbour_checksum[i] = neighbour_checksum(used);
    largest = std::max(largest, t.u[i].norm());
  }
  t.u_bound = 100.0 * largest + 1.0;
  return t;
}

ControlVerdict check_control(const transport::Control& c, const StepTruth& truth, int index, bool exact_possible,
                             bool checksum_covers_inputs) {
  const Vec u(c.u[0], c.u[1], c.u[2]);
  if (!u.allFinite() || !(u.norm() <= truth.u_bound)) return ControlVerdict::Rejected;
  // An agent cannot have used fewer than no neighbours or more than the others.
  if (c.neighbour_count < 0 || c.neighbour_count >= static_cast<int>(truth.neighbour_count.size()))
    return ControlVerdict::Rejected;
  const bool true_set = c.neighbour_count == truth.neighbour_count[index] &&
                        c.neighbour_checksum == truth.neighbour_checksum[index];
  if (!exact_possible || !true_set) return ControlVerdict::Inexact;
  if (u == truth.u[index]) return ControlVerdict::Exact;
  return checksum_covers_inputs ? ControlVerdict::Rejected : ControlVerdict::Inexact;
}

}  // namespace flocktrack::world
