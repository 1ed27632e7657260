// Range-limited discovery cells: names, coverage of the interaction ball,
// regions, the subscription's hysteresis and the --cells parser.
#include "flocktrack/agent/cells.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "flocktrack/transport/topics.hpp"

namespace fa = flocktrack::agent;
using flocktrack::Vec;

namespace {

fa::CellScheme scheme(double side, int region = 6) {
  fa::CellScheme s;
  s.side = side;
  s.region_cells = region;
  s.dimensions = 2;
  return s;
}

}  // namespace

TEST(Cells, NamesFloorNegativeCoordinates) {
  const auto s = scheme(3.0, 6);
  const auto c = fa::cell_index(Vec(-0.1, 3.2, 0), s);
  EXPECT_EQ(c, (fa::CellIndex{-1, 1, 0}));
  EXPECT_EQ(fa::cell_name(c, s), "c-1_1");
  EXPECT_EQ(fa::region_name(c, s), "rm1_0");                               // floor(-1/6) = -1
  EXPECT_EQ(fa::region_name(fa::CellIndex{-6, 5, 0}, s), "rm1_0");         // -6/6 = -1 exactly
  EXPECT_EQ(fa::region_name(fa::CellIndex{-7, 6, 0}, s), "rm2_1");
  EXPECT_EQ(fa::cell_name(fa::cell_index(Vec(8.9, -9.0, 0), s), s), "c2_-3");
}

TEST(Cells, ThreeDimensionsNameAllAxes) {
  auto s = scheme(2.0, 2);
  s.dimensions = 3;
  const auto c = fa::cell_index(Vec(1, -1, 5), s);
  EXPECT_EQ(fa::cell_name(c, s), "c0_-1_2");
  EXPECT_EQ(fa::region_name(c, s), "r0_m1_1");
}

TEST(Cells, RegionZeroPutsEveryCellOnOneTopic) {
  const auto s = fa::parse_cell_scheme("3,0,1,0");
  EXPECT_EQ(s.region_cells, 0);
  EXPECT_EQ(fa::cell_scheme_text(s), "3,0,1,0");
  for (long long x : {-4000LL, -7LL, -1LL, 0LL, 13LL, 9000LL})
    EXPECT_EQ(fa::region_name(fa::CellIndex{x, -x, 0}, s), "rall");
  const auto interest = fa::interest_of(fa::cells_within(Vec(0.5, -0.5, 0), 10.0, s), s);
  ASSERT_EQ(interest.size(), 1u);  // the ball straddles the origin, where regions of any size would split it
  EXPECT_GT(interest.at("rall").size(), 20u);
}

TEST(Cells, RegionNamesAreValidSubtopics) {
  const auto s = scheme(3.0, 6);
  for (long long x : {-40LL, -7LL, -1LL, 0LL, 13LL})
    EXPECT_NO_THROW(flocktrack::transport::dds_topic_name(flocktrack::transport::Topic::State,
                                                          fa::region_name(fa::CellIndex{x, -x, 0}, s)));
}

TEST(Cells, BallIsCoveredAndNothingFarIsIncluded) {
  const auto s = scheme(3.0);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-50, 50), ang(0, 2 * M_PI), rad(0, 1);
  const double r = 9.0;
  for (int trial = 0; trial < 200; ++trial) {
    const Vec q(u(rng), u(rng), 0);
    const auto cells = fa::cells_within(q, r, s);
    ASSERT_TRUE(std::is_sorted(cells.begin(), cells.end()));
    for (int k = 0; k < 50; ++k) {  // every point within r lies in a listed cell
      const double a = ang(rng), d = r * std::sqrt(rad(rng));
      const Vec p = q + Vec(d * std::cos(a), d * std::sin(a), 0);
      EXPECT_TRUE(std::binary_search(cells.begin(), cells.end(), fa::cell_index(p, s)));
    }
    for (const auto& c : cells) {  // and every listed cell comes within r of q
      double gap2 = 0;
      for (int d = 0; d < 2; ++d) {
        const double lo = c[d] * s.side, hi = lo + s.side;
        const double g = q[d] < lo ? lo - q[d] : (q[d] > hi ? q[d] - hi : 0.0);
        gap2 += g * g;
      }
      EXPECT_LE(gap2, r * r);
    }
  }
}

