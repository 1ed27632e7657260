#include "run_options.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>
#include <stdexcept>

#include "child_processes.hpp"
#include "flocktrack/agent/agent_node.hpp"
#include "flocktrack/agent/cells.hpp"
#include "flocktrack/io/cli.hpp"
#include "flocktrack/io/state_csv.hpp"
#include "flocktrack/transport/backend.hpp"
#include "flocktrack/transport/domain_ports.hpp"
#include "flocktrack/world/realtime_world.hpp"
#include "flocktrack/world/world_node.hpp"

namespace flocktrack::cli {
namespace {

namespace fs = std::filesystem;

void declare_options(io::CommandLine& cl) {
  const world::WorldOptions world_defaults;  // the defaults, written once, in the option structs
  const RunPlan plan_defaults;
  const std::string backends = transport::built_backends_text();
  cl.option("scenario", "FILE", "scenario file (protobuf text, e.g. scenarios/sine.pbtxt)")
      .option("law", "LAW", std::string(kLawChoices), "multi")
      .option("agents", "N", "number of agent processes (default: the scenario's n)")
      .option("steps", "K", "stop after K steps (default: the scenario's duration)")
      .option("initial", "FILE.csv", "start from this state (id,qx,qy[,qz],px,py[,pz]); sets the agent count")
      .option("out", "DIR", "output folder (default: out/run-<scenario>-<law>)")
      .option("dds", "VENDOR", "DDS backend of world and agents: " + backends, transport::default_backend())
      .option("agent-dds", "LIST",
              "comma-separated vendors the agents cycle through (mixed-vendor run), e.g. "
              "fastdds,cyclonedds; default: --dds")
      .option("domain", "D", "DDS domain id, 0..82 (default: a free one, claimed for the run, so runs never collide)")
      .option(
          "secure", "DIR",
          "DDS Security with the key store `flocktrack pki init DIR --agents N` made (one vendor; docs/security.md)")
      .option("join-timeout", "SECONDS", "how long the world waits for all agents",
              io::seconds_text(world_defaults.join_timeout))
      .option("agent-timeout", "SECONDS",
              "drop a remote agent whose control is this late (agents here are dropped only when their process "
              "is gone: a slow or paused agent costs time, never correctness)",
              io::seconds_text(world_defaults.agent_timeout))
      .option("stall-timeout", "SECONDS",
              "lockstep: fail the run when a step gets no control for this long while every agent it waits for "
              "runs (a stuck run is reported, a paused agent is waited for)",
              io::seconds_text(world_defaults.stall_timeout))
      .option("stagger-ms", "MS", "pause between agent starts", std::to_string(plan_defaults.stagger_ms))
      .option("wave", "K", "start agents K at a time, each wave once the previous one has joined (0: all at once)",
              std::to_string(plan_defaults.wave))
      .option("snapshot-every", "K", "write every agent's state every K steps",
              std::to_string(world_defaults.snapshot_every))
      .option("cells", "SIDE,MARGIN,SLACK[,REGION]",
              "agents' range-limited discovery cells (m, m, m, cells per region topic, 0: one topic), passed to "
              "flocktrack-agent (default: " +
                  agent::cell_scheme_text(agent::AgentOptions{}.cells) +
                  "; with Cyclone DDS for the world and every agent, the same with one topic)")
      .option("mode", "MODE",
              "lockstep (bit-identical to flocktrack sim) or realtime (agents on their own clocks, "
              "the world on the scaled wall clock, zero-order hold of each control)",
              "lockstep")
      .option("time-scale", "S", "realtime: simulated seconds per wall second (0.1: ten times slower)", "1")
      .option("control-hz", "H", "realtime: control rate in simulated Hz (1/dt must be a multiple of it)", "50")
      .option("max-state-age", "MS", "realtime: agents use no neighbour state older than this (simulated ms)", "100")
      .option("kill", "K@T", "SIGKILL K agents (the highest ids) at simulated time T seconds")
      .option("join", "K@T",
              "start K more agent processes at simulated time T s; the world gives them the next ids and "
              "places them as the scenario's join_placement says, at its rear by default (lock-step: at the first step "
              "at or after T, equal to "
              "`flocktrack sim --join K@T`; not with law consensus)")
      .option("pause", "K@T,D", "SIGSTOP K agents (the highest ids not killed) at simulated time T for D wall seconds")
      .option("loss", "P",
              "drop P (0..1) of every UDP datagram, in a network namespace the launcher creates "
              "(needs root and iptables; the host's interfaces are not touched)")
      .option("delay", "MS[,JITTER]",
              "hold every UDP datagram MS +- JITTER ms (uniform) in the launcher's network namespace "
              "(NFQUEUE; root); in realtime the samples MS simulated ms, DDS discovery MS wall ms; in "
              "lockstep both wall ms");
}

// --scenario, --law, --agents and --initial (which sets the agent count).
void read_flock(const io::CommandLine& cl, RunPlan& plan) {
  plan.scenario = io::load_scenario_file(cl.get("scenario"));
  plan.law = cl.get("law");
  if (!parse_law(plan.law))
    throw io::UsageError("--law must be " + std::string(kLawChoices) + ", got '" + plan.law + "'");
  plan.agents = static_cast<int>(cl.get_int_optional("agents", 1, 10000).value_or(plan.scenario.agents));
  if (const auto initial = cl.get_optional("initial")) {
    const auto state = io::read_state_csv(*initial, plan.scenario.dimensions);
    if (cl.has("agents") && static_cast<int>(state.size()) != plan.agents)
      throw io::UsageError("--agents " + std::to_string(plan.agents) + " disagrees with the " +
                           std::to_string(state.size()) + " agents of --initial " + *initial);
    plan.agents = static_cast<int>(state.size());
  }
}

// --secure DIR: every child reads the key store from the environment (the
// transports' FLOCKTRACK_DDS_SECURITY). Fast DDS 2.9's discovery-server client
// has no security, so a secured run discovers by unicast peers; and secured
// Cyclone <-> Fast DDS handshakes fail when Fast DDS begins them (Fast DDS
// #3802, Cyclone #701), so a secured run has one vendor.
void use_key_store(const std::string& dir, int agents, std::size_t vendor_count) {
  const fs::path keys = fs::absolute(dir);
  const std::string last_agent = "agent_" + std::to_string(agents - 1);
  if (!fs::is_regular_file(keys / "governance.p7s") || !fs::is_directory(keys / "identities" / last_agent))
    throw io::UsageError("--secure " + dir + ": no key store with " + std::to_string(agents) +
                         " agent identities there (make one: flocktrack pki init " + dir + " --agents " +
                         std::to_string(agents) + ")");
  if (vendor_count > 1)
    throw io::UsageError(
        "--secure with two vendors: secured Cyclone DDS <-> Fast DDS handshakes fail when Fast DDS "
        "2.9 begins them (Fast DDS #3802, Cyclone #701); use one --dds");
  setenv("FLOCKTRACK_DDS_SECURITY", keys.c_str(), 1);
  setenv("FLOCKTRACK_FASTDDS_DISCOVERY", "peers", 1);
}

// --dds, --agent-dds, --cells and --secure.
void read_vendors(const io::CommandLine& cl, RunPlan& plan) {
  plan.dds = cl.get("dds");
  const auto built = transport::built_backends();
  auto check_vendor = [&](const std::string& v) {
    if (std::find(built.begin(), built.end(), v) == built.end())
      throw io::UsageError("DDS vendor '" + v +
                           "' is not built into this flocktrack (built: " + transport::built_backends_text() + ")");
  };
  check_vendor(plan.dds);
  std::stringstream list(cl.get_optional("agent-dds").value_or(plan.dds));
  for (std::string v; std::getline(list, v, ',');) {
    check_vendor(v);
    plan.agent_dds.push_back(v);
  }
  if (auto cells = cl.get_optional("cells")) agent::parse_cell_scheme(*cells);  // fail here, not in 120 agents
  if (auto dir = cl.get_optional("secure")) {
    use_key_store(*dir, plan.agents, plan.vendors().size());
  }
}

// A domain of our own for the run's lifetime: two launches never share one.
void claim_domain(const io::CommandLine& cl, RunPlan& plan) {
  const auto range = transport::domain_ports::valid_domain_range();
  const auto requested = cl.get_int_optional("domain", range.first, range.last);
  plan.lease.emplace(requested ? transport::DomainLease::claim(static_cast<int>(*requested))
                               : transport::DomainLease::claim_free(transport::DomainLease::guess_for(getpid())));
  plan.domain = plan.lease->domain();
  if (const std::string e = transport::domain_ports::plan_error(plan.domain, plan.agents + 10); !e.empty())
    throw io::UsageError(e);
}

// flocktrack-world's argv for a lock-step run (--mode and --join add theirs).
void read_world_args(const io::CommandLine& cl, RunPlan& plan) {
  // Checked here, so that a bad value is a usage error of this command, not a failed world.
  cl.get_seconds("agent-timeout");
  cl.get_seconds("stall-timeout");
  plan.out_dir = cl.get_optional("out").value_or("out/run-" + plan.scenario.name + "-" + plan.law);
  plan.world_args = {sibling("flocktrack-world").string(),
                     "--scenario",
                     cl.get("scenario"),
                     "--law",
                     plan.law,
                     "--agents",
                     std::to_string(plan.agents),
                     "--out",
                     plan.out_dir,
                     "--dds",
                     plan.dds,
                     "--domain",
                     std::to_string(plan.domain),
                     "--max-participants",
                     std::to_string(plan.agents + 10),
                     "--join-timeout",
                     cl.get("join-timeout"),
                     "--agent-timeout",
                     cl.get("agent-timeout"),
                     "--stall-timeout",
                     cl.get("stall-timeout"),
                     "--snapshot-every",
                     cl.get("snapshot-every"),
                     "--progress"};
  if (auto initial = cl.get_optional("initial")) plan.world_args.insert(plan.world_args.end(), {"--initial", *initial});
  if (auto k = cl.get_int_optional("steps", 1, plan.scenario.steps)) {
    plan.world_args.insert(plan.world_args.end(), {"--steps", std::to_string(*k)});
    plan.scenario.steps = static_cast<int>(*k);
  }
  io::check_run_size(plan.agents, plan.scenario.steps);
}

// --mode, and in real time --control-hz and --time-scale.
void read_mode(const io::CommandLine& cl, RunPlan& plan) {
  plan.mode = cl.get("mode");
  if (plan.mode != "lockstep" && plan.mode != "realtime")
    throw io::UsageError("--mode must be lockstep or realtime, got '" + plan.mode + "'");
  if (!plan.realtime()) return;
  try {
    world::body_every_steps(cl.get_double("control-hz"), plan.scenario.dt);  // fail here, not in the world
  } catch (const std::invalid_argument& e) {
    throw io::UsageError(e.what());
  }
  const double scale = cl.get_double("time-scale");
  if (!(scale > 0.0 && scale <= 1000.0))
    throw io::UsageError("--time-scale must be > 0 and <= 1000, got " + cl.get("time-scale"));
  plan.time_scale = scale;
  plan.world_args.insert(plan.world_args.end(), {"--mode", "realtime", "--time-scale", cl.get("time-scale"),
                                                 "--control-hz", cl.get("control-hz")});
}

// --join K@T: the world gives the K joiners the next ids and places them at
// the flock's rear; in lock-step at the first step at or after T, which it
// waits for them at (as `flocktrack sim --join K@T` does).
void read_join(const io::CommandLine& cl, RunPlan& plan, double end_s) {
  const auto j = cl.get_optional("join");
  if (!j) return;
  plan.join_fault = parse_fault("join", *j, false, 10000 - plan.agents, " (at most 10000 agents in all)", end_s);
  if (plan.join_fault->at_s <= 0.0) throw io::UsageError("--join " + *j + ": T must be > 0 (at 0, use --agents)");
  if (!plan.realtime()) {
    if (parse_law(plan.law) == Law::Consensus) throw io::UsageError("--join: law consensus does not model joins");
    const int step = world::first_step_at(plan.join_fault->at_s, plan.scenario.dt);
    if (step >= plan.scenario.steps) throw io::UsageError("--join " + *j + ": T falls after the run's last step");
    plan.world_args.insert(plan.world_args.end(), {"--join-step", std::to_string(step)});
  }
  plan.late = plan.join_fault->count;
  if (const std::string e = transport::domain_ports::plan_error(plan.domain, plan.agents + plan.late + 10); !e.empty())
    throw io::UsageError(e);
  const auto mp = std::find(plan.world_args.begin(), plan.world_args.end(), "--max-participants");
  *(mp + 1) = std::to_string(plan.agents + plan.late + 10);
  plan.world_args.insert(plan.world_args.end(), {"--late-joins", std::to_string(plan.late)});
}

// --kill, --pause, --join, --loss and --delay.
void read_faults(const io::CommandLine& cl, RunPlan& plan) {
  const double end_s = plan.scenario.steps * plan.scenario.dt;
  const std::string one_stays = " (one agent must stay)";
  if (auto k = cl.get_optional("kill"))
    plan.kill_fault = parse_fault("kill", *k, false, plan.agents - 1, one_stays, end_s);
  if (auto p = cl.get_optional("pause"))
    plan.pause_fault = parse_fault("pause", *p, true, plan.agents - 1, one_stays, end_s);
  read_join(cl, plan, end_s);
  if (plan.kill_fault && plan.pause_fault && plan.kill_fault->count + plan.pause_fault->count >= plan.agents)
    throw io::UsageError("--kill and --pause together must leave one agent running");
  if (auto p = cl.get_optional("loss")) {
    plan.loss = cl.get_double("loss");
    if (!(plan.loss >= 0.0 && plan.loss < 1.0)) throw io::UsageError("--loss must be 0 <= P < 1, got " + *p);
  }
  if (auto d = cl.get_optional("delay")) plan.delay = parse_delay(*d);
}

// How the agents are started: --wave, --stagger-ms, and what each gets.
void read_agent_launch(const io::CommandLine& cl, RunPlan& plan) {
  plan.join_timeout_s = static_cast<int>(cl.get_int("join-timeout", 1, 86400));
  plan.wave = static_cast<int>(cl.get_int("wave", 0, 10000));
  plan.agent_options = {"--join-timeout", cl.get("join-timeout")};
  // Every agent gets the scheme spelled out, so that the launcher's first
  // line can say which one the run used.
  agent::CellScheme cells = agent::AgentOptions{}.cells;
  if (plan.vendors() == std::set<std::string>{"cyclonedds"}) {
    // Region topics exist for Fast DDS's discovery server, which forwards an
    // endpoint only to the participants on its topic. Cyclone announces every
    // endpoint to every participant, so on Cyclone they only multiply the
    // endpoints one move recreates: one topic for all cells
    // (docs/lockstep-ladder.md, row 18).
    cells.region_cells = 0;
  }
  plan.cells = cl.get_optional("cells").value_or(agent::cell_scheme_text(cells));
  plan.agent_options.insert(plan.agent_options.end(), {"--cells", plan.cells});
  if (plan.realtime())
    plan.agent_options.insert(plan.agent_options.end(),
                              {"--mode", "realtime", "--time-scale", cl.get("time-scale"), "--control-hz",
                               cl.get("control-hz"), "--max-state-age", cl.get("max-state-age")});
}

}  // namespace

std::optional<RunPlan> parse_run_plan(int argc, const char* const* argv) {
  io::CommandLine cl("flocktrack run",
                     "Runs a scenario distributed: one flocktrack-world process and one flocktrack-agent process\n"
                     "per agent, exchanging samples over DDS on this machine (loopback only). Writes the world's\n"
                     "outputs to --out and every process's log to --out/logs.");
  declare_options(cl);
  if (!cl.parse(argc, argv)) return std::nullopt;
  RunPlan plan;
  read_flock(cl, plan);
  read_vendors(cl, plan);
  claim_domain(cl, plan);
  plan.stagger_ms = static_cast<int>(cl.get_int("stagger-ms", 0, 10000));
  read_world_args(cl, plan);
  read_mode(cl, plan);
  read_faults(cl, plan);
  read_agent_launch(cl, plan);
  for (const char* exe : {"flocktrack-world", "flocktrack-agent"})
    if (!fs::exists(sibling(exe))) throw io::UsageError(std::string(exe) + " not found beside flocktrack");
  return plan;
}

}  // namespace flocktrack::cli
