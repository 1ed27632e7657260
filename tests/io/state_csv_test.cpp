// Agent-state CSV: bit-exact round trip, and errors naming file, line and problem.
#include "flocktrack/io/state_csv.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "test_files.hpp"

namespace flocktrack::io {
namespace {

using namespace flocktrack::testing_files;

std::vector<AgentState> awkward_state(int n, int dims) {
  // Values whose shortest decimal forms are long, tiny, huge, negative zero, subnormal.
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1e3, 1e3);
  std::vector<AgentState> agents(n);
  for (int i = 0; i < n; ++i) {
    agents[i].id = i;
    for (int d = 0; d < dims; ++d) agents[i].q[d] = u(rng), agents[i].p[d] = u(rng) * 1e-7;
  }
  agents[0].q[0] = 0.1 + 0.2;
  agents[0].p[0] = -0.0;
  agents[1 % n].q[1] = std::numeric_limits<double>::min();  // smallest normal (subnormals: see below)
  agents[2 % n].p[1] = 1.0 / 3.0;
  agents[3 % n].q[0] = 1.7976931348623157e308;
  return agents;
}

void expect_bit_equal(const std::vector<AgentState>& a, const std::vector<AgentState>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].id, b[i].id);
    for (int d = 0; d < 3; ++d) {
      EXPECT_EQ(std::signbit(a[i].q[d]), std::signbit(b[i].q[d]));
      EXPECT_EQ(std::signbit(a[i].p[d]), std::signbit(b[i].p[d]));
      EXPECT_EQ(a[i].q[d], b[i].q[d]) << i << "," << d;
      EXPECT_EQ(a[i].p[d], b[i].p[d]) << i << "," << d;
    }
  }
}

TEST(StateCsv, RoundTripBitExact2D) {
  const auto dir = scratch_dir();
  const auto agents = awkward_state(50, 2);
  write_state_csv(dir / "s.csv", agents, 2);
  EXPECT_EQ(read_text(dir / "s.csv").substr(0, 16), "id,qx,qy,px,py\n0");
  expect_bit_equal(read_state_csv(dir / "s.csv", 2), agents);
}

TEST(StateCsv, RoundTripBitExact3D) {
  const auto dir = scratch_dir();
  const auto agents = awkward_state(40, 3);
  write_state_csv(dir / "s.csv", agents, 3);
  EXPECT_EQ(read_text(dir / "s.csv").substr(0, 21), "id,qx,qy,qz,px,py,pz\n");
  expect_bit_equal(read_state_csv(dir / "s.csv", 3), agents);
}

// KNOWN ISSUE (reported): write_state_csv prints a subnormal coordinate
// (%.17g: "4.9406564584124654e-324") that read_state_csv rejects, because
// std::stod throws std::out_of_range on underflow. Enable once fixed.
TEST(StateCsv, SubnormalRoundTrip) {
  const auto dir = scratch_dir();
  auto agents = awkward_state(4, 2);
  agents[1].q[1] = std::numeric_limits<double>::denorm_min();
  write_state_csv(dir / "s.csv", agents, 2);
  expect_bit_equal(read_state_csv(dir / "s.csv", 2), agents);
}

TEST(StateCsv, RowsInAnyOrderAreSortedById) {
  const auto dir = scratch_dir();
  write_text(dir / "s.csv", "id,qx,qy,px,py\n2,1,2,3,4\n0,5,6,7,8\n1,9,10,11,12\n");
  const auto agents = read_state_csv(dir / "s.csv", 2);
  ASSERT_EQ(agents.size(), 3u);
  EXPECT_EQ(agents[0].q, Vec(5, 6, 0));
  EXPECT_EQ(agents[2].p, Vec(3, 4, 0));
  EXPECT_EQ(agents[1].id, 1);
}

std::string csv_error(const std::filesystem::path& path, const std::string& text, int dims = 2) {
  write_text(path, text);
  try {
    read_state_csv(path, dims);
  } catch (const CsvError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no CsvError for:\n" << text;
  return "";
}

TEST(StateCsv, BadIds) {
  const auto dir = scratch_dir();
  const auto f = dir / "bad.csv";
  EXPECT_HAS(csv_error(f, "id,qx,qy,px,py\n0,1,2,3,4\n2,1,2,3,4\n"), "ids must be 0..1, got 2");
  EXPECT_HAS(csv_error(f, "id,qx,qy,px,py\n0,1,2,3,4\n0,1,2,3,4\n"), "id 0 appears twice");
  EXPECT_HAS(csv_error(f, "id,qx,qy,px,py\n0.5,1,2,3,4\n"), "ids must be 0..0");
  EXPECT_HAS(csv_error(f, "id,qx,qy,px,py\n-1,1,2,3,4\n"), "ids must be 0..0");
  EXPECT_HAS(csv_error(f, "id,qx,qy,px,py\n1,1,2,3,4\n"), f.string());  // names the file
}

TEST(StateCsv, OtherErrors) {
  const auto dir = scratch_dir();
  const auto f = dir / "bad.csv";
  EXPECT_HAS(csv_error(f, "id,x,y,px,py\n0,1,2,3,4\n"), "header must be 'id,qx,qy,px,py'; column 2 is not 'qx'");
  EXPECT_HAS(csv_error(f, "id,qx,qy,px,py\n0,1,2,3,4\n1,1,2,3\n"), "line 3: expected 5 columns, got 4");
  // A trailing comma is a sixth, empty column (it was dropped and the row read).
  EXPECT_HAS(csv_error(f, "id,qx,qy,px,py\n0,1,2,3,4,\n"), "line 2: expected 5 columns, got 6");
  EXPECT_HAS(csv_error(f, "id,qx,qy,px,py,\n0,1,2,3,4\n"), "it has 6 columns, not 5");
  EXPECT_HAS(csv_error(f, "id,qx,qy,px,py\n0,1,abc,3,4\n"), "line 2, column qy: not a number");
  EXPECT_HAS(csv_error(f, "id,qx,qy,px,py\n0,1,nan,3,4\n"), "line 2, column qy: value must be finite");
  EXPECT_HAS(csv_error(f, "id,qx,qy,px,py\n"), "has no agents");
  EXPECT_HAS(csv_error(f, ""), "is empty");
  EXPECT_HAS(csv_error(f, "id,qx,qy,px,py\n0,1,2,3,4\n", 3), "header must be 'id,qx,qy,qz,px,py,pz'");
  try {
    read_state_csv(dir / "missing.csv", 2);
    FAIL();
  } catch (const CsvError& e) {
    EXPECT_HAS(e.what(), "cannot open");
  }
}

TEST(TargetCsv, ReadsWaypoints) {
  const auto dir = scratch_dir();
  write_text(dir / "t.csv", "t,qx,qy\n0,0,0\n1,10,0\n2,10,5\n");
  const auto points = read_target_csv(dir / "t.csv", 2);
  ASSERT_EQ(points.size(), 3u);
  EXPECT_EQ(points[1].t, 1.0);
  EXPECT_EQ(points[2].q, Vec(10, 5, 0));
}

}  // namespace
}  // namespace flocktrack::io
