// The world process: owns the clock, the scenario, the obstacles and the
// target; assigns ids to agents as they join; runs the lock-step protocol
// and integrates the physics with the engine's code path; records ground
// truth, neighbour recall and message load.
//
// The lock-step protocol, world side (the agent's half is in agent_node.hpp):
//   join     publish RunConfig and a RunStatus heartbeat (every 0.5 s, all
//            run long: agents leave when it stops); give each JoinRequest
//            the next id by Assignment, until n agents joined;
//   body     write Body(k) to each agent: its state, the target and how
//            many in-range neighbours it must wait for (best-effort);
//   collect  take Control(k) from every alive agent, checking each against
//            the world's own recomputation (control_check.hpp); re-send
//            Body(k) with a doubling back-off to agents still silent (a
//            lost body); drop only the dead (agent_liveness.hpp), then
//            re-send Body(k) with revised counts to the agents that were
//            waiting for a dropped neighbour;
//   advance  integrate, record, next step.
// A dropped agent that comes back sees RunStatus's step pass its own, learns
// it was dropped and exits.
#pragma once

#include <atomic>
#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "flocktrack/common/run_model.hpp"
#include "flocktrack/transport/participant.hpp"

namespace flocktrack::world {

struct WorldOptions {
  Law law = Law::MultiCom;
  std::filesystem::path out = "out/world";
  std::string dds;  // recorded in the outputs
  std::chrono::milliseconds join_timeout{120000};  // for all agents to join
  // Only for agents the world cannot watch through the kernel (another host
  // or container): drop one whose control is this late. Local agents are
  // waited for as long as their process lives.
  std::chrono::milliseconds agent_timeout{10000};
  // A lock-step step in which no control came and no agent was dropped for
  // this long, while none of the agents it waits for was paused (SIGSTOP),
  // ends the run as failed: slow is waited for, stuck is reported.
  std::chrono::milliseconds stall_timeout{900000};
  // An agent that sends nothing but rejected controls for this long is dropped.
  std::chrono::milliseconds reject_timeout{10000};
  // Body re-sends to a silent agent: the first after twice the recent step time
  // (within [repeat_first, repeat_cap]), then doubling up to repeat_cap.
  std::chrono::milliseconds repeat_first{50};
  std::chrono::milliseconds repeat_cap{500};
  int snapshot_every = 50;
  // Start from this state (ascending ids 0..n-1) instead of the scenario's seed.
  std::vector<AgentState> initial;
  // Print "joined <count> <n> <id> <pid>" and "progress <step> <steps> <alive>"
  // lines on stdout for the launcher.
  bool progress_lines = false;
  // Take the target's state from the ft_target topic (target_feed.hpp)
  // instead of the scenario's motion; end the run when the sample a step
  // needs has not come for target_timeout.
  bool target_from_topic = false;
  std::chrono::milliseconds target_timeout{10000};
  // Lock-step joins: step join_step waits (up to join_timeout) for exactly
  // late_joins more agents, placed at the flock's rear (Simulation::add_agents).
  int late_joins = 0;
  int join_step = -1;
};

class WorldNode {
 public:
  WorldNode(transport::Participant& participant, const RunModel& scenario, WorldOptions options);
  // 0: the run completed; 1: it failed (agents missing, no agent left,
  // diverging physics, another world on the domain, stop).
  int run(const std::atomic<bool>& stop);

 private:
  transport::Participant& participant_;
  const RunModel scenario_;
  WorldOptions options_;
};

}  // namespace flocktrack::world
