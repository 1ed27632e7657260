// The neighbour states a real-time agent holds: the newest state of each
// sender, whatever its step (there is no barrier: neighbours run on their
// own clocks). Pure: no transport, no clock.
#pragma once

#include <cstdint>
#include <map>

#include "flocktrack/transport/messages.hpp"

namespace flocktrack::agent {

enum class Fresh {
  Newer,        // newer than what we held from that sender (or the first): kept
  Stale,        // not newer than what we hold (a late or repeated sample): ignored
  Implausible,  // NaN, inf, absurd values or a bad id: rejected
};

class FreshStates {
 public:
  explicit FreshStates(std::int32_t self_id) : self_(self_id) {}

  Fresh offer(const transport::NeighbourState& s);
  // Forgets states of steps before `oldest_step` (too old to use).
  void forget_before(std::uint32_t oldest_step);
  // Newest state of every sender, by ascending id.
  const std::map<std::int32_t, transport::NeighbourState>& newest() const { return newest_; }

 private:
  std::int32_t self_;
  std::map<std::int32_t, transport::NeighbourState> newest_;
};

}  // namespace flocktrack::agent
