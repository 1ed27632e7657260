// How the world judges a Control in lock-step. It knows every true state of
// the step, so it recomputes each agent's control with the engine's code
// and checks what the agent sent against it: a run that reports success
// had every control of every step verified, not merely received.
// Pure: no transport, no clock.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "flocktrack/common/flock.hpp"
#include "flocktrack/common/neighbour_grid.hpp"
#include "flocktrack/transport/messages.hpp"

namespace flocktrack::world {

enum class ControlVerdict {
  Exact,     // the true neighbour states were used and u is the world's u, bit for bit
  Inexact,   // another neighbour set (a miss), or a step with a drop: u within the bound
  Rejected,  // not finite, beyond the bound, or the true set with another u (forged or broken)
};

// What each agent of a step should send, by index in the step's agents.
struct StepTruth {
  std::vector<int> neighbour_count;
  std::vector<std::uint64_t> neighbour_checksum;
  std::vector<Vec> u;
  // Largest |u| accepted when u cannot be checked exactly: two orders of
  // magnitude above the largest control the true states produce this step,
  // plus 1 m/s² (so a flock at rest still has room). A sanity bound against
  // absurd or hostile values, not a proof about partial neighbour sets.
  double u_bound = 0.0;
};

// `com_estimates`: law Consensus only, the world's own run of every agent's
// estimator (Simulation::com_estimates()).
StepTruth step_truth(const FlockModel& model, std::span<const AgentState> agents, const NeighbourLists& neighbours,
                     const TargetState& target, std::span<const CentreOfMass> com_estimates = {});

// `exact_possible` is false on a step where an agent was dropped: then a
// neighbour state may be missing for reasons the barrier allows, and
// Single-CoM's mean may lack the dropped agent. `checksum_covers_inputs` is
// false where u depends on states the neighbour checksum does not cover
// (Single-CoM's mean of the whole flock): a u other than the world's is then
// inexact rather than rejected, since a forged far state, not the agent,
// may have moved it.
ControlVerdict check_control(const transport::Control& c, const StepTruth& truth, int index, bool exact_possible,
                             bool checksum_covers_inputs = true);

}  // namespace flocktrack::world
