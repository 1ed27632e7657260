// β-agents: an α-agent's projection onto a circular/spherical obstacle
// (Olfati-Saber 2006, used by the paper's eq. 5).
#pragma once

#include "flocktrack/common/params.hpp"
#include "flocktrack/common/vec.hpp"

namespace flocktrack {

struct BetaAgent {
  Vec q;  // q̂ = μ q + (1 − μ) y
  Vec p;  // p̂ = μ P p, P = I − a aᵀ
};

// μ = R / ||q − y||, a = (q − y) / ||q − y||. Requires q outside the
// obstacle's centre point (||q − y|| > 0).
BetaAgent project_onto_obstacle(const Vec& q, const Vec& p, const Obstacle& obstacle);

}  // namespace flocktrack
