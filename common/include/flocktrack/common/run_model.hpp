// The model of one run as a plain value: what io::parse_scenario produces
// and what the engine, the recorder and the nodes hold by value. No I/O
// here; parsing and its bounds stay in flocktrack::io (scenario.hpp).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "flocktrack/common/flock.hpp"

namespace flocktrack {

// Declared only: common does not depend on flocktrack::target. A shared_ptr
// to an incomplete type can be default-constructed, copied and destroyed
// (its deleter was captured where the Motion was made); callers that call
// the Motion include flocktrack/target/motion.hpp.
namespace target {
class Motion;
}

// Where agents that join a running flock start (`--join`): d behind the
// rearmost agent along the flock's heading, or d ahead of the foremost.
enum class JoinPlacement { Rear, Front };

struct RunModel {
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
  JoinPlacement join_placement = JoinPlacement::Rear;
  // Null when loaded with io::TargetLoading::Skip (agents get the target from
  // the world). Shared, not copied: a Motion is immutable.
  std::shared_ptr<const target::Motion> target;
  std::string text;  // the protobuf text it was parsed from

  FlockModel model(Law law) const { return {law, params, gains, obstacles, dimensions}; }
};

}  // namespace flocktrack
