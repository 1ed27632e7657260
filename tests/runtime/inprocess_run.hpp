// A world and its agents as threads of this test process, on one in-process
// Bus (transport/inprocess/), each node with its own participant and stop
// flag. A watchdog bounds the whole run: past its limit it sets every stop
// flag, so a hung run fails its test instead of hanging it.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "flocktrack/agent/agent_node.hpp"
#include "flocktrack/agent/realtime_agent.hpp"
#include "flocktrack/common/run_model.hpp"
#include "flocktrack/inprocess/bus.hpp"
#include "flocktrack/transport/participant.hpp"
#include "flocktrack/world/realtime_world.hpp"
#include "flocktrack/world/world_node.hpp"

namespace flocktrack::runtime_test {

class InProcessRun {
 public:
  // Keeps a copy of `scenario`: the caller's may go before the run ends.
  InProcessRun(const RunModel& scenario, world::WorldOptions world, agent::AgentOptions agent,
               inprocess::LossModel loss = {}, std::chrono::seconds watchdog = std::chrono::seconds(60));
  ~InProcessRun();  // stops and joins whatever still runs
  InProcessRun(const InProcessRun&) = delete;
  InProcessRun& operator=(const InProcessRun&) = delete;

  inprocess::Bus& bus() { return bus_; }

  // Real-time mode for the world and every agent started after this call
  // (lock-step otherwise).
  void use_realtime(world::RealtimeWorldOptions world, agent::RealtimeAgentOptions agent);

  void start_world();
  // A new participant "agent-<index>" (index: 0, 1, ... in creation order)
  // and its AgentNode thread. Returns the index.
  int start_agent();
  // Sets that agent's stop flag, waits for its thread and destroys its
  // participant (as a process that exits). Returns the agent's exit code.
  int stop_agent(int index);
  // Waits for the world's thread, then for every agent's.
  void wait();

  // -1 until the node returned (or threw: see error()).
  int world_exit() const { return world_exit_; }
  int agent_exit(int index) const;
  bool watchdog_fired() const { return fired_; }
  std::string error() const;  // an exception a node threw, if any

  // Agents that hold an id: each then reads its own Body subtopic.
  int agents_with_id() const;
  // The participant whose agent got `id` ("" if none yet).
  std::string participant_of(int id) const;

  // Calls `ready` every millisecond until it returns true (-> true) or
  // `limit` passed (-> false).
  static bool wait_until(const std::function<bool()>& ready, std::chrono::milliseconds limit);

 private:
  struct Node {
    std::unique_ptr<transport::Participant> participant;
    std::atomic<bool> stop{false};
    std::atomic<int> exit{-1};
    std::thread thread;
  };

  void watch(std::chrono::seconds limit);
  void record_error(const std::string& what);
  static void join(Node& node);

  const RunModel scenario_;
  world::WorldOptions world_options_;
  agent::AgentOptions agent_options_;
  std::optional<world::RealtimeWorldOptions> realtime_world_;
  std::optional<agent::RealtimeAgentOptions> realtime_agent_;
  inprocess::Bus bus_;

  std::unique_ptr<transport::Participant> world_participant_;
  std::atomic<bool> world_stop_{false};
  std::atomic<int> world_exit_{-1};
  std::thread world_thread_;

  mutable std::mutex mutex_;  // agents_ (the vector), error_, done_
  std::vector<std::unique_ptr<Node>> agents_;
  std::string error_;
  bool done_ = false;
  std::condition_variable done_changed_;
  std::atomic<bool> fired_{false};
  std::thread watchdog_;
};

}  // namespace flocktrack::runtime_test
