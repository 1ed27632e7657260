// flocktrack target: an external target source for a world run with
// --target-from-topic. Publishes the scenario's own motion (or a CSV of
// t,x,y[,z],vx,vy[,vz], one row per step from step 0) as TargetSamples on
// ft_target, step by step: at most kAhead steps past the step the world's
// RunStatus reports, so the topic's keep-last history (topics.hpp) holds
// every sample the world has not taken yet.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "flocktrack/common/run_model.hpp"
#include "flocktrack/io/cli.hpp"
#include "flocktrack/io/read_file.hpp"
#include "flocktrack/io/scenario.hpp"
#include "flocktrack/io/stop_signal.hpp"
#include "flocktrack/target/motion.hpp"
#include "flocktrack/transport/backend.hpp"
#include "flocktrack/transport/domain_ports.hpp"

namespace flocktrack::cli {
namespace {

using Clock = std::chrono::steady_clock;
constexpr std::uint32_t kAhead = 32;  // < the ft_target depth (64) minus one

struct Sample {
  double t = 0.0;
  transport::Vec3 q{}, p{};
};

// The built-in motion at t = k·dt, exactly as the world computes it
// (Simulation::target_now: state_at(motion, step·dt, dt)).
std::vector<Sample> motion_samples(const RunModel& s, int steps) {
  std::vector<Sample> out;
  for (int k = 0; k <= steps; ++k) {
    const double t = k * s.dt;
    const TargetState st = target::state_at(*s.target, t, s.dt);
    out.push_back({t, {st.q.x(), st.q.y(), st.q.z()}, {st.p.x(), st.p.y(), st.p.z()}});
  }
  return out;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    std::string cell = line.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    while (!cell.empty() && (cell.back() == '\r' || cell.back() == ' ')) cell.pop_back();
    while (!cell.empty() && cell.front() == ' ') cell.erase(cell.begin());
    cells.push_back(cell);
    if (comma == std::string::npos) return cells;
    start = comma + 1;
  }
}

// Rows t,x,y[,z],vx,vy[,vz]: row k is step k, its t within dt/2 of k·dt.
// Errors name the file, line and column, never the file's contents.
std::vector<Sample> csv_samples(const std::string& path, int dimensions, double dt, int steps) {
  std::istringstream lines;
  try {
    lines.str(io::read_file_capped(path, io::kMaxCsvBytes, "target CSV"));
  } catch (const io::InputFileError& e) {
    throw io::UsageError(e.what());
  }
  const std::vector<std::string> header = dimensions == 3
                                              ? std::vector<std::string>{"t", "x", "y", "z", "vx", "vy", "vz"}
                                              : std::vector<std::string>{"t", "x", "y", "vx", "vy"};
  std::string line;
  if (!std::getline(lines, line) || split(line) != header)
    throw io::UsageError("--csv '" + path + "': the header must be " +
                         (dimensions == 3 ? "t,x,y,z,vx,vy,vz" : "t,x,y,vx,vy") + " (the scenario is " +
                         std::to_string(dimensions) + "-D)");
  std::vector<Sample> out;
  for (int number = 2; std::getline(lines, line) && static_cast<int>(out.size()) <= steps; ++number) {
    if (line.empty() || line == "\r") continue;
    const std::string where = "--csv '" + path + "' line " + std::to_string(number);
    const auto cells = split(line);
    if (cells.size() != header.size())
      throw io::UsageError(where + ": expected " + std::to_string(header.size()) + " columns, got " +
                           std::to_string(cells.size()));
    double v[7] = {};
    for (std::size_t c = 0; c < cells.size(); ++c) {
      char* end = nullptr;
      v[c] = std::strtod(cells[c].c_str(), &end);
      if (cells[c].empty() || end != cells[c].c_str() + cells[c].size() || !std::isfinite(v[c]))
        throw io::UsageError(where + ", column " + header[c] + ": not a finite number");
    }
    const int k = static_cast<int>(out.size());
    if (std::abs(v[0] - k * dt) > dt / 2) {
      char expected[128];
      std::snprintf(expected, sizeof expected, "%.17g (row %d is step %d, dt %.17g)", k * dt, k, k, dt);
      throw io::UsageError(where + ": t must be step * dt = " + expected + ", within dt/2");
    }
    Sample s;
    s.t = k * dt;  // the world's own clock
    for (int d = 0; d < dimensions; ++d) {
      s.q[d] = v[1 + d];
      s.p[d] = v[1 + dimensions + d];
    }
    out.push_back(s);
  }
  if (static_cast<int>(out.size()) < steps + 1)
    throw io::UsageError("--csv '" + path + "' has " + std::to_string(out.size()) + " rows; the run needs " +
                         std::to_string(steps + 1) + " (steps 0.." + std::to_string(steps) + ")");
  return out;
}

// What one `flocktrack target` publishes, and where.
struct TargetRun {
  std::vector<Sample> samples;
  std::unique_ptr<transport::Participant> participant;
  std::chrono::milliseconds wait{0}, world_timeout{0};
};

void declare_options(io::CommandLine& cl) {
  cl.option("scenario", "FILE", "scenario file (protobuf text): dt, steps and the built-in motion")
      .option("csv", "FILE", "publish this CSV instead: header t,x,y[,z],vx,vy[,vz], row k = step k (t = k*dt)")
      .option("steps", "K", "publish steps 0..K (default: the scenario's)")
      .option("dds", "VENDOR", "DDS backend: " + transport::built_backends_text(), transport::default_backend())
      .option("domain", "D", "DDS domain id, 0..82", "0")
      .option("max-participants", "N", "participants the run may have (as the world's)", "130")
      .option("wait", "SECONDS", "give up when no world shows up for this long", "120")
      .option("world-timeout", "SECONDS", "exit when the world is silent this long after it showed up", "5")
      .option("log-level", "LEVEL", "trace, debug, info, warn, error", "info");
}

// The samples and the participant; throws naming a bad option.
TargetRun open_target_run(const io::CommandLine& cl) {
  TargetRun run;
  spdlog::set_default_logger(spdlog::stderr_color_st("flocktrack"));
  spdlog::set_level(spdlog::level::from_str(cl.get("log-level")));
  const RunModel scenario = io::load_scenario_file(cl.get("scenario"));
  const int steps = static_cast<int>(cl.get_int_optional("steps", 1, scenario.steps).value_or(scenario.steps));
  if (auto csv = cl.get_optional("csv")) run.samples = csv_samples(*csv, scenario.dimensions, scenario.dt, steps);
  else run.samples = motion_samples(scenario, steps);
  run.wait = std::chrono::milliseconds(cl.get_int("wait", 1, 86400) * 1000);
  run.world_timeout = std::chrono::milliseconds(cl.get_int("world-timeout", 1, 86400) * 1000);
  const auto range = transport::domain_ports::valid_domain_range();
  const int domain = static_cast<int>(cl.get_int("domain", range.first, range.last));
  const int max_participants =
      static_cast<int>(cl.get_int("max-participants", 2, transport::domain_ports::kMaxParticipants));
  run.participant = transport::create_participant(
      cl.get("dds"), transport::ParticipantConfig::from_environment(domain, "target", max_participants));
  return run;
}

// The world this source follows: the first one heard; its status alone counts.
struct FollowedWorld {
  bool heard = false;  // a plain flag, not std::optional: GCC 12 warns falsely on the latter here
  std::uint64_t run_id = 0;
  std::uint32_t step = 0;  // the latest step its status named
  Clock::time_point last_heard = Clock::now();
};

// Takes the world's statuses; the exit code once the run is over for us
// (done, aborted, never there or gone silent).
std::optional<int> follow_status(transport::Reader<transport::RunStatus>& reader, FollowedWorld& world,
                                 const TargetRun& run, std::uint32_t published) {
  std::vector<transport::RunStatus> statuses;
  reader.take(statuses);
  for (const auto& s : statuses) {
    if (!world.heard) {
      world.heard = true;
      world.run_id = s.run_id;
      spdlog::info("target: following run {}", s.run_id);
    }
    if (s.run_id != world.run_id) continue;
    world.last_heard = Clock::now();
    if (s.phase == transport::RunPhase::Done) {
      spdlog::info("target: the run is done at step {} ({} samples published)", s.step, published);
      return 0;
    }
    if (s.phase == transport::RunPhase::Aborted) {
      spdlog::error("target: the run ended at step {}: {}", s.step, s.reason);
      return 1;
    }
    world.step = std::max(world.step, s.step);
  }
  if (!world.heard && Clock::now() - world.last_heard > run.wait) {
    spdlog::error("target: no flocktrack world on this domain within {} s", run.wait.count() / 1000);
    return 1;
  }
  if (world.heard && Clock::now() - world.last_heard > run.world_timeout) {
    spdlog::error("target: the world has been silent for {} s", run.world_timeout.count() / 1000);
    return 1;
  }
  return std::nullopt;
}

// Publishes at most kAhead steps past the world's status step until the run ends.
int publish(TargetRun& run, const std::atomic<bool>& stop) {
  auto status_reader = run.participant->create_reader<transport::RunStatus>();
  auto writer = run.participant->create_writer<transport::TargetSample>();
  FollowedWorld world;
  std::uint32_t next = 0;
  while (!stop.load()) {
    run.participant->wait_for_data(std::chrono::milliseconds(20));
    if (const auto code = follow_status(*status_reader, world, run, next)) return *code;
    for (; world.heard && next < run.samples.size() && next <= world.step + kAhead; ++next) {
      const Sample& s = run.samples[next];
      writer->write({world.run_id, next, s.t, s.q, s.p});
    }
  }
  spdlog::info("target: stopped after {} samples", next);
  return 1;
}

}  // namespace

int target_command(int argc, const char* const* argv) {
  io::CommandLine cl("flocktrack target",
                     "An external target source: publishes the scenario's target motion (or --csv) on the DDS topic\n"
                     "ft_target, one sample per step, for a flocktrack-world run with --target-from-topic.\n"
                     "It paces itself by the world's RunStatus and exits when the run ends.");
  declare_options(cl);
  TargetRun run;
  try {
    if (!cl.parse(argc, argv)) return 0;
    run = open_target_run(cl);
  } catch (const std::exception& e) {
    std::cerr << "flocktrack target: " << e.what() << "\n";
    return 2;
  }
  const auto& stop = io::install_stop_handler();
  try {
    return publish(run, stop);
  } catch (const std::exception& e) {
    std::cerr << "flocktrack target: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace flocktrack::cli
