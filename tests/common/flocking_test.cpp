// The scalar/vector functions of Sec. II against values worked out by hand
// from the paper's definitions. Each expectation states its arithmetic; the
// decimal literals were evaluated independently (python3, math module).
#include "flocktrack/common/flocking.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace flocktrack {
namespace {

constexpr double kTol = 1e-12;

// The reference parameters: ε = 0.1, a = b = 5, d = 7.5, r = 9, h_α = 0.2,
// h_β = 0.9, r' = 10.8.
FlockParams reference() { return FlockParams::make(0.1, 5, 5, 7.5, 9, 0.2, 0.9, 10.8); }

TEST(SigmaNorm, OfThreeFour) {
  // ||(3,4)||² = 25; (sqrt(1 + 0.1·25) − 1) / 0.1 = (sqrt(3.5) − 1)/0.1
  //            = (1.8708286933869707 − 1)·10 = 8.708286933869706
  const double expected = (std::sqrt(1.0 + 0.1 * 25.0) - 1.0) / 0.1;
  EXPECT_NEAR(sigma_norm(Vec(3, 4, 0), 0.1), expected, kTol);
  EXPECT_NEAR(sigma_norm(Vec(3, 4, 0), 0.1), 8.708286933869706, kTol);
  // The same in 3-D: (2,3,6) has norm 7: (sqrt(1 + 0.1·49) − 1)/0.1 = (sqrt(5.9) − 1)·10
  EXPECT_NEAR(sigma_norm(Vec(2, 3, 6), 0.1), (std::sqrt(5.9) - 1.0) * 10.0, kTol);
  EXPECT_NEAR(sigma_norm_of_length(5.0, 0.1), 8.708286933869706, kTol);
  EXPECT_EQ(sigma_norm(Vec::Zero(), 0.1), 0.0);
  EXPECT_EQ(sigma_norm_of_length(0.0, 0.1), 0.0);
}

TEST(SigmaNorm, DerivedParameters) {
  const FlockParams fp = reference();
  // r_α = ||9||_σ = (sqrt(1 + 0.1·81) − 1)/0.1 = (sqrt(9.1) − 1)·10 = 20.166206257996713
  EXPECT_NEAR(fp.r_alpha, 20.166206257996713, kTol);
  // d_α = ||7.5||_σ = (sqrt(1 + 0.1·56.25) − 1)/0.1 = (sqrt(6.625) − 1)·10 = 15.739075352467502
  EXPECT_NEAR(fp.d_alpha, 15.739075352467502, kTol);
  // d_β = ||10.8||_σ = (sqrt(1 + 0.1·116.64) − 1)/0.1 = (sqrt(12.664) − 1)·10 = 25.586514299661324
  EXPECT_NEAR(fp.d_beta, 25.586514299661324, kTol);
  // c = |5 − 5| / sqrt(4·25) = 0
  EXPECT_EQ(fp.c, 0.0);
  // a = 2, b = 8: c = 6 / sqrt(64) = 0.75
  EXPECT_NEAR(FlockParams::make(0.1, 2, 8, 7.5, 9, 0.2, 0.9, 10.8).c, 0.75, kTol);
}

TEST(Sigma1, Values) {
  EXPECT_EQ(sigma1(0.0), 0.0);
  // 1 / sqrt(2)
  EXPECT_NEAR(sigma1(1.0), 0.7071067811865476, kTol);
  // −3 / sqrt(10)
  EXPECT_NEAR(sigma1(-3.0), -0.9486832980505138, kTol);
  // odd, bounded by ±1
  EXPECT_NEAR(sigma1(1e9), 1.0, 1e-15);
  EXPECT_NEAR(sigma1(-1e9), -1.0, 1e-15);
}

TEST(Bump, Pieces) {
  const double h = 0.2;
  // [0, h): 1
  EXPECT_EQ(bump(0.0, h), 1.0);
  EXPECT_EQ(bump(0.1, h), 1.0);
  EXPECT_EQ(bump(std::nextafter(h, 0.0), h), 1.0);
  // at h: ½[1 + cos(π·0)] = 1
  EXPECT_EQ(bump(h, h), 1.0);
  // inside: z = 0.6: ½[1 + cos(π·0.4/0.8)] = ½[1 + cos(π/2)] = 0.5
  EXPECT_NEAR(bump(0.6, h), 0.5, kTol);
  // z = 0.4: ½[1 + cos(π·0.2/0.8)] = ½[1 + cos(π/4)] = ½(1 + 0.70710678…) = 0.8535533905932737
  EXPECT_NEAR(bump(0.4, h), 0.8535533905932737, kTol);
  // just below 1: ½[1 + cos(≈π)] ≈ 0
  EXPECT_NEAR(bump(std::nextafter(1.0, 0.0), h), 0.0, 1e-15);
  // at 1 and beyond: 0 ("otherwise")
  EXPECT_EQ(bump(1.0, h), 0.0);
  EXPECT_EQ(bump(1.5, h), 0.0);
  EXPECT_EQ(bump(1e6, h), 0.0);
  // negative arguments are "otherwise" as well
  EXPECT_EQ(bump(-0.1, h), 0.0);
  // h = 0.9: z = 0.95: ½[1 + cos(π·0.05/0.1)] = 0.5
  EXPECT_NEAR(bump(0.95, 0.9), 0.5, kTol);
}

TEST(Bump, MonotoneNonIncreasingOnUnitInterval) {
  double previous = 1.0;
  for (int k = 0; k <= 1000; ++k) {
    const double v = bump(k / 1000.0, 0.2);
    EXPECT_LE(v, previous + 1e-15);
    previous = v;
  }
}

TEST(Phi, ZeroAtZeroWhenAEqualsB) {
  // a = b = 5, c = 0: φ(0) = ½[10·σ1(0) + 0] = 0
  const FlockParams fp = reference();
  EXPECT_EQ(phi(0.0, fp), 0.0);
  // φ(z) = 5·σ1(z): φ(1) = 5/sqrt(2)
  EXPECT_NEAR(phi(1.0, fp), 5.0 / std::sqrt(2.0), kTol);
}

TEST(Phi, ZeroAtZeroWhenALessThanB) {
  // a = 2, b = 8: c = 0.75, σ1(0.75) = 0.75/sqrt(1.5625) = 0.75/1.25 = 0.6,
  // φ(0) = ½[10·0.6 + (2 − 8)] = ½[6 − 6] = 0
  const FlockParams fp = FlockParams::make(0.1, 2, 8, 7.5, 9, 0.2, 0.9, 10.8);
  EXPECT_NEAR(phi(0.0, fp), 0.0, 1e-15);
  // φ(1) = ½[10·σ1(1.75) − 6] = ½[10·1.75/sqrt(4.0625) − 6] = 1.3412157106222962
  EXPECT_NEAR(phi(1.0, fp), 1.3412157106222962, kTol);
  // the limits: φ(+∞) = ½[(a + b) + (a − b)] = a, φ(−∞) = ½[−(a + b) + (a − b)] = −b
  EXPECT_NEAR(phi(1e9, fp), 2.0, 1e-9);
  EXPECT_NEAR(phi(-1e9, fp), -8.0, 1e-9);
  // other pairs a < b: φ(0) = 0 every time
  for (const auto& [a, b] : {std::pair{1.0, 2.0}, std::pair{0.5, 10.0}, std::pair{3.0, 3.5}}) {
    const FlockParams q = FlockParams::make(0.1, a, b, 7.5, 9, 0.2, 0.9, 10.8);
    EXPECT_NE(q.c, 0.0);
    EXPECT_NEAR(phi(0.0, q), 0.0, 1e-14) << "a=" << a << " b=" << b;
  }
}

TEST(PhiAlpha, Values) {
  const FlockParams fp = reference();
  // at z = d_α: ρ(d_α/r_α)·φ(0) = 0 (the desired distance is the equilibrium)
  EXPECT_NEAR(phi_alpha(fp.d_alpha, fp), 0.0, 1e-15);
  // z = 3: 3/r_α = 0.14876 < h, so ρ = 1; φ(3 − d_α) = 5·σ1(−12.739075352467502)
  //      = 5·(−12.739…/sqrt(1 + 162.28…)) = −4.984665742965721
  EXPECT_NEAR(phi_alpha(3.0, fp), 5.0 * sigma1(3.0 - 15.739075352467502), kTol);
  EXPECT_NEAR(phi_alpha(3.0, fp), -4.984665742965721, kTol);
  // z = 10: 10/r_α = 0.4958793, ρ = ½[1 + cos(π(0.4958793 − 0.2)/0.8)] = 0.6987918043027002,
  //      φ(10 − d_α) = 5·σ1(−5.739075352467502) = −4.925783246381322,
  //      product −3.442096962342815
  EXPECT_NEAR(phi_alpha(10.0, fp), -3.442096962342815, kTol);
  // vanishes for z ≥ r_α
  EXPECT_EQ(phi_alpha(fp.r_alpha, fp), 0.0);
  EXPECT_EQ(phi_alpha(fp.r_alpha + 1e-9, fp), 0.0);
  EXPECT_EQ(phi_alpha(30.0, fp), 0.0);
  EXPECT_EQ(phi_alpha(1e6, fp), 0.0);
  // attractive beyond d_α (positive), repulsive below (negative)
  EXPECT_GT(phi_alpha(17.0, fp), 0.0);
  EXPECT_LT(phi_alpha(15.0, fp), 0.0);
}

TEST(PhiBeta, Values) {
  const FlockParams fp = reference();
  // z = 0: ρ_0.9(0) = 1, σ1(−d_β) − 1 = −25.5865/sqrt(1 + 654.67) − 1 = −1.9992371299457603
  EXPECT_NEAR(phi_beta(0.0, fp), -1.9992371299457603, kTol);
  // z = 10: 10/d_β = 0.3908 < 0.9, ρ = 1; σ1(10 − d_β) − 1 = −1.9979482059158307
  EXPECT_NEAR(phi_beta(10.0, fp), sigma1(10.0 - fp.d_beta) - 1.0, kTol);
  EXPECT_NEAR(phi_beta(10.0, fp), -1.9979482059158307, kTol);
  // z = 0.95·d_β: ρ_0.9(0.95) = ½[1 + cos(π/2)] = 0.5, times σ1(−0.05·d_β) − 1:
  //      0.5·(−1.2793257/sqrt(1 + 1.6366743) − 1) = −0.8939334794407153
  EXPECT_NEAR(phi_beta(0.95 * fp.d_beta, fp), -0.8939334794407153, kTol);
  // purely repulsive and vanishing for z ≥ d_β
  EXPECT_LT(phi_beta(20.0, fp), 0.0);
  EXPECT_EQ(phi_beta(fp.d_beta, fp), 0.0);
  EXPECT_EQ(phi_beta(40.0, fp), 0.0);
}

TEST(Nij, Values) {
  // q_i = (1,1), q_j = (4,5): q_j − q_i = (3,4), sqrt(1 + 0.1·25) = sqrt(3.5)
  // n_ij = (3,4)/1.8708286933869707 = (1.6035674514745464, 2.138089935299395)
  const Vec n = n_ij(Vec(1, 1, 0), Vec(4, 5, 0), 0.1);
  EXPECT_NEAR(n.x(), 1.6035674514745464, kTol);
  EXPECT_NEAR(n.y(), 2.138089935299395, kTol);
  EXPECT_EQ(n.z(), 0.0);
  // antisymmetric: n_ji = −n_ij
  EXPECT_EQ(n_ij(Vec(4, 5, 0), Vec(1, 1, 0), 0.1), (-n).eval());
  // 3-D: (2,3,6)/sqrt(1 + 4.9) = (2,3,6)/sqrt(5.9)
  const Vec m = n_ij(Vec::Zero(), Vec(2, 3, 6), 0.1);
  EXPECT_NEAR(m.x(), 2.0 / std::sqrt(5.9), kTol);
  EXPECT_NEAR(m.y(), 3.0 / std::sqrt(5.9), kTol);
  EXPECT_NEAR(m.z(), 6.0 / std::sqrt(5.9), kTol);
  EXPECT_EQ(n_ij(Vec(1, 2, 3), Vec(1, 2, 3), 0.1), Vec::Zero().eval());
}

TEST(Aij, Values) {
  const FlockParams fp = reference();
  // ||(3,4)||_σ / r_α = 8.708286933869706 / 20.166206257996713 = 0.4318257396785536,
  // ρ_0.2 = ½[1 + cos(π·0.2318257/0.8)] = 0.8067238139688695
  EXPECT_NEAR(a_ij(Vec(1, 1, 0), Vec(4, 5, 0), fp), 0.8067238139688695, kTol);
  EXPECT_EQ(a_ij(Vec(1, 1, 0), Vec(4, 5, 0), fp), a_ij(Vec(4, 5, 0), Vec(1, 1, 0), fp));  // symmetric
  // close pair: z/r_α < h → 1
  EXPECT_EQ(a_ij(Vec(0, 0, 0), Vec(1, 0, 0), fp), 1.0);
  // at distance exactly r: ||r||_σ / r_α = 1 → 0; beyond: 0
  EXPECT_NEAR(a_ij(Vec(0, 0, 0), Vec(9, 0, 0), fp), 0.0, 1e-15);
  EXPECT_EQ(a_ij(Vec(0, 0, 0), Vec(12, 0, 0), fp), 0.0);
}

TEST(WithinRange, IncludesTheBoundary) {
  // eq. (1): ||q_j − q_i|| ≤ r
  EXPECT_TRUE(within_range(Vec(0, 0, 0), Vec(9, 0, 0), 9.0));
  EXPECT_TRUE(within_range(Vec(1, 1, 0), Vec(4, 5, 0), 5.0));
  EXPECT_FALSE(within_range(Vec(0, 0, 0), Vec(std::nextafter(9.0, 10.0), 0, 0), 9.0));
}

TEST(LawNames, RoundTrip) {
  for (Law law : {Law::NoCom, Law::SingleCom, Law::MultiCom}) EXPECT_EQ(parse_law(law_name(law)), law);
  EXPECT_EQ(law_name(Law::NoCom), "nocom");
  EXPECT_EQ(law_name(Law::SingleCom), "single");
  EXPECT_EQ(law_name(Law::MultiCom), "multi");
  EXPECT_FALSE(parse_law("Single").has_value());
  EXPECT_FALSE(parse_law("").has_value());
}

}  // namespace
}  // namespace flocktrack
