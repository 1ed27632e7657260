// random_initial_state against its spec (fixed so that any implementation
// reproduces the same initial state from the seed), recomputed here:
//   std::mt19937_64 rng(seed); for i in 0..n−1, for d in 0..m−1:
//     u = (rng() >> 11) · 2^-53;  q_i[d] = lo + (hi − lo)·u
//   velocities 0, ids 0..n−1.
#include "flocktrack/common/initial_state.hpp"

#include <gtest/gtest.h>

#include <random>

namespace flocktrack {
namespace {

TEST(InitialState, ReproducesTheSpec) {
  for (int dims : {2, 3}) {
    const std::uint64_t seed = 20090512;
    const auto agents = random_initial_state(120, dims, seed, 0.0, 90.0);
    ASSERT_EQ(agents.size(), 120u);
    std::mt19937_64 rng(seed);
    for (int i = 0; i < 120; ++i) {
      EXPECT_EQ(agents[i].id, i);
      for (int d = 0; d < dims; ++d) {  // coordinate-major within agent
        const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
        EXPECT_EQ(agents[i].q[d], 0.0 + (90.0 - 0.0) * u) << "agent " << i << " d " << d;
      }
      for (int d = dims; d < 3; ++d) EXPECT_EQ(agents[i].q[d], 0.0);
      EXPECT_EQ(agents[i].p, Vec::Zero());
    }
  }
}

TEST(InitialState, FirstDrawsByHand) {
  // The first output of std::mt19937_64 seeded with the default 5489 is
  // 14514284786278117030 (the standard's own check value is the 10000th,
  // 9981545732273789042). (14514284786278117030 >> 11)·2^-53 = 0.786820954...
  std::mt19937_64 check(5489);
  EXPECT_EQ(check(), 14514284786278117030ULL);
  const auto a = random_initial_state(1, 2, 5489, -10.0, 10.0);
  const double u0 = static_cast<double>(14514284786278117030ULL >> 11) * 0x1.0p-53;
  EXPECT_EQ(a[0].q.x(), -10.0 + 20.0 * u0);
  EXPECT_NEAR(u0, 0.78682095, 1e-8);
  // u ∈ [0, 1): every coordinate inside [lo, hi)
  for (const AgentState& s : random_initial_state(1000, 3, 1, 5.0, 6.0))
    for (int d = 0; d < 3; ++d) {
      EXPECT_GE(s.q[d], 5.0);
      EXPECT_LT(s.q[d], 6.0);
    }
}

TEST(InitialState, SeedMatters) {
  const auto a = random_initial_state(10, 2, 1, 0, 90), b = random_initial_state(10, 2, 2, 0, 90),
             c = random_initial_state(10, 2, 1, 0, 90);
  EXPECT_NE(a[0].q, b[0].q);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(a[i].q, c[i].q);
}

}  // namespace
}  // namespace flocktrack
