// The processes of one `flocktrack run`: flocktrack-world first (its stdout
// piped to the launcher), then the agents in waves, each wave once the
// previous one has joined; and logs/pids.txt, who is who.
#pragma once

#include <sys/types.h>

#include <atomic>
#include <filesystem>
#include <vector>

#include "child_processes.hpp"
#include "run_options.hpp"
#include "world_output.hpp"

namespace flocktrack::cli {

class Launch {
 public:
  // Opens the world's stdout pipe; throws std::runtime_error if it cannot.
  Launch(const RunPlan& plan, std::filesystem::path logs);
  ~Launch();
  Launch(const Launch&) = delete;
  Launch& operator=(const Launch&) = delete;

  // Starts the world, then the plan's agents in waves of --wave (until
  // `stop`). Throws std::runtime_error if a process cannot start or the
  // world exits while agents are joining; the caller stops what started.
  void start(const std::atomic<bool>& stop);
  // Starts agent process i (0.., joiners from agents() on), its log and
  // stats agent-<i>.*; returns its pid.
  pid_t spawn_agent(int i);
  // Rewrites logs/pids.txt ("<name> <pid> <world id or ->") and links
  // logs/id-<id>.log to each joined agent's log, for users and tests that
  // need to signal one process.
  void write_pids() const;
  // Closes the read end of the world's stdout once the world has exited.
  void close_world_output();

  int agents() const { return plan_.agents; }
  const std::vector<Child>& children() const { return children_; }
  std::vector<Child>& children() { return children_; }
  const Child& world() const { return children_.front(); }  // once started
  const WorldOutput& world_output() const { return output_; }
  WorldOutput& world_output() { return output_; }

 private:
  void wait_for_joins(int count, const std::atomic<bool>& stop);

  const RunPlan& plan_;
  std::filesystem::path logs_;
  int pipe_[2] = {-1, -1};  // the world's stdout: read end, write end
  WorldOutput output_;
  std::vector<Child> children_;  // the world first
};

}  // namespace flocktrack::cli
