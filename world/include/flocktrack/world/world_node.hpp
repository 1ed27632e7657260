// The world process: owns the clock, the scenario, the obstacles and the
// target; assigns ids to agents as they join; runs the lock-step protocol
// (DESIGN §5) and integrates the physics with the engine's code path;
// records ground truth, neighbour recall and message load.
#pragma once

#include <atomic>
#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "flocktrack/io/scenario.hpp"
#include "flocktrack/transport/participant.hpp"

namespace flocktrack::world {

struct WorldOptions {
  Law law = Law::MultiCom;
  std::filesystem::path out = "out/world";
  std::string dds;  // recorded in the outputs
  std::chrono::milliseconds join_timeout{120000};  // for all agents to join
  // First step: every agent must have discovered its neighbours, so longer.
  std::chrono::milliseconds first_step_timeout{120000};
  // Later steps: an agent whose control is this late is dropped.
  std::chrono::milliseconds agent_timeout{5000};
  int snapshot_every = 50;
  // Start from this state (ascending ids 0..n-1) instead of the scenario's seed.
  std::vector<AgentState> initial;
  // Print "progress <step> <steps> <alive>" lines on stdout for the launcher.
  bool progress_lines = false;
};

class WorldNode {
 public:
  WorldNode(transport::Participant& participant, const io::Scenario& scenario, WorldOptions options);
  // 0: the run completed; 1: it failed (agents missing, no agent left, stop).
  int run(const std::atomic<bool>& stop);

 private:
  transport::Participant& participant_;
  const io::Scenario& scenario_;
  WorldOptions options_;
};

}  // namespace flocktrack::world
