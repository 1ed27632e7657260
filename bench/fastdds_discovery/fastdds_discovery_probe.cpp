// Discovery and lock-step probe for the Fast DDS backend.
//
//   fastdds_discovery_probe --agents N [--domain D] [--timeout S] [--rounds-s S]
//                           [--round tick|body|full|idle] [--stagger-ms M] [--server]
//
// The launcher claims its DDS domain as `flocktrack run` does (DomainLease:
// --domain D, else a free one of 1..82), so a probe never shares one with a
// run or another probe; the children join it.
//
// The launcher forks/execs itself once for the world and N times for agents.
// Every child creates a backend Participant through create_fastdds_participant
// with flocktrack's endpoint set:
//   agent i: Join writer, Assignment/Config/Status readers, Body reader in
//            partition "a<i>", State writer in its block's partition "c<b>"
//            (blocks of 10 agents), State reader in "c<b-1>","c<b>","c<b+1>",
//            Control writer;
//   world:   Join reader, Assignment/Config/Status writers, one Body writer per
//            agent (partition "a<i>"), Control reader.
// Each child reports on its stdout pipe when all of its expected matches are
// there ("M <index> <ms since launch>"). When all children matched (or the
// timeout passed) the launcher tells the world to run lock-step rounds for
// --rounds-s seconds:
//   tick: world writes one RunStatus, every agent answers with a Control;
//   body: world writes one Body to every agent (its partition), agent answers;
//   full: body + every agent writes its State and waits for the states of all
//         agents in its three blocks before answering (the runtime's pattern).
// Tuning is passed to the children through FLOCKTRACK_FASTDDS_TUNING.
// All loops are bounded by time; the launcher kills its children by PID.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "flocktrack/fastdds/fastdds_participant.hpp"
#include "flocktrack/transport/domain_lease.hpp"
#include "flocktrack/transport/domain_ports.hpp"
#include "flocktrack/transport/participant.hpp"

namespace ft = flocktrack::transport;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

