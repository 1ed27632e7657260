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

// Throws ScenarioError. Relative replay paths resolve against base_dir.
Scenario parse_scenario(const std::string& text, const std::filesystem::path& base_dir,
                        TargetLoading target_loading = TargetLoading::Load);
Scenario load_scenario_file(const std::filesystem::path& path);

}  // namespace flocktrack::io
