// flocktrack-world: the world process of a distributed run.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

#include "flocktrack/io/cli.hpp"
#include "flocktrack/io/scenario.hpp"
#include "flocktrack/io/state_csv.hpp"
#include "flocktrack/io/stop_signal.hpp"
#include "flocktrack/transport/backend.hpp"
#include "flocktrack/transport/domain_ports.hpp"
#include "flocktrack/world/realtime_world.hpp"
#include "flocktrack/world/world_node.hpp"

namespace flocktrack {
namespace {

// What one flocktrack-world runs, every option checked.
struct WorldRun {
  RunModel scenario;
  world::WorldOptions options;
  world::RealtimeWorldOptions realtime;
  bool realtime_mode = false;
  std::unique_ptr<transport::Participant> participant;
};

void declare_options(io::CommandLine& cl) {
  const world::WorldOptions defaults;
  cl.option("scenario", "FILE", "scenario file (protobuf text)")
      .option("law", "LAW", std::string(kLawChoices), "multi")
      .option("agents", "N", "number of agents (overrides the scenario's n)")
      .option("initial", "FILE.csv", "start from this state (id,qx,qy[,qz],px,py[,pz]) instead of the seed")
      .option("steps", "K", "stop after K steps (default: the scenario's duration)")
      .option("out", "DIR", "output folder", "out/world")
      .option("dds", "VENDOR", "DDS backend: " + transport::built_backends_text(), transport::default_backend())
      .option("secure", "DIR", "DDS Security with this key store (flocktrack pki init; docs/security.md)")
      .option("domain", "D", "DDS domain id, 0..82", "0")
      .option("max-participants", "N", "participants the run may have (sizes discovery; default agents + 10)")
      .option("join-timeout", "SECONDS", "wait this long for all agents to join",
              io::seconds_text(defaults.join_timeout))
      .option("agent-timeout", "SECONDS",
              "drop a remote agent (another host or container) whose control is this late; local agents are "
              "dropped only when their process is gone",
              io::seconds_text(defaults.agent_timeout))
      .option("stall-timeout", "SECONDS",
              "lockstep: fail the run when a step gets no control for this long while every agent it waits for "
              "runs (a paused agent is waited for)",
              io::seconds_text(defaults.stall_timeout))
      .option("snapshot-every", "K", "write every agent's state every K steps", std::to_string(defaults.snapshot_every))
      .option("mode", "MODE",
              "lockstep (bit-identical to flocktrack sim), or realtime: integrate on the scaled "
              "wall clock, holding each agent's newest control",
              "lockstep")
      .option("control-hz", "H", "realtime: bodies (and so controls) per simulated second; 1/dt must be a multiple",
              "50")
      .option("time-scale", "S", "realtime: simulated seconds per wall second (0.1: ten times slower)", "1")
      .option("late-joins", "K",
              "admit K more agents once the run has started (placed by the scenario's join_placement): in real time "
              "up to K whenever they come; in lock-step exactly K at --join-step",
              "0")
      .option("join-step", "S",
              "lockstep with --late-joins K: step S waits for the K joiners (as `flocktrack sim --join K@T` "
              "with S the first step at or after T)")
      .flag("target-from-topic",
            "lockstep: take the target's state from the ft_target topic (written by another "
            "program, e.g. `flocktrack target`) instead of the scenario's motion")
      .option("target-timeout", "SECONDS",
              "--target-from-topic: end the run when a step's target sample has not "
              "come for this long",
              io::seconds_text(defaults.target_timeout))
      .flag("progress", "print 'progress <step> <steps> <alive>' lines on stdout")
      .option("log-level", "LEVEL", "trace, debug, info, warn, error", "info");
}

Law read_law(const io::CommandLine& cl) {
  const auto law = parse_law(cl.get("law"));
  if (!law) throw io::UsageError("--law must be " + std::string(kLawChoices) + ", got '" + cl.get("law") + "'");
  return *law;
}

// --agents, --steps and --initial applied to the scenario (and the initial state).
void size_the_run(const io::CommandLine& cl, RunModel& scenario, world::WorldOptions& options) {
  if (auto n = cl.get_int_optional("agents", 1, 10000)) scenario.agents = static_cast<int>(*n);
  if (auto k = cl.get_int_optional("steps", 1, scenario.steps)) scenario.steps = static_cast<int>(*k);
  if (auto initial = cl.get_optional("initial")) {
    options.initial = io::read_state_csv(*initial, scenario.dimensions);
    if (cl.has("agents") && static_cast<int>(options.initial.size()) != scenario.agents)
      throw io::UsageError("--agents " + std::to_string(scenario.agents) + " disagrees with the " +
                           std::to_string(options.initial.size()) + " agents of --initial " + *initial);
    scenario.agents = static_cast<int>(options.initial.size());
  }
}

// Output, vendor, timeouts and what the world writes.
void read_world_options(const io::CommandLine& cl, world::WorldOptions& options) {
  options.out = cl.get("out");
  options.dds = cl.get("dds");
  options.join_timeout = std::chrono::milliseconds(cl.get_int("join-timeout", 1, 86400) * 1000);
  options.agent_timeout = cl.get_seconds("agent-timeout");
  options.stall_timeout = cl.get_seconds("stall-timeout");
  options.snapshot_every = static_cast<int>(cl.get_int("snapshot-every", 0, 1000000000));
  options.progress_lines = cl.flag_set("progress");
}

// Lock-step joins: exactly --late-joins K at --join-step S, so that the run
// can equal `flocktrack sim --join`.
void read_lockstep_joins(const io::CommandLine& cl, WorldRun& run) {
  const int k = run.realtime.late_joins;
  run.realtime.late_joins = 0;
  if (k == 0 && !cl.has("join-step")) return;
  if (k == 0 || !cl.has("join-step"))
    throw io::UsageError("lock-step joins need both --late-joins K (>= 1) and --join-step S");
  if (run.options.law == Law::Consensus) throw io::UsageError("--late-joins: law consensus does not model joins");
  run.options.late_joins = k;
  run.options.join_step = static_cast<int>(cl.get_int("join-step", 1, run.scenario.steps - 1));
}

// --mode and the options that belong to one mode only (refused in the other).
void read_mode_options(const io::CommandLine& cl, WorldRun& run) {
  const std::string mode = cl.get("mode");
  if (mode != "lockstep" && mode != "realtime")
    throw io::UsageError("--mode must be lockstep or realtime, got '" + mode + "'");
  run.realtime_mode = mode == "realtime";
  run.options.target_from_topic = cl.flag_set("target-from-topic");
  if (run.options.target_from_topic && run.realtime_mode)
    throw io::UsageError("--target-from-topic works in --mode lockstep only");
  run.options.target_timeout = cl.get_seconds("target-timeout");
  run.realtime.control_hz = cl.get_double("control-hz");
  run.realtime.time_scale = cl.get_double("time-scale");
  if (!(run.realtime.time_scale > 0.0 && run.realtime.time_scale <= 1000.0))
    throw io::UsageError("--time-scale must be > 0 and <= 1000, got " + cl.get("time-scale"));
  run.realtime.late_joins = static_cast<int>(cl.get_int("late-joins", 0, 10000));
  if (!run.realtime_mode) {
    read_lockstep_joins(cl, run);
    return;
  }
  if (cl.has("join-step")) throw io::UsageError("--join-step works in --mode lockstep only");
  try {
    world::body_every_steps(run.realtime.control_hz, run.scenario.dt);
  } catch (const std::invalid_argument& e) {
    throw io::UsageError(e.what());
  }
}

std::unique_ptr<transport::Participant> open_participant(const io::CommandLine& cl, const std::string& dds,
                                                         int agents) {
  const auto range = transport::domain_ports::valid_domain_range();
  const int domain = static_cast<int>(cl.get_int("domain", range.first, range.last));
  const int max_participants = static_cast<int>(
      cl.get_int_optional("max-participants", 2, transport::domain_ports::kMaxParticipants).value_or(agents + 10));
  auto config = transport::ParticipantConfig::from_environment(domain, "world", max_participants);
  // Every agent's control and acknowledgements reach the world in the same
  // instant: with the default buffer it dropped thousands of datagrams per run.
  config.receive_buffer_bytes = 4 << 20;
  if (auto keys = cl.get_optional("secure")) setenv("FLOCKTRACK_DDS_SECURITY", keys->c_str(), 1);
  return transport::create_participant(dds, config);
}

// The scenario, the options and the participant; throws naming a bad option.
WorldRun open_world_run(const io::CommandLine& cl) {
  WorldRun run;
  // Logs go to stderr: stdout carries the progress lines the launcher reads.
  spdlog::set_default_logger(spdlog::stderr_color_st("flocktrack"));
  spdlog::set_level(spdlog::level::from_str(cl.get("log-level")));
  run.scenario = io::load_scenario_file(cl.get("scenario"));
  run.options.law = read_law(cl);
  size_the_run(cl, run.scenario, run.options);
  read_world_options(cl, run.options);
  read_mode_options(cl, run);
  run.participant = open_participant(cl, run.options.dds, run.scenario.agents);
  return run;
}

int run_world(WorldRun& run, const std::atomic<bool>& stop) {
  if (run.realtime_mode)
    return world::run_realtime_world(*run.participant, run.scenario, run.options, run.realtime, stop);
  world::WorldNode node(*run.participant, run.scenario, run.options);
  return node.run(stop);
}

}  // namespace
}  // namespace flocktrack

