// A validated scenario: the model parameters, the target, the run length.
// Loaded from protobuf text; every rule broken is reported as a
// ScenarioError that names the field, the value and the rule.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "flocktrack/common/flock.hpp"
#include "flocktrack/target/motion.hpp"

namespace flocktrack::io {

class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Scenario {
  std::string name;
  int dimensions = 2;
  int agents = 0;
  std::uint64_t seed = 0;
  double box_lo = 0.0, box_hi = 0.0;
  double dt = 0.0;
  double duration = 0.0;
  int steps = 0;  // duration / dt
  FlockParams params;
  Gains gains;
  std::vector<Obstacle> obstacles;
  std::optional<double> gap_time;
  // Null when loaded with TargetLoading::Skip (agents get the target from the world).
  std::shared_ptr<const target::Motion> target;
  std::string text;  // the protobuf text it was parsed from

  FlockModel model(Law law) const { return {law, params, gains, obstacles, dimensions}; }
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
void check_initial_density(const Scenario& scenario);
double initial_neighbours_per_agent(const Scenario& scenario);

// Throws ScenarioError. A replay CSV must be a relative path inside base_dir
// (no '..', not absolute, not a symbolic link out of it).
Scenario parse_scenario(const std::string& text, const std::filesystem::path& base_dir,
                        TargetLoading target_loading = TargetLoading::Load);
// Reads at most kMaxScenarioBytes (read_file.hpp).
Scenario load_scenario_file(const std::filesystem::path& path);

}  // namespace flocktrack::io
