// Where and when agents join a running flock: the placement rule and the
// step a join at simulated time T happens, shared by the engine (`flocktrack
// sim --join`), the lock-step and real-time worlds and the launcher, so that
// every one of them puts the same joiner in the same place at the same step.
#pragma once

#include <span>

#include "flocktrack/common/flock.hpp"
#include "flocktrack/common/run_model.hpp"

namespace flocktrack::world {

// Where an agent joining a running flock starts; the default (and, as no
// scenario names another, the only) rule, "rear": behind the rearmost agent
// along the flock's heading by `spacing` (the scenario's d), the `slot`-th
// joiner of the same step offset sideways by (slot: 0, +1, -1, +2, ...)·spacing,
// with the flock's mean velocity. Heading: the mean velocity, or if the
// flock is at rest the target's velocity, else +x; sideways: its left normal
// in the xy-plane (+y if the heading is along z). `flock` must not be empty.
AgentState rear_join_state(std::span<const AgentState> flock, const TargetState& target, double spacing, int id,
                           int slot);

// The same d ahead of the foremost agent (slots as above, along the same sideways axis).
AgentState front_join_state(std::span<const AgentState> flock, const TargetState& target, double spacing, int id,
                            int slot);
// The state of the rule the scenario names (RunModel::join_placement).
AgentState join_state(JoinPlacement rule, std::span<const AgentState> flock, const TargetState& target, double spacing,
                      int id, int slot);

// "rear" or "front", as the scenario names it.
const char* join_placement_name(JoinPlacement rule);

// The first step k >= 0 with k·dt >= t_s: the step at which a join (or any
// launcher fault) at simulated time t_s happens. dt must be > 0.
int first_step_at(double t_s, double dt);

}  // namespace flocktrack::world
