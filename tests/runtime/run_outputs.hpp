// The reference a lock-step run must equal, and what tests read back from a
// run's output folder.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "flocktrack/common/params.hpp"
#include "flocktrack/common/run_model.hpp"

namespace flocktrack::runtime_test {

// An agent the world dropped: removed from the flock before step `step`'s
// controls were integrated (the record's AgentDropped frame).
struct Removal {
  int id = -1;
  int step = 0;
};

// Writes what `flocktrack sim --scenario ... --law ... --agents n --steps k`
// writes to `out` (the loop of tools/flocktrack/sim_command.cpp, in this
// process), with `removal`'s agent taken out of the flock before its step
// as the world takes out a dropped agent.
void write_sim_reference(const RunModel& scenario, Law law, const std::filesystem::path& out,
                         std::optional<Removal> removal = std::nullopt);

// Success when both files exist and are equal byte for byte; otherwise says
// where they first differ.
::testing::AssertionResult same_file(const std::filesystem::path& a, const std::filesystem::path& b);

// The drop events of a record.pb, in order.
std::vector<Removal> dropped_in_record(const std::filesystem::path& record);

// The raw JSON text of a top-level field of summary.json ("" if absent),
// e.g. "0", "true", "[3]".
std::string summary_field(const std::filesystem::path& summary, const std::string& key);

}  // namespace flocktrack::runtime_test
