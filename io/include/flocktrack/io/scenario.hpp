// Loading a scenario: protobuf text in, a validated RunModel out (the model
// parameters, the target, the run length). Every rule broken is reported as
// a ScenarioError that names the field, the value and the rule.
#pragma once

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "flocktrack/common/run_model.hpp"
// Complete type for the model's target, for callers that sample it.
#include "flocktrack/target/motion.hpp"

namespace flocktrack::io {

class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class TargetLoading { Load, Skip };

// Bounds on what a scenario may ask for, so that a typo cannot ask for hours
// of work or gigabytes (10^6 agents in a 90 m box took > 60 s and > 2 GB for
// 5 steps). The paper's runs are 120 agents x 4250 steps with ~3.7 neighbours
// per agent at the start; the engine's benchmark is 10,000 x 1000.
inline constexpr std::int64_t kMaxAgents = 100000;
inline constexpr std::int64_t kMaxSteps = 10000000;  // the recorder keeps 24 bytes a step
inline constexpr double kMaxAgentSteps = 1e9;        // ~10 min at 1.6 M agent-steps/s
// Expected α-neighbours per agent when the agents start uniformly in the
// initial box: the work and memory of a step grow with it.
inline constexpr double kMaxInitialNeighbours = 100;

// Throw ScenarioError stating the bound. parse_scenario calls both; a command
// that overrides the agents or steps (--agents, --steps, --initial) calls them again.
void check_run_size(std::int64_t agents, std::int64_t steps);
void check_initial_density(const RunModel& scenario);
double initial_neighbours_per_agent(const RunModel& scenario);

// Throws ScenarioError. A replay CSV must be a relative path inside base_dir
// (no '..', not absolute, not a symbolic link out of it).
RunModel parse_scenario(const std::string& text, const std::filesystem::path& base_dir,
                        TargetLoading target_loading = TargetLoading::Load);
// Reads at most kMaxScenarioBytes (read_file.hpp).
RunModel load_scenario_file(const std::filesystem::path& path);

}  // namespace flocktrack::io
