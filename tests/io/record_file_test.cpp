// After a crash every output file is whole up to the last
// recorded step (metrics.csv lagged record.pb by up to 256 steps and ended in
// a torn line), and check_record tells a whole record, a crashed run's
// truncated one and a file that is not a record (an all-zero file read as
// 1,000 valid empty frames).
#include "flocktrack/io/record_file.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "flocktrack/common/run_model.hpp"
#include "flocktrack/io/run_recorder.hpp"
#include "flocktrack/io/scenario.hpp"
#include "record.pb.h"
#include "record_reader.hpp"
#include "test_files.hpp"

namespace flocktrack::io {
namespace {

using namespace flocktrack::testing_files;
using Status = RecordCheck::Status;

std::size_t line_count(const std::string& text) {
  std::size_t n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

RunModel small_scenario(int agents, int steps) {
  RunModel s = parse_scenario(read_text(scenario_path("sine")), source_dir());
  s.agents = agents;
  s.steps = steps;
  return s;
}

std::vector<AgentState> flock(int n) {
  std::vector<AgentState> agents(n);
  for (int i = 0; i < n; ++i) agents[i] = {i, Vec(i, 2 * i, 0), Vec(0.5, 0, 0)};
  return agents;
}

TEST(RunRecorderCrash, EveryFileIsWholeAfterEachStep) {
  // What a SIGKILL after step k leaves: the files as they are on disk while
  // the recorder is still open. 300 steps, past the old 256-step flush.
  const auto dir = scratch_dir();
  const RunModel s = small_scenario(200, 300);  // 200 agents: a snapshot is ~13 KiB, past stdio's buffer
  RecorderOptions options;
  options.snapshot_every = 7;
  RunRecorder rec(dir, s, Law::MultiCom, options);
  auto agents = flock(200);
  FlockMetrics m;
  rec.record_initial(agents, m);
  int snapshots = 1;
  for (int k = 1; k <= 300; ++k) {
    for (auto& a : agents) a.q.x() += 0.001;
    m.err = k;
    rec.record_step(k, k * s.dt, m, Vec(0, k, 0), agents);
    snapshots += k % 7 == 0 || k == 300;  // and the last step
    if (k % 50 != 0 && k != 1 && k != 299) continue;
    const std::string metrics = read_text(dir / "metrics.csv"), snap = read_text(dir / "snapshots.csv");
    ASSERT_EQ(line_count(metrics), 1u + k) << "metrics.csv after step " << k;
    EXPECT_EQ(metrics.back(), '\n');
    ASSERT_EQ(line_count(snap), 1u + 200u * snapshots) << "snapshots.csv after step " << k;
    EXPECT_EQ(snap.back(), '\n');
    const RecordCheck r = check_record(dir / "record.pb");
    EXPECT_EQ(r.status, Status::Truncated);
    EXPECT_EQ(r.last_step, k);
    EXPECT_EQ(r.problem, "no end frame: stops after step " + std::to_string(k));
  }
  rec.finish(agents, true, "", 1.0);
  EXPECT_EQ(check_record(dir / "record.pb").status, Status::Whole);
  EXPECT_FALSE(std::filesystem::exists(dir / "summary.json.partial"));
  EXPECT_HAS(read_text(dir / "summary.json"), "\"completed\": true");
}

// A whole record of `steps` steps, one agent dropped at step 2.
std::string whole_record(const std::filesystem::path& dir, int steps) {
  const RunModel s = small_scenario(3, steps);
  {
    RunRecorder rec(dir, s, Law::SingleCom, {});
    auto agents = flock(3);
    FlockMetrics m;
    rec.record_initial(agents, m);
    for (int k = 1; k <= steps; ++k) {
      if (k == 2) {
        rec.record_dropped(1, 2, "killed");
        agents.erase(agents.begin() + 1);
      }
      rec.record_step(k, k * s.dt, m, Vec(0, k, 0), agents);
    }
    rec.finish(agents, true, "", 1.0);
  }
  return read_text(dir / "record.pb");
}

RecordCheck check_bytes(const std::filesystem::path& dir, const std::string& bytes) {
  write_text(dir / "probe.pb", bytes);
  return check_record(dir / "probe.pb");
}

TEST(CheckRecord, AWholeRecord) {
  const auto dir = scratch_dir();
  whole_record(dir, 5);
  const RecordCheck r = check_record(dir / "record.pb");
  EXPECT_EQ(r.status, Status::Whole) << r.problem;
  EXPECT_EQ(r.frames, 1 + 5 + 1 + 1);
  EXPECT_EQ(r.step_frames, 5);
  EXPECT_EQ(r.first_step, 1);
  EXPECT_EQ(r.last_step, 5);
  EXPECT_EQ(r.agents, 3);
  EXPECT_EQ(r.alive_at_last_step, 2);
  EXPECT_EQ(r.dropped_ids, std::vector<int>{1});
  EXPECT_TRUE(r.has_end);
  EXPECT_TRUE(r.completed);
  EXPECT_EQ(r.scenario_name, "sine");
  EXPECT_EQ(r.law, "single");
  EXPECT_EQ(r.valid_bytes, r.file_bytes);
}

TEST(CheckRecord, CutAnywhereIsTruncatedAtTheLastWholeFrame) {
  const auto dir = scratch_dir();
  const std::string bytes = whole_record(dir, 5);
  const testing_files::Record frames = read_record(bytes);
  const std::size_t header_end = frames.frame_ends[0];
  for (std::size_t cut = header_end; cut < bytes.size(); ++cut) {
    const RecordCheck r = check_bytes(dir, bytes.substr(0, cut));
    ASSERT_EQ(r.status, Status::Truncated) << "cut at " << cut << ": " << r.problem;
    // valid up to the last frame end at or before the cut
    std::size_t last_end = 0;
    for (std::size_t e : frames.frame_ends)
      if (e <= cut) last_end = e;
    EXPECT_EQ(r.valid_bytes, last_end) << cut;
    EXPECT_HAS(r.problem, "stops after step " + std::to_string(r.last_step));
  }
  // inside the header: not a record yet
  for (std::size_t cut = 1; cut < header_end; cut += 7)
    EXPECT_EQ(check_bytes(dir, bytes.substr(0, cut)).status, Status::NotARecord) << cut;
}

TEST(CheckRecord, AnAllZeroFileIsNotARecord) {
  // Before: 1,000 zero bytes read as 1,000 valid empty frames.
  const auto dir = scratch_dir();
  const RecordCheck r = check_bytes(dir, std::string(1000, '\0'));
  EXPECT_EQ(r.status, Status::NotARecord);
  EXPECT_EQ(r.problem, "frame 1 (byte 0): an empty frame (no header, step, drop or end)");
  EXPECT_EQ(r.frames, 0);
  EXPECT_EQ(check_bytes(dir, "").problem, "empty: no header frame");
  // zeros after a whole record's frames are not a record either
  const std::string bytes = whole_record(dir, 3);
  const testing_files::Record frames = read_record(bytes);
  const RecordCheck tail = check_bytes(dir, bytes.substr(0, frames.frame_ends[2]) + std::string(64, '\0'));
  EXPECT_EQ(tail.status, Status::NotARecord);
  EXPECT_HAS(tail.problem, "frame 4 (byte " + std::to_string(frames.frame_ends[2]) + "): an empty frame");
}

std::string framed(const proto::Frame& f) {
  std::string body = f.SerializeAsString(), out;
  std::uint32_t n = static_cast<std::uint32_t>(body.size());
  do {
    out += static_cast<char>((n & 0x7f) | (n > 0x7f ? 0x80 : 0));
    n >>= 7;
  } while (n);
  return out + body;
}

TEST(CheckRecord, FramesOutOfOrderAreNotARecord) {
  const auto dir = scratch_dir();
  proto::Frame header, step1, step3, end;
  header.mutable_header()->set_scenario_name("x");
  step1.mutable_step()->set_step(1);
  step3.mutable_step()->set_step(3);
  end.mutable_end()->set_completed(true);
  EXPECT_EQ(check_bytes(dir, framed(header) + framed(step1) + framed(end)).status, Status::Whole);
  EXPECT_HAS(check_bytes(dir, framed(step1)).problem, "frame 1 (byte 0): the first frame is not a header");
  EXPECT_HAS(check_bytes(dir, framed(header) + framed(header)).problem, "a second header");
  EXPECT_HAS(check_bytes(dir, framed(header) + framed(step1) + framed(step3)).problem, "step 3 after step 1");
  EXPECT_HAS(check_bytes(dir, framed(header) + framed(end) + framed(step1)).problem, "bytes after the end frame");
  EXPECT_HAS(check_bytes(dir, framed(header) + "\xff\xff\xff\xff\x0f").problem, "more than any frame");
  EXPECT_EQ(check_bytes(dir, framed(header) + "\x03\xff\xff\xff").status, Status::NotARecord);  // not a frame
  EXPECT_HAS(check_record(dir / "missing.pb").problem, "cannot open");
}

}  // namespace
}  // namespace flocktrack::io
