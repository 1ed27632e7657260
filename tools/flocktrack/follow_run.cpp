#include "follow_run.hpp"

#include <chrono>
#include <iostream>
#include <string>
#include <thread>

#include "progress.hpp"

namespace flocktrack::cli {
namespace {

using Clock = std::chrono::steady_clock;

}  // namespace

FollowResult follow_world(Launch& launch, FaultInjector& faults, int steps, const std::atomic<bool>& stop) {
  FollowResult result;
  Progress progress(steps);
  std::size_t ids_written = 0;  // pids.txt is rewritten whenever the world names another agent
  auto next_sample = Clock::now();
  while (launch.world().exit_code < 0) {
    if (Clock::now() >= next_sample) {
      sample_memory(launch.children());
      next_sample = Clock::now() + std::chrono::seconds(2);
    }
    if (stop.load()) {
      result.interrupted = true;
      std::cerr << "\nflocktrack run: interrupted, stopping " << running(launch.children()) << " processes\n";
      stop_all(launch.children(), std::chrono::milliseconds(3000));
      break;
    }
    launch.world_output().read(200, [&](int step) {
      result.last_step = step;
      progress.update(step, "agents alive " + std::to_string(launch.world_output().alive()));
      faults.apply(step, launch);
    });
    faults.resume_due();
    if (launch.world_output().ids_known() != ids_written) {
      launch.write_pids();
      ids_written = launch.world_output().ids_known();
    }
    reap(launch.children());
  }
  progress.finish();
  return result;
}

void tear_down(Launch& launch, FaultInjector& faults) {
  launch.close_world_output();
  faults.resume_all();  // none stays stopped past the run
  const auto until = Clock::now() + std::chrono::seconds(5);
  while (running(launch.children()) > 0 && Clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    reap(launch.children());
  }
  stop_all(launch.children(), std::chrono::milliseconds(3000));
}

}  // namespace flocktrack::cli