int main(int argc, char** argv) {
  using flocktrack::io::CommandLine;
  CommandLine cl("flocktrack-world",
                 "The world of a distributed flocktrack run: waits for --agents agent processes on the DDS\n"
                 "domain, runs the scenario in lock-step and writes metrics.csv, summary.json,\n"
                 "final_state.csv, snapshots.csv, load.csv and record.pb to --out.\n"
                 "Network (env): FLOCKTRACK_DDS_INTERFACE, FLOCKTRACK_DDS_PEERS, FLOCKTRACK_DDS_MULTICAST.");
  flocktrack::declare_options(cl);
  flocktrack::WorldRun run;
  try {
    if (!cl.parse(argc - 1, argv + 1)) return 0;
    run = flocktrack::open_world_run(cl);
  } catch (const std::exception& e) {
    std::cerr << "flocktrack-world: " << e.what() << "\n";
    return 2;
  }
  // The launcher reads our progress lines; if it dies, the run goes on (and
  // ends by the parent-death signal the launcher asked for), never by SIGPIPE.
  std::signal(SIGPIPE, SIG_IGN);
  const auto& stop = flocktrack::io::install_stop_handler();
  try {
    return flocktrack::run_world(run, stop);
  } catch (const std::exception& e) {
    std::cerr << "flocktrack-world: " << e.what() << "\n";
    return 1;
  }
}
