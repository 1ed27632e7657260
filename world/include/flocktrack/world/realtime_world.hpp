// The world in real-time mode (`flocktrack run --mode realtime`). Joining is
// as in lock-step (world_node.hpp); then there is no barrier:
//   clock    step k is due at k·dt / time_scale wall seconds after the start;
//            a world that falls behind integrates at once (and says by how
//            much in `world_lag_ms_*`);
//   bodies   every body_every = 1 / (control_hz·dt) steps, each agent's body
//            and the target go out (best-effort, as in lock-step), with
//            the flock's CoM as the origin of the agents' discovery cells;
//   controls each agent's newest control is held (zero-order hold) until a
//            newer one arrives; an agent without one yet gets u = 0;
//   joins    with late_joins > 0, up to that many agents may join the running
//            flock (`flocktrack run --join K@T`); each gets the next id and
//            starts at the flock's rear (rear_join_state);
//   drops    an agent whose process is gone, or (local or not) without a new
//            control for --agent-timeout, is dropped and its id written as
//            not given in the roster: a paused agent's control is held until then.
// Recorded: neighbour recall (in-range states used / true in-range count at
// the body's step, from the counts in the control: an upper bound of the
// set recall), control age ((k − body step)·dt when applied at step k),
// controls missed (an agent with no new control between two bodies), per
// body in realtime.csv and summarised in summary.json.
#pragma once

#include <atomic>
#include <span>

#include "flocktrack/common/control_law.hpp"

#include "flocktrack/world/join_placement.hpp"
#include "flocktrack/world/world_node.hpp"

namespace flocktrack::world {

struct RealtimeWorldOptions {
  double control_hz = 50.0;  // simulated time; must divide 1/dt into whole steps
  double time_scale = 1.0;   // simulated seconds per wall second
  int late_joins = 0;        // agents admitted after the start (--join)
};

// Steps between bodies for `control_hz` at `dt`; throws std::invalid_argument
// naming the values when 1 / (control_hz·dt) is not a whole number >= 1.
int body_every_steps(double control_hz, double dt);

// 0: the run completed; 1: it failed (as WorldNode::run).
int run_realtime_world(transport::Participant& participant, const RunModel& scenario, const WorldOptions& options,
                       const RealtimeWorldOptions& realtime, const std::atomic<bool>& stop);

}  // namespace flocktrack::world