// In 3-D the ball is a sphere: every point within r lies in a listed cell,
// every listed cell comes within r, and the cells span z as well.
TEST(Cells, ThreeDimensionalBallIsCoveredAndNothingFarIsIncluded) {
  auto s = scheme(3.0);
  s.dimensions = 3;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-50, 50), normal_ish(-1, 1), rad(0, 1);
  const double r = 9.0;
  for (int trial = 0; trial < 100; ++trial) {
    const Vec q(u(rng), u(rng), u(rng));
    const auto cells = fa::cells_within(q, r, s);
    ASSERT_TRUE(std::is_sorted(cells.begin(), cells.end()));
    for (int k = 0; k < 100; ++k) {  // uniform in the ball: a random direction, radius r·cbrt(U)
      Vec dir(normal_ish(rng), normal_ish(rng), normal_ish(rng));
      if (dir.norm() > 1.0 || dir.norm() < 1e-6) continue;  // rejection: uniform directions
      const Vec p = q + dir.normalized() * (r * std::cbrt(rad(rng)));
      EXPECT_TRUE(std::binary_search(cells.begin(), cells.end(), fa::cell_index(p, s)));
    }
    long long z_lo = cells.front()[2], z_hi = z_lo;
    for (const auto& c : cells) {
      double gap2 = 0;
      for (int d = 0; d < 3; ++d) {
        const double lo = c[d] * s.side, hi = lo + s.side;
        const double g = q[d] < lo ? lo - q[d] : (q[d] > hi ? q[d] - hi : 0.0);
        gap2 += g * g;
      }
      EXPECT_LE(gap2, r * r);
      z_lo = std::min(z_lo, c[2]);
      z_hi = std::max(z_hi, c[2]);
    }
    EXPECT_GE(z_hi - z_lo + 1, 6);  // a 18 m wide ball over 3 m cells
    // fewer cells than the bounding cube of the ball: the corners are left out
    EXPECT_LT(cells.size(), static_cast<std::size_t>(8 * 8 * 8));
  }
}

TEST(Cells, ThreeDimensionalRegionsSplitZ) {
  auto s = scheme(3.0, 6);
  s.dimensions = 3;
  // z from 8.5 to 26.5 crosses the region edge at z = 18; x and y stay in region 0
  const auto interest = fa::interest_of(fa::cells_within(Vec(1.5, 1.5, 17.5), 9.0, s), s);
  EXPECT_EQ(interest.count("r0_0_0"), 1u);
  EXPECT_EQ(interest.count("r0_0_1"), 1u);
  for (const auto& [region, names] : interest)
    for (const auto& name : names) EXPECT_EQ(std::count(name.begin(), name.end(), '_'), 2) << name;
}

TEST(Subscription, ThreeDimensionalMoveInZAloneResubscribes) {
  auto s = scheme(3.0);
  s.dimensions = 3;
  s.margin = 0.0;
  s.slack = 1.0;
  fa::Subscription sub(9.0, s);
  fa::Interest interest;
  EXPECT_TRUE(sub.update(Vec(0.5, 0.5, 0.5), interest));
  EXPECT_FALSE(sub.update(Vec(0.5, 0.5, 0.9), interest));  // 0.4 m up: still covered
  EXPECT_TRUE(sub.update(Vec(0.5, 0.5, 4.0), interest));   // 3.5 m up: beyond the slack
  const auto needed = fa::cells_within(Vec(0.5, 0.5, 4.0), 9.0, s);
  EXPECT_TRUE(std::includes(sub.current().begin(), sub.current().end(), needed.begin(), needed.end()));
}

TEST(Cells, InterestGroupsEveryCellUnderItsRegion) {
  const auto s = scheme(3.0, 6);
  const auto cells = fa::cells_within(Vec(17.5, -0.5, 0), 9.0, s);
  const auto interest = fa::interest_of(cells, s);
  std::size_t total = 0;
  for (const auto& [region, names] : interest) {
    EXPECT_TRUE(std::is_sorted(names.begin(), names.end()));
    total += names.size();
  }
  EXPECT_EQ(total, cells.size());
  for (const auto& c : cells) {
    const auto& names = interest.at(fa::region_name(c, s));
    EXPECT_NE(std::find(names.begin(), names.end(), fa::cell_name(c, s)), names.end());
  }
  EXPECT_GE(interest.size(), 2u);  // x from 8.5 to 26.5 crosses the region edge at 18
}

