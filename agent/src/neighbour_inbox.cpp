#include "flocktrack/agent/neighbour_inbox.hpp"

#include <algorithm>
#include <cmath>

namespace flocktrack::agent {
namespace {

constexpr double kAbsurd = 1e9;  // metres or m/s: no scenario comes near it

bool same_values(const transport::NeighbourState& a, const transport::NeighbourState& b) {
  return a.q == b.q && a.p == b.p;
}

}  // namespace

bool plausible(const transport::Vec3& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x) && std::abs(x) < kAbsurd; });
}

void NeighbourInbox::set_step(std::uint32_t k) {
  if (k == step_) return;
  if (k == step_ + 1) {
    current_ = std::move(next_);
  } else {
    current_.clear();
  }
  next_.clear();
  step_ = k;
}

Offer NeighbourInbox::offer(const transport::NeighbourState& s) {
  if (s.id < 0 || s.id >= flock_size_ || s.id == self_ || !plausible(s.q) || !plausible(s.p)) return Offer::Implausible;
  std::map<std::int32_t, transport::NeighbourState>* slot = nullptr;
  if (s.step == step_) slot = &current_;
  else if (s.step == step_ + 1) slot = &next_;
  else if (s.step < step_) return Offer::Repeat;
  else return Offer::OutOfStep;
  const auto [it, inserted] = slot->try_emplace(s.id, s);
  if (inserted) return Offer::Kept;
  return same_values(it->second, s) ? Offer::Duplicate : Offer::Conflicting;
}

}  // namespace flocktrack::agent
