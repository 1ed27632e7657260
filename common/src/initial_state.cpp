#include "flocktrack/common/initial_state.hpp"

#include <random>

namespace flocktrack {

std::vector<AgentState> random_initial_state(int agents, int dimensions, std::uint64_t seed, double box_lo,
                                             double box_hi) {
  std::mt19937_64 rng(seed);
  std::vector<AgentState> out(agents);
  for (int i = 0; i < agents; ++i) {
    out[i].id = i;
    for (int d = 0; d < dimensions; ++d) {
      const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
      out[i].q[d] = box_lo + (box_hi - box_lo) * u;
    }
  }
  return out;
}

}  // namespace flocktrack
