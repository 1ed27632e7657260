#include "flocktrack/target/motion.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace flocktrack::target {

Sine::Sine(Vec origin, Vec velocity, Vec amplitude, double omega, double phase)
    : origin_(origin), velocity_(velocity), amplitude_(amplitude), omega_(omega), phase_(phase) {}

Vec Sine::position(double t) const { return origin_ + velocity_ * t + amplitude_ * std::sin(omega_ * t + phase_); }

Circle::Circle(Vec centre, double radius, double omega, double phase)
    : centre_(centre), radius_(radius), omega_(omega), phase_(phase) {}

Vec Circle::position(double t) const {
  const double angle = omega_ * t + phase_;
  return centre_ + Vec(-radius_ * std::cos(angle), radius_ * std::sin(angle), 0.0);
}

Line::Line(Vec start, Vec velocity) : start_(start), velocity_(velocity) {}

Vec Line::position(double t) const { return start_ + velocity_ * t; }

Waypoints::Waypoints(std::vector<Waypoint> points) : points_(std::move(points)) {
  if (points_.empty()) throw std::invalid_argument("waypoints: need at least one waypoint");
  for (std::size_t i = 1; i < points_.size(); ++i)
    if (!(points_[i].t > points_[i - 1].t))
      throw std::invalid_argument("waypoints: t must increase strictly, got t=" + std::to_string(points_[i].t) +
                                  " after t=" + std::to_string(points_[i - 1].t) + " at waypoint " +
                                  std::to_string(i));
}

Vec Waypoints::position(double t) const {
  if (t <= points_.front().t) return points_.front().q;
  if (t >= points_.back().t) return points_.back().q;
  const auto next = std::upper_bound(points_.begin(), points_.end(), t,
                                     [](double value, const Waypoint& w) { return value < w.t; });
  const Waypoint& b = *next;
  const Waypoint& a = *(next - 1);
  const double s = (t - a.t) / (b.t - a.t);
  return a.q + s * (b.q - a.q);
}

TargetState state_at(const Motion& motion, double t, double dt) {
  const Vec q = motion.position(t);
  return {q, (q - motion.position(t - dt)) / dt};
}

}  // namespace flocktrack::target
