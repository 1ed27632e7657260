// NeighbourGrid::find must give exactly the sets of eq. (1) (||q_j − q_i|| ≤ r,
// ascending ids), which brute_force_neighbours computes in O(n²).
#include "flocktrack/common/neighbour_grid.hpp"

#include <limits>
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

namespace flocktrack {
namespace {

void expect_same(const NeighbourLists& got, const NeighbourLists& want) {
  ASSERT_EQ(got.agents(), want.agents());
  EXPECT_EQ(got.offsets, want.offsets);
  EXPECT_EQ(got.indices, want.indices);
}

std::vector<AgentState> uniform(std::uint64_t seed, int n, int dims, double lo, double hi) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  std::vector<AgentState> out(n);
  for (int i = 0; i < n; ++i) {
    out[i].id = i;
    for (int d = 0; d < dims; ++d) out[i].q[d] = u(rng);
  }
  return out;
}

void check(const std::vector<AgentState>& agents, double r, int dims) {
  NeighbourGrid grid;
  NeighbourLists lists;
  grid.find(agents, r, dims, lists);
  const NeighbourLists want = brute_force_neighbours(agents, r);
  expect_same(lists, want);
  // each list ascending, self excluded, symmetric
  for (int i = 0; i < static_cast<int>(agents.size()); ++i) {
    const auto of = lists.of(i);
    for (std::size_t k = 1; k < of.size(); ++k) EXPECT_LT(of[k - 1], of[k]);
    for (int j : of) {
      EXPECT_NE(j, i);
      const auto back = lists.of(j);
      EXPECT_NE(std::find(back.begin(), back.end(), i), back.end());
    }
  }
  // The grid reuses its buffers: a second call on the same state is identical.
  NeighbourLists again;
  grid.find(agents, r, dims, again);
  expect_same(again, want);
}

TEST(NeighbourGrid, UniformStates2D) {
  for (int n : {1, 2, 7, 60, 300, 1000})
    for (std::uint64_t seed : {1u, 2u}) {
      SCOPED_TRACE(::testing::Message() << "n=" << n << " seed=" << seed);
      check(uniform(seed, n, 2, 0, 90), 9.0, 2);
    }
}

TEST(NeighbourGrid, UniformStates3D) {
  for (int n : {1, 5, 80, 500})
    for (std::uint64_t seed : {3u, 4u}) {
      SCOPED_TRACE(::testing::Message() << "n=" << n << " seed=" << seed);
      check(uniform(seed, n, 3, -20, 40), 9.0, 3);
    }
}

TEST(NeighbourGrid, Clustered) {
  // Everybody within a few metres: every pair is a neighbour.
  for (int dims : {2, 3}) {
    auto agents = uniform(5, 200, dims, 10, 13);
    check(agents, 9.0, dims);
    // several tight clusters far apart
    auto clusters = uniform(6, 300, dims, 0, 2);
    for (int i = 0; i < 300; ++i) clusters[i].q.x() += 1000.0 * (i % 3);
    check(clusters, 9.0, dims);
    // all agents at one point
    std::vector<AgentState> same(50);
    for (int i = 0; i < 50; ++i) same[i] = {i, Vec(4, 4, dims == 3 ? 4 : 0), Vec::Zero()};
    check(same, 9.0, dims);
  }
}

TEST(NeighbourGrid, VerySpreadOut) {
  // A few agents over 1e7 m: the grid must grow its cells, not allocate 1e12 of them.
  for (int dims : {2, 3}) {
    auto agents = uniform(7, 400, dims, -5e6, 5e6);
    // plus a few pairs within range of each other
    for (int k = 0; k < 20; ++k) {
      AgentState a = agents[k];
      a.id = static_cast<int>(agents.size());
      a.q.x() += 3.0;
      agents.push_back(a);
    }
    check(agents, 9.0, dims);
  }
}

TEST(NeighbourGrid, SpreadThatOverflowsADouble) {
  // A regression test: at ±1e308 the spread hi − lo is +inf, and the
  // cell-count loop used to double the cell side forever (a run hung).
  // Finite positions must always end.
  const double big = std::numeric_limits<double>::max();
  for (int dims : {2, 3}) {
    std::vector<AgentState> agents(6);
    for (int i = 0; i < 6; ++i) agents[i].id = i;
    agents[0].q.x() = -1e308;
    agents[1].q.x() = 1e308;
    agents[2].q = Vec(0, 0, 0);
    agents[3].q = Vec(3, 0, 0);  // a pair within range in the middle
    agents[4].q = Vec(-big, big, dims == 3 ? -big : 0);
    agents[5].q = Vec(big, -big, dims == 3 ? big : 0);
    check(agents, 9.0, dims);
  }
}

TEST(NeighbourGrid, ZeroOrNonFiniteRangeIsAnError) {
  // A reach of 0 made the cell count NaN, which no doubling of the side fixes.
  std::vector<AgentState> agents(2);
  agents[1].id = 1;
  NeighbourGrid grid;
  NeighbourLists lists;
  for (double r : {0.0, -1.0, std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN()})
    EXPECT_THROW(grid.find(agents, r, 2, lists), std::invalid_argument) << "r = " << r;
}

TEST(NeighbourGrid, AgentsExactlyAtDistanceR) {
  // A square lattice of spacing exactly r (and r·(3/5, 4/5) diagonals in 2-D):
  // ||q_j − q_i|| = r is a neighbour (eq. 1 is ≤).
  const double r = 9.0;
  for (int dims : {2, 3}) {
    std::vector<AgentState> agents;
    const int side = dims == 2 ? 12 : 5;
    for (int x = 0; x < side; ++x)
      for (int y = 0; y < side; ++y)
        for (int z = 0; z < (dims == 3 ? side : 1); ++z)
          agents.push_back({static_cast<int>(agents.size()), Vec(x * r, y * r, z * r), Vec::Zero()});
    check(agents, r, dims);
    NeighbourGrid grid;
    NeighbourLists lists;
    grid.find(agents, r, dims, lists);
    // an interior agent has 2m neighbours, all at distance exactly r
    int interior = 0;
    for (int i = 0; i < static_cast<int>(agents.size()); ++i)
      if (lists.count(i) == 2 * dims) ++interior;
    EXPECT_GT(interior, 0);
  }
  // 3-4-5 triangles: (0,0), (5.4, 7.2) are exactly 9 apart, in doubles too
  // (5.4² + 7.2² = 81 up to rounding; include whatever within_range says).
  std::vector<AgentState> tri;
  for (int k = 0; k < 40; ++k) tri.push_back({k, Vec(5.4 * (k % 8), 7.2 * (k / 8), 0), Vec::Zero()});
  check(tri, 9.0, 2);
  // Offsets landing exactly on cell boundaries relative to lo
  std::vector<AgentState> line;
  for (int k = 0; k < 30; ++k) line.push_back({k, Vec(-27.0 + 4.5 * k, 0, 0), Vec::Zero()});
  check(line, 9.0, 2);
}

TEST(NeighbourGrid, RandomRangesAndDensities) {
  std::mt19937_64 rng(99);
  for (int trial = 0; trial < 20; ++trial) {
    const int dims = 2 + trial % 2;
    const int n = 1 + static_cast<int>(rng() % 700);
    const double r = 0.5 + static_cast<double>(rng() % 200) / 10.0;
    const double box = 1.0 + static_cast<double>(rng() % 3000) / 10.0;
    SCOPED_TRACE(::testing::Message() << "n=" << n << " r=" << r << " box=" << box << " dims=" << dims);
    check(uniform(rng(), n, dims, 0, box), r, dims);
  }
}

TEST(NeighbourGrid, ReusedAcrossMovingStates) {
  // The grid keeps a Verlet list between calls; whatever the motion (tiny
  // steps, steps just over the skin, jumps, a changed r or agent count), each
  // call must still give exactly the eq. (1) sets.
  for (int dims : {2, 3}) {
    std::mt19937_64 rng(1234 + dims);
    std::normal_distribution<double> jitter(0.0, 1.0);
    auto agents = uniform(8, 400, dims, 0, 120);
    NeighbourGrid grid;
    for (int step = 0; step < 200; ++step) {
      const double scale = step % 37 == 0 ? 30.0 : step % 11 == 0 ? 0.8 : 0.05;
      for (auto& a : agents)
        for (int d = 0; d < dims; ++d) a.q[d] += scale * jitter(rng);
      const double r = step < 150 ? 9.0 : 7.0;
      if (step == 100) agents.pop_back();
      NeighbourLists lists;
      grid.find(agents, r, dims, lists);
      const NeighbourLists want = brute_force_neighbours(agents, r);
      ASSERT_EQ(lists.offsets, want.offsets) << "dims " << dims << " step " << step;
      ASSERT_EQ(lists.indices, want.indices) << "dims " << dims << " step " << step;
    }
  }
}

TEST(NeighbourGrid, ReusedOnUnrelatedStates) {
  // One grid, different flocks of the same size one after the other.
  NeighbourGrid grid;
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    const auto agents = uniform(seed, 150, 2, 0, 60);
    NeighbourLists lists;
    grid.find(agents, 9.0, 2, lists);
    const NeighbourLists want = brute_force_neighbours(agents, 9.0);
    EXPECT_EQ(lists.offsets, want.offsets);
    EXPECT_EQ(lists.indices, want.indices);
  }
}

TEST(NeighbourGrid, Empty) {
  NeighbourGrid grid;
  NeighbourLists lists;
  grid.find({}, 9.0, 2, lists);
  EXPECT_EQ(lists.agents(), 0u);
  EXPECT_TRUE(lists.indices.empty());
}

}  // namespace
}  // namespace flocktrack

TEST(NeighbourGrid, NonFinitePositionIsAnErrorNotAHang) {
  using namespace flocktrack;
  std::vector<AgentState> agents(3);
  for (int i = 0; i < 3; ++i) agents[i].id = i;
  agents[1].q.x() = std::numeric_limits<double>::quiet_NaN();
  NeighbourGrid grid;
  NeighbourLists lists;
  EXPECT_THROW(grid.find(agents, 9.0, 2, lists), std::invalid_argument);
  agents[1].q.x() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(grid.find(agents, 9.0, 2, lists), std::invalid_argument);
}
