// The reproducible initial state of a scenario: any implementation given
// the seed draws the same positions (the algorithm below is the contract).
#pragma once

#include <cstdint>
#include <vector>

#include "flocktrack/common/control_law.hpp"

namespace flocktrack {

// std::mt19937_64 rng(seed); for i in 0..n−1, for d in 0..m−1:
//   u = (rng() >> 11) * 2^-53;  q_i[d] = box_lo + (box_hi − box_lo) * u
// velocities 0, ids 0..n−1.
std::vector<AgentState> random_initial_state(int agents, int dimensions, std::uint64_t seed, double box_lo,
                                             double box_hi);

}  // namespace flocktrack
