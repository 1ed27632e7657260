// world::Simulation: one step is the laws of every agent (control()) plus
// semi-implicit Euler, neighbour lists stay the exact eq. (1) sets, and the
// run is reproducible bit for bit.
#include "flocktrack/world/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <tuple>

#include "flocktrack/common/initial_state.hpp"
#include "flocktrack/common/run_model.hpp"
#include "flocktrack/io/scenario.hpp"
#include "flocktrack/world/join_placement.hpp"
#include "test_files.hpp"

namespace flocktrack::world {
namespace {

using namespace flocktrack::testing_files;

RunModel tiny() { return io::load_scenario_file(source_dir() / "tests/data/tiny.pbtxt"); }
RunModel sine() { return io::load_scenario_file(scenario_path("sine")); }

std::vector<AgentState> initial_of(const RunModel& s) {
  return random_initial_state(s.agents, s.dimensions, s.seed, s.box_lo, s.box_hi);
}

TEST(Simulation, TinyScenarioIs100Steps) {
  const RunModel s = tiny();
  EXPECT_EQ(s.agents, 8);
  EXPECT_EQ(s.steps, 100);
  EXPECT_EQ(s.name, "tiny");
}

TEST(Simulation, OneStepIsControlThenSemiImplicitEuler) {
  const RunModel s = sine();
  for (Law law : {Law::NoCom, Law::SingleCom, Law::MultiCom}) {
    Simulation sim(s, law, initial_of(s));
    for (int k = 0; k < 5; ++k) sim.step();  // somewhere with nonzero velocities
    const std::vector<AgentState> before(sim.agents().begin(), sim.agents().end());
    const TargetState mt = target::state_at(*s.target, sim.time(), s.dt);
    EXPECT_EQ(sim.target_now().q, mt.q);
    EXPECT_EQ(sim.target_now().p, mt.p);
    const NeighbourLists lists = brute_force_neighbours(before, s.params.r);
    const CentreOfMass com = flock_centre_of_mass(before);
    sim.step();
    ASSERT_EQ(sim.agents().size(), before.size());
    for (std::size_t i = 0; i < before.size(); ++i) {
      std::vector<AgentState> nbs;
      for (int j : lists.of(static_cast<int>(i))) nbs.push_back(before[j]);
      const ControlInput in{before[i], nbs, s.obstacles, mt, &com};
      const Vec u = control(law, in, s.params, s.gains);
      const Vec p = before[i].p + u * s.dt;  // p ← p + u·dt
      const Vec q = before[i].q + p * s.dt;  // q ← q + p·dt
      EXPECT_EQ(sim.agents()[i].p, p) << law_name(law) << " agent " << i;
      EXPECT_EQ(sim.agents()[i].q, q) << law_name(law) << " agent " << i;
    }
    EXPECT_EQ(sim.step_index(), 6);
    EXPECT_DOUBLE_EQ(sim.time(), 6 * s.dt);
  }
}

TEST(Simulation, NeighbourListsStayExact) {
  const RunModel s = sine();
  Simulation sim(s, Law::MultiCom, initial_of(s));
  for (int k = 0; k < 300; ++k) {
    sim.step();
    if (k % 50 == 0) {
      const NeighbourLists want = brute_force_neighbours(sim.agents(), s.params.r);
      EXPECT_EQ(sim.neighbours().offsets, want.offsets) << k;
      EXPECT_EQ(sim.neighbours().indices, want.indices) << k;
    }
  }
}

TEST(Simulation, MetricsOfTheCurrentState) {
  const RunModel s = sine();
  Simulation sim(s, Law::SingleCom, initial_of(s));
  for (int k = 0; k < 10; ++k) sim.step();
  const FlockMetrics m = sim.metrics();
  const FlockMetrics want =
      measure_flock(sim.agents(), brute_force_neighbours(sim.agents(), s.params.r), s.obstacles,
                    s.target->position(sim.time()));
  EXPECT_EQ(m.com, want.com);
  EXPECT_EQ(m.err, want.err);
  EXPECT_EQ(m.min_pair_dist, want.min_pair_dist);
  EXPECT_EQ(m.components, want.components);
  EXPECT_EQ(m.min_obstacle_clearance, want.min_obstacle_clearance);
  EXPECT_NEAR(m.err, (flock_centre_of_mass(sim.agents()).q - s.target->position(sim.time())).norm(), 1e-12);
}

TEST(Simulation, Reproducible) {
  const RunModel s = sine();
  Simulation a(s, Law::MultiCom, initial_of(s)), b(s, Law::MultiCom, initial_of(s));
  for (int k = 0; k < 200; ++k) a.step(), b.step();
  for (std::size_t i = 0; i < a.agents().size(); ++i) {
    EXPECT_EQ(a.agents()[i].q, b.agents()[i].q);
    EXPECT_EQ(a.agents()[i].p, b.agents()[i].p);
  }
}

TEST(Simulation, AdvanceWithGivenControls) {
  const RunModel s = tiny();
  Simulation sim(s, Law::NoCom, initial_of(s));
  std::vector<Vec> u(sim.agents().size(), Vec(1, -2, 0));
  const AgentState first = sim.agents()[0];
  sim.advance(u);
  // p = 0 + (1,−2)·0.002 = (0.002, −0.004); q += p·0.002
  EXPECT_EQ(sim.agents()[0].p, Vec(1, -2, 0) * s.dt);
  EXPECT_EQ(sim.agents()[0].q, (first.q + (Vec(1, -2, 0) * s.dt) * s.dt).eval());
  EXPECT_EQ(sim.step_index(), 1);
  u.pop_back();
  EXPECT_THROW(sim.advance(u), std::invalid_argument);
}

TEST(Simulation, RemoveAgent) {
  const RunModel s = tiny();
  Simulation sim(s, Law::MultiCom, initial_of(s));
  sim.remove_agent(3);
  ASSERT_EQ(sim.agents().size(), 7u);
  for (const AgentState& a : sim.agents()) EXPECT_NE(a.id, 3);
  EXPECT_EQ(sim.neighbours().agents(), 7u);
  sim.remove_agent(42);  // unknown: no-op
  EXPECT_EQ(sim.agents().size(), 7u);
  sim.step();
  EXPECT_EQ(sim.agents().size(), 7u);
}

// Joiners enter at the flock's rear, side by side, as rear_join_state says
// for the flock as it stands (not with each other), and step with it.
TEST(Simulation, AddAgentsPutsJoinersAtTheRearAndTheyStepWithTheFlock) {
  const RunModel s = tiny();
  Simulation sim(s, Law::MultiCom, initial_of(s));
  for (int k = 0; k < 10; ++k) sim.step();
  const std::vector<AgentState> before(sim.agents().begin(), sim.agents().end());
  const std::vector<int> ids{8, 9, 10};
  const std::vector<AgentState> joiners = sim.add_agents(ids);
  ASSERT_EQ(joiners.size(), 3u);
  ASSERT_EQ(sim.agents().size(), 11u);
  for (int j = 0; j < 3; ++j) {
    const AgentState want = rear_join_state(before, sim.target_now(), s.params.d, ids[j], j);
    EXPECT_EQ(joiners[j].id, ids[j]);
    EXPECT_EQ(sim.agents()[8 + j].id, ids[j]);
    EXPECT_EQ(sim.agents()[8 + j].q, want.q);
    EXPECT_EQ(sim.agents()[8 + j].p, want.p);
  }
  EXPECT_EQ(sim.neighbours().agents(), 11u);
  EXPECT_EQ(sim.step_index(), 10);  // a join is not a step
  sim.step();
  EXPECT_EQ(sim.agents().size(), 11u);
  EXPECT_NE(sim.agents()[8].q, joiners[0].q);  // it moved
}

// Real time admits joiners one at a time: each is placed from the flock as it
// stands, the earlier joiners of the step included, at the slot first_slot says.
TEST(Simulation, AddAgentsOneAtATimeTakesTheSlotItIsGiven) {
  const RunModel s = tiny();
  Simulation sim(s, Law::MultiCom, initial_of(s));
  for (int k = 0; k < 10; ++k) sim.step();
  const AgentState first = sim.add_agents(std::vector<int>{8}, 0).front();
  const std::vector<AgentState> with_first(sim.agents().begin(), sim.agents().end());
  const AgentState second = sim.add_agents(std::vector<int>{9}, 1).front();
  const AgentState want = rear_join_state(with_first, sim.target_now(), s.params.d, 9, 1);
  EXPECT_EQ(second.q, want.q);
  EXPECT_EQ(second.p, want.p);
  EXPECT_NE(second.q, first.q);
  ASSERT_EQ(sim.agents().size(), 10u);
  EXPECT_EQ(sim.agents().back().id, 9);
}

TEST(Simulation, AddAgentsRefusesIdsOutOfOrderAndLawConsensus) {
  const RunModel s = tiny();
  Simulation sim(s, Law::MultiCom, initial_of(s));
  EXPECT_THROW(sim.add_agents(std::vector<int>{7}), std::invalid_argument);  // not above the flock's 0..7
  EXPECT_THROW(sim.add_agents(std::vector<int>{9, 8}), std::invalid_argument);
  EXPECT_EQ(sim.agents().size(), 8u);  // refused whole
  Simulation consensus(s, Law::Consensus, initial_of(s));
  EXPECT_THROW(consensus.add_agents(std::vector<int>{8}), std::invalid_argument);
}

TEST(Simulation, RejectsBadInput) {
  const RunModel s = tiny();
  auto agents = initial_of(s);
  std::swap(agents[0], agents[1]);
  EXPECT_THROW(Simulation(s, Law::MultiCom, agents), std::invalid_argument);
  RunModel no_target = io::parse_scenario(s.text, source_dir(), io::TargetLoading::Skip);
  EXPECT_THROW(Simulation(no_target, Law::MultiCom, initial_of(s)), std::invalid_argument);
}


TEST(Simulation, InitialStateOutOfBoundsIsStateDiverged) {
  // A regression test: --initial with qx = ±1e308 hung the neighbour search.
  const RunModel s = tiny();
  for (const auto& [q, p, message] :
       {std::tuple{Vec(-1e308, 0, 0), Vec::Zero().eval(), "agent 1 position qx = -1e+308 is beyond its bound"},
        std::tuple{Vec(0, 2e9, 0), Vec::Zero().eval(), "agent 1 position qy = 2000000000 is beyond its bound"},
        std::tuple{Vec::Zero().eval(), Vec(0, 0, NAN), "agent 1 velocity pz = nan is not finite"},
        std::tuple{Vec::Zero().eval(), Vec(-1e7, 0, 0), "agent 1 velocity px = -10000000 is beyond its bound"}}) {
    auto agents = initial_of(s);
    agents[1].q = q;
    agents[1].p = p;
    try {
      Simulation sim(s, Law::MultiCom, agents);
      ADD_FAILURE() << "no StateDiverged for " << message;
    } catch (const StateDiverged& e) {
      EXPECT_EQ(e.agent_id, 1);
      EXPECT_EQ(e.step, 0);
      EXPECT_HAS(e.what(), message);
      EXPECT_HAS(e.what(), "state diverged at step 0");
      EXPECT_HAS(e.what(), "(bound: |");
    }
  }
}

TEST(Simulation, AdvanceToAnAbsurdStateThrowsAndKeepsTheLastGoodState) {
  // A regression test: a control of 1e300 was integrated as if it were a force.
  const RunModel s = tiny();
  Simulation sim(s, Law::NoCom, initial_of(s));
  sim.step();
  const std::vector<AgentState> good(sim.agents().begin(), sim.agents().end());
  for (double bad : {1e300, -1e300, static_cast<double>(NAN), static_cast<double>(INFINITY)}) {
    std::vector<Vec> u(sim.agents().size(), Vec::Zero());
    u[5] = Vec(0, bad, 0);
    try {
      sim.advance(u);
      ADD_FAILURE() << "no StateDiverged for u = " << bad;
    } catch (const StateDiverged& e) {
      EXPECT_EQ(e.agent_id, sim.agents()[5].id);
      EXPECT_EQ(e.step, 2);
      EXPECT_HAS(e.what(), "state diverged at step 2: agent 5 velocity py");
    }
    EXPECT_EQ(sim.step_index(), 1);
    for (std::size_t i = 0; i < good.size(); ++i) {
      EXPECT_EQ(sim.agents()[i].q, good[i].q);
      EXPECT_EQ(sim.agents()[i].p, good[i].p);
    }
  }
  sim.step();  // still usable
  EXPECT_EQ(sim.step_index(), 2);
}

TEST(Simulation, BoundsAreFarAboveThePapersRuns) {
  // Every law on both reference trajectories stays 1000x inside the bounds.
  for (const char* name : {"sine", "circle"}) {
    const RunModel s = io::load_scenario_file(scenario_path(name));
    for (Law law : {Law::NoCom, Law::SingleCom, Law::MultiCom}) {
      Simulation sim(s, law, initial_of(s));
      double q_max = 0, p_max = 0;
      for (int k = 0; k < s.steps; ++k) {
        sim.step();
        for (const AgentState& a : sim.agents()) {
          q_max = std::max(q_max, a.q.cwiseAbs().maxCoeff());
          p_max = std::max(p_max, a.p.cwiseAbs().maxCoeff());
        }
      }
      EXPECT_LT(q_max, StateDiverged::kMaxPosition / 1000) << name << " " << law_name(law);
      EXPECT_LT(p_max, StateDiverged::kMaxVelocity / 1000) << name << " " << law_name(law);
      std::printf("%s %s: max |q| %.1f m, max |p| %.1f m/s\n", name, std::string(law_name(law)).c_str(), q_max, p_max);
    }
  }
}

}  // namespace
}  // namespace flocktrack::world
