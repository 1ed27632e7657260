// Motion models of the moving target (the paper's γ-agent). Each gives the
// target position at time t; its velocity is the one-step backward
// difference, as the paper and the reference scenarios define it.
#pragma once

#include <memory>
#include <vector>

#include "flocktrack/common/control_law.hpp"
#include "flocktrack/common/vec.hpp"

namespace flocktrack::target {

class Motion {
 public:
  virtual ~Motion() = default;
  virtual Vec position(double t) const = 0;
};

// q(t) = origin + velocity·t + amplitude·sin(ω t + phase)
// The paper's sine: origin (50, 295), velocity (35, 0), amplitude (0, −35), ω = 1.
class Sine final : public Motion {
 public:
  Sine(Vec origin, Vec velocity, Vec amplitude, double omega, double phase);
  Vec position(double t) const override;

 private:
  Vec origin_, velocity_, amplitude_;
  double omega_, phase_;
};

// q(t) = centre + radius·(−cos(ω t + phase), sin(ω t + phase), 0)
// The paper's circle: centre (310, 255), radius 160, ω = 1, phase 0.
class Circle final : public Motion {
 public:
  Circle(Vec centre, double radius, double omega, double phase);
  Vec position(double t) const override;

 private:
  Vec centre_;
  double radius_, omega_, phase_;
};

// q(t) = start + velocity·t
class Line final : public Motion {
 public:
  Line(Vec start, Vec velocity);
  Vec position(double t) const override;

 private:
  Vec start_, velocity_;
};

struct Waypoint {
  double t = 0.0;
  Vec q = Vec::Zero();
};

// Piecewise-linear through waypoints with strictly increasing t; before the
// first and after the last the target rests there. Used for CSV replay too.
class Waypoints final : public Motion {
 public:
  // Throws std::invalid_argument if empty or t not strictly increasing.
  explicit Waypoints(std::vector<Waypoint> points);
  Vec position(double t) const override;

 private:
  std::vector<Waypoint> points_;
};

// (q(t), (q(t) − q(t − dt)) / dt)
TargetState state_at(const Motion& motion, double t, double dt);

}  // namespace flocktrack::target
