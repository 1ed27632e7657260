#include "flocktrack/common/beta_agent.hpp"

namespace flocktrack {

BetaAgent project_onto_obstacle(const Vec& q, const Vec& p, const Obstacle& obstacle) {
  const Vec offset = q - obstacle.centre;
  const double distance = offset.norm();
  const double mu = obstacle.radius / distance;
  const Vec a = offset / distance;
  const Mat P = Mat::Identity() - a * a.transpose();
  return {mu * q + (1.0 - mu) * obstacle.centre, mu * (P * p)};
}

}  // namespace flocktrack
