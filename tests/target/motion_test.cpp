// Target motion models against the paper's Sec. IV formulas:
//   sine:   q_mt(t) = [50 + 35t, 295 − 35 sin t]
//   circle: q_mt(t) = [310 − 160 cos t, 255 + 160 sin t]
//   p_mt(t) = (q_mt(t) − q_mt(t − Δt)) / Δt   (one-step backward difference)
#include "flocktrack/target/motion.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace flocktrack::target {
namespace {

constexpr double kTol = 1e-12;

Sine paper_sine() { return Sine(Vec(50, 295, 0), Vec(35, 0, 0), Vec(0, -35, 0), 1.0, 0.0); }
Circle paper_circle() { return Circle(Vec(310, 255, 0), 160.0, 1.0, 0.0); }

TEST(Sine, PaperFormula) {
  const Sine s = paper_sine();
  // t = 0: [50, 295]
  EXPECT_NEAR(s.position(0).x(), 50.0, kTol);
  EXPECT_NEAR(s.position(0).y(), 295.0, kTol);
  // t = 1: [50 + 35, 295 − 35·sin 1] = [85, 295 − 35·0.8414709848078965] = [85, 265.54851553172364]
  EXPECT_NEAR(s.position(1).x(), 85.0, kTol);
  EXPECT_NEAR(s.position(1).y(), 265.54851553172364, 1e-10);
  EXPECT_NEAR(s.position(1).y(), 295.0 - 35.0 * std::sin(1.0), kTol);
  EXPECT_EQ(s.position(1).z(), 0.0);
  // t = 8.5 (end of the run): [347.5, 295 − 35 sin 8.5]
  EXPECT_NEAR(s.position(8.5).x(), 347.5, 1e-10);
  EXPECT_NEAR(s.position(8.5).y(), 295.0 - 35.0 * std::sin(8.5), 1e-10);
}

TEST(Sine, PhaseAndOmega) {
  // origin + velocity·t + amplitude·sin(ωt + φ): ω = 2, φ = π/2 at t = 0 → sin(π/2) = 1
  const Sine s(Vec(1, 2, 3), Vec(0, 0, 1), Vec(4, 0, 0), 2.0, M_PI / 2);
  EXPECT_NEAR(s.position(0).x(), 5.0, kTol);
  EXPECT_NEAR(s.position(0).z(), 3.0, kTol);
  // t = π/4: sin(π/2 + π/2) = 0 → x = 1, z = 3 + π/4
  EXPECT_NEAR(s.position(M_PI / 4).x(), 1.0, kTol);
  EXPECT_NEAR(s.position(M_PI / 4).z(), 3.0 + M_PI / 4, kTol);
}

TEST(Circle, PaperFormula) {
  const Circle c = paper_circle();
  // t = 0: [310 − 160, 255 + 0] = [150, 255]
  EXPECT_NEAR(c.position(0).x(), 150.0, kTol);
  EXPECT_NEAR(c.position(0).y(), 255.0, kTol);
  // t = 1: [310 − 160·0.5403023058681398, 255 + 160·0.8414709848078965]
  //      = [223.55163106109762, 389.6353575692634]
  EXPECT_NEAR(c.position(1).x(), 223.55163106109762, 1e-10);
  EXPECT_NEAR(c.position(1).y(), 389.6353575692634, 1e-10);
  EXPECT_NEAR(c.position(1).x(), 310.0 - 160.0 * std::cos(1.0), kTol);
  EXPECT_NEAR(c.position(1).y(), 255.0 + 160.0 * std::sin(1.0), kTol);
  // radius 160 at every t
  for (double t = 0; t < 5; t += 0.37) EXPECT_NEAR((c.position(t) - Vec(310, 255, 0)).norm(), 160.0, 1e-10);
}

TEST(Line, Formula) {
  const Line l(Vec(1, 2, 0), Vec(3, -1, 0));
  EXPECT_EQ(l.position(0), Vec(1, 2, 0));
  EXPECT_EQ(l.position(2), Vec(7, 0, 0));
}

TEST(StateAt, BackwardDifference) {
  const double dt = 0.002;
  const Sine s = paper_sine();
  // p_mt(1) = (q(1) − q(0.998)) / 0.002; x: 35 exactly up to rounding,
  // y: −35(sin 1 − sin 0.998)/0.002 ≈ −35 cos(0.999) = −18.9405...
  const TargetState st = state_at(s, 1.0, dt);
  EXPECT_EQ(st.q, s.position(1.0));
  EXPECT_EQ(st.p, ((s.position(1.0) - s.position(1.0 - dt)) / dt).eval());
  EXPECT_NEAR(st.p.x(), 35.0, 1e-9);
  EXPECT_NEAR(st.p.y(), -35.0 * (std::sin(1.0) - std::sin(0.998)) / 0.002, 1e-9);
  EXPECT_NEAR(st.p.y(), -35.0 * std::cos(0.999), 1e-5);
  // at t = 0 it looks back to t = −dt (the formula, extended)
  const TargetState s0 = state_at(s, 0.0, dt);
  EXPECT_EQ(s0.p, ((s.position(0.0) - s.position(-dt)) / dt).eval());
  // circle: p(0) = (q(0) − q(−dt))/dt ≈ (160 sin(dt)·… ) ≈ (−160·sin(−dt)/dt·0, 160) → (≈0, ≈160)
  const TargetState c0 = state_at(paper_circle(), 0.0, dt);
  EXPECT_NEAR(c0.p.x(), -160.0 * (std::cos(0.0) - std::cos(-dt)) / dt, 1e-9);
  EXPECT_NEAR(c0.p.y(), 160.0 * (std::sin(0.0) - std::sin(-dt)) / dt, 1e-9);
  EXPECT_NEAR(c0.p.y(), 160.0, 1e-3);
}

TEST(Waypoints, Interpolation) {
  const Waypoints w({{0.0, Vec(0, 0, 0)}, {2.0, Vec(10, 0, 0)}, {3.0, Vec(10, 5, 0)}});
  // before the first: rests at the first; after the last: rests at the last
  EXPECT_EQ(w.position(-1.0), Vec(0, 0, 0));
  EXPECT_EQ(w.position(0.0), Vec(0, 0, 0));
  EXPECT_EQ(w.position(99.0), Vec(10, 5, 0));
  EXPECT_EQ(w.position(3.0), Vec(10, 5, 0));
  // t = 0.5: 0.25 of the way to (10,0) → (2.5, 0); t = 2: the waypoint; t = 2.4: (10, 2)
  EXPECT_NEAR(w.position(0.5).x(), 2.5, kTol);
  EXPECT_NEAR(w.position(2.0).x(), 10.0, kTol);
  EXPECT_NEAR(w.position(2.0).y(), 0.0, kTol);
  EXPECT_NEAR(w.position(2.4).x(), 10.0, kTol);
  EXPECT_NEAR(w.position(2.4).y(), 2.0, kTol);
  // velocity by backward difference on the first leg: (5, 0)
  EXPECT_NEAR(state_at(w, 1.0, 0.002).p.x(), 5.0, 1e-9);
  // single waypoint: constant
  const Waypoints one({{1.0, Vec(3, 4, 0)}});
  EXPECT_EQ(one.position(0.0), Vec(3, 4, 0));
  EXPECT_EQ(one.position(5.0), Vec(3, 4, 0));
  EXPECT_EQ(state_at(one, 2.0, 0.002).p, Vec::Zero());
}

TEST(Waypoints, RejectsNonIncreasingTimes) {
  EXPECT_THROW(Waypoints({}), std::invalid_argument);
  EXPECT_THROW(Waypoints({{0.0, Vec::Zero()}, {0.0, Vec::Zero()}}), std::invalid_argument);
  EXPECT_THROW(Waypoints({{0.0, Vec::Zero()}, {1.0, Vec::Zero()}, {0.5, Vec::Zero()}}), std::invalid_argument);
  try {
    Waypoints({{0.0, Vec::Zero()}, {1.0, Vec::Zero()}, {1.0, Vec::Zero()}});
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("strictly"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("waypoint 2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace flocktrack::target
