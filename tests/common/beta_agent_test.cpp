// β-agents (Olfati-Saber 2006, used in the paper's eq. 5): the projection of
// an α-agent onto a circular / spherical obstacle of centre y, radius R:
//   μ = R / ||q − y||, a = (q − y)/||q − y||,
//   q̂ = μ q + (1 − μ) y   (on the surface),  p̂ = μ (I − a aᵀ) p
// i.e. p̂ is p minus its radial component, scaled by μ.
#include "flocktrack/common/beta_agent.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace flocktrack {
namespace {

constexpr double kTol = 1e-12;

TEST(BetaAgent, CircleIn2D) {
  // y = (0,0), R = 2, q = (3,4): ||q − y|| = 5, μ = 0.4, a = (0.6, 0.8)
  // q̂ = 0.4·(3,4) + 0.6·(0,0) = (1.2, 1.6)          (||q̂|| = 2: on the circle)
  // p = (1,2): a·p = 0.6 + 1.6 = 2.2; p − 2.2a = (1 − 1.32, 2 − 1.76) = (−0.32, 0.24)
  // p̂ = 0.4·(−0.32, 0.24) = (−0.128, 0.096)
  const Obstacle o{Vec(0, 0, 0), 2.0};
  const BetaAgent b = project_onto_obstacle(Vec(3, 4, 0), Vec(1, 2, 0), o);
  EXPECT_NEAR(b.q.x(), 1.2, kTol);
  EXPECT_NEAR(b.q.y(), 1.6, kTol);
  EXPECT_EQ(b.q.z(), 0.0);
  EXPECT_NEAR((b.q - o.centre).norm(), o.radius, kTol);
  EXPECT_NEAR(b.p.x(), -0.128, kTol);
  EXPECT_NEAR(b.p.y(), 0.096, kTol);
  EXPECT_EQ(b.p.z(), 0.0);
  // tangent to the circle: a·p̂ = 0.6·(−0.128) + 0.8·0.096 = 0
  EXPECT_NEAR(b.p.dot(Vec(0.6, 0.8, 0)), 0.0, kTol);
}

TEST(BetaAgent, CircleOffOrigin) {
  // y = (10, −5), R = 3, q = y + (0, 7): μ = 3/7, a = (0,1);
  // q̂ = y + R a = (10, −2); p = (2, 5): radial part 5·(0,1) removed → (2, 0), times 3/7
  const Obstacle o{Vec(10, -5, 0), 3.0};
  const BetaAgent b = project_onto_obstacle(Vec(10, 2, 0), Vec(2, 5, 0), o);
  EXPECT_NEAR(b.q.x(), 10.0, kTol);
  EXPECT_NEAR(b.q.y(), -2.0, kTol);
  EXPECT_NEAR(b.p.x(), 2.0 * 3.0 / 7.0, kTol);
  EXPECT_NEAR(b.p.y(), 0.0, kTol);
}

TEST(BetaAgent, SphereIn3D) {
  // y = (1,1,1), R = 3, q = y + (2,3,6): ||q − y|| = 7, μ = 3/7, a = (2,3,6)/7
  // q̂ = y + R a = (1 + 6/7, 1 + 9/7, 1 + 18/7)
  // p = (1,0,0): a·p = 2/7; p − (2/7)a = (1 − 4/49, −6/49, −12/49) = (45, −6, −12)/49
  // p̂ = (3/7)·(45, −6, −12)/49 = (135, −18, −36)/343
  const Obstacle o{Vec(1, 1, 1), 3.0};
  const BetaAgent b = project_onto_obstacle(Vec(3, 4, 7), Vec(1, 0, 0), o);
  EXPECT_NEAR(b.q.x(), 1.0 + 6.0 / 7.0, kTol);
  EXPECT_NEAR(b.q.y(), 1.0 + 9.0 / 7.0, kTol);
  EXPECT_NEAR(b.q.z(), 1.0 + 18.0 / 7.0, kTol);
  EXPECT_NEAR((b.q - o.centre).norm(), 3.0, kTol);
  EXPECT_NEAR(b.p.x(), 135.0 / 343.0, kTol);
  EXPECT_NEAR(b.p.y(), -18.0 / 343.0, kTol);
  EXPECT_NEAR(b.p.z(), -36.0 / 343.0, kTol);
  EXPECT_NEAR(b.p.dot(Vec(2, 3, 6)), 0.0, kTol);
}

TEST(BetaAgent, PurelyRadialVelocityProjectsToZero) {
  const Obstacle o{Vec(0, 0, 0), 1.0};
  const BetaAgent b = project_onto_obstacle(Vec(0, 5, 0), Vec(0, -3, 0), o);
  EXPECT_NEAR(b.p.norm(), 0.0, kTol);
  EXPECT_NEAR(b.q.y(), 1.0, kTol);
}

}  // namespace
}  // namespace flocktrack
