// One sensor in real-time mode (`flocktrack run --mode realtime`): no
// barrier, no expected neighbour count. The agent joins as in lock-step
// (agent_node.hpp), then runs its own loop, driven by the bodies the world
// publishes at the control rate:
//   body     take the newest Body (older or repeated ones are ignored);
//   state    publish NeighbourState stamped with the body's step, at once;
//   control  half a control period later (wall clock), compute u_i from the
//            newest state of every neighbour held that is at most
//            max_state_age old (simulated time) and within r, and send it.
// Half a period lets the neighbours' states of the same body reach us; what
// is lost or late is simply missing (recall < 1) or older (state age > 0).
// Ages are in simulated time: now = the body's t plus the wall time since it
// arrived times the time scale; a state of step s was true at s·dt.
#pragma once

#include <atomic>
#include <filesystem>
#include <optional>

#include "flocktrack/agent/agent_node.hpp"

namespace flocktrack::agent {

struct RealtimeAgentOptions {
  double control_hz = 50.0;         // control rate in simulated time (the world's body rate)
  double time_scale = 1.0;          // simulated seconds per wall second
  double max_state_age_ms = 100.0;  // simulated ms: older neighbour states are not used
  // Written at exit: the ages of the states used ("state_age_ms <ms> <count>"
  // lines) and the controls sent, for the launcher's summary.
  std::optional<std::filesystem::path> stats;
};

// 0: the world ended the run (or stop); 1: no world, dropped, world silent.
int run_realtime_agent(transport::Participant& participant, const AgentOptions& options,
                       const RealtimeAgentOptions& realtime, const std::atomic<bool>& stop);

}  // namespace flocktrack::agent
