// α-neighbour search with a uniform grid of cells of side >= r, so each
// agent looks only at the 3^m cells around its own. O(n·k) per step.
//
// Between calls the grid keeps a Verlet list: every pair within r + skin at
// its last rebuild. While no agent has moved more than 0.45·skin since, every
// pair now within r is in it, so a call only filters it by the exact test
// (the result is the same sets as a fresh search). Agents move ~0.1 m a step
// in the reference scenarios, so the grid is rebuilt only every ~10 steps.
#pragma once

#include <array>
#include <span>
#include <vector>

#include "flocktrack/common/control_law.hpp"

namespace flocktrack {

// For every agent (by index into the agents array), the indices of all
// agents within r, ascending. When agents are stored by ascending id, index
// order is id order, which the laws require.
struct NeighbourLists {
  std::vector<int> offsets;  // size n + 1
  std::vector<int> indices;

  std::span<const int> of(int i) const {
    return {indices.data() + offsets[i], static_cast<std::size_t>(offsets[i + 1] - offsets[i])};
  }
  int count(int i) const { return offsets[i + 1] - offsets[i]; }
  std::size_t agents() const { return offsets.empty() ? 0 : offsets.size() - 1; }
};

class NeighbourGrid {
 public:
  // Fills `out` with the α-neighbours (within_range) of every agent.
  // dimensions: 2 or 3 (2 ignores z). Reuses its buffers between calls.
  void find(std::span<const AgentState> agents, double r, int dimensions, NeighbourLists& out);

 private:
  // Verlet skin as a fraction of r.
  static constexpr double kSkin = 0.25;

  bool candidates_still_valid(std::span<const AgentState> agents, double r, int dimensions) const;
  // The grid search proper: every pair within `reach`, into `out`.
  void search(std::span<const AgentState> agents, double reach, int dimensions, NeighbourLists& out);

  // Verlet list: pairs within r·(1 + kSkin) of the positions at the last rebuild.
  NeighbourLists candidates_;
  std::vector<Vec> built_q_;
  double built_r_ = -1.0;
  int built_dimensions_ = 0;

  // grid search buffers
  std::vector<std::array<int, 3>> cell_xyz_;  // each agent's cell coordinates
  std::vector<int> cell_start_;               // agents of cell c: sorted_[cell_start_[c] .. cell_start_[c + 1])
  std::vector<int> sorted_;                   // agent indices by cell
  std::vector<Vec> sorted_q_;                 // their positions, in the same order
};

// The same sets by brute force, O(n²): the test oracle.
NeighbourLists brute_force_neighbours(std::span<const AgentState> agents, double r);

}  // namespace flocktrack
