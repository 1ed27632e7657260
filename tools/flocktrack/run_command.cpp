// `flocktrack run`: the launcher. Starts flocktrack-world and N
// flocktrack-agent processes natively, shows progress, forwards Ctrl-C and
// cleans up every child by PID. One run, step by step:
//   parse_run_plan (run_options.cpp)  every option checked, exit 2 if bad
//   set_up_network (run_network.cpp)  --loss / --delay: a namespace of its own
//   start_supports (here)             e.g. a discovery server, before any child
//   Launch::start (launch.cpp)        the world, then the agents in waves
//   follow_world (follow_run.cpp)     progress lines, faults (launcher_faults.cpp)
//   tear_down (follow_run.cpp)        every process stopped by PID
//   run_summary.cpp                   processes.csv, summary.json, the last line
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <optional>
#include <vector>

#include "commands.hpp"
#include "flocktrack/io/stop_signal.hpp"
#include "flocktrack/transport/backend.hpp"
#include "follow_run.hpp"
#include "launch.hpp"
#include "run_network.hpp"
#include "run_options.hpp"
#include "run_summary.hpp"

namespace flocktrack::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using Supports = std::vector<std::unique_ptr<transport::RunSupport>>;

// Whatever the vendors need besides participants (e.g. a discovery server),
// started first, stopped last, its environment passed to every child.
Supports start_supports(const RunPlan& plan, const fs::path& logs) {
  const std::set<std::string> vendors = plan.vendors();
  Supports supports;
  for (const auto& v : vendors) {
    transport::RunSupportRequest request{plan.domain, plan.agents + 1, logs.string(), vendors.size() > 1};
    if (auto support = transport::start_run_support(v, request)) {
      for (const auto& [key, value] : support->environment()) setenv(key.c_str(), value.c_str(), 1);
      std::cerr << "flocktrack run: started " << support->describe() << "\n";
      supports.push_back(std::move(support));
    }
  }
  return supports;
}

// Starts, follows and stops the run's processes; the exit code.
int run_processes(const RunPlan& plan, const fs::path& logs, DelayQueue& delay_queue, const std::atomic<bool>& stop) {
  std::optional<Launch> launch;
  try {
    launch.emplace(plan, logs);
  } catch (const std::exception& e) {
    std::cerr << "flocktrack run: " << e.what() << "\n";
    return 1;
  }
  const auto start = Clock::now();
  try {
    launch->start(stop);
  } catch (const std::exception& e) {
    std::cerr << "flocktrack run: " << e.what() << "\n";
    stop_all(launch->children(), std::chrono::milliseconds(2000));
    return 1;
  }
  launch->write_pids();
  FaultInjector faults(plan.kill_fault, plan.pause_fault, plan.join_fault, plan.scenario.dt);
  const FollowResult result = follow_world(*launch, faults, plan.scenario.steps, stop);
  tear_down(*launch, faults);
  const double wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  write_process_costs(logs, launch->children());
  tear_down_network(plan, delay_queue, logs);
  add_launcher_fields(plan, faults, *launch, logs);
  return report_end(plan, *launch, result, wall_s);
}

}  // namespace

int run_command(int argc, const char* const* argv, const char*) {
  std::optional<RunPlan> plan;
  try {
    plan = parse_run_plan(argc, argv);
    if (!plan) return 0;  // --help
  } catch (const std::exception& e) {
    std::cerr << "flocktrack run: " << e.what() << "\n";
    return 2;
  }
  const fs::path logs = fs::path(plan->out_dir) / "logs";
  std::error_code ec;
  fs::create_directories(logs, ec);
  if (ec) {
    std::cerr << "flocktrack run: cannot create " << logs << ": " << ec.message() << "\n";
    return 2;
  }
  DelayQueue delay_queue;
  Supports supports;  // outlives every child
  try {
    delay_queue = set_up_network(*plan, logs);
  } catch (const std::exception& e) {
    std::cerr << "flocktrack run: " << e.what() << "\n";
    return 1;
  }
  const auto& stop = io::install_stop_handler();
  try {
    supports = start_supports(*plan, logs);
  } catch (const std::exception& e) {
    std::cerr << "flocktrack run: " << e.what() << "\n";
    return 1;
  }
  return run_processes(*plan, logs, delay_queue, stop);
}

}  // namespace flocktrack::cli
