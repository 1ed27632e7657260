// One sensor of the flock as its own process: joins the world, gets an id,
// and every step publishes its state to the agents in range, waits for
// theirs, computes u_i with the core library and sends it to the world.
//
// The lock-step protocol, agent side (the world's half is in world_node.hpp):
//   join     read the run's RunConfig, write a JoinRequest, wait for the
//            Assignment with our token (reliable, transient-local topics);
//   body     wait for Body(k), our state at step k (best-effort);
//   state    publish NeighbourState(k) in our cell (best-effort);
//   gather   wait until we hold the step-k state of every in-range neighbour
//            the world counted for us (Body.expected_neighbours; Single-CoM:
//            all alive agents);
//   control  compute u_i, send Control(k) (best-effort); back to body.
// Nothing per step is acknowledged: while step k is open we repeat our
// state (and, once sent, our control) with a doubling back-off, so a lost
// sample or a late discovery match costs time, never a wrong neighbour set.
// There is no per-step timeout: the world tells us when a neighbour is gone
// (a revised Body(k) with fewer expected neighbours), and we only give up
// on a silent world (no RunStatus heartbeat for world_timeout).
#pragma once

#include <atomic>
#include <chrono>

#include "flocktrack/agent/cells.hpp"
#include "flocktrack/transport/participant.hpp"

namespace flocktrack::agent {

struct AgentOptions {
  // How long to wait for the world's run configuration and an id.
  std::chrono::milliseconds join_timeout{120000};
  // The world writes a RunStatus heartbeat every half second; this much
  // silence means it is gone, and the agent exits (1) instead of waiting.
  std::chrono::milliseconds world_timeout{5000};
  // Repeats while a step is open: the first after twice the recent step time
  // (within [repeat_first, repeat_cap]), then doubling up to repeat_cap.
  std::chrono::milliseconds repeat_first{50};
  std::chrono::milliseconds repeat_cap{500};
  CellScheme cells;  // `dimensions` is taken from the scenario
};

class AgentNode {
 public:
  AgentNode(transport::Participant& participant, AgentOptions options);
  // Runs until the world ends the run (0), or fails (1): no world, dropped
  // by the world, or the world went silent. Returns 0 promptly when `stop`
  // is set.
  int run(const std::atomic<bool>& stop);

 private:
  transport::Participant& participant_;
  AgentOptions options_;
};

}  // namespace flocktrack::agent
