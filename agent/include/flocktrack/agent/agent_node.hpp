// One sensor of the flock as its own process: joins the world, gets an id,
// and every step publishes its state to the agents in range, waits for
// theirs, computes u_i with the core library and sends it to the world.
#pragma once

#include <atomic>
#include <chrono>

#include "flocktrack/agent/cells.hpp"
#include "flocktrack/transport/participant.hpp"

namespace flocktrack::agent {

struct AgentOptions {
  // How long to wait for the world's run configuration and id.
  std::chrono::milliseconds join_timeout{120000};
  // How long to wait for the next step's body (the world waits for every
  // agent's control in between, and for all joins before step 0).
  std::chrono::milliseconds body_timeout{120000};
  // How long to wait for the neighbours' states of a step before computing
  // with what arrived (the world then counts the miss). Keep it below the
  // world's agent deadline so a dead neighbour does not get us dropped too.
  std::chrono::milliseconds neighbour_timeout{2000};
  CellScheme cells;  // `dimensions` is taken from the scenario
};

class AgentNode {
 public:
  AgentNode(transport::Participant& participant, AgentOptions options);
  // Runs until the world ends the run (0), or fails (1). Returns 0 promptly
  // when `stop` is set.
  int run(const std::atomic<bool>& stop);

 private:
  transport::Participant& participant_;
  AgentOptions options_;
};

}  // namespace flocktrack::agent
