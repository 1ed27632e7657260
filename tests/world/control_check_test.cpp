// The world's judgement of a Control (control_check.hpp): exact when the true
// neighbour states were used and u is the world's own u, bit for bit.
#include "flocktrack/world/control_check.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "flocktrack/common/control_law.hpp"
#include "flocktrack/common/neighbour_grid.hpp"
#include "flocktrack/common/run_model.hpp"
#include "flocktrack/io/scenario.hpp"

namespace flocktrack::world {
namespace {

struct Fixture {
  RunModel scenario = io::load_scenario_file(FLOCKTRACK_SOURCE_DIR "/scenarios/sine.pbtxt");
  FlockModel model = scenario.model(Law::MultiCom);
  // Three agents in a line, 5 m apart: 0–1 and 1–2 are neighbours (r = 9), 0–2 are not.
  std::vector<AgentState> agents{{0, Vec(0, 0, 0), Vec(1, 0, 0)},
                                 {1, Vec(5, 0, 0), Vec(0, 1, 0)},
                                 {2, Vec(10, 0, 0), Vec(0, 0, 0)}};
  NeighbourLists nb;
  TargetState target{Vec(30, 30, 0), Vec(1, 1, 0)};
  StepTruth truth;
  Fixture() {
    NeighbourGrid grid;
    grid.find(agents, model.params.r, 2, nb);
    truth = step_truth(model, agents, nb, target);
  }
  transport::Control honest(int i) const {
    transport::Control c;
    c.id = agents[i].id;
    c.u = {truth.u[i].x(), truth.u[i].y(), truth.u[i].z()};
    std::vector<AgentState> used;
    for (int j : nb.of(i)) used.push_back(agents[j]);
    c.neighbour_count = static_cast<int>(used.size());
    c.neighbour_checksum = neighbour_checksum(used);
    return c;
  }
};

TEST(ControlCheck, TruthIsTheEnginesControlAndNeighbourSet) {
  Fixture f;
  ASSERT_EQ(f.truth.neighbour_count, (std::vector<int>{1, 2, 1}));
  std::vector<Vec> u;
  std::vector<AgentState> scratch;
  compute_controls(f.model, f.agents, f.nb, f.target, u, scratch);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(f.truth.u[i], u[i]);
  double largest = 0;
  for (const Vec& v : u) largest = std::max(largest, v.norm());
  EXPECT_EQ(f.truth.u_bound, 100 * largest + 1);
}

TEST(ControlCheck, HonestControlIsExact) {
  Fixture f;
  for (int i = 0; i < 3; ++i) EXPECT_EQ(check_control(f.honest(i), f.truth, i, true), ControlVerdict::Exact);
}

TEST(ControlCheck, OneUlpOffWithTheTrueSetIsRejected) {
  Fixture f;
  transport::Control c = f.honest(1);
  c.u[0] = std::nextafter(c.u[0], 1e9);
  EXPECT_EQ(check_control(c, f.truth, 1, true), ControlVerdict::Rejected);
}

TEST(ControlCheck, AbsurdOrNonFiniteIsRejectedEvenWhenExactnessIsImpossible) {
  Fixture f;
  for (double bad : {1e300, std::numeric_limits<double>::infinity(), std::nan("")}) {
    transport::Control c = f.honest(0);
    c.u[1] = bad;
    EXPECT_EQ(check_control(c, f.truth, 0, true), ControlVerdict::Rejected) << bad;
    EXPECT_EQ(check_control(c, f.truth, 0, false), ControlVerdict::Rejected) << bad;
  }
}

TEST(ControlCheck, AnotherNeighbourSetWithinTheBoundIsInexact) {
  Fixture f;
  transport::Control c = f.honest(1);
  c.neighbour_count = 1;  // missed a neighbour
  c.neighbour_checksum = neighbour_checksum(std::vector<AgentState>{f.agents[0]});
  c.u[0] += 0.5;
  EXPECT_EQ(check_control(c, f.truth, 1, true), ControlVerdict::Inexact);
}

TEST(ControlCheck, ForgedNeighbourValuesChangeTheChecksum) {
  Fixture f;
  transport::Control c = f.honest(1);
  std::vector<AgentState> forged{f.agents[0], f.agents[2]};
  forged[0].q.x() += 0.5;  // right ids, a state 0.5 m off
  c.neighbour_checksum = neighbour_checksum(forged);
  EXPECT_EQ(check_control(c, f.truth, 1, true), ControlVerdict::Inexact);
}

TEST(ControlCheck, WhereTheChecksumDoesNotCoverTheInputsAnotherUIsInexact) {
  // Single-CoM: a forged far state moves the flock's mean, not the checksum.
  Fixture f;
  transport::Control c = f.honest(1);
  c.u[0] = std::nextafter(c.u[0], 1e9);
  EXPECT_EQ(check_control(c, f.truth, 1, true, false), ControlVerdict::Inexact);
  EXPECT_EQ(check_control(f.honest(1), f.truth, 1, true, false), ControlVerdict::Exact);
  c.u[0] = 1e300;
  EXPECT_EQ(check_control(c, f.truth, 1, true, false), ControlVerdict::Rejected);
}

TEST(ControlCheck, AStepWithADropIsNeverExact) {
  Fixture f;
  EXPECT_EQ(check_control(f.honest(0), f.truth, 0, false), ControlVerdict::Inexact);
}

}  // namespace
}  // namespace flocktrack::world
