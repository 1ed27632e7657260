// The lock-step protocol with world and agents as threads of this process on
// the in-process transport (no DDS, no processes): a run is bit-identical to
// `flocktrack sim`, and so it stays through the protocol's edge cases — a
// late joiner, an agent that stops mid-run (dropped, the run completes), lost
// samples, and readers renewed after a match that never delivers.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <ostream>
#include <string>

#include "flocktrack/common/initial_state.hpp"
#include "flocktrack/io/scenario.hpp"
#include "flocktrack/world/simulation.hpp"
#include "inprocess_run.hpp"
#include "log_capture.hpp"
#include "run_outputs.hpp"
#include "test_files.hpp"

namespace flocktrack::runtime_test {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using flocktrack::testing_files::scratch_dir;
using flocktrack::testing_files::scenario_path;
using inprocess::DeliveryInfo;
using inprocess::LossModel;
using transport::Topic;

constexpr int kAgents = 30;

RunModel sine(int agents, int steps) {
  RunModel s = io::load_scenario_file(scenario_path("sine"));
  s.agents = agents;
  s.steps = steps;
  return s;
}

world::WorldOptions world_options(const fs::path& out, Law law) {
  world::WorldOptions o;
  o.law = law;
  o.out = out;
  o.dds = "inprocess";
  return o;
}

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
}

// The id with the most α-neighbours at step 0: it waits on others every step.
int busiest_agent(const RunModel& s, Law law) {
  const world::Simulation sim(s, law, random_initial_state(s.agents, s.dimensions, s.seed, s.box_lo, s.box_hi));
  int best = 0;
  for (int i = 1; i < s.agents; ++i)
    if (sim.neighbours().of(i).size() > sim.neighbours().of(best).size()) best = i;
  EXPECT_GT(sim.neighbours().of(best).size(), 0u);
  return best;
}

// Every node returned 0, without the watchdog or an exception.
void expect_clean_end(const InProcessRun& run, int agents) {
  EXPECT_FALSE(run.watchdog_fired()) << "the run hung and was stopped by the watchdog";
  EXPECT_EQ(run.error(), "");
  EXPECT_EQ(run.world_exit(), 0);
  for (int i = 0; i < agents; ++i) EXPECT_EQ(run.agent_exit(i), 0) << "agent-" << i;
}

void expect_equal_outputs(const fs::path& sim, const fs::path& run) {
  EXPECT_TRUE(same_file(sim / "final_state.csv", run / "final_state.csv"));
  EXPECT_TRUE(same_file(sim / "metrics.csv", run / "metrics.csv"));
}

void expect_complete_without_misses(const fs::path& run, int agents) {
  EXPECT_EQ(summary_field(run / "summary.json", "completed"), "true");
  EXPECT_EQ(summary_field(run / "summary.json", "neighbour_misses"), "0");
  EXPECT_EQ(summary_field(run / "summary.json", "dropped_agents"), "[]");
  EXPECT_EQ(summary_field(run / "summary.json", "agents_final"), std::to_string(agents));
}

// ---- the reference is flocktrack sim ------------------------------------------------

#ifdef FLOCKTRACK_BIN
// write_sim_reference is the loop of `flocktrack sim`: the same files, byte for byte.
TEST(Reference, IsWhatFlocktrackSimWrites) {
  const fs::path dir = scratch_dir();
  const RunModel s = sine(kAgents, 300);
  write_sim_reference(s, Law::MultiCom, dir / "reference");
  const std::string cmd = std::string(FLOCKTRACK_BIN) + " sim --scenario " + scenario_path("sine").string() +
                          " --law multi --agents 30 --steps 300 --out " + (dir / "cli").string() + " > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  expect_equal_outputs(dir / "cli", dir / "reference");
}
#endif

// ---- a whole run per law --------------------------------------------------------

struct LawRun {
  Law law;
  int steps;
};

void PrintTo(const LawRun& r, std::ostream* os) { *os << law_name(r.law) << ", " << r.steps << " steps"; }

class BitIdentical : public ::testing::TestWithParam<LawRun> {};

