// `flocktrack run`: the launcher. Starts flocktrack-world and N
// flocktrack-agent processes natively, shows progress, forwards Ctrl-C and
// cleans up every child by PID.
#include <fcntl.h>
#include <poll.h>
#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <thread>
#include <vector>

#include "commands.hpp"
#include "delay_queue.hpp"
#include "flocktrack/agent/agent_node.hpp"
#include "flocktrack/agent/cells.hpp"
#include "flocktrack/common/age_histogram.hpp"
#include "flocktrack/io/cli.hpp"
#include "flocktrack/io/json.hpp"
#include "flocktrack/io/scenario.hpp"
#include "flocktrack/io/state_csv.hpp"
#include "flocktrack/io/stop_signal.hpp"
#include "flocktrack/transport/backend.hpp"
#include "flocktrack/transport/domain_lease.hpp"
#include "flocktrack/transport/domain_ports.hpp"
#include "flocktrack/world/realtime_world.hpp"
#include "flocktrack/world/world_node.hpp"
#include "process_memory.hpp"
#include "progress.hpp"

extern char** environ;

namespace flocktrack::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct Child {
  pid_t pid = -1;
  std::string name;
  int exit_code = -1;  // -1 while running
  rusage usage{};      // CPU time and peak RSS, once exited
  long max_pss_kib = 0, max_private_kib = 0;  // sampled while it runs (process_memory.hpp)
};

// Samples every running child's memory, keeping the peaks.
void sample_memory(std::vector<Child>& children) {
  for (Child& c : children) {
    if (c.exit_code >= 0) continue;
    if (const auto m = read_process_memory(c.pid)) {
      c.max_pss_kib = std::max(c.max_pss_kib, m->pss_kib);
      c.max_private_kib = std::max(c.max_private_kib, m->private_kib);
    }
  }
}

// Spawns `argv` with stdout to `stdout_fd` (or the log) and stderr to the log
// file. The child gets SIGTERM when the launcher dies, however it dies
// (PR_SET_PDEATHSIG, set between fork and exec), so no agent outlives a
// SIGKILLed launcher.
pid_t spawn(const std::vector<std::string>& argv, const fs::path& log, int stdout_fd) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("cannot start " + argv[0] + ": fork: " + std::strerror(errno));
  if (pid == 0) {  // only async-signal-safe calls until exec
    if (prctl(PR_SET_PDEATHSIG, SIGTERM) != 0 || getppid() != parent) _exit(127);  // the launcher is already gone
    const int err = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    const int in = open("/dev/null", O_RDONLY | O_CLOEXEC);
    if (err < 0 || in < 0) _exit(127);
    dup2(err, STDERR_FILENO);
    dup2(stdout_fd >= 0 ? stdout_fd : err, STDOUT_FILENO);
    dup2(in, STDIN_FILENO);
    execve(args[0], args.data(), environ);
    _exit(127);
  }
  return pid;
}

