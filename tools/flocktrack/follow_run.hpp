// A started run, followed to its end: the world's progress lines drive the
// progress bar and the faults; then every process is stopped by PID.
#pragma once

#include <atomic>

#include "launch.hpp"
#include "launcher_faults.hpp"

namespace flocktrack::cli {

struct FollowResult {
  int last_step = 0;         // the world's last progress line
  bool interrupted = false;  // Ctrl-C or SIGTERM: every process was stopped
};

// Follows the world's output until it exits (or `stop`), applying the
// faults, sampling the children's memory every 2 s and keeping pids.txt up
// to date.
FollowResult follow_world(Launch& launch, FaultInjector& faults, int steps, const std::atomic<bool>& stop);

// After the world: no agent stays paused, the agents get a moment to leave
// on the world's last status, then whatever still runs is stopped.
void tear_down(Launch& launch, FaultInjector& faults);

}  // namespace flocktrack::cli
