#include "flocktrack/common/flock_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace flocktrack {
namespace {

int find_root(std::vector<int>& parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

// Signed area test: do segments p1p2 and p3p4 properly intersect (2-D)?
double cross2(const Vec& o, const Vec& a, const Vec& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}
bool segments_intersect(const Vec& p1, const Vec& p2, const Vec& p3, const Vec& p4) {
  const double d1 = cross2(p3, p4, p1), d2 = cross2(p3, p4, p2);
  const double d3 = cross2(p1, p2, p3), d4 = cross2(p1, p2, p4);
  return ((d1 > 0) != (d2 > 0)) && d1 != 0 && ((d3 > 0) != (d4 > 0)) && d3 != 0 && d4 != 0;
}

}  // namespace

FlockMetrics measure_flock(std::span<const AgentState> agents, const NeighbourLists& neighbours,
                           std::span<const Obstacle> obstacles, const Vec& target_q) {
  FlockMetrics m;
  const int n = static_cast<int>(agents.size());
  if (n == 0) return m;

  m.com = flock_centre_of_mass(agents).q;
  m.err = (m.com - target_q).norm();

  // Pairs closer than r are all in the neighbour lists; only when there is
  // none must every pair be looked at.
  double min_sq = std::numeric_limits<double>::infinity();
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  for (int i = 0; i < n; ++i)
    for (int j : neighbours.of(i)) {
      if (j <= i) continue;
      min_sq = std::min(min_sq, (agents[j].q - agents[i].q).squaredNorm());
      const int ri = find_root(parent, i), rj = find_root(parent, j);
      if (ri != rj) parent[std::max(ri, rj)] = std::min(ri, rj);
    }
  if (!std::isfinite(min_sq))
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) min_sq = std::min(min_sq, (agents[j].q - agents[i].q).squaredNorm());
  m.min_pair_dist = std::sqrt(min_sq);

  std::vector<int> size(n, 0);
  for (int i = 0; i < n; ++i) ++size[find_root(parent, i)];
  for (int i = 0; i < n; ++i)
    if (size[i] > 0) {
      ++m.components;
      m.largest_component = std::max(m.largest_component, size[i]);
    }

  m.min_obstacle_clearance = obstacles.empty() ? std::numeric_limits<double>::quiet_NaN()
                                               : std::numeric_limits<double>::infinity();
  // min over agents of ‖q − y‖ − R is sqrt(min ‖q − y‖²) − R: sqrt and − R
  // are monotone in floating point too, so one sqrt per obstacle, same bits.
  for (const Obstacle& o : obstacles) {
    double nearest_sq = std::numeric_limits<double>::infinity();
    for (const AgentState& a : agents) nearest_sq = std::min(nearest_sq, (a.q - o.centre).squaredNorm());
    m.min_obstacle_clearance = std::min(m.min_obstacle_clearance, std::sqrt(nearest_sq) - o.radius);
  }
  return m;
}

GapCounter::GapCounter(std::span<const Obstacle> obstacles, int dimensions, std::optional<double> gap_time,
                       int agents) {
  if (dimensions != 2 || obstacles.size() != 2 || !gap_time) return;
  const Obstacle& o1 = obstacles[0];
  const Obstacle& o2 = obstacles[1];
  const Vec dir = (o2.centre - o1.centre).normalized();
  a_ = o1.centre + o1.radius * dir;
  b_ = o2.centre - o2.radius * dir;
  gap_time_ = *gap_time;
  crossed_.assign(agents, 0);
  enabled_ = true;
}

void GapCounter::observe(std::span<const AgentState> before, std::span<const AgentState> after, double t) {
  if (!enabled_ || t > gap_time_) return;
  const std::size_t n = std::min({before.size(), after.size(), crossed_.size()});
  for (std::size_t i = 0; i < n; ++i)
    if (!crossed_[i] && segments_intersect(before[i].q, after[i].q, a_, b_)) crossed_[i] = 1;
}

std::optional<int> GapCounter::count() const {
  if (!enabled_) return std::nullopt;
  return static_cast<int>(std::count(crossed_.begin(), crossed_.end(), 1));
}

}  // namespace flocktrack