void reap(std::vector<Child>& children) {
  for (Child& c : children) {
    if (c.exit_code >= 0) continue;
    int status = 0;
    if (wait4(c.pid, &status, WNOHANG, &c.usage) == c.pid)
      c.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
}

int running(const std::vector<Child>& children) {
  int n = 0;
  for (const Child& c : children) n += c.exit_code < 0;
  return n;
}

// SIGTERM, then SIGKILL after `grace`, to every child still running.
void stop_all(std::vector<Child>& children, std::chrono::milliseconds grace) {
  for (const Child& c : children)
    if (c.exit_code < 0) {
      kill(c.pid, SIGTERM);
      kill(c.pid, SIGCONT);  // a paused (--pause) child acts on SIGTERM only once resumed
    }
  const auto until = Clock::now() + grace;
  while (running(children) > 0 && Clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    reap(children);
  }
  for (Child& c : children)
    if (c.exit_code < 0) {
      kill(c.pid, SIGKILL);
      int status = 0;
      wait4(c.pid, &status, 0, &c.usage);
      c.exit_code = 128 + SIGKILL;
    }
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The number after "key": in a flat JSON object such as summary.json.
std::optional<double> json_number(const std::string& json, const std::string& key) {
  const auto at = json.find("\"" + key + "\":");
  if (at == std::string::npos) return std::nullopt;
  try {
    return std::stod(json.substr(at + key.size() + 3));
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// A launcher fault: K agents at simulated time T (kill, join), stopped for D
// wall seconds (pause).
struct Fault {
  int count = 0;
  double at_s = 0.0;
  double duration_s = 0.0;  // pause only
  bool done = false;
};

// "K@T" (kill, join) or "K@T,D" (pause), 1 <= K <= max_count; throws
// io::UsageError naming the value.
Fault parse_fault(const std::string& option, const std::string& text, bool with_duration, int max_count,
                  const std::string& count_why, double end_s) {
  const std::string form = with_duration ? "K@T,D" : "K@T";
  const auto at = text.find('@');
  const auto comma = text.find(',');
  Fault f;
  try {
    if (at == std::string::npos || (with_duration != (comma != std::string::npos))) throw std::invalid_argument(form);
    std::size_t used = 0;
    f.count = std::stoi(text.substr(0, at), &used);
    if (used != at) throw std::invalid_argument(form);
    const std::string t = text.substr(at + 1, with_duration ? comma - at - 1 : std::string::npos);
    f.at_s = std::stod(t, &used);
    if (used != t.size()) throw std::invalid_argument(form);
    if (with_duration) {
      const std::string d = text.substr(comma + 1);
      f.duration_s = std::stod(d, &used);
      if (used != d.size()) throw std::invalid_argument(form);
    }
  } catch (const std::exception&) {
    throw io::UsageError("--" + option + " takes " + form + " (agents @ simulated seconds" +
                         (with_duration ? ", wall seconds stopped" : "") + "), got '" + text + "'");
  }
  if (f.count < 1 || f.count > max_count)
    throw io::UsageError("--" + option + " " + text + ": K must be 1.." + std::to_string(max_count) + count_why);
  if (!(f.at_s >= 0.0 && f.at_s < end_s))
    throw io::UsageError("--" + option + " " + text + ": T must be within the run, 0 <= T < " + (std::ostringstream() << end_s).str() + " s");
  if (with_duration && !(f.duration_s > 0.0 && f.duration_s <= 3600.0))
    throw io::UsageError("--" + option + " " + text + ": D must be > 0 and <= 3600 s");
  return f;
}

// Runs a tool (no shell) and returns its exit code; its output goes to `log`.
int run_tool(const std::vector<std::string>& argv, const fs::path& log) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) return 127;
  if (pid == 0) {
    const int out = open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (out >= 0) {
      dup2(out, STDOUT_FILENO);
      dup2(out, STDERR_FILENO);
    }
    execvp(args[0], args.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// --loss and --delay: this launcher (and so every child) moves to a network
// namespace of its own, with only a loopback. The host's interfaces are never
// touched.
void enter_own_namespace(const fs::path& log) {
  if (unshare(CLONE_NEWNET) != 0)
    throw std::runtime_error(std::string("--loss and --delay need a network namespace of their own: "
                                         "unshare(CLONE_NEWNET): ") + std::strerror(errno) + " (run as root)");
  if (run_tool({"ip", "link", "set", "lo", "up"}, log) != 0)
    throw std::runtime_error("'ip link set lo up' failed in the run's namespace; see " + log.string());
}

// --loss: iptables drops `probability` of every UDP datagram into lo.
void add_loss_rule(double probability, const fs::path& log) {
  char p[32];
  std::snprintf(p, sizeof p, "%.6f", probability);
  if (run_tool({"iptables", "-A", "INPUT", "-i", "lo", "-p", "udp", "-m", "statistic", "--mode", "random",
                "--probability", p, "-j", "DROP"}, log) != 0)
    throw std::runtime_error("--loss: iptables could not add the statistic DROP rule (Debian package iptables); see " +
                             log.string());
}

// --delay: every UDP datagram leaving on lo goes to the holding process
// (delay_queue.hpp), already bound to the queue.
void add_delay_rule(int queue_num, const fs::path& log) {
  if (run_tool({"iptables", "-A", "OUTPUT", "-o", "lo", "-p", "udp", "-j", "NFQUEUE", "--queue-num",
                std::to_string(queue_num)}, log) != 0)
    throw std::runtime_error("--delay: iptables could not add the NFQUEUE rule; see " + log.string());
}

// "key value" lines (the delay queue's stats) as JSON fields "<prefix>key": value.
std::vector<std::pair<std::string, std::string>> stats_fields(const fs::path& path, const std::string& prefix) {
  std::vector<std::pair<std::string, std::string>> fields;
  std::ifstream in(path);
  std::string key;
  double value = 0;
  while (in >> key >> value) fields.emplace_back(prefix + key, io::JsonObject::format_number(value));
  return fields;
}

// Appends fields to the world's summary.json (a JSON object), skipping keys
// it already has. False if the file is not there.
bool add_summary_fields(const fs::path& path, const std::vector<std::pair<std::string, std::string>>& fields) {
  std::string text = read_text(path);
  const auto end = text.rfind('}');
  if (end == std::string::npos) return false;
  std::string added;
  for (const auto& [key, value] : fields)
    if (text.find("\"" + key + "\":") == std::string::npos) added += ",\n  \"" + key + "\": " + value;
  std::size_t at = end;
  while (at > 0 && std::isspace(static_cast<unsigned char>(text[at - 1]))) --at;
  text.insert(at, added);
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp);
    out << text;
    if (!out) return false;
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  return !ec;
}

std::string json_ids(const std::vector<int>& ids) {
  std::string s = "[";
  for (std::size_t i = 0; i < ids.size(); ++i) s += (i ? ", " : "") + std::to_string(ids[i]);
  return s + "]";
}

// The agents' state ages (realtime --stats files) merged; p95 or null.
std::string merged_state_age_p95(const fs::path& logs, int agents) {
  AgeHistogram ages;
  for (int i = 0; i < agents; ++i) {
    std::ifstream in(logs / ("agent-" + std::to_string(i) + ".stats"));
    std::string word;
    double ms = 0;
    std::uint64_t count = 0;
    for (std::string line; std::getline(in, line);) {
      std::istringstream fields(line);
      if (fields >> word >> ms >> count && word == "state_age_ms") ages.add(ms, count);
    }
  }
  const auto p95 = ages.percentile(0.95);
  return p95 ? io::JsonObject::format_number(*p95) : "null";
}

fs::path sibling(const char* name) {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return (ec ? fs::path(".") : self.parent_path()) / name;
}

}  // namespace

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
    throw io::UsageError("--secure with two vendors: secured Cyclone DDS <-> Fast DDS handshakes fail when Fast DDS "
                         "2.9 begins them (Fast DDS #3802, Cyclone #701); use one --dds");
  setenv("FLOCKTRACK_DDS_SECURITY", keys.c_str(), 1);
  setenv("FLOCKTRACK_FASTDDS_DISCOVERY", "peers", 1);
}

int run_command(int argc, const char* const* argv, const char*) {
  io::CommandLine cl("flocktrack run",
                     "Runs a scenario distributed: one flocktrack-world process and one flocktrack-agent process\n"
                     "per agent, exchanging samples over DDS on this machine (loopback only). Writes the world's\n"
                     "outputs to --out and every process's log to --out/logs.");
  const world::WorldOptions world_defaults;  // the defaults, written once, in the option structs
  const std::string backends = transport::built_backends_text();
  cl.option("scenario", "FILE", "scenario file (protobuf text, e.g. scenarios/sine.pbtxt)")
      .option("law", "LAW", std::string(kLawChoices), "multi")
      .option("agents", "N", "number of agent processes (default: the scenario's n)")
      .option("steps", "K", "stop after K steps (default: the scenario's duration)")
      .option("initial", "FILE.csv", "start from this state (id,qx,qy[,qz],px,py[,pz]); sets the agent count")
      .option("out", "DIR", "output folder (default: out/run-<scenario>-<law>)")
      .option("dds", "VENDOR", "DDS backend of world and agents: " + backends, transport::default_backend())
      .option("agent-dds", "LIST", "comma-separated vendors the agents cycle through (mixed-vendor run), e.g. "
                                   "fastdds,cyclonedds; default: --dds")
      .option("domain", "D", "DDS domain id, 0..82 (default: a free one, claimed for the run, so runs never collide)")
      .option("secure", "DIR",
              "DDS Security with the key store `flocktrack pki init DIR --agents N` made (one vendor; docs/security.md)")
      .option("join-timeout", "SECONDS", "how long the world waits for all agents",
              io::seconds_text(world_defaults.join_timeout))
      .option("agent-timeout", "SECONDS",
              "drop a remote agent whose control is this late (agents here are dropped only when their process "
              "is gone: a slow or paused agent costs time, never correctness)",
              io::seconds_text(world_defaults.agent_timeout))
      .option("stagger-ms", "MS", "pause between agent starts", "10")
      .option("wave", "K", "start agents K at a time, each wave once the previous one has joined (0: all at once)", "20")
      .option("snapshot-every", "K", "write every agent's state every K steps",
              std::to_string(world_defaults.snapshot_every))
      .option("cells", "SIDE,MARGIN,SLACK[,REGION]",
              "agents' range-limited discovery cells (m, m, m, cells per region topic), passed to flocktrack-agent "
              "(default: " + agent::cell_scheme_text(agent::AgentOptions{}.cells) + ")")
      .option("mode", "MODE", "lockstep (bit-identical to flocktrack sim) or realtime (agents on their own clocks, "
                              "the world on the scaled wall clock, zero-order hold of each control)", "lockstep")
      .option("time-scale", "S", "realtime: simulated seconds per wall second (0.1: ten times slower)", "1")
      .option("control-hz", "H", "realtime: control rate in simulated Hz (1/dt must be a multiple of it)", "50")
      .option("max-state-age", "MS", "realtime: agents use no neighbour state older than this (simulated ms)", "100")
      .option("kill", "K@T", "SIGKILL K agents (the highest ids) at simulated time T seconds")
      .option("join", "K@T", "realtime: start K more agent processes at simulated time T s; the world gives them "
                             "the next ids and places them at the flock's rear")
      .option("pause", "K@T,D", "SIGSTOP K agents (the highest ids not killed) at simulated time T for D wall seconds")
      .option("loss", "P", "drop P (0..1) of every UDP datagram, in a network namespace the launcher creates "
                           "(needs root and iptables; the host's interfaces are not touched)")
      .option("delay", "MS[,JITTER]", "hold every UDP datagram MS +- JITTER ms (uniform; simulated ms in realtime, "
                                      "wall ms in lockstep) in the launcher's network namespace (NFQUEUE; root)");

  io::Scenario scenario;
  std::string law, out_dir, dds;
  std::vector<std::string> agent_dds;
  int agents = 0, domain = 0, stagger_ms = 10;
  std::vector<std::string> world_args;
  std::optional<transport::DomainLease> lease;  // held until every child has exited
  std::string mode;
  std::optional<Fault> kill_fault, pause_fault, join_fault;
  int late = 0;  // --join's K
  double loss = 0.0;
  std::optional<DelaySpec> delay;
  double time_scale = 1.0;
  try {
    if (!cl.parse(argc, argv)) return 0;
    scenario = io::load_scenario_file(cl.get("scenario"));
    law = cl.get("law");
    if (!parse_law(law)) throw io::UsageError("--law must be " + std::string(kLawChoices) + ", got '" + law + "'");
    agents = static_cast<int>(cl.get_int_optional("agents", 1, 10000).value_or(scenario.agents));
    std::optional<std::string> initial = cl.get_optional("initial");
    if (initial) {
      const auto state = io::read_state_csv(*initial, scenario.dimensions);
      if (cl.has("agents") && static_cast<int>(state.size()) != agents)
        throw io::UsageError("--agents " + std::to_string(agents) + " disagrees with the " +
                             std::to_string(state.size()) + " agents of --initial " + *initial);
      agents = static_cast<int>(state.size());
    }
    dds = cl.get("dds");
    const auto built = transport::built_backends();
    auto check_vendor = [&](const std::string& v) {
      if (std::find(built.begin(), built.end(), v) == built.end())
        throw io::UsageError("DDS vendor '" + v + "' is not built into this flocktrack (built: " + backends + ")");
    };
    check_vendor(dds);
    std::stringstream list(cl.get_optional("agent-dds").value_or(dds));
    for (std::string v; std::getline(list, v, ',');) {
      check_vendor(v);
      agent_dds.push_back(v);
    }
    if (auto cells = cl.get_optional("cells")) agent::parse_cell_scheme(*cells);  // fail here, not in 120 agents
    if (auto dir = cl.get_optional("secure")) {
      std::set<std::string> vendors(agent_dds.begin(), agent_dds.end());
      vendors.insert(dds);
      use_key_store(*dir, agents, vendors.size());
    }
    // A domain of our own for the run's lifetime: two launches never share one.
    const auto range = transport::domain_ports::valid_domain_range();
    const auto requested = cl.get_int_optional("domain", range.first, range.last);
    lease.emplace(requested ? transport::DomainLease::claim(static_cast<int>(*requested))
                            : transport::DomainLease::claim_free(transport::DomainLease::guess_for(getpid())));
    domain = lease->domain();
    if (const std::string e = transport::domain_ports::plan_error(domain, agents + 10); !e.empty())
      throw io::UsageError(e);
    stagger_ms = static_cast<int>(cl.get_int("stagger-ms", 0, 10000));
    out_dir = cl.get_optional("out").value_or("out/run-" + scenario.name + "-" + law);
    world_args = {sibling("flocktrack-world").string(), "--scenario", cl.get("scenario"), "--law", law,
                  "--agents", std::to_string(agents), "--out", out_dir, "--dds", dds, "--domain",
                  std::to_string(domain), "--max-participants", std::to_string(agents + 10), "--join-timeout",
                  cl.get("join-timeout"), "--agent-timeout", cl.get("agent-timeout"), "--snapshot-every",
                  cl.get("snapshot-every"), "--progress"};
    if (initial) world_args.insert(world_args.end(), {"--initial", *initial});
    if (auto k = cl.get_int_optional("steps", 1, scenario.steps)) {
      world_args.insert(world_args.end(), {"--steps", std::to_string(*k)});
      scenario.steps = static_cast<int>(*k);
    }
    io::check_run_size(agents, scenario.steps);
    mode = cl.get("mode");
    if (mode != "lockstep" && mode != "realtime")
      throw io::UsageError("--mode must be lockstep or realtime, got '" + mode + "'");
    if (mode == "realtime") {
      try {
        world::body_every_steps(cl.get_double("control-hz"), scenario.dt);  // fail here, not in the world
      } catch (const std::invalid_argument& e) {
        throw io::UsageError(e.what());
      }
      const double scale = cl.get_double("time-scale");
      if (!(scale > 0.0 && scale <= 1000.0))
        throw io::UsageError("--time-scale must be > 0 and <= 1000, got " + cl.get("time-scale"));
      world_args.insert(world_args.end(), {"--mode", "realtime", "--time-scale", cl.get("time-scale"), "--control-hz",
                                           cl.get("control-hz")});
    }
    const double end_s = scenario.steps * scenario.dt;
    const std::string one_stays = " (one agent must stay)";
    if (auto k = cl.get_optional("kill")) kill_fault = parse_fault("kill", *k, false, agents - 1, one_stays, end_s);
    if (auto p = cl.get_optional("pause")) pause_fault = parse_fault("pause", *p, true, agents - 1, one_stays, end_s);
    if (auto j = cl.get_optional("join")) {
      if (mode != "realtime")
        throw io::UsageError("--join works in --mode realtime only: a lock-step run must equal flocktrack sim bit "
                             "for bit, and sim has no joins (docs/realtime.md)");
      join_fault = parse_fault("join", *j, false, 10000 - agents, " (at most 10000 agents in all)", end_s);
      if (join_fault->at_s <= 0.0) throw io::UsageError("--join " + *j + ": T must be > 0 (at 0, use --agents)");
      late = join_fault->count;
      if (const std::string e = transport::domain_ports::plan_error(domain, agents + late + 10); !e.empty())
        throw io::UsageError(e);
      const auto mp = std::find(world_args.begin(), world_args.end(), "--max-participants");
      *(mp + 1) = std::to_string(agents + late + 10);
      world_args.insert(world_args.end(), {"--late-joins", std::to_string(late)});
    }
    if (kill_fault && pause_fault && kill_fault->count + pause_fault->count >= agents)
      throw io::UsageError("--kill and --pause together must leave one agent running");
    if (auto p = cl.get_optional("loss")) {
      loss = cl.get_double("loss");
      if (!(loss >= 0.0 && loss < 1.0)) throw io::UsageError("--loss must be 0 <= P < 1, got " + *p);
    }
    if (auto d = cl.get_optional("delay")) delay = parse_delay(*d);
    if (mode == "realtime") time_scale = cl.get_double("time-scale");
    for (const char* exe : {"flocktrack-world", "flocktrack-agent"})
      if (!fs::exists(sibling(exe))) throw io::UsageError(std::string(exe) + " not found beside flocktrack");
  } catch (const std::exception& e) {
    std::cerr << "flocktrack run: " << e.what() << "\n";
    return 2;
  }

  const fs::path logs = fs::path(out_dir) / "logs";
  std::error_code ec;
  fs::create_directories(logs, ec);
  if (ec) {
    std::cerr << "flocktrack run: cannot create " << logs << ": " << ec.message() << "\n";
    return 2;
  }
  DelayQueue delay_queue;
  if (loss > 0.0 || delay) {
    try {
      enter_own_namespace(logs / "netns.log");
      if (loss > 0.0) {
        add_loss_rule(loss, logs / "netns.log");
        std::cerr << "flocktrack run: in a network namespace of its own, dropping " << loss
                  << " of UDP datagrams on loopback\n";
      }
      if (delay) {
        // Simulated ms in real time: the wall hold is MS / S.
        delay_queue = start_delay_queue(delay->delay_ms / time_scale, delay->jitter_ms / time_scale, 0,
                                        logs / "delay.txt");
        add_delay_rule(0, logs / "netns.log");
        std::cerr << "flocktrack run: in a network namespace of its own, holding every UDP datagram "
                  << delay->delay_ms / time_scale << " +- " << delay->jitter_ms / time_scale << " wall ms (pid "
                  << delay_queue.pid << ")\n";
      }
    } catch (const std::exception& e) {
      std::cerr << "flocktrack run: " << e.what() << "\n";
      return 1;
    }
  }
  const auto& stop = io::install_stop_handler();
  // Whatever the vendors need besides participants (e.g. a discovery server),
  // started first, stopped last, its environment passed to every child.
  std::vector<std::unique_ptr<transport::RunSupport>> supports;
  try {
    std::vector<std::string> vendors = agent_dds;
    vendors.push_back(dds);
    std::sort(vendors.begin(), vendors.end());
    vendors.erase(std::unique(vendors.begin(), vendors.end()), vendors.end());
    for (const auto& v : vendors) {
      transport::RunSupportRequest request{domain, agents + 1, logs.string(), vendors.size() > 1};
      if (auto support = transport::start_run_support(v, request)) {
        for (const auto& [key, value] : support->environment()) setenv(key.c_str(), value.c_str(), 1);
        std::cerr << "flocktrack run: started " << support->describe() << "\n";
        supports.push_back(std::move(support));
      }
    }
  } catch (const std::exception& e) {
    std::cerr << "flocktrack run: " << e.what() << "\n";
    return 1;
  }
  std::vector<Child> children;
  int world_out[2];
  if (pipe(world_out) != 0) {
    std::cerr << "flocktrack run: pipe: " << std::strerror(errno) << "\n";
    return 1;
  }
  fcntl(world_out[0], F_SETFD, FD_CLOEXEC);
  // The world's stdout: "joined k n" and "progress step steps alive" lines.
  std::string buffer;
  int joined = 0, alive = agents;
  std::map<int, int> id_of_pid;  // from the world's "joined <count> <n> <id> <pid>" lines
  auto read_world_lines = [&](int timeout_ms, auto on_progress) {
    pollfd pfd{world_out[0], POLLIN, 0};
    if (poll(&pfd, 1, timeout_ms) <= 0) return;
    char chunk[4096];
    const ssize_t got = read(world_out[0], chunk, sizeof chunk);
    if (got > 0) buffer.append(chunk, static_cast<std::size_t>(got));
    for (std::size_t nl; (nl = buffer.find('\n')) != std::string::npos; buffer.erase(0, nl + 1)) {
      std::istringstream line(buffer.substr(0, nl));
      std::string word;
      int a = 0, b = 0;
      line >> word >> a >> b;
      if (word == "joined") {
        joined = a;
        int id = -1, pid = -1;
        if (line >> id >> pid) id_of_pid[pid] = id;
      }
      if (word == "progress" && line >> alive) on_progress(a);
    }
  };
  const auto join_deadline_s = cl.get_int("join-timeout", 1, 86400);
  auto wait_for_joins = [&](int count) {
    const auto until = Clock::now() + std::chrono::seconds(join_deadline_s);
    while (joined < count && Clock::now() < until && !stop.load()) {
      read_world_lines(200, [](int) {});
      reap(children);
      if (children[0].exit_code >= 0) throw std::runtime_error("the world exited while agents were joining");
    }
    std::cerr << "flocktrack run: " << joined << " of " << agents << " agents joined\n";
  };
  // Agent process i (0.., joiners from `agents` on): its log and stats are agent-<i>.*.
  auto spawn_agent = [&](int i) {
    const std::string vendor = agent_dds[i % agent_dds.size()];
    std::vector<std::string> args = {sibling("flocktrack-agent").string(), "--dds", vendor, "--domain",
                                     std::to_string(domain), "--max-participants", std::to_string(agents + late + 10),
                                     "--join-timeout", cl.get("join-timeout")};
    if (auto cells = cl.get_optional("cells")) args.insert(args.end(), {"--cells", *cells});
    if (mode == "realtime")
      args.insert(args.end(), {"--mode", "realtime", "--time-scale", cl.get("time-scale"), "--control-hz",
                               cl.get("control-hz"), "--max-state-age", cl.get("max-state-age"), "--stats",
                               (logs / ("agent-" + std::to_string(i) + ".stats")).string()});
    children.push_back({spawn(args, logs / ("agent-" + std::to_string(i) + ".log"), -1), "agent-" + std::to_string(i)});
    if (stagger_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(stagger_ms));
  };
  const auto start = Clock::now();
  std::cerr << "flocktrack run: " << agents << " agents, " << law << ", " << dds << " on domain " << domain
            << ", logs in " << logs.string() << "\n";
  try {
    children.push_back({spawn(world_args, logs / "world.log", world_out[1]), "world"});
    close(world_out[1]);
    const int wave = static_cast<int>(cl.get_int("wave", 0, 10000));
    for (int i = 0; i < agents && !stop.load(); ++i) {
      if (wave > 0 && i > 0 && i % wave == 0) wait_for_joins(i);
      spawn_agent(i);
    }
  } catch (const std::exception& e) {
    std::cerr << "flocktrack run: " << e.what() << "\n";
    stop_all(children, std::chrono::milliseconds(2000));
    return 1;
  }

  // Who is who, for users and tests that need to signal one process: the
  // launcher's name, the pid, and the world's id once the agent has joined
  // (logs/id-<id>.log links to that agent's log).
  auto write_pids = [&] {
    std::ofstream pids(logs / "pids.txt");
    for (const Child& c : children) {
      const auto it = id_of_pid.find(c.pid);
      pids << c.name << " " << c.pid << " " << (it == id_of_pid.end() ? std::string("-") : std::to_string(it->second))
           << "\n";
      if (it != id_of_pid.end()) {
        const fs::path link = logs / ("id-" + std::to_string(it->second) + ".log");
        std::error_code ignored;
        fs::remove(link, ignored);
        fs::create_symlink(c.name + ".log", link, ignored);
      }
    }
  };
  write_pids();
  std::size_t ids_written = 0;  // pids.txt is rewritten whenever the world names another agent

  // Faults: victims are the highest ids still running and not yet faulted.
  std::vector<int> killed, paused;
  std::vector<std::pair<pid_t, Clock::time_point>> to_resume;
  auto victims = [&](int count) {
    std::vector<std::pair<int, pid_t>> by_id;  // (id, pid)
    for (const Child& c : children) {
      const auto it = id_of_pid.find(c.pid);
      if (c.exit_code >= 0 || it == id_of_pid.end()) continue;
      if (std::find(killed.begin(), killed.end(), it->second) != killed.end() ||
          std::find(paused.begin(), paused.end(), it->second) != paused.end())
        continue;
      by_id.emplace_back(it->second, c.pid);
    }
    std::sort(by_id.rbegin(), by_id.rend());
    by_id.resize(std::min<std::size_t>(by_id.size(), static_cast<std::size_t>(count)));
    return by_id;
  };
  std::vector<pid_t> joiner_pids;
  auto apply_faults = [&](int step) {
    const double t = step * scenario.dt;
    if (join_fault && !join_fault->done && t >= join_fault->at_s) {
      join_fault->done = true;
      std::cerr << "\nflocktrack run: starting " << join_fault->count << " joining agents at step " << step << "\n";
      for (int j = 0; j < join_fault->count; ++j) {
        spawn_agent(agents + j);
        joiner_pids.push_back(children.back().pid);
      }
      write_pids();
    }
    if (kill_fault && !kill_fault->done && t >= kill_fault->at_s) {
      kill_fault->done = true;
      for (const auto& [id, pid] : victims(kill_fault->count)) {
        kill(pid, SIGKILL);
        killed.push_back(id);
        std::cerr << "\nflocktrack run: killed agent id " << id << " (pid " << pid << ") at step " << step << "\n";
      }
    }
    if (pause_fault && !pause_fault->done && t >= pause_fault->at_s) {
      pause_fault->done = true;
      const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                            std::chrono::duration<double>(pause_fault->duration_s));
      for (const auto& [id, pid] : victims(pause_fault->count)) {
        kill(pid, SIGSTOP);
        paused.push_back(id);
        to_resume.emplace_back(pid, until);
        std::cerr << "\nflocktrack run: paused agent id " << id << " (pid " << pid << ") at step " << step << " for "
                  << pause_fault->duration_s << " s\n";
      }
    }
  };
  auto resume_due = [&] {
    for (auto it = to_resume.begin(); it != to_resume.end();) {
      if (Clock::now() < it->second) {
        ++it;
        continue;
      }
      kill(it->first, SIGCONT);
      it = to_resume.erase(it);
    }
  };

  // Follow the world's progress lines until it exits.
  Progress progress(scenario.steps);
  int last_step = 0;
  bool interrupted = false;
  auto next_sample = Clock::now();
  while (children[0].exit_code < 0) {
    if (Clock::now() >= next_sample) {
      sample_memory(children);
      next_sample = Clock::now() + std::chrono::seconds(2);
    }
    if (stop.load() && !interrupted) {
      interrupted = true;
      std::cerr << "\nflocktrack run: interrupted, stopping " << running(children) << " processes\n";
      stop_all(children, std::chrono::milliseconds(3000));
      break;
    }
    read_world_lines(200, [&](int step) {
      last_step = step;
      progress.update(step, "agents alive " + std::to_string(alive));
      apply_faults(step);
    });
    resume_due();
    if (id_of_pid.size() != ids_written) {
      write_pids();
      ids_written = id_of_pid.size();
    }
    reap(children);
  }
  progress.finish();
  close(world_out[0]);
  for (const auto& [pid, when] : to_resume) kill(pid, SIGCONT);  // none stays stopped past the run
  to_resume.clear();
  // Agents leave on the world's last status; give them a moment, then make sure.
  const auto until = Clock::now() + std::chrono::seconds(5);
  while (running(children) > 0 && Clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    reap(children);
  }
  stop_all(children, std::chrono::milliseconds(3000));

  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  {
    // What each process cost (bench/distributed reads it).
    std::ofstream costs(logs / "processes.csv");
    // max_rss counts shared library pages in full; max_pss shares them out
    // (peaks sampled every 2 s while stepping), max_private is the process's own.
    costs << "name,pid,exit_code,cpu_user_s,cpu_sys_s,max_rss_kib,max_pss_kib,max_private_kib\n";
    for (const Child& c : children)
      costs << c.name << "," << c.pid << "," << c.exit_code << "," << c.usage.ru_utime.tv_sec + c.usage.ru_utime.tv_usec * 1e-6
            << "," << c.usage.ru_stime.tv_sec + c.usage.ru_stime.tv_usec * 1e-6 << "," << c.usage.ru_maxrss << ","
            << c.max_pss_kib << "," << c.max_private_kib << "\n";
  }
  if (loss > 0.0 || delay) run_tool({"iptables", "-n", "-v", "-x", "-L"}, logs / "iptables.txt");
  stop_delay_queue(delay_queue);
  // The run's mode and faults, for every run (the world knows neither the
  // launcher's faults nor the agents' state ages).
  // The joiners' ids, as the world gave them ("joined ... <id> <pid>" lines).
  std::vector<int> joined_ids;
  for (const pid_t pid : joiner_pids)
    if (const auto it = id_of_pid.find(pid); it != id_of_pid.end()) joined_ids.push_back(it->second);
  std::sort(joined_ids.begin(), joined_ids.end());
  if (join_fault && joined_ids.size() != static_cast<std::size_t>(late))
    std::cerr << "flocktrack run: only " << joined_ids.size() << " of " << late << " joining agents got an id\n";
  write_pids();
  std::vector<std::pair<std::string, std::string>> fields = {
                      {"mode", "\"" + mode + "\""},
                      {"state_age_ms_p95", mode == "realtime" ? merged_state_age_p95(logs, agents + late) : "null"},
                      {"loss", io::JsonObject::format_number(loss)},
                      {"delay_ms", io::JsonObject::format_number(delay ? delay->delay_ms : 0.0)},
                      {"jitter_ms", io::JsonObject::format_number(delay ? delay->jitter_ms : 0.0)},
                      {"killed", json_ids(killed)},
                      {"paused", json_ids(paused)},
                      {"joined", json_ids(joined_ids)}};
  if (delay)  // what the holding process did (logs/delay.txt), e.g. delay_queued, delay_released
    for (auto& f : stats_fields(logs / "delay.txt", "delay_"))
      if (f.first != "delay_delay_ms" && f.first != "delay_jitter_ms") fields.push_back(std::move(f));
  add_summary_fields(fs::path(out_dir) / "summary.json", fields);
  const int world_code = children[0].exit_code;
  int failed_agents = 0;
  for (std::size_t i = 1; i < children.size(); ++i) failed_agents += children[i].exit_code != 0;
  if (interrupted) return 130;
  if (world_code != 0) {
    std::cerr << "flocktrack run: the world failed (exit " << world_code << "); see " << (logs / "world.log").string()
              << "\n";
    return 1;
  }
  // The world's own timing (summary.json), not the launcher's: it excludes
  // process start-up and shutdown.
  const std::string summary = read_text(fs::path(out_dir) / "summary.json");
  std::ostringstream line;
  line.precision(1);
  line << std::fixed << "flocktrack run: completed " << last_step << " steps in " << wall << " s";
  if (const auto join = json_number(summary, "join_s"), first = json_number(summary, "first_step_s"),
      rate = json_number(summary, "steps_per_s_after_first");
      join && first && rate)
    line << " (all joined in " << *join << " s, step 0 in " << *first << " s, then " << *rate << " steps/s)";
  std::cout << line.str() << " -> " << out_dir << " (" << failed_agents << " agent processes exited non-zero)\n";
  return 0;
}

}  // namespace flocktrack::cli
