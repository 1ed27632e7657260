// RunRecorder on a synthetic run whose numbers are known: metrics.csv rows,
// summary.json statistics, final_state.csv and record.pb frames, including a
// record truncated mid-frame.
#include "flocktrack/io/run_recorder.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "flocktrack/common/run_model.hpp"
#include "flocktrack/io/scenario.hpp"
#include "flocktrack/io/state_csv.hpp"
#include "record_reader.hpp"
#include "test_files.hpp"

namespace flocktrack::io {
namespace {

using namespace flocktrack::testing_files;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream s(text);
  for (std::string line; std::getline(s, line);) out.push_back(line);
  return out;
}

// 10 steps of 3 agents; err at step k is k (so the last 30% = steps 8, 9, 10:
// mean 9, max 10), min pair distance 20 − k.
struct SyntheticRun {
  RunModel scenario;
  std::vector<AgentState> agents;
  std::filesystem::path dir;
  JsonObject summary;

  explicit SyntheticRun(std::filesystem::path out) : dir(std::move(out)) {
    scenario = parse_scenario(read_text(scenario_path("sine")), source_dir());
    scenario.agents = 3;
    scenario.steps = 10;
    agents = {{0, Vec(1, 2, 0), Vec(0.1, 0, 0)}, {1, Vec(3, 4, 0), Vec::Zero()}, {2, Vec(5, 6, 0), Vec(0, -1, 0)}};
    RecorderOptions options;
    options.snapshot_every = 4;
    RunRecorder rec(dir, scenario, Law::SingleCom, options);
    FlockMetrics m;
    m.min_pair_dist = 25;
    rec.record_initial(agents, m);
    for (int k = 1; k <= 10; ++k) {
      for (auto& a : agents) a.q.x() += 0.5;
      m.com = Vec(k, 2 * k, 0);
      m.err = k;
      m.min_pair_dist = 20 - k;
      m.components = 1;
      m.largest_component = 3;
      m.min_obstacle_clearance = 100 - k;
      rec.record_step(k, k * scenario.dt, m, Vec(0, k, 0), agents);
    }
    rec.summary_extras().integer("neighbour_misses", 0);
    summary = rec.finish(agents, true, "", 1.25);
  }
};

TEST(RunRecorder, MetricsCsv) {
  const SyntheticRun run(scratch_dir());
  const auto lines = lines_of(read_text(run.dir / "metrics.csv"));
  ASSERT_EQ(lines.size(), 11u);  // header + one row per step
  EXPECT_EQ(lines[0], "t,com_x,com_y,target_x,target_y,err,min_pair_dist,components,min_obstacle_clearance");
  // step 1: t = 0.002, com (1,2), target (0,1), err 1, min pair 19, 1 component, clearance 99
  EXPECT_EQ(lines[1], "0.002,1,2,0,1,1,19,1,99");
  EXPECT_EQ(lines[10], "0.02,10,20,0,10,10,10,1,90");
}

TEST(RunRecorder, SummaryJson) {
  const SyntheticRun run(scratch_dir());
  const std::string json = read_text(run.dir / "summary.json");
  // last 30% of 10 steps = steps 8..10: mean (8 + 9 + 10)/3 = 9, max 10; final 10
  EXPECT_NE(json.find("\"err_mean_last30\": 9,"), std::string::npos) << json;
  EXPECT_NE(json.find("\"err_max_last30\": 10,"), std::string::npos) << json;
  EXPECT_NE(json.find("\"err_final\": 10,"), std::string::npos) << json;
  // min over the initial state (25) and the steps (19 … 10): 10. After 1 s: no sample → null
  EXPECT_NE(json.find("\"min_pair_dist\": 10,"), std::string::npos) << json;
  EXPECT_NE(json.find("\"min_pair_dist_after_1s\": null,"), std::string::npos) << json;
  EXPECT_NE(json.find("\"components_final\": 1,"), std::string::npos) << json;
  EXPECT_NE(json.find("\"largest_component_final\": 3,"), std::string::npos) << json;
  EXPECT_NE(json.find("\"gap_count\": 0,"), std::string::npos) << json;  // nobody crossed
  EXPECT_NE(json.find("\"steps\": 10,"), std::string::npos) << json;
  EXPECT_NE(json.find("\"wall_s\": 1.25"), std::string::npos) << json;
  EXPECT_NE(json.find("\"law\": \"single\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"neighbour_misses\": 0"), std::string::npos) << json;
  EXPECT_EQ(run.summary.dump(), json);
}

TEST(RunRecorder, FinalStateAndSnapshots) {
  const SyntheticRun run(scratch_dir());
  const auto final_state = read_state_csv(run.dir / "final_state.csv", 2);
  ASSERT_EQ(final_state.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(final_state[i].q, run.agents[i].q);
    EXPECT_EQ(final_state[i].p, run.agents[i].p);
  }
  // snapshots at steps 0, 4, 8 and 10 (the last): 4 × 3 rows + header
  const auto snaps = lines_of(read_text(run.dir / "snapshots.csv"));
  EXPECT_EQ(snaps.size(), 13u);
  EXPECT_EQ(snaps[0], "step,t,id,qx,qy,px,py");
  EXPECT_EQ(snaps[1], "0,0,0,1,2,0.10000000000000001,0");
}

TEST(RunRecorder, RecordFrames) {
  const SyntheticRun run(scratch_dir());
  const Record r = read_record(read_text(run.dir / "record.pb"));
  EXPECT_FALSE(r.truncated);
  EXPECT_FALSE(r.corrupt);
  ASSERT_EQ(r.frames.size(), 12u);  // header, 10 steps, end
  ASSERT_TRUE(r.frames[0].has_header());
  EXPECT_EQ(r.frames[0].header().scenario_name(), "sine");
  EXPECT_EQ(r.frames[0].header().law(), "single");
  EXPECT_EQ(r.frames[0].header().agents(), 3u);
  EXPECT_EQ(r.frames[0].header().steps(), 10u);
  EXPECT_EQ(r.frames[0].header().dt(), 0.002);
  EXPECT_EQ(r.frames[0].header().source(), "sim");
  EXPECT_EQ(r.frames[0].header().scenario_text(), run.scenario.text);
  for (int k = 1; k <= 10; ++k) {
    ASSERT_TRUE(r.frames[k].has_step());
    const proto::StepFrame& s = r.frames[k].step();
    EXPECT_EQ(s.step(), static_cast<unsigned>(k));
    EXPECT_EQ(s.err(), k);
    ASSERT_EQ(s.com_size(), 2);
    EXPECT_EQ(s.com(1), 2 * k);
    EXPECT_EQ(s.alive(), 3u);
    // agent samples on snapshot steps (4, 8, 10) only
    EXPECT_EQ(s.agents_size(), (k == 4 || k == 8 || k == 10) ? 3 : 0) << k;
  }
  ASSERT_TRUE(r.frames[11].has_end());
  EXPECT_TRUE(r.frames[11].end().completed());
  EXPECT_EQ(r.frames[11].end().steps(), 10u);
}

TEST(RunRecorder, TruncatedRecordReadableUpToLastWholeFrame) {
  const SyntheticRun run(scratch_dir());
  const std::string bytes = read_text(run.dir / "record.pb");
  const Record whole = read_record(bytes);
  ASSERT_EQ(whole.frames.size(), 12u);
  // cut in the middle of every frame in turn
  for (std::size_t f = 1; f < whole.frame_ends.size(); ++f) {
    const std::size_t begin = whole.frame_ends[f - 1], end = whole.frame_ends[f];
    for (std::size_t cut : {begin + 1, (begin + end) / 2, end - 1}) {
      const Record r = read_record(bytes.substr(0, cut));
      EXPECT_TRUE(r.truncated) << "cut at " << cut;
      EXPECT_FALSE(r.corrupt);
      ASSERT_EQ(r.frames.size(), f) << "cut at " << cut;
      EXPECT_EQ(r.frames.back().SerializeAsString(), whole.frames[f - 1].SerializeAsString());
    }
  }
}

TEST(RunRecorder, UnwritableFolder) {
  const auto dir = scratch_dir();
  write_text(dir / "file", "x");
  const RunModel s = parse_scenario(read_text(scenario_path("sine")), source_dir());
  EXPECT_THROW(RunRecorder(dir / "file" / "sub", s, Law::MultiCom, {}), std::runtime_error);
}

}  // namespace
}  // namespace flocktrack::io
