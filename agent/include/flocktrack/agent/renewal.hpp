// When an agent recreates readers that wait too long: a match that never
// completes (seen through Fast DDS's discovery server) is repaired only by
// fresh endpoints, which are announced afresh. Each renewal is discovery
// work too, so the schedule backs off.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdint>

namespace flocktrack::agent {

class Renewal {
 public:
  using Clock = std::chrono::steady_clock;

  // The state readers' schedule for a wait in step k that began at `start`.
  // Steps after 0: after 2 s, then doubling up to 32 s. Step 0 makes every
  // agent's first matches at once, and through Fast DDS's discovery server
  // they can take tens of seconds on 2 cores; renewals from 30 s on turned
  // such slow steps 0 into ones that never finished (113 agents renewing
  // every 32 s for 20 minutes, docs/lockstep-ladder.md rows 20 and 30), so
  // step 0 renews only every 5 minutes, for a match that truly never completes.
  static Renewal for_states(std::uint32_t k, Clock::time_point start) {
    using std::chrono::seconds;
    return k == 0 ? Renewal(start, seconds(300), seconds(300)) : Renewal(start);
  }

  explicit Renewal(Clock::time_point start, std::chrono::seconds first = std::chrono::seconds(2),
                   std::chrono::seconds cap = std::chrono::seconds(32))
      : interval_(first), cap_(std::max(cap, first)), at_(start + first) {}

  // True once per due time; the next is one interval later, the interval doubling up to the cap.
  bool due(Clock::time_point now) {
    if (now < at_) return false;
    at_ = now + interval_;
    interval_ = std::min(interval_ * 2, cap_);
    return true;
  }

 private:
  std::chrono::seconds interval_;
  std::chrono::seconds cap_;
  Clock::time_point at_;
};

}  // namespace flocktrack::agent
