// flocktrack-agent: one sensor of the flock. Needs no id: the world assigns
// one on joining, so identical containers or processes work.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>

#include "flocktrack/agent/agent_node.hpp"
#include "flocktrack/agent/realtime_agent.hpp"
#include "flocktrack/io/cli.hpp"
#include "flocktrack/io/stop_signal.hpp"
#include "flocktrack/transport/backend.hpp"
#include "flocktrack/transport/domain_ports.hpp"

namespace flocktrack {
namespace {

// What one flocktrack-agent runs, every option checked.
struct AgentRun {
  agent::AgentOptions options;
  agent::RealtimeAgentOptions realtime;
  bool realtime_mode = false;
  std::unique_ptr<transport::Participant> participant;
};

void declare_options(io::CommandLine& cl) {
  const agent::AgentOptions defaults;
  cl.option("dds", "VENDOR", "DDS backend: " + transport::built_backends_text(), transport::default_backend())
      .option("domain", "D", "DDS domain id, 0..82", "0")
      .option("secure", "DIR", "DDS Security with this key store (flocktrack pki init; docs/security.md)")
      .option("identity", "NAME", "with --secure: the key store's identity to use (default: the lowest free agent_i)")
      .option("max-participants", "N", "participants the run may have (sizes discovery)", "130")
      .option("join-timeout", "SECONDS", "wait this long for the world and an id",
              io::seconds_text(defaults.join_timeout))
      .option("world-timeout", "SECONDS", "exit when the world has been silent this long (it heartbeats every 0.5 s)",
              io::seconds_text(defaults.world_timeout))
      .option("cells", "SIDE,MARGIN,SLACK[,REGION]",
              "range-limited discovery: cell side, subscription margin beyond r, re-subscription slack (m), cells "
              "per region topic (0: one topic for all cells)",
              agent::cell_scheme_text(defaults.cells))
      .option("mode", "MODE", "lockstep, or realtime: no barrier, act on each body the world sends", "lockstep")
      .option("control-hz", "H", "realtime: the world's body rate (simulated Hz), for the control's timing", "50")
      .option("time-scale", "S", "realtime: simulated seconds per wall second", "1")
      .option("max-state-age", "MS", "realtime: use no neighbour state older than this (simulated ms)", "100")
      .option("stats", "FILE", "realtime: write the ages of the states used and the controls sent here at exit")
      .option("log-level", "LEVEL", "trace, debug, info, warn, error", "warn");
}

// How long to wait for the world, and which cells to listen to.
void read_lockstep_options(const io::CommandLine& cl, agent::AgentOptions& options) {
  options.join_timeout = std::chrono::milliseconds(cl.get_int("join-timeout", 1, 86400) * 1000);
  const double world_timeout = cl.get_double("world-timeout");
  if (!(world_timeout >= 1.0 && world_timeout <= 86400.0))
    throw io::UsageError("--world-timeout must be 1..86400 seconds, got " + cl.get("world-timeout"));
  options.world_timeout = std::chrono::milliseconds(static_cast<long long>(world_timeout * 1000));
  options.cells = agent::parse_cell_scheme(cl.get("cells"));
}

// --mode and the real-time options (checked in either mode).
void read_mode_options(const io::CommandLine& cl, AgentRun& run) {
  const std::string mode = cl.get("mode");
  if (mode != "lockstep" && mode != "realtime")
    throw io::UsageError("--mode must be lockstep or realtime, got '" + mode + "'");
  run.realtime_mode = mode == "realtime";
  run.realtime.control_hz = cl.get_double("control-hz");
  if (!(run.realtime.control_hz > 0.0 && run.realtime.control_hz <= 100000.0))
    throw io::UsageError("--control-hz must be > 0 and <= 100000, got " + cl.get("control-hz"));
  run.realtime.time_scale = cl.get_double("time-scale");
  if (!(run.realtime.time_scale > 0.0 && run.realtime.time_scale <= 1000.0))
    throw io::UsageError("--time-scale must be > 0 and <= 1000, got " + cl.get("time-scale"));
  run.realtime.max_state_age_ms = cl.get_double("max-state-age");
  if (!(run.realtime.max_state_age_ms >= 0.0 && run.realtime.max_state_age_ms <= 1e7))
    throw io::UsageError("--max-state-age must be 0..1e7 ms, got " + cl.get("max-state-age"));
  if (auto stats = cl.get_optional("stats")) run.realtime.stats = *stats;
}

std::unique_ptr<transport::Participant> open_participant(const io::CommandLine& cl) {
  const auto range = transport::domain_ports::valid_domain_range();
  const int domain = static_cast<int>(cl.get_int("domain", range.first, range.last));
  const int max_participants =
      static_cast<int>(cl.get_int("max-participants", 2, transport::domain_ports::kMaxParticipants));
  const auto config =
      transport::ParticipantConfig::from_environment(domain, "agent-" + std::to_string(getpid()), max_participants);
  if (auto keys = cl.get_optional("secure")) setenv("FLOCKTRACK_DDS_SECURITY", keys->c_str(), 1);
  if (auto identity = cl.get_optional("identity")) setenv("FLOCKTRACK_DDS_IDENTITY", identity->c_str(), 1);
  return transport::create_participant(cl.get("dds"), config);
}

// The options and the participant; throws naming a bad option.
AgentRun open_agent_run(const io::CommandLine& cl) {
  AgentRun run;
  // Logs go to stderr: stdout carries the progress lines the launcher reads.
  spdlog::set_default_logger(spdlog::stderr_color_st("flocktrack"));
  spdlog::set_level(spdlog::level::from_str(cl.get("log-level")));
  read_lockstep_options(cl, run.options);
  read_mode_options(cl, run);
  run.participant = open_participant(cl);
  return run;
}

int run_agent(AgentRun& run, const std::atomic<bool>& stop) {
  if (run.realtime_mode) return agent::run_realtime_agent(*run.participant, run.options, run.realtime, stop);
  agent::AgentNode node(*run.participant, run.options);
  return node.run(stop);
}

}  // namespace
}  // namespace flocktrack

int main(int argc, char** argv) {
  flocktrack::io::CommandLine cl(
      "flocktrack-agent",
      "One sensor of a flocktrack run: joins the world on the DDS domain, gets its id and state,\n"
      "exchanges states with the agents in range and sends its control every step.\n"
      "Network (env): FLOCKTRACK_DDS_INTERFACE, FLOCKTRACK_DDS_PEERS, FLOCKTRACK_DDS_MULTICAST;\n"
      "vendor: --dds or FLOCKTRACK_DDS.");
  flocktrack::declare_options(cl);
  flocktrack::AgentRun run;
  try {
    if (!cl.parse(argc - 1, argv + 1)) return 0;
    run = flocktrack::open_agent_run(cl);
  } catch (const std::exception& e) {
    std::cerr << "flocktrack-agent: " << e.what() << "\n";
    return 2;
  }
  return flocktrack::run_agent(run, flocktrack::io::install_stop_handler());
}
