// What a finished `flocktrack run` leaves behind: logs/processes.csv, the
// launcher's fields in the world's summary.json, and the last line and exit
// code.
#pragma once

#include <filesystem>

#include "follow_run.hpp"
#include "launch.hpp"
#include "launcher_faults.hpp"
#include "run_options.hpp"

namespace flocktrack::cli {

// logs/processes.csv: what each process cost (bench/distributed reads it).
void write_process_costs(const std::filesystem::path& logs, const std::vector<Child>& children);

// The run's mode and faults, for every run (the world knows neither the
// launcher's faults nor the agents' state ages), added to summary.json;
// pids.txt rewritten with the joiners' ids.
void add_launcher_fields(const RunPlan& plan, const FaultInjector& faults, const Launch& launch,
                         const std::filesystem::path& logs);

// The exit code (130 interrupted, 1 if the world failed, else 0) and, on
// success, the "completed" line on stdout with the world's own timing.
int report_end(const RunPlan& plan, const Launch& launch, const FollowResult& result, double wall_s);

}  // namespace flocktrack::cli