TEST(Subscription, ChangesOnlyWhenTheBallLeavesTheCoverage) {
  auto s = scheme(3.0);
  s.margin = 0.0;
  s.slack = 1.0;
  fa::Subscription sub(9.0, s);
  fa::Interest interest;
  EXPECT_TRUE(sub.update(Vec(0.5, 0.5, 0), interest));  // first call always subscribes
  EXPECT_FALSE(interest.empty());
  EXPECT_FALSE(sub.update(Vec(0.9, 0.5, 0), interest));  // 0.4 m: still covered
  EXPECT_TRUE(sub.update(Vec(4.0, 0.5, 0), interest));   // 3.5 m: beyond the 1 m slack
  const auto needed = fa::cells_within(Vec(4.0, 0.5, 0), 9.0, s);
  EXPECT_TRUE(std::includes(sub.current().begin(), sub.current().end(), needed.begin(), needed.end()));
}

TEST(CellScheme, ParsesThreeOrFourValues) {
  auto s = fa::parse_cell_scheme("3,0,1");
  EXPECT_DOUBLE_EQ(s.side, 3.0);
  EXPECT_DOUBLE_EQ(s.margin, 0.0);
  EXPECT_DOUBLE_EQ(s.slack, 1.0);
  EXPECT_EQ(s.region_cells, 6);
  s = fa::parse_cell_scheme("4.5,0.5,2,4");
  EXPECT_DOUBLE_EQ(s.side, 4.5);
  EXPECT_EQ(s.region_cells, 4);
}

TEST(CellScheme, RejectsBadValuesNamingThem) {
  auto message = [](const std::string& text) {
    try {
      fa::parse_cell_scheme(text);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("0,0,1").find("side must be > 0, got 0"), std::string::npos);
  EXPECT_NE(message("3,-1,1").find("margin must be >= 0"), std::string::npos);
  EXPECT_NE(message("3,0,-2").find("slack must be >= 0"), std::string::npos);
  EXPECT_NE(message("3,0,1,-1").find("region must be a whole number"), std::string::npos);
  EXPECT_NE(message("3,0,1,1.5").find("region must be a whole number"), std::string::npos);
  EXPECT_NE(message("3,x,1").find("'x' is not a number"), std::string::npos);
  EXPECT_NE(message("3,0").find("expects SIDE,MARGIN,SLACK"), std::string::npos);
  EXPECT_NE(message("3,nan,1").find("'nan' is not a number"), std::string::npos);
}

TEST(Subtopic, NameAndValidation) {
  using flocktrack::transport::Topic;
  EXPECT_EQ(flocktrack::transport::dds_topic_name(Topic::State, ""), "ft_state");
  EXPECT_EQ(flocktrack::transport::dds_topic_name(Topic::State, "r1_m2"), "ft_state_r1_m2");
  EXPECT_THROW(flocktrack::transport::dds_topic_name(Topic::Body, "a-1"), std::invalid_argument);
}

TEST(Cells, SchemeTextIsWhatTheParserReads) {
  // The CLIs print their --cells default with cell_scheme_text(): it must
  // read back as the same scheme.
  const fa::CellScheme defaults;
  EXPECT_EQ(fa::cell_scheme_text(defaults), "3,0,1,6");
  const fa::CellScheme back = fa::parse_cell_scheme(fa::cell_scheme_text(defaults));
  EXPECT_EQ(back.side, defaults.side);
  EXPECT_EQ(back.margin, defaults.margin);
  EXPECT_EQ(back.slack, defaults.slack);
  EXPECT_EQ(back.region_cells, defaults.region_cells);
  EXPECT_EQ(fa::cell_scheme_text(fa::parse_cell_scheme("4.5,0.5,1.25,8")), "4.5,0.5,1.25,8");
}
