// α-neighbour search with a uniform grid of cells of side >= r, so each
// agent looks only at the 3^m cells around its own. O(n·k) per step.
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
  std::vector<std::array<int, 3>> cell_xyz_;  // each agent's cell coordinates
  std::vector<int> cell_start_;               // agents of cell c: sorted_[cell_start_[c] .. cell_start_[c + 1])
  std::vector<int> sorted_;                   // agent indices by cell
  std::vector<Vec> sorted_q_;                 // their positions, in the same order
};

// The same sets by brute force, O(n²): the test oracle.
NeighbourLists brute_force_neighbours(std::span<const AgentState> agents, double r);

}  // namespace flocktrack
