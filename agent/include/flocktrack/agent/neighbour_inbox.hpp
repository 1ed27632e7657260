// The neighbour states an agent holds for the lock-step barrier: those of the
// step it is computing (k) and of the next one (k + 1, from neighbours that
// already have their next body). Pure: no transport, no clock.
//
// Why exactly two steps: a neighbour can be one step ahead (it got body k + 1
// while we wait for ours) but never more (step k + 1 needs our control for
// step k), and a sample of step k − 1 is a repeat the repair path sends
// while a step is open. Anything else cannot come from an honest agent of
// this run: it is rejected and counted, so it can never displace a state we
// still need.
#pragma once

#include <cstdint>
#include <map>

#include "flocktrack/transport/messages.hpp"

namespace flocktrack::agent {

enum class Offer {
  Kept,         // a new state of step k or k + 1, stored
  Duplicate,    // the same state again (a repeat while its step is open), ignored
  Repeat,       // an older step: a late repeat of a finished step, ignored
  Implausible,  // NaN, inf, absurd values or a bad id: rejected
  OutOfStep,    // any other step: rejected
  Conflicting,  // same sender and step as a kept state, other values: rejected
};

class NeighbourInbox {
 public:
  // Ids run 0..flock_size - 1: a sender with any other id is invented, and
  // keeping it would grow the inbox and fill Single-CoM's barrier early.
  NeighbourInbox(std::int32_t self_id, std::int32_t flock_size) : self_(self_id), flock_size_(flock_size) {}

  // The step the agent is working on. Moving forward drops what is older than
  // the new step and keeps what was already received for it.
  void set_step(std::uint32_t k);
  std::uint32_t step() const { return step_; }

  Offer offer(const transport::NeighbourState& s);

  // Step-k states by ascending sender id.
  const std::map<std::int32_t, transport::NeighbourState>& current() const { return current_; }

 private:
  std::int32_t self_;
  std::int32_t flock_size_;
  std::uint32_t step_ = 0;
  std::map<std::int32_t, transport::NeighbourState> current_, next_;
};

// Anything a sane flock cannot produce: far beyond any scenario's extent or speed.
bool plausible(const transport::Vec3& v);

}  // namespace flocktrack::agent
