#include "flocktrack/world/target_feed.hpp"

#include <cmath>
#include <cstdio>

#include "flocktrack/world/simulation.hpp"

namespace flocktrack::world {

std::string target_sample_problem(const transport::TargetSample& s, int dimensions, double dt) {
  char text[256];
  for (int d = 0; d < 3; ++d) {
    const double values[2] = {s.q[d], s.p[d]};
    const double bounds[2] = {StateDiverged::kMaxPosition, StateDiverged::kMaxVelocity};
    for (int k = 0; k < 2; ++k) {
      const double v = values[k];
      const char* what = std::isfinite(v) && std::abs(v) > bounds[k] ? "beyond its bound"
                         : !std::isfinite(v)                         ? "not finite"
                         : d == 2 && dimensions == 2 && v != 0.0     ? "not 0 in a 2-D run"
                                                                     : nullptr;
      if (what == nullptr) continue;
      std::snprintf(text, sizeof text, "target sample of step %u: %c%c = %.17g is %s (bound: |%c| <= %g)", s.step,
                    "qp"[k], "xyz"[d], v, what, "qp"[k], bounds[k]);
      return text;
    }
  }
  const double expected_t = static_cast<double>(s.step) * dt;
  if (!std::isfinite(s.t) || std::abs(s.t - expected_t) > dt / 2) {
    std::snprintf(text, sizeof text, "target sample of step %u: t = %.17g is not step * dt = %.17g (within dt/2)",
                  s.step, s.t, expected_t);
    return text;
  }
  return "";
}

TargetFeed::TargetFeed(transport::Participant& participant, std::uint64_t run_id, int dimensions, double dt)
    : reader_(participant.create_reader<transport::TargetSample>()), run_id_(run_id), dimensions_(dimensions),
      dt_(dt) {}

void TargetFeed::poll() {
  incoming_.clear();
  reader_->take(incoming_);
  for (const transport::TargetSample& s : incoming_) {
    if (s.run_id != run_id_) {
      ++foreign_;
      continue;
    }
    if (const std::string problem = target_sample_problem(s, dimensions_, dt_); !problem.empty())
      throw BadTargetSample(problem);
    if (s.step > 0x7fffffffu) throw BadTargetSample("target sample of step " + std::to_string(s.step) + ": no such step");
    TargetState state;
    for (int d = 0; d < 3; ++d) {
      state.q[d] = s.q[d];
      state.p[d] = s.p[d];
    }
    samples_.emplace(static_cast<int>(s.step), state);  // a repeat of a step keeps the first
  }
}

std::optional<TargetState> TargetFeed::at(int step) const {
  const auto it = samples_.find(step);
  if (it == samples_.end()) return std::nullopt;
  return it->second;
}

void TargetFeed::forget_before(int step) { samples_.erase(samples_.begin(), samples_.lower_bound(step)); }

}  // namespace flocktrack::world
