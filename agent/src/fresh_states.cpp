#include "flocktrack/agent/fresh_states.hpp"

#include "flocktrack/agent/neighbour_inbox.hpp"  // plausible()

namespace flocktrack::agent {

Fresh FreshStates::offer(const transport::NeighbourState& s) {
  if (s.id < 0 || s.id == self_ || !plausible(s.q) || !plausible(s.p)) return Fresh::Implausible;
  const auto it = newest_.find(s.id);
  if (it != newest_.end() && it->second.step >= s.step) return Fresh::Stale;
  newest_[s.id] = s;
  return Fresh::Newer;
}

void FreshStates::forget_before(std::uint32_t oldest_step) {
  for (auto it = newest_.begin(); it != newest_.end();)
    it = it->second.step < oldest_step ? newest_.erase(it) : std::next(it);
}

}  // namespace flocktrack::agent
