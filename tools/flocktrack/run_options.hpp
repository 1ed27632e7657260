// `flocktrack run`'s options, read and checked before any process starts:
// every bad value exits 2 naming it, never half a run.
#pragma once

#include <optional>
#include <set>
#include <string>
#include <vector>

#include "delay_queue.hpp"
#include "flocktrack/common/run_model.hpp"
#include "flocktrack/io/scenario.hpp"
#include "flocktrack/transport/domain_lease.hpp"
#include "launcher_faults.hpp"

namespace flocktrack::cli {

// What one `flocktrack run` was asked to do, validated.
struct RunPlan {
  RunModel scenario;  // steps cut to --steps
  std::string law, out_dir, mode;
  std::string dds;                     // the world's vendor
  std::vector<std::string> agent_dds;  // the vendors the agents cycle through
  int agents = 0;                      // started at once (--join's come later)
  int late = 0;                        // --join's K
  int domain = 0;
  std::optional<transport::DomainLease> lease;  // held until every child has exited
  int stagger_ms = 10;
  // All at once: a Fast DDS client's first announcement is answered only
  // after one discovery-server sync period (5 s), so each wave cost 5 s more
  // (docs/lockstep-ladder.md, row 23).
  int wave = 0;
  int join_timeout_s = 0;
  std::vector<std::string> world_args;     // flocktrack-world's whole argv
  std::string cells;                       // the agents' discovery cells (--cells), as passed to each
  std::vector<std::string> agent_options;  // what every flocktrack-agent gets besides vendor, domain and stats
  std::optional<Fault> kill_fault, pause_fault, join_fault;
  double loss = 0.0;
  std::optional<DelaySpec> delay;
  double time_scale = 1.0;  // 1 in lock-step

  // Every vendor of the run's processes, the world's and the agents', once each.
  std::set<std::string> vendors() const {
    std::set<std::string> all(agent_dds.begin(), agent_dds.end());
    all.insert(dds);
    return all;
  }
  bool realtime() const { return mode == "realtime"; }
  bool own_network() const { return loss > 0.0 || delay; }  // --loss or --delay
};

// Parses the command line; nullopt if --help was asked (help printed).
// Throws io::UsageError (or io::ScenarioError, ...) naming the bad value.
// --secure sets the key store's environment for every child.
std::optional<RunPlan> parse_run_plan(int argc, const char* const* argv);

}  // namespace flocktrack::cli