namespace {

struct Options {
  int agents = 30;
  int domain = -1;  // launcher: -1 claims a free one; children always get it
  double timeout_s = 60;
  double rounds_s = 5;
  std::string round = "body";
  int stagger_ms = 0;
  bool server = false;
  int server_port = 0;  // 0: the domain's own (domain_ports::discovery_server_port)
  // child-only
  std::string role;  // "", "world", "agent"
  int index = 0;
  long long t0_ns = 0;
};

long long now_ns() { return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count(); }

double ms_since(long long t0) { return (now_ns() - t0) / 1e6; }

int block_of(int agent) { return (agent - 1) / 10; }

std::string cell_name(int block) {
  char s[32];
  std::snprintf(s, sizeof s, "c%d", block);
  return s;
}
std::string agent_partition(int agent) {
  char s[32];
  std::snprintf(s, sizeof s, "a%d", agent);
  return s;
}

ft::Partitions state_read_partitions(int agent, int agents) {
  const int b = block_of(agent), last = block_of(agents);
  ft::Partitions p;
  for (int x = std::max(0, b - 1); x <= std::min(last, b + 1); ++x) p.push_back(cell_name(x));
  return p;
}

// Agents whose state writer lands in agent's state reader (incl. itself).
int state_peers(int agent, int agents) {
  const int b = block_of(agent);
  int n = 0;
  for (int j = 1; j <= agents; ++j)
    if (std::abs(block_of(j) - b) <= 1) ++n;
  return n;
}

void say(const std::string& line) {
  const std::string l = line + "\n";
  (void)!::write(STDOUT_FILENO, l.data(), l.size());
}

std::unique_ptr<ft::Participant> participant(const Options& o, const std::string& name) {
  ft::ParticipantConfig c = ft::ParticipantConfig::from_environment(o.domain, name, o.agents + 1);
  return ft::create_fastdds_participant(c);
}

// ---- agent ------------------------------------------------------------------------

int run_agent(const Options& o) {
  const auto life_end = Clock::now() + std::chrono::duration<double>(o.timeout_s + o.rounds_s + 15);
  const int i = o.index;
  auto p = participant(o, "agent-" + std::to_string(i));
  auto join = p->create_writer<ft::JoinRequest>();
  auto assign = p->create_reader<ft::Assignment>();
  auto config = p->create_reader<ft::RunConfig>();
  auto status = p->create_reader<ft::RunStatus>();
  auto body = p->create_reader<ft::Body>({agent_partition(i)});
  auto state_w = p->create_writer<ft::NeighbourState>({cell_name(block_of(i))});
  auto state_r = p->create_reader<ft::NeighbourState>(state_read_partitions(i, o.agents));
  auto control = p->create_writer<ft::Control>();
  const int peers = state_peers(i, o.agents);
  join->write({static_cast<std::uint64_t>(i), static_cast<std::int32_t>(::getpid()), "localhost"});

  auto matched = [&] {
    return join->matched_readers() >= 1 && assign->matched_writers() >= 1 && config->matched_writers() >= 1 &&
           status->matched_writers() >= 1 && body->matched_writers() >= 1 && control->matched_readers() >= 1 &&
           state_w->matched_readers() >= peers && state_r->matched_writers() >= peers;
  };
  bool reported = false;
  const auto match_deadline = Clock::now() + std::chrono::duration<double>(o.timeout_s);
  std::vector<ft::Body> bodies;
  std::vector<ft::RunStatus> statuses;
  std::vector<ft::NeighbourState> states;
  std::map<std::uint32_t, std::set<int>> seen_states;  // step -> ids
  std::set<std::uint32_t> pending;                     // steps waiting for neighbours
  std::vector<ft::Assignment> a_sink;
  std::vector<ft::RunConfig> c_sink;
  ft::Control c;
  c.id = i;
  while (Clock::now() < life_end) {
    p->wait_for_data(20ms);
    if (!reported && matched()) {
      char line[64];
      std::snprintf(line, sizeof line, "M %d %.1f", i, ms_since(o.t0_ns));
      say(line);
      reported = true;
    } else if (!reported && Clock::now() > match_deadline) {
      std::ostringstream s;
      s << "U " << i << " join=" << join->matched_readers() << " assign=" << assign->matched_writers()
        << " config=" << config->matched_writers() << " status=" << status->matched_writers()
        << " body=" << body->matched_writers() << " control=" << control->matched_readers()
        << " state_w=" << state_w->matched_readers() << "/" << peers << " state_r=" << state_r->matched_writers()
        << "/" << peers;
      say(s.str());
      reported = true;
    }
    assign->take(a_sink);
    config->take(c_sink);
    a_sink.clear();
    c_sink.clear();
    statuses.clear();
    status->take(statuses);
    for (const auto& s : statuses) {
      if (s.phase != ft::RunPhase::Running) return 0;
      c.step = s.step;
      control->write(c);
    }
    bodies.clear();
    body->take(bodies);
    for (const auto& b : bodies) {
      if (b.expected_neighbours < 0) {  // "full" mode marker is expected_neighbours >= 0
        c.step = b.step;
        control->write(c);
      } else {
        state_w->write({i, b.step, b.q, b.p});
        pending.insert(b.step);
      }
    }
    states.clear();
    state_r->take(states);
    for (const auto& s : states) seen_states[s.step].insert(s.id);
    for (auto it = pending.begin(); it != pending.end();) {
      if (static_cast<int>(seen_states[*it].size()) >= peers) {
        c.step = *it;
        control->write(c);
        seen_states.erase(*it);
        it = pending.erase(it);
      } else {
        ++it;
      }
    }
  }
  return 0;
}

// ---- world ------------------------------------------------------------------------

int run_world(const Options& o) {
  const auto life_end = Clock::now() + std::chrono::duration<double>(o.timeout_s + o.rounds_s + 15);
  const int n = o.agents;
  auto p = participant(o, "world");
  auto join = p->create_reader<ft::JoinRequest>();
  auto assign = p->create_writer<ft::Assignment>();
  auto config = p->create_writer<ft::RunConfig>();
  auto status = p->create_writer<ft::RunStatus>();
  std::vector<std::unique_ptr<ft::Writer<ft::Body>>> bodies;
  for (int i = 1; i <= n; ++i) bodies.push_back(p->create_writer<ft::Body>({agent_partition(i)}));
  auto control = p->create_reader<ft::Control>();
  config->write({1, "probe", "multi", n});

  auto matched = [&] {
    if (join->matched_writers() < n || assign->matched_readers() < n || config->matched_readers() < n ||
        status->matched_readers() < n || control->matched_writers() < n)
      return false;
    for (const auto& b : bodies)
      if (b->matched_readers() < 1) return false;
    return true;
  };
  bool reported = false;
  const auto match_deadline = Clock::now() + std::chrono::duration<double>(o.timeout_s);
  std::vector<ft::JoinRequest> joins;
  // Wait for "go" on stdin (the launcher writes it when everybody matched).
  ::fcntl(STDIN_FILENO, F_SETFL, O_NONBLOCK);
  bool go = false;
  while (!go && Clock::now() < life_end) {
    p->wait_for_data(20ms);
    join->take(joins);
    if (!reported && matched()) {
      char line[64];
      std::snprintf(line, sizeof line, "M 0 %.1f", ms_since(o.t0_ns));
      say(line);
      reported = true;
    } else if (!reported && Clock::now() > match_deadline) {
      int body_ok = 0;
      for (const auto& b : bodies) body_ok += b->matched_readers() >= 1;
      std::ostringstream s;
      s << "U 0 join=" << join->matched_writers() << " assign=" << assign->matched_readers()
        << " config=" << config->matched_readers() << " status=" << status->matched_readers()
        << " control=" << control->matched_writers() << " bodies=" << body_ok << "/" << n;
      say(s.str());
      reported = true;
    }
    char buf[16];
    if (::read(STDIN_FILENO, buf, sizeof buf) > 0) go = true;
  }
  if (!go) return 0;

  // Lock-step rounds.
  std::vector<ft::Control> controls;
  const auto rounds_end = Clock::now() + std::chrono::duration<double>(o.rounds_s);
  std::uint32_t step = 0;
  int done = 0, stalled = 0;
  std::vector<double> round_ms;
  ft::Body b;
  b.expected_neighbours = o.round == "full" ? 1 : -1;
  if (o.round == "idle") {  // measure the background cost of a matched, silent graph
    std::this_thread::sleep_until(rounds_end);
    char line[64];
    std::snprintf(line, sizeof line, "R 0 0 %.3f 0 0", o.rounds_s);
    say(line);
    return 0;
  }
  while (Clock::now() < rounds_end) {
    ++step;
    const auto start = Clock::now();
    if (o.round == "tick") {
      status->write({1, ft::RunPhase::Running, step, ""});
    } else {
      b.step = step;
      for (int i = 1; i <= n; ++i) {
        b.id = i;
        bodies[i - 1]->write(b);
      }
    }
    std::set<int> got;
    const auto round_deadline = start + 2s;
    while (static_cast<int>(got.size()) < n && Clock::now() < round_deadline) {
      p->wait_for_data(5ms);
      controls.clear();
      control->take(controls);
      for (const auto& c : controls)
        if (c.step == step) got.insert(c.id);
    }
    if (static_cast<int>(got.size()) < n) {
      ++stalled;
    } else {
      ++done;
      round_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
    }
  }
  std::sort(round_ms.begin(), round_ms.end());
  const double med = round_ms.empty() ? 0 : round_ms[round_ms.size() / 2];
  const double p90 = round_ms.empty() ? 0 : round_ms[round_ms.size() * 9 / 10];
  std::ostringstream s;
  s << "R " << done << " " << stalled << " " << o.rounds_s << " " << med << " " << p90;
  say(s.str());
  status->write({1, ft::RunPhase::Done, step, "probe done"});
  std::this_thread::sleep_for(300ms);
  return 0;
}

// ---- launcher ---------------------------------------------------------------------

volatile sig_atomic_t g_stop = 0;  // SIGTERM/SIGINT to the launcher: clean up children
void on_signal(int) { g_stop = 1; }

struct Child {
  pid_t pid = -1;
  int out = -1;  // read end of its stdout
  int in = -1;   // write end of its stdin
  std::string buffer;
};

long rss_kib(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(f, line);)
    if (line.rfind("VmRSS:", 0) == 0) return std::atol(line.c_str() + 6);
  return 0;
}

