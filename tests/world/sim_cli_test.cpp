// `flocktrack sim` end to end: exit codes and messages for bad input, and the
// output folder of a tiny run (tests/data/tiny.pbtxt: 8 agents, 100 steps)
// against the in-process Simulation, step by step.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "flocktrack/common/initial_state.hpp"
#include "flocktrack/common/run_model.hpp"
#include "flocktrack/io/scenario.hpp"
#include "flocktrack/io/state_csv.hpp"
#include "flocktrack/world/simulation.hpp"
#include "record_reader.hpp"
#include "test_files.hpp"

#ifdef FLOCKTRACK_BIN

namespace flocktrack {
// Test names and messages show the law by name.
inline void PrintTo(Law law, std::ostream* os) { *os << law_name(law); }
}  // namespace flocktrack

namespace flocktrack::world {
namespace {

using namespace flocktrack::testing_files;

struct Result {
  int exit_code = -1;
  std::string out, err;
};

std::string quoted(const std::string& s) { return "'" + s + "'"; }

// Runs `flocktrack <args>` with stdout/stderr captured in files of `dir`.
Result run(const std::filesystem::path& dir, const std::string& args) {
  const auto out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = quoted(FLOCKTRACK_BIN) + " " + args + " >" + quoted(out) + " 2>" + quoted(err);
  const int status = std::system(cmd.c_str());
  Result r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_text(out);
  r.err = read_text(err);
  return r;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream s(text);
  for (std::string line; std::getline(s, line);) out.push_back(line);
  return out;
}

std::filesystem::path tiny_path() { return source_dir() / "tests/data/tiny.pbtxt"; }

TEST(SimCli, Help) {
  const auto dir = scratch_dir();
  const Result r = run(dir, "sim --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_HAS(r.out, "usage: flocktrack sim");
  EXPECT_HAS(r.out, "--scenario FILE");
  EXPECT_HAS(r.out, "--law LAW");
}

TEST(SimCli, BadScenarioExits2WithTheMessage) {
  const auto dir = scratch_dir();
  const std::string sine = read_text(scenario_path("sine"));
  struct Case {
    std::string from, to, message;
  };
  const Case cases[] = {
      {"a: 5 b: 5", "a: 6 b: 5", "lattice.a must be > 0 and <= lattice.b, got a=6 b=5"},
      {"dt: 0.002", "dt: nan", "dt must be a finite number, got nan"},
      {"dt: 0.002", "dt: 0", "dt must be > 0, got 0"},
      {"radius: 24", "radius: -24", "obstacles[0].radius must be > 0, got -24"},
      {"agents: 120", "agents: 0", "agents must be >= 1, got 0"},
      {"dt: 0.002", "dt: 0.002\nwind: 3", "wind"},
  };
  int k = 0;
  for (const Case& c : cases) {
    const auto file = dir / ("bad" + std::to_string(k++) + ".pbtxt");
    write_text(file, replaced(sine, c.from, c.to));
    const Result r = run(dir, "sim --scenario " + quoted(file) + " --out " + quoted(dir / "out"));
    EXPECT_EQ(r.exit_code, 2) << c.message;
    EXPECT_HAS(r.err, c.message);
    EXPECT_HAS(r.err, file.string());
    EXPECT_FALSE(std::filesystem::exists(dir / "out")) << "no output folder for a bad scenario";
  }
  const Result missing = run(dir, "sim --scenario " + quoted(dir / "missing.pbtxt"));
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_HAS(missing.err, "cannot open scenario file");
}

TEST(SimCli, UsageErrorsExit2) {
  const auto dir = scratch_dir();
  EXPECT_EQ(run(dir, "sim").exit_code, 2);  // --scenario is required
  const Result law = run(dir, "sim --scenario " + quoted(tiny_path()) + " --law best");
  EXPECT_EQ(law.exit_code, 2);
  EXPECT_HAS(law.err, "--law must be nocom, single, multi or consensus, got 'best'");
  const Result steps = run(dir, "sim --scenario " + quoted(tiny_path()) + " --steps 101");
  EXPECT_EQ(steps.exit_code, 2);
  EXPECT_HAS(steps.err, "--steps must be <= the scenario's 100 steps, got 101");
  EXPECT_EQ(run(dir, "sim --bogus").exit_code, 2);
}

TEST(SimCli, InitialWithBadIdsExits2) {
  const auto dir = scratch_dir();
  write_text(dir / "gap.csv", "id,qx,qy,px,py\n0,1,2,0,0\n2,5,5,0,0\n");
  const Result r = run(dir, "sim --scenario " + quoted(tiny_path()) + " --initial " + quoted(dir / "gap.csv") +
                                " --out " + quoted(dir / "out"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_HAS(r.err, "ids must be 0..1, got 2");
  write_text(dir / "twice.csv", "id,qx,qy,px,py\n0,1,2,0,0\n0,5,5,0,0\n");
  const Result t = run(dir, "sim --scenario " + quoted(tiny_path()) + " --initial " + quoted(dir / "twice.csv"));
  EXPECT_EQ(t.exit_code, 2);
  EXPECT_HAS(t.err, "id 0 appears twice");
  // --agents disagreeing with the file
  write_text(dir / "ok.csv", "id,qx,qy,px,py\n0,1,2,0,0\n1,5,5,0,0\n");
  const Result a = run(dir, "sim --scenario " + quoted(tiny_path()) + " --initial " + quoted(dir / "ok.csv") +
                                " --agents 3");
  EXPECT_EQ(a.exit_code, 2);
  EXPECT_HAS(a.err, "--agents 3 disagrees with the 2 agents");
}

// The in-process reference of the tiny run: metrics rows formatted as the
// recorder formats them, and the final state.
struct Reference {
  std::vector<std::string> rows;
  std::vector<AgentState> final_state;
};

Reference reference_run(const RunModel& s, Law law, std::vector<AgentState> initial) {
  Simulation sim(s, law, std::move(initial));
  Reference ref;
  for (int k = 1; k <= s.steps; ++k) {
    sim.step();
    const FlockMetrics m = sim.metrics();
    const Vec target = s.target->position(sim.time());
    char buf[512];
    std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d,%.17g", sim.time(), m.com.x(),
                  m.com.y(), target.x(), target.y(), m.err, m.min_pair_dist, m.components, m.min_obstacle_clearance);
    ref.rows.push_back(buf);
  }
  ref.final_state.assign(sim.agents().begin(), sim.agents().end());
  return ref;
}

class SimCliTinyRun : public ::testing::TestWithParam<Law> {};

TEST_P(SimCliTinyRun, OutputFolderMatchesTheSimulation) {
  const Law law = GetParam();
  const auto dir = scratch_dir();
  const auto out = dir / "run";
  const Result r = run(dir, "sim --scenario " + quoted(tiny_path()) + " --law " + std::string(law_name(law)) +
                                " --out " + quoted(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_HAS(r.out, "100 steps of 8 agents");

  const RunModel s = io::load_scenario_file(tiny_path());
  const Reference ref = reference_run(s, law, random_initial_state(s.agents, s.dimensions, s.seed, s.box_lo, s.box_hi));

  // metrics.csv: exact header, one row per step, equal to the Simulation's metrics
  const auto lines = lines_of(read_text(out / "metrics.csv"));
  ASSERT_EQ(lines.size(), 101u);
  EXPECT_EQ(lines[0], "t,com_x,com_y,target_x,target_y,err,min_pair_dist,components,min_obstacle_clearance");
  for (int k = 1; k <= 100; ++k) EXPECT_EQ(lines[k], ref.rows[k - 1]) << "step " << k;

  // summary.json: every key
  const std::string json = read_text(out / "summary.json");
  for (const char* key : {"err_mean_last30", "err_max_last30", "err_final", "min_pair_dist", "min_pair_dist_after_1s",
                          "components_final", "largest_component_final", "gap_count", "steps", "wall_s"})
  {
    std::string needle = "\"";  // (built by append: GCC 12 warns falsely on "\"" + std::string)
    needle.append(key).append("\": ");
    EXPECT_HAS(json, needle);
  }
  EXPECT_HAS(json, "\"steps\": 100,");
  EXPECT_HAS(json, "\"gap_count\": 0,");
  EXPECT_HAS(json, "\"law\": \"" + std::string(law_name(law)) + "\"");
  EXPECT_HAS(json, "\"completed\": true");

  // final_state.csv bit-equal to the Simulation's state
  const auto final_state = io::read_state_csv(out / "final_state.csv", 2);
  ASSERT_EQ(final_state.size(), ref.final_state.size());
  for (std::size_t i = 0; i < final_state.size(); ++i) {
    EXPECT_EQ(final_state[i].id, ref.final_state[i].id);
    EXPECT_EQ(final_state[i].q, ref.final_state[i].q) << i;
    EXPECT_EQ(final_state[i].p, ref.final_state[i].p) << i;
  }

  // record.pb: header, 100 step frames, end; and readable when cut mid-frame
  const std::string bytes = read_text(out / "record.pb");
  const Record rec = read_record(bytes);
  EXPECT_FALSE(rec.truncated);
  EXPECT_FALSE(rec.corrupt);
  ASSERT_EQ(rec.frames.size(), 102u);
  ASSERT_TRUE(rec.frames.front().has_header());
  EXPECT_EQ(rec.frames.front().header().scenario_name(), "tiny");
  EXPECT_EQ(rec.frames.front().header().law(), law_name(law));
  EXPECT_EQ(rec.frames.front().header().steps(), 100u);
  for (int k = 1; k <= 100; ++k) {
    ASSERT_TRUE(rec.frames[k].has_step()) << k;
    EXPECT_EQ(rec.frames[k].step().step(), static_cast<unsigned>(k));
    EXPECT_EQ(rec.frames[k].step().alive(), 8u);
  }
  // the last step carries every agent's final state
  const proto::StepFrame& last = rec.frames[100].step();
  ASSERT_EQ(last.agents_size(), 8);
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(last.agents(i).q(0), ref.final_state[i].q.x());
    EXPECT_EQ(last.agents(i).p(1), ref.final_state[i].p.y());
  }
  ASSERT_TRUE(rec.frames.back().has_end());
  EXPECT_TRUE(rec.frames.back().end().completed());

  const std::size_t mid = (rec.frame_ends[49] + rec.frame_ends[50]) / 2;  // inside frame 50
  const Record cut = read_record(bytes.substr(0, mid));
  EXPECT_TRUE(cut.truncated);
  ASSERT_EQ(cut.frames.size(), 50u);
  EXPECT_EQ(cut.frames.back().step().step(), 49u);
}

INSTANTIATE_TEST_SUITE_P(Laws, SimCliTinyRun, ::testing::Values(Law::NoCom, Law::SingleCom, Law::MultiCom),
                         [](const auto& info) { return std::string(law_name(info.param)); });

TEST(SimCli, InitialStateFileRun) {
  // --initial: the run starts from the file and matches the Simulation from it.
  const auto dir = scratch_dir();
  const RunModel s = io::load_scenario_file(tiny_path());
  auto initial = random_initial_state(5, 2, 7, 0, 20);
  for (auto& a : initial) a.p = Vec(1, -1, 0);
  io::write_state_csv(dir / "init.csv", initial, 2);
  const Result r = run(dir, "sim --scenario " + quoted(tiny_path()) + " --law single --steps 40 --initial " +
                                quoted(dir / "init.csv") + " --out " + quoted(dir / "run"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  RunModel short_run = s;
  short_run.steps = 40;
  short_run.agents = 5;
  const Reference ref = reference_run(short_run, Law::SingleCom, initial);
  const auto got = io::read_state_csv(dir / "run/final_state.csv", 2);
  ASSERT_EQ(got.size(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(got[i].q, ref.final_state[i].q) << i;
  EXPECT_EQ(lines_of(read_text(dir / "run/metrics.csv")).size(), 41u);
}


TEST(SimCli, InitialStateOfOverflowingSpreadStopsWithStateDiverged) {
  // A regression test: with qx = ±1e308 the neighbour grid's cell loop never ended.
  const auto dir = scratch_dir();
  write_text(dir / "huge.csv", "id,qx,qy,px,py\n0,-1e308,0,0,0\n1,1e308,0,0,0\n");
  const Result r = run(dir, "sim --scenario " + quoted(scenario_path("sine")) + " --initial " +
                                quoted(dir / "huge.csv") + " --steps 5 --out " + quoted(dir / "run"));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_HAS(r.err, "state diverged at step 0: agent 0 position qx = -1e+308 is beyond its bound (bound: |q| <= 1e+09 m)");
  const std::string summary = read_text(dir / "run/summary.json");
  EXPECT_HAS(summary, "\"completed\": false");
  EXPECT_HAS(summary, "\"reason\": \"state diverged at step 0: agent 0");
  EXPECT_HAS(summary, "\"steps\": 0,");
  const Record rec = read_record(read_text(dir / "run/record.pb"));
  EXPECT_FALSE(rec.truncated);
  ASSERT_EQ(rec.frames.size(), 2u);  // header, end
  EXPECT_FALSE(rec.frames.back().end().completed());
}

TEST(SimCli, RunawayStateStopsAtTheLastGoodStep) {
  // One agent 4e8 m from the target: the tracking feedback −c1_mt·(q − q_mt)
  // kicks it to −8.8e5 m/s at step 1 (inside the bound) and −1.76e6 m/s at
  // step 2 (past it). Step 1 is the last good one.
  const auto dir = scratch_dir();
  write_text(dir / "runaway.csv", "id,qx,qy,px,py\n0,400000000,10,0,0\n");
  const Result r = run(dir, "sim --scenario " + quoted(tiny_path()) + " --law nocom --initial " +
                                quoted(dir / "runaway.csv") + " --snapshot-every 1 --out " + quoted(dir / "run"));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_HAS(r.err, "state diverged at step 2: agent 0 velocity px = -1756303.8");
  const std::string summary = read_text(dir / "run/summary.json");
  EXPECT_HAS(summary, "\"completed\": false");
  EXPECT_HAS(summary, "\"reason\": \"state diverged at step 2");
  EXPECT_HAS(summary, "\"steps\": 1,");
  EXPECT_EQ(lines_of(read_text(dir / "run/metrics.csv")).size(), 2u);  // header, step 1
  const auto final_state = io::read_state_csv(dir / "run/final_state.csv", 2);  // the state after step 1
  ASSERT_EQ(final_state.size(), 1u);
  EXPECT_GT(final_state[0].p.x(), -1e6);
  const auto snapshots = lines_of(read_text(dir / "run/snapshots.csv"));
  ASSERT_EQ(snapshots.size(), 3u);  // header, steps 0 and 1
  EXPECT_EQ(snapshots.back().substr(0, 2), "1,");
  const Record rec = read_record(read_text(dir / "run/record.pb"));
  EXPECT_FALSE(rec.truncated);
  ASSERT_EQ(rec.frames.size(), 3u);  // header, step 1, end
  EXPECT_EQ(rec.frames[1].step().step(), 1u);
  EXPECT_FALSE(rec.frames.back().end().completed());
  EXPECT_EQ(rec.frames.back().end().steps(), 1u);
}


TEST(RecordCli, WholeTruncatedAndGarbage) {
  // Nothing used to read record.pb; an all-zero file must not pass as a record.
  const auto dir = scratch_dir();
  ASSERT_EQ(run(dir, "sim --scenario " + quoted(tiny_path()) + " --out " + quoted(dir / "run")).exit_code, 0);
  const Result whole = run(dir, "record " + quoted(dir / "run"));
  EXPECT_EQ(whole.exit_code, 0) << whole.err;
  EXPECT_HAS(whole.out, "record.pb: whole");
  EXPECT_HAS(whole.out, "frames: 102 whole (100 steps, 0 dropped, end)");
  EXPECT_HAS(whole.out, "steps:  1 .. 100");
  EXPECT_HAS(whole.out, "end:    completed");
  EXPECT_HAS(whole.out, "agents: 8 at the start, 8 alive at step 100");

  const std::string bytes = read_text(dir / "run/record.pb");
  const Record rec = read_record(bytes);
  write_text(dir / "cut.pb", bytes.substr(0, (rec.frame_ends[40] + rec.frame_ends[41]) / 2));  // inside step 41
  const Result cut = run(dir, "record " + quoted(dir / "cut.pb"));
  EXPECT_EQ(cut.exit_code, 1) << cut.err;
  EXPECT_HAS(cut.out, "truncated (frame 42 (byte " + std::to_string(rec.frame_ends[40]) + ") is cut");
  EXPECT_HAS(cut.out, "stops after step 40");
  EXPECT_HAS(cut.out, "end:    none: the record stops after step 40");
  const Result json = run(dir, "record --json " + quoted(dir / "cut.pb"));
  EXPECT_EQ(json.exit_code, 1);
  EXPECT_HAS(json.out, "\"interaction_range\": 9,");
  EXPECT_HAS(json.out, "\"completed\": false,");
  EXPECT_HAS(json.out, "\"steps\": 40,");

  write_text(dir / "zero.pb", std::string(1000, '\0'));
  const Result zero = run(dir, "record " + quoted(dir / "zero.pb"));
  EXPECT_EQ(zero.exit_code, 2);
  EXPECT_HAS(zero.err, "is not a run record: frame 1 (byte 0): an empty frame");
  EXPECT_EQ(run(dir, "record").exit_code, 2);
  EXPECT_EQ(run(dir, "record --help").exit_code, 0);
}


TEST(ReportCli, ACrashedRunsFolderWithoutSummaryIsReportedWhereItStops) {
  // A world killed mid-run leaves no summary.json and cut files;
  // `flocktrack report` refused the folder. It reads the run from record.pb.
  const auto dir = scratch_dir();
  const auto run_dir = dir / "run";
  ASSERT_EQ(run(dir, "sim --scenario " + quoted(tiny_path()) + " --snapshot-every 10 --out " + quoted(run_dir)).exit_code, 0);
  std::filesystem::remove(run_dir / "summary.json");
  const std::string bytes = read_text(run_dir / "record.pb");
  const Record rec = read_record(bytes);
  write_text(run_dir / "record.pb", bytes.substr(0, rec.frame_ends[60] + 3));  // step 60 whole, then a cut frame
  const std::string metrics = read_text(run_dir / "metrics.csv");
  std::size_t end = 0;
  for (int line = 0; line <= 60; ++line) end = metrics.find('\n', end) + 1;
  write_text(run_dir / "metrics.csv", metrics.substr(0, end + 10));  // header, steps 1..60, a cut line
  const Result r = run(dir, "report " + quoted(run_dir) + " --out " + quoted(dir / "report"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_HAS(r.err, "no summary.json (a crashed run?): the run is read from record.pb");
  EXPECT_HAS(r.err, "metrics.csv: the last line is cut");
  EXPECT_HAS(r.err, "stops after step 60; metrics.csv stops at t = 0.12 s (step 60)");
  EXPECT_TRUE(std::filesystem::exists(dir / "report/error_tiny.png"));
  EXPECT_HAS(read_text(dir / "report/report.md"), "incomplete run (completed: false)");
}

}  // namespace
}  // namespace flocktrack::world

#endif  // FLOCKTRACK_BIN
