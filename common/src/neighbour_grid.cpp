#include "flocktrack/common/neighbour_grid.hpp"

#include <algorithm>
#include <cmath>

#include "flocktrack/common/flocking.hpp"

namespace flocktrack {

void NeighbourGrid::find(std::span<const AgentState> agents, double r, int dimensions, NeighbourLists& out) {
  const int n = static_cast<int>(agents.size());
  out.offsets.assign(n + 1, 0);
  out.indices.clear();
  if (n == 0) return;

  const int m = dimensions == 3 ? 3 : 2;
  Vec lo = agents[0].q, hi = agents[0].q;
  for (const AgentState& a : agents) {
    lo = lo.cwiseMin(a.q);
    hi = hi.cwiseMax(a.q);
  }
  // Cells of side >= r. A spread-out flock would need a huge dense grid, so
  // cap the cell count near 4n by growing the side (more candidates, same result).
  double side = r;
  const double max_cells = 4.0 * n + 64.0;
  for (;;) {
    double cells = 1.0;
    for (int d = 0; d < m; ++d) cells *= std::floor((hi[d] - lo[d]) / side) + 1.0;
    if (cells <= max_cells) break;
    side *= 2.0;
  }
  int dims[3] = {1, 1, 1};
  for (int d = 0; d < m; ++d) dims[d] = static_cast<int>(std::floor((hi[d] - lo[d]) / side)) + 1;
  const int cell_count = dims[0] * dims[1] * dims[2];

  auto coord = [&](const Vec& q, int d) {
    return std::min(dims[d] - 1, static_cast<int>(std::floor((q[d] - lo[d]) / side)));
  };

  // Counting sort of agents by cell; stable, so each cell lists ascending indices.
  cell_of_.resize(n);
  cell_start_.assign(cell_count + 1, 0);
  for (int i = 0; i < n; ++i) {
    const Vec& q = agents[i].q;
    const int c = (coord(q, 2) * dims[1] + coord(q, 1)) * dims[0] + coord(q, 0);
    cell_of_[i] = c;
    ++cell_start_[c + 1];
  }
  for (int c = 0; c < cell_count; ++c) cell_start_[c + 1] += cell_start_[c];
  sorted_.resize(n);
  {
    std::vector<int>& fill = out.offsets;  // borrow as a cursor, reset below
    fill.assign(cell_start_.begin(), cell_start_.end() - 1);
    for (int i = 0; i < n; ++i) sorted_[fill[cell_of_[i]]++] = i;
  }

  out.offsets.assign(n + 1, 0);
  for (int i = 0; i < n; ++i) {
    const Vec& qi = agents[i].q;
    const int cx = coord(qi, 0), cy = coord(qi, 1), cz = coord(qi, 2);
    const std::size_t first = out.indices.size();
    for (int z = std::max(0, cz - 1); z <= std::min(dims[2] - 1, cz + 1); ++z)
      for (int y = std::max(0, cy - 1); y <= std::min(dims[1] - 1, cy + 1); ++y)
        for (int x = std::max(0, cx - 1); x <= std::min(dims[0] - 1, cx + 1); ++x) {
          const int c = (z * dims[1] + y) * dims[0] + x;
          for (int s = cell_start_[c]; s < cell_start_[c + 1]; ++s) {
            const int j = sorted_[s];
            if (j != i && within_range(qi, agents[j].q, r)) out.indices.push_back(j);
          }
        }
    std::sort(out.indices.begin() + static_cast<std::ptrdiff_t>(first), out.indices.end());
    out.offsets[i + 1] = static_cast<int>(out.indices.size());
  }
}

NeighbourLists brute_force_neighbours(std::span<const AgentState> agents, double r) {
  NeighbourLists out;
  const int n = static_cast<int>(agents.size());
  out.offsets.assign(n + 1, 0);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j)
      if (j != i && within_range(agents[i].q, agents[j].q, r)) out.indices.push_back(j);
    out.offsets[i + 1] = static_cast<int>(out.indices.size());
  }
  return out;
}

}  // namespace flocktrack
