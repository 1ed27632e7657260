// Writes a run's output folder, the same for `flocktrack sim` and the
// distributed world:
//   metrics.csv      one row per step, %.17g
//   snapshots.csv    every agent's state every `snapshot_every` steps
//   record.pb        length-delimited protobuf frames
//   summary.json     written by finish()
//   final_state.csv  written by finish()
// Each step's rows and frame are written whole as it is recorded (one
// write(2) per file, AppendFile), so after a crash every file is whole up to
// the last recorded step: no lag, no torn line.
#pragma once

#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "flocktrack/common/flock_metrics.hpp"
#include "flocktrack/common/run_model.hpp"
#include "flocktrack/io/append_file.hpp"
#include "flocktrack/io/json.hpp"

namespace flocktrack::io {

struct RecorderOptions {
  std::string source = "sim";  // "sim" or "world"
  std::string dds;             // backend name for distributed runs
  int snapshot_every = 50;     // steps between snapshots; 0 = first and last only
};

// Per-step facts only a distributed run has.
struct StepExtras {
  int alive = -1;             // -1: not applicable (all agents)
  int neighbour_misses = 0;
  double step_wall_s = 0.0;
};

// The first fields of summary.json: what was run (scenario, law, agents,
// seed, dimensions, dt, interaction_range, obstacles, gap_time).
JsonObject run_description(const RunModel& scenario, const std::string& law, const std::string& source,
                           const std::string& dds);

class RunRecorder {
 public:
  // Creates dir if needed. Throws std::runtime_error if it cannot write there.
  RunRecorder(const std::filesystem::path& dir, const RunModel& scenario, Law law, RecorderOptions options);
  ~RunRecorder();
  RunRecorder(const RunRecorder&) = delete;
  RunRecorder& operator=(const RunRecorder&) = delete;

  // The state before step 1 (t = 0).
  void record_initial(std::span<const AgentState> agents, const FlockMetrics& metrics);
  // The state after `step` steps (t = step·dt). `agents` in ascending id.
  void record_step(int step, double t, const FlockMetrics& metrics, const Vec& target_q,
                   std::span<const AgentState> agents, const StepExtras& extras = {});
  void record_dropped(int id, int step, const std::string& reason);

  // Extra summary fields (neighbour_misses, load headlines, ...).
  JsonObject& summary_extras() { return extras_; }

  // Writes summary.json and final_state.csv, the record's end frame. Returns the summary.
  JsonObject finish(std::span<const AgentState> final_agents, bool completed, const std::string& reason,
                    double wall_s);

  const std::filesystem::path& dir() const { return dir_; }

 private:
  void write_frame(const std::string& bytes);
  void write_snapshot(int step, double t, std::span<const AgentState> agents);
  bool is_snapshot_step(int step) const;

  std::filesystem::path dir_;
  const RunModel scenario_;  // a copy: no caller's scenario has to outlive the recorder
  Law law_;
  RecorderOptions options_;
  AppendFile metrics_;
  AppendFile snapshots_;
  AppendFile record_;
  GapCounter gap_;
  std::vector<AgentState> previous_;  // positions one step back, for the gap counter
  std::vector<double> t_, err_, min_pair_;
  int last_snapshot_step_ = -1;
  int components_final_ = 0, largest_final_ = 0;
  int steps_recorded_ = 0;
  JsonObject extras_;
};

}  // namespace flocktrack::io
