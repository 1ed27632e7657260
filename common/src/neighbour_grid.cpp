#include "flocktrack/common/neighbour_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "flocktrack/common/flocking.hpp"

namespace flocktrack {

void NeighbourGrid::find(std::span<const AgentState> agents, double r, int dimensions, NeighbourLists& out) {
  if (!candidates_still_valid(agents, r, dimensions)) {
    search(agents, r * (1.0 + kSkin), dimensions, candidates_);
    built_q_.resize(agents.size());
    for (std::size_t i = 0; i < agents.size(); ++i) built_q_[i] = agents[i].q;
    built_r_ = r;
    built_dimensions_ = dimensions;
  }
  // The exact test on the candidates; they are ascending, so the lists are too.
  const int n = static_cast<int>(agents.size());
  out.offsets.resize(n + 1);
  out.indices.resize(candidates_.indices.size());  // an upper bound, trimmed below
  int kept = 0;
  out.offsets[0] = 0;
  for (int i = 0; i < n; ++i) {
    const Vec& qi = agents[i].q;
    for (int j : candidates_.of(i))
      if (within_range(qi, agents[j].q, r)) out.indices[kept++] = j;
    out.offsets[i + 1] = kept;
  }
  out.indices.resize(kept);
}

bool NeighbourGrid::candidates_still_valid(std::span<const AgentState> agents, double r, int dimensions) const {
  if (r != built_r_ || dimensions != built_dimensions_ || agents.size() != built_q_.size()) return false;
  // A pair now within r was within r + 2·0.45·skin at the rebuild, inside the
  // list's r + skin with a margin far beyond any rounding.
  const double max_move = 0.45 * kSkin * r;
  for (std::size_t i = 0; i < agents.size(); ++i)
    if (!((agents[i].q - built_q_[i]).squaredNorm() <= max_move * max_move)) return false;  // NaN: rebuild too
  return true;
}

void NeighbourGrid::search(std::span<const AgentState> agents, double reach, int dimensions, NeighbourLists& out) {
  const int n = static_cast<int>(agents.size());
  out.offsets.assign(n + 1, 0);
  out.indices.clear();
  if (n == 0) return;

  if (!(reach > 0.0 && std::isfinite(reach)))  // 0 or NaN would make every cell count NaN below
    throw std::invalid_argument("neighbour search: the range must be finite and > 0, got " + std::to_string(reach));
  const int m = dimensions == 3 ? 3 : 2;
  Vec lo = agents[0].q, hi = agents[0].q;
  for (const AgentState& a : agents) {
    if (!a.q.allFinite())
      throw std::invalid_argument("neighbour search: agent " + std::to_string(a.id) + " has a non-finite position");
    lo = lo.cwiseMin(a.q);
    hi = hi.cwiseMax(a.q);
  }
  // Offsets from lo are taken halved: hi − lo overflows to +inf for finite
  // positions near ±1e308, hi/2 − lo/2 cannot. Halving is exact, so for any
  // ordinary flock the cells are the same as with (q − lo) / side.
  auto half_offset = [&](const Vec& q, int d) { return q[d] * 0.5 - lo[d] * 0.5; };
  // Cells of side >= reach. A spread-out flock would need a huge dense grid, so
  // cap the cell count near 4n by growing the side (more candidates, same result).
  // This ends: the counts are finite, and a side past the spread gives one cell.
  double side = reach;
  const double max_cells = 4.0 * n + 64.0;
  for (;;) {
    double cells = 1.0;
    for (int d = 0; d < m; ++d) cells *= std::floor(half_offset(hi, d) / (0.5 * side)) + 1.0;
    if (cells <= max_cells) break;
    side *= 2.0;
  }
  int dims[3] = {1, 1, 1};
  for (int d = 0; d < m; ++d) dims[d] = static_cast<int>(std::floor(half_offset(hi, d) / (0.5 * side))) + 1;
  const int cell_count = dims[0] * dims[1] * dims[2];

  auto coord = [&](const Vec& q, int d) {
    const double c = std::floor(half_offset(q, d) / (0.5 * side));
    return static_cast<int>(std::min(static_cast<double>(dims[d] - 1), c));
  };

  // Each agent's cell, computed once.
  cell_xyz_.resize(n);
  for (int i = 0; i < n; ++i) {
    const Vec& q = agents[i].q;
    cell_xyz_[i] = {coord(q, 0), coord(q, 1), coord(q, 2)};
  }

  // Counting sort of agents by cell; stable, so each cell lists ascending
  // indices. The positions are copied in that order, so a scan of
  // neighbouring cells reads contiguous memory.
  cell_start_.assign(cell_count + 1, 0);
  for (int i = 0; i < n; ++i) {
    const auto& [x, y, z] = cell_xyz_[i];
    ++cell_start_[(z * dims[1] + y) * dims[0] + x + 1];
  }
  for (int c = 0; c < cell_count; ++c) cell_start_[c + 1] += cell_start_[c];
  sorted_.resize(n);
  sorted_q_.resize(n);
  {
    std::vector<int>& fill = out.offsets;  // borrow as a cursor, reset below
    fill.assign(cell_start_.begin(), cell_start_.end() - 1);
    for (int i = 0; i < n; ++i) {
      const auto& [x, y, z] = cell_xyz_[i];
      const int slot = fill[(z * dims[1] + y) * dims[0] + x]++;
      sorted_[slot] = i;
      sorted_q_[slot] = agents[i].q;
    }
  }

  out.offsets.assign(n + 1, 0);
  for (int i = 0; i < n; ++i) {
    const Vec& qi = agents[i].q;
    const auto& [cx, cy, cz] = cell_xyz_[i];
    const int x_lo = std::max(0, cx - 1), x_hi = std::min(dims[0] - 1, cx + 1);
    const std::size_t first = out.indices.size();
    for (int z = std::max(0, cz - 1); z <= std::min(dims[2] - 1, cz + 1); ++z)
      for (int y = std::max(0, cy - 1); y <= std::min(dims[1] - 1, cy + 1); ++y) {
        // cells x_lo..x_hi of this row are consecutive: one run of candidates
        const int row = (z * dims[1] + y) * dims[0];
        const int end = cell_start_[row + x_hi + 1];
        for (int s = cell_start_[row + x_lo]; s < end; ++s)
          if (within_range(qi, sorted_q_[s], reach) && sorted_[s] != i) out.indices.push_back(sorted_[s]);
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
