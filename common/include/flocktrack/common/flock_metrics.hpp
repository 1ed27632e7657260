// Ground-truth measures of a flock at one instant, and the gap-crossing
// count of the two-obstacle scenarios.
#pragma once

#include <optional>
#include <span>
#include <vector>

#include "flocktrack/common/control_law.hpp"
#include "flocktrack/common/neighbour_grid.hpp"

namespace flocktrack {

struct FlockMetrics {
  Vec com = Vec::Zero();
  double err = 0.0;              // ||q̄ − q_mt||
  double min_pair_dist = 0.0;    // over all pairs; +inf for one agent
  int components = 0;            // of the r-disc graph
  int largest_component = 0;
  double min_obstacle_clearance = 0.0;  // min ||q − y|| − R; NaN without obstacles
};

FlockMetrics measure_flock(std::span<const AgentState> agents, const NeighbourLists& neighbours,
                           std::span<const Obstacle> obstacles, const Vec& target_q);

// Counts agents that crossed the segment joining the two obstacles' facing
// surfaces, up to `gap_time`. Defined for 2-D runs with exactly two obstacles.
class GapCounter {
 public:
  GapCounter(std::span<const Obstacle> obstacles, int dimensions, std::optional<double> gap_time, int agents);
  bool enabled() const { return enabled_; }
  // Call once per step with the positions before and after it (same order),
  // and the time at the end of the step.
  void observe(std::span<const AgentState> before, std::span<const AgentState> after, double t);
  std::optional<int> count() const;

 private:
  bool enabled_ = false;
  double gap_time_ = 0.0;
  Vec a_ = Vec::Zero(), b_ = Vec::Zero();  // gap segment end points
  std::vector<char> crossed_;
};

}  // namespace flocktrack