TEST_P(BitIdentical, ThirtyAgentThreadsEqualFlocktrackSim) {
  LogCapture log;
  const fs::path dir = scratch_dir();
  const RunModel s = sine(kAgents, GetParam().steps);
  write_sim_reference(s, GetParam().law, dir / "sim");

  const double cpu0 = cpu_seconds();
  const auto wall0 = std::chrono::steady_clock::now();
  {
    InProcessRun run(s, world_options(dir / "run", GetParam().law), {});
    // Agents before the world: they wait for its (transient-local) run configuration.
    for (int i = 0; i < kAgents; ++i) run.start_agent();
    run.start_world();
    run.wait();
    expect_clean_end(run, kAgents);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  std::printf("%s: %d agents x %d steps in %.2f s wall, %.2f s CPU (world + agents)\n",
              std::string(law_name(GetParam().law)).c_str(), kAgents, s.steps, wall, cpu_seconds() - cpu0);
  expect_equal_outputs(dir / "sim", dir / "run");
  expect_complete_without_misses(dir / "run", kAgents);
  EXPECT_EQ(summary_field(dir / "run" / "summary.json", "controls_rejected"), "0");
}

INSTANTIATE_TEST_SUITE_P(Laws, BitIdentical,
                         ::testing::Values(LawRun{Law::MultiCom, 300}, LawRun{Law::NoCom, 100},
                                           LawRun{Law::SingleCom, 100}, LawRun{Law::Consensus, 100}),
                         [](const auto& info) { return std::string(law_name(info.param.law)); });

// ---- edge cases -------------------------------------------------------------------

// The last agent's participant is created only once the others hold their
// ids: the world waits for it without stepping. One more agent, once the run
// is underway, is refused (it exits 1) and changes nothing. While it joins,
// every control is lost, so the world is still at step 0 and must handle the
// request between repairs.
TEST(EdgeCases, LateJoinerIsWaitedForAndAnExtraOneIsRefused) {
  const fs::path dir = scratch_dir();
  const RunModel s = sine(kAgents, 100);
  write_sim_reference(s, Law::MultiCom, dir / "sim");

  std::atomic<bool> hold{true};
  LogCapture log;
  LossModel loss;
  loss.drop = [&hold](const DeliveryInfo& d) { return d.topic == Topic::Control && hold.load(); };
  InProcessRun run(s, world_options(dir / "run", Law::MultiCom), {}, loss);
  run.start_world();
  for (int i = 0; i < kAgents - 1; ++i) run.start_agent();
  ASSERT_TRUE(InProcessRun::wait_until([&] { return run.agents_with_id() == kAgents - 1; }, 30s));
  // Some time for a wrong world to start without the last agent.
  std::this_thread::sleep_for(100ms);
  EXPECT_FALSE(fs::exists(dir / "run" / "metrics.csv")) << "the world started before every agent joined";
  EXPECT_EQ(run.world_exit(), -1);

  run.start_agent();  // the late joiner
  ASSERT_TRUE(InProcessRun::wait_until([&] { return run.agents_with_id() == kAgents; }, 30s));
  // The extra agent comes only once the world is repairing step 0: under a
  // sanitizer its join could otherwise be refused before any control was sent.
  ASSERT_TRUE(InProcessRun::wait_until([&] { return run.bus().stats().samples_lost > 0; }, 30s));
  const int extra = run.start_agent();
  ASSERT_TRUE(InProcessRun::wait_until([&] { return log.count("refused a join request") == 1; }, 30s));
  hold = false;
  run.wait();

  EXPECT_FALSE(run.watchdog_fired());
  EXPECT_EQ(run.world_exit(), 0);
  for (int i = 0; i < kAgents; ++i) EXPECT_EQ(run.agent_exit(i), 0) << "agent-" << i;
  EXPECT_EQ(run.agent_exit(extra), 1) << "an agent without an id must fail";
  EXPECT_EQ(log.count("the run ended before this agent got an id"), 1);
  EXPECT_EQ(summary_field(dir / "run" / "summary.json", "join_requests_refused"), "1");
  EXPECT_GT(run.bus().stats().samples_lost, 0u);
  expect_equal_outputs(dir / "sim", dir / "run");
  expect_complete_without_misses(dir / "run", kAgents);
}

// A Multi-CoM run in which `probability` of every best-effort delivery
// (bodies, states, controls) is lost, world and agents repeating from
// `first` up to `cap`: it must end as flocktrack sim's, without a miss.
inprocess::BusStats run_lossy(const RunModel& s, const fs::path& dir, double probability, std::uint64_t seed,
                              std::chrono::milliseconds first, std::chrono::milliseconds cap) {
  write_sim_reference(s, Law::MultiCom, dir / "sim");
  LossModel loss;
  loss.drop_probability = probability;
  loss.seed = seed;
  world::WorldOptions w = world_options(dir / "run", Law::MultiCom);
  w.repeat_first = first;
  w.repeat_cap = cap;
  agent::AgentOptions a;
  a.repeat_first = first;
  a.repeat_cap = cap;
  InProcessRun run(s, w, a, loss);
  run.start_world();
  for (int i = 0; i < kAgents; ++i) run.start_agent();
  run.wait();
  expect_clean_end(run, kAgents);
  expect_equal_outputs(dir / "sim", dir / "run");
  expect_complete_without_misses(dir / "run", kAgents);
  return run.bus().stats();
}

// Under steady loss nearly every step needs a timed repeat and so lasts about
// as long as the first repeat. Those steps are left out of the healthy step
// time (Karn's rule): otherwise the first repeat, twice that time, climbed
// step by step to the cap and every step waited for the cap (the 10 % loss
// process tests took ~180 s for 200 steps). Checked by what the world
// reports, not by a clock: the longest first-repeat interval stays far below
// the cap, and the repaired steps are counted.
TEST(EdgeCases, SteadyLossDoesNotStretchTheFirstRepeat) {
  LogCapture log;
  const fs::path dir = scratch_dir();
  const RunModel s = sine(kAgents, 150);
  run_lossy(s, dir, 0.15, 7, 5ms, 400ms);
  const fs::path summary = dir / "run" / "summary.json";
  const int repaired = std::stoi(summary_field(summary, "repaired_steps"));
  const double first_max = std::stod(summary_field(summary, "first_repeat_ms_max"));
  std::printf("repaired steps %d of %d, longest first repeat %.1f ms (cap 400)\n", repaired, s.steps, first_max);
  EXPECT_GT(repaired, s.steps / 2) << "with 15 % loss most steps need a timed repeat";
  EXPECT_LT(first_max, 100.0) << "the first repeat climbed towards the cap";
}

// An agent's thread is stopped between two steps, its participant destroyed
// (as a process that exits): the world waits, drops it as silent (these
// agents are "remote" to it: it cannot watch a thread through /proc), and
// completes; the flock equals flocktrack sim's with that agent removed at
// the same step.
//
// "Between two steps" is made exact with the loss model: every body for
// this agent from its 6th on is lost, so it finishes a step and never starts
// the next. The world's timed body repeats are slowed to 1 s so that the 6th
// body is a first send, not a repeat of a body the agent already has (the
// in-process writers report no reader matches, so the world's late-match
// burst never sends one either). Only the repeat of a step-0 body sent
// before the agent's body reader existed comes first (hence "a step", 4 or
// 5), and a step of more than 1 s could still add one: so the victim is an
// agent no other agent waits for, and the reference removes it at the step
// the record names.
constexpr int kStopSteps = 60;
constexpr std::uint64_t kLastBody = 4;  // the victim gets the world's bodies 0..4

void stop_agent_mid_run(const RunModel& s, int victim) {
  LogCapture log;
  const fs::path dir = scratch_dir();
  std::string subtopic = "a";
  subtopic += std::to_string(victim);
  const std::string victim_body = transport::dds_topic_name(Topic::Body, subtopic);

  std::atomic<bool> cut{false};
  LossModel loss;
  loss.drop = [&](const DeliveryInfo& d) {
    if (d.dds_topic != victim_body || d.sample_index <= kLastBody) return false;
    cut = true;
    return true;
  };
  world::WorldOptions w = world_options(dir / "run", Law::MultiCom);
  w.repeat_first = w.repeat_cap = 1s;
  w.agent_timeout = 2s;  // silence before a remote agent is dropped
  InProcessRun run(s, w, {}, loss);
  run.start_world();
  for (int i = 0; i < kAgents; ++i) run.start_agent();
  ASSERT_TRUE(InProcessRun::wait_until([&] { return run.agents_with_id() == kAgents; }, 30s));
  const std::string name = run.participant_of(victim);
  ASSERT_EQ(name.rfind("agent-", 0), 0u) << name;
  const int index = std::stoi(name.substr(6));
  ASSERT_TRUE(InProcessRun::wait_until([&] { return cut.load(); }, 30s));
  EXPECT_EQ(run.stop_agent(index), 0) << "a stopped agent exits 0";
  run.wait();

  EXPECT_FALSE(run.watchdog_fired());
  EXPECT_EQ(run.error(), "");
  EXPECT_EQ(run.world_exit(), 0);
  for (int i = 0; i < kAgents; ++i) EXPECT_EQ(run.agent_exit(i), 0) << "agent-" << i;
  const std::vector<Removal> drops = dropped_in_record(dir / "run" / "record.pb");
  ASSERT_EQ(drops.size(), 1u) << "only the stopped agent may be dropped";
  EXPECT_EQ(drops[0].id, victim);
  EXPECT_GE(drops[0].step, 1);
  EXPECT_LE(drops[0].step, static_cast<int>(kLastBody) + 1);
  EXPECT_EQ(summary_field(dir / "run" / "summary.json", "completed"), "true");
  EXPECT_EQ(summary_field(dir / "run" / "summary.json", "dropped_agents"), "[" + std::to_string(victim) + "]");
  EXPECT_EQ(summary_field(dir / "run" / "summary.json", "agents_final"), std::to_string(kAgents - 1));
  write_sim_reference(s, Law::MultiCom, dir / "sim", drops[0]);
  expect_equal_outputs(dir / "sim", dir / "run");
}

// An agent without α-neighbours around the stop (steps 0..10): nobody waits
// for its state, so where exactly it stops changes no other control.
int isolated_agent(const RunModel& s) {
  world::Simulation sim(s, Law::MultiCom, random_initial_state(s.agents, s.dimensions, s.seed, s.box_lo, s.box_hi));
  std::vector<bool> isolated(static_cast<std::size_t>(s.agents), true);
  for (int k = 0; k <= 10; ++k, sim.step())
    for (int i = 0; i < s.agents; ++i)
      if (!sim.neighbours().of(i).empty()) isolated[static_cast<std::size_t>(i)] = false;
  for (int i = 0; i < s.agents; ++i)
    if (isolated[static_cast<std::size_t>(i)]) return i;
  ADD_FAILURE() << "no agent of the scenario is isolated over steps 0..10";
  return 0;
}

TEST(EdgeCases, AgentStoppedMidRunIsDroppedAndTheRunCompletes) {
  const RunModel s = sine(kAgents, kStopSteps);
  stop_agent_mid_run(s, isolated_agent(s));
}

// A stopped *remote* agent with neighbours: they wait for its state, so they
// send no control either, but they repeat their last one, which tells the
// world they are alive; only the stopped agent is dropped (before the fix
// drop_the_dead() dropped the victim and its 3 neighbours in one pass).
// Local agents were always safe (the world watches their processes).
TEST(EdgeCases, StoppedAgentsNeighboursAreNotDropped) {
  const RunModel s = sine(kAgents, kStopSteps);
  stop_agent_mid_run(s, busiest_agent(s, Law::MultiCom));
}

// While one agent's controls are lost the world stays on that step, and the
// other agents wait for their next body far longer than the 2 s after which
// a missing body renews the body reader. They must not renew it: the world
// has not sent that body. Such renewals (every agent that had finished a
// slow step 0) were discovery load on an overloaded machine
// (docs/lockstep-ladder.md, row 24).
TEST(EdgeCases, NoBodyRenewalWhileTheWorldIsStillOnTheStepBefore) {
  const fs::path dir = scratch_dir();
  const RunModel s = sine(kAgents, 12);
  write_sim_reference(s, Law::MultiCom, dir / "sim");
  std::atomic<int> renewals{0};
  LogCapture log([&](const std::string& m) {
    if (m.find("renewing the body reader") != std::string::npos) ++renewals;
  });
  std::atomic<bool> armed{false};
  std::atomic<std::int64_t> lose_until_ns{0};  // 0: not started
  std::string victim;                          // written before `armed` is set
  LossModel loss;
  loss.drop = [&](const DeliveryInfo& d) {
    if (!armed.load() || d.topic != Topic::Control || d.writer_participant != victim || d.sample_index < 3)
      return false;
    using std::chrono::nanoseconds;
    const std::int64_t now =
        std::chrono::duration_cast<nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
    std::int64_t until = 0;
    lose_until_ns.compare_exchange_strong(until, now + nanoseconds(4500ms).count());
    return now < lose_until_ns.load();
  };
  InProcessRun run(s, world_options(dir / "run", Law::MultiCom), {}, loss);
  run.start_world();
  for (int i = 0; i < kAgents; ++i) run.start_agent();
  ASSERT_TRUE(InProcessRun::wait_until([&] { return run.agents_with_id() == kAgents; }, 30s));
  victim = run.participant_of(busiest_agent(s, Law::MultiCom));
  armed = true;
  run.wait();

  expect_clean_end(run, kAgents);
  EXPECT_NE(lose_until_ns.load(), 0) << "no control of the victim was lost";
  EXPECT_EQ(renewals.load(), 0) << "agents renewed their body reader while the world waited for the victim";
  expect_equal_outputs(dir / "sim", dir / "run");
  expect_complete_without_misses(dir / "run", kAgents);
}

// 10 % of every best-effort delivery is lost: the nodes' repeats repair it,
// so lock-step trades time, never correctness. Short repeat intervals keep
// the repairs quick.
TEST(EdgeCases, LostSamplesCostTimeNeverCorrectness) {
  LogCapture log;
  const fs::path dir = scratch_dir();
  const auto stats = run_lossy(sine(kAgents, 60), dir, 0.1, 12, 2ms, 10ms);
  std::printf("lost %llu of %llu best-effort deliveries\n", static_cast<unsigned long long>(stats.samples_lost),
              static_cast<unsigned long long>(stats.samples_lost + stats.samples_delivered));
  EXPECT_GT(stats.samples_lost, 100u);
  EXPECT_NE(summary_field(dir / "run" / "summary.json", "body_resends"), "0");
}

// A reader that matched but never delivers (seen once through Fast DDS's
// discovery server): every state sent to one agent after its first control
// (past step 0, whose first renewal waits 5 minutes) is lost until that agent,
// after 2 s of waiting, renews its state readers; or every body from its 5th
// on until it renews its body reader. Only the renewal ends the
// blackout, so the run completes only if the renewal happens and the
// writers answer the fresh match.
struct Blackout {
  Topic topic;
  std::string renewal_log;  // what the agent logs as it renews
};

void PrintTo(const Blackout& b, std::ostream* os) { *os << transport::topic_name(b.topic); }

class Renewal : public ::testing::TestWithParam<Blackout> {};

TEST_P(Renewal, RenewedReadersEndABlackout) {
  const fs::path dir = scratch_dir();
  const RunModel s = sine(kAgents, 30);
  write_sim_reference(s, Law::MultiCom, dir / "sim");
  const int target = busiest_agent(s, Law::MultiCom);
  const std::string body_topic = transport::dds_topic_name(Topic::Body, "a" + std::to_string(target));

  std::atomic<bool> armed{false}, renewed{false}, past_step_0{false};
  std::string reader;  // written before `armed` is set
  const std::string renewal = "agent " + std::to_string(target) + ": ";
  LogCapture log([&](const std::string& m) {
    if (m.rfind(renewal, 0) == 0 && m.find(GetParam().renewal_log) != std::string::npos) renewed = true;
  });
  LossModel loss;
  loss.drop = [&](const DeliveryInfo& d) {
    if (renewed.load() || !armed.load()) return false;
    if (d.topic == Topic::Control && d.writer_participant == reader) past_step_0 = true;
    if (d.topic != GetParam().topic) return false;
    return d.topic == Topic::Body ? d.dds_topic == body_topic && d.sample_index >= 4
                                  : past_step_0.load() && d.reader_participant == reader;
  };
  InProcessRun run(s, world_options(dir / "run", Law::MultiCom), {}, loss);
  run.start_world();
  for (int i = 0; i < kAgents; ++i) run.start_agent();
  ASSERT_TRUE(InProcessRun::wait_until([&] { return run.agents_with_id() == kAgents; }, 30s));
  reader = run.participant_of(target);
  armed = true;
  run.wait();

  expect_clean_end(run, kAgents);
  EXPECT_TRUE(renewed.load()) << "agent " << target << " never logged '" << GetParam().renewal_log << "'";
  EXPECT_GT(run.bus().stats().samples_lost, 0u);
  expect_equal_outputs(dir / "sim", dir / "run");
  expect_complete_without_misses(dir / "run", kAgents);
}

INSTANTIATE_TEST_SUITE_P(Readers, Renewal,
                         ::testing::Values(Blackout{Topic::State, "renewing the state readers"},
                                           Blackout{Topic::Body, "renewing the body reader"}),
                         [](const auto& info) { return info.param.topic == Topic::State ? "State" : "Body"; });

}  // namespace
}  // namespace flocktrack::runtime_test
