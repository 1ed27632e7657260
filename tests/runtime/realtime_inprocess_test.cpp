// Real-time mode with world and agents as threads of this process on the
// in-process transport: what the world's bodies carry.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <vector>

#include "flocktrack/inprocess/inprocess_participant.hpp"
#include "flocktrack/io/scenario.hpp"
#include "flocktrack/transport/topics.hpp"
#include "inprocess_run.hpp"
#include "test_files.hpp"

namespace flocktrack::runtime_test {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using flocktrack::testing_files::scenario_path;
using flocktrack::testing_files::scratch_dir;
using transport::Body;

// The agents lay out their discovery cells from the body's cell_origin. In
// the target's frame (what real time used before) a converging flock of 120
// changed cells about ten times as often as in the flock's own frame, and
// that discovery load left Fast DDS runs without a single control. So every
// body of a step carries the flock's centre of mass of that step.
TEST(Realtime, BodiesCarryTheFlocksCentreOfMassAsTheCellOrigin) {
  constexpr int kAgents = 6;
  RunModel scenario = io::load_scenario_file(scenario_path("sine"));
  scenario.agents = kAgents;
  scenario.steps = 200;  // 0.4 s simulated: 20 bodies per agent at 50 Hz
  const fs::path out = scratch_dir();
  world::WorldOptions world;
  world.law = Law::MultiCom;
  world.out = out;
  world.dds = "inprocess";
  InProcessRun run(scenario, world, agent::AgentOptions{});
  world::RealtimeWorldOptions world_rt;
  world_rt.time_scale = 0.5;
  agent::RealtimeAgentOptions agent_rt;
  agent_rt.time_scale = 0.5;
  run.use_realtime(world_rt, agent_rt);

  // Bodies are volatile: the spy's readers exist before the first is sent.
  inprocess::InProcessParticipant spy(run.bus(), "spy");
  std::vector<std::unique_ptr<transport::Reader<Body>>> readers;
  for (int id = 0; id < kAgents; ++id) readers.push_back(spy.create_reader<Body>({}, transport::body_subtopic(id)));

  run.start_world();
  for (int i = 0; i < kAgents; ++i) run.start_agent();
  // Keep-last 2 per agent: taken while the run goes (bounded by the watchdog).
  std::map<std::uint32_t, std::vector<Body>> by_step;
  std::vector<Body> taken;
  const auto take_bodies = [&] {
    for (auto& r : readers) {
      taken.clear();
      r->take(taken);
      for (const Body& b : taken) by_step[b.step].push_back(b);
    }
  };
  InProcessRun::wait_until(
      [&] {
        take_bodies();
        return run.world_exit() != -1 || run.watchdog_fired() || !run.error().empty();
      },
      60s);
  run.wait();
  take_bodies();
  ASSERT_FALSE(run.watchdog_fired());
  ASSERT_EQ(run.error(), "");
  ASSERT_EQ(run.world_exit(), 0);
  int whole_steps = 0;
  for (const auto& [step, bodies] : by_step) {
    if (static_cast<int>(bodies.size()) != kAgents) continue;  // the in-process bus loses nothing, but be exact
    ++whole_steps;
    Vec com = Vec::Zero();
    for (const Body& b : bodies) com += Vec(b.q[0], b.q[1], b.q[2]);
    com /= kAgents;
    for (const Body& b : bodies) {
      const Vec origin(b.cell_origin[0], b.cell_origin[1], b.cell_origin[2]);
      EXPECT_LT((origin - com).norm(), 1e-9 * (1.0 + com.norm()))
          << "step " << step << ", id " << b.id << ": cell origin [" << origin.transpose() << "], flock CoM ["
          << com.transpose() << "]";
    }
  }
  EXPECT_GE(whole_steps, 10) << "bodies of " << by_step.size() << " steps seen";
}

}  // namespace
}  // namespace flocktrack::runtime_test