// utime + stime of all children, in seconds.
double children_cpu_s(const std::vector<Child>& kids) {
  long long ticks = 0;
  for (const auto& k : kids) {
    std::ifstream f("/proc/" + std::to_string(k.pid) + "/stat");
    std::string all((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    const auto rp = all.rfind(')');
    if (rp == std::string::npos) continue;
    std::istringstream rest(all.substr(rp + 2));
    std::string field;
    for (int i = 3; i <= 15 && rest >> field; ++i)
      if (i == 14 || i == 15) ticks += std::atoll(field.c_str());
  }
  return static_cast<double>(ticks) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

long long udp_out_datagrams() {
  std::ifstream f("/proc/net/snmp");
  std::string line;
  while (std::getline(f, line)) {
    if (line.rfind("Udp: ", 0) == 0 && line.find("InDatagrams") == std::string::npos) {
      std::istringstream s(line.substr(5));
      long long in = 0, noports = 0, inerr = 0, out = 0;
      s >> in >> noports >> inerr >> out;
      return out;
    }
  }
  return 0;
}

Child spawn(const std::string& self, const Options& o, const std::string& role, int index) {
  int out[2], in[2];
  if (::pipe2(out, O_CLOEXEC) != 0 || ::pipe2(in, O_CLOEXEC) != 0) throw std::runtime_error("pipe");
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork");
  if (pid == 0) {
    ::dup2(in[0], STDIN_FILENO);
    ::dup2(out[1], STDOUT_FILENO);
    const std::vector<std::string> args = {self,        "--role",    role,
                                           "--index",   std::to_string(index),
                                           "--agents",  std::to_string(o.agents),
                                           "--domain",  std::to_string(o.domain),
                                           "--timeout", std::to_string(o.timeout_s),
                                           "--rounds-s", std::to_string(o.rounds_s),
                                           "--round",   o.round,
                                           "--t0",      std::to_string(o.t0_ns)};
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(self.c_str(), argv.data());
    ::_exit(127);
  }
  ::close(out[1]);
  ::close(in[0]);
  return {pid, out[0], in[1], {}};
}

int launch(const Options& o_in, const std::string& self) {
  Options o = o_in;
  ::signal(SIGTERM, on_signal);
  ::signal(SIGINT, on_signal);
  pid_t server = -1;
  if (o.server) {
    server = ft::fastdds::start_discovery_server("127.0.0.1", static_cast<std::uint16_t>(o.server_port));
    ::setenv("FLOCKTRACK_FASTDDS_DISCOVERY_SERVER", ("127.0.0.1:" + std::to_string(o.server_port)).c_str(), 1);
  }
  o.t0_ns = now_ns();
  const long long udp_at_start = udp_out_datagrams();
  std::vector<Child> kids;
  kids.push_back(spawn(self, o, "world", 0));
  for (int i = 1; i <= o.agents; ++i) {
    if (o.stagger_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(o.stagger_ms));
    kids.push_back(spawn(self, o, "agent", i));
  }
  const double spawned_ms = ms_since(o.t0_ns);
  std::map<int, double> matched_ms;
  std::vector<std::string> unmatched, results;
  long rss_world = 0, rss_agent = 0;
  const auto deadline = Clock::now() + std::chrono::duration<double>(o.timeout_s + 2);
  bool go_sent = false;
  Clock::time_point go_at{};
  double cpu_at_go = 0;
  long long udp_at_go = 0, discovery_udp = 0;
  const auto total_end = Clock::now() + std::chrono::duration<double>(o.timeout_s + o.rounds_s + 10);
  while (Clock::now() < total_end && !g_stop) {
    std::vector<pollfd> fds;
    for (const auto& k : kids) fds.push_back({k.out, POLLIN, 0});
    ::poll(fds.data(), fds.size(), 50);
    for (std::size_t j = 0; j < kids.size(); ++j) {
      if (!(fds[j].revents & (POLLIN | POLLHUP))) continue;
      char buf[4096];
      const ssize_t r = ::read(kids[j].out, buf, sizeof buf);
      if (r <= 0) continue;
      kids[j].buffer.append(buf, static_cast<std::size_t>(r));
      for (std::size_t nl; (nl = kids[j].buffer.find('\n')) != std::string::npos;) {
        const std::string line = kids[j].buffer.substr(0, nl);
        kids[j].buffer.erase(0, nl + 1);
        if (line.rfind("M ", 0) == 0) {
          int idx = 0;
          double ms = 0;
          std::sscanf(line.c_str(), "M %d %lf", &idx, &ms);
          matched_ms[idx] = ms;
        } else if (line.rfind("U ", 0) == 0) {
          unmatched.push_back(line);
        } else if (line.rfind("R ", 0) == 0) {
          results.push_back(line);
        }
      }
    }
    const bool all = static_cast<int>(matched_ms.size()) == o.agents + 1;
    if (!go_sent && (all || Clock::now() > deadline)) {
      rss_world = rss_kib(kids[0].pid);
      if (kids.size() > 1) rss_agent = rss_kib(kids[1].pid);
      (void)!::write(kids[0].in, "go\n", 3);
      go_sent = true;
      go_at = Clock::now();
      cpu_at_go = children_cpu_s(kids);
      udp_at_go = udp_out_datagrams();
      discovery_udp = udp_at_go - udp_at_start;
      if (!all) break;  // no rounds without a complete graph
    }
    if (!results.empty()) break;
  }
  const double phase_s = go_sent ? std::chrono::duration<double>(Clock::now() - go_at).count() : 0;
  const double phase_cpu = go_sent ? children_cpu_s(kids) - cpu_at_go : 0;
  const long long phase_udp = go_sent ? udp_out_datagrams() - udp_at_go : 0;
  for (auto& k : kids) ::kill(k.pid, SIGKILL);
  for (auto& k : kids) {
    ::waitpid(k.pid, nullptr, 0);
    ::close(k.out);
    ::close(k.in);
  }
  ft::fastdds::stop_discovery_server(server);

  std::vector<double> t;
  for (const auto& [idx, ms] : matched_ms) t.push_back(ms);
  std::sort(t.begin(), t.end());
  const char* tuning = std::getenv("FLOCKTRACK_FASTDDS_TUNING");
  std::printf("agents=%d domain=%d server=%d stagger_ms=%d tuning=%s spawned_ms=%.0f\n", o.agents, o.domain, o.server,
              o.stagger_ms, tuning ? tuning : "(default)", spawned_ms);
  std::printf("matched %zu/%d  median_ms=%.0f  all_ms=%s  rss_world_mib=%.1f rss_agent_mib=%.1f\n", t.size(),
              o.agents + 1, t.empty() ? 0.0 : t[t.size() / 2],
              static_cast<int>(t.size()) == o.agents + 1 ? std::to_string(static_cast<int>(t.back())).c_str() : "TIMEOUT",
              rss_world / 1024.0, rss_agent / 1024.0);
  std::printf("discovery: %lld UDP datagrams sent (host-wide); after match: %.1f s, %.2f CPU-s (%.0f%% of one core), %lld datagrams\n",
              discovery_udp, phase_s, phase_cpu, phase_s > 0 ? 100 * phase_cpu / phase_s : 0.0, phase_udp);
  for (std::size_t j = 0; j < unmatched.size() && j < 5; ++j) std::printf("  %s\n", unmatched[j].c_str());
  if (unmatched.size() > 5) std::printf("  ... %zu unmatched\n", unmatched.size());
  for (const auto& r : results) {
    int done = 0, stalled = 0;
    double secs = 0, med = 0, p90 = 0;
    std::sscanf(r.c_str(), "R %d %d %lf %lf %lf", &done, &stalled, &secs, &med, &p90);
    std::printf("rounds(%s): %d in %.1fs = %.1f rounds/s, stalled=%d, median_ms=%.2f p90_ms=%.2f\n", o.round.c_str(),
                done, secs, done / secs, stalled, med, p90);
  }
  return static_cast<int>(t.size()) == o.agents + 1 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int a = 1; a < argc; ++a) {
    const std::string k = argv[a];
    auto next = [&]() -> std::string {
      if (a + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", k.c_str());
        std::exit(2);
      }
      return argv[++a];
    };
    if (k == "--agents") o.agents = std::stoi(next());
    else if (k == "--domain") o.domain = std::stoi(next());
    else if (k == "--timeout") o.timeout_s = std::stod(next());
    else if (k == "--rounds-s") o.rounds_s = std::stod(next());
    else if (k == "--round") o.round = next();
    else if (k == "--stagger-ms") o.stagger_ms = std::stoi(next());
    else if (k == "--server") o.server = true;
    else if (k == "--server-port") o.server_port = std::stoi(next());
    else if (k == "--role") o.role = next();
    else if (k == "--index") o.index = std::stoi(next());
    else if (k == "--t0") o.t0_ns = std::stoll(next());
    else {
      std::fprintf(stderr,
                   "usage: %s --agents N [--domain D] [--timeout S] [--rounds-s S] [--round tick|body|full|idle] "
                   "[--stagger-ms M] [--server [--server-port P]]\n",
                   argv[0]);
      return 2;
    }
  }
  try {
    if (o.role == "world") return run_world(o);
    if (o.role == "agent") return run_agent(o);
    char self[4096];
    const ssize_t n = ::readlink("/proc/self/exe", self, sizeof self - 1);
    if (n <= 0) return 2;
    self[n] = '\0';
    const ft::DomainLease lease = o.domain < 0 ? ft::DomainLease::claim_free(ft::DomainLease::guess_for(::getpid()))
                                               : ft::DomainLease::claim(o.domain);
    o.domain = lease.domain();
    if (o.server_port == 0) o.server_port = ft::domain_ports::discovery_server_port(o.domain);
    return launch(o, self);
  } catch (const std::invalid_argument& e) {  // a bad --domain, named in the message
    std::fprintf(stderr, "launcher: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s %d: %s\n", o.role.empty() ? "launcher" : o.role.c_str(), o.index, e.what());
    return 3;
  }
}
