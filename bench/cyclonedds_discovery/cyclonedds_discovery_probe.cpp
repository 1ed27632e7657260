// Discovery and lock-step probe for the Cyclone DDS backend.
//
// The parent spawns 1 world + N agent processes (fork/exec of this binary),
// each creating one Participant through create_cyclonedds_participant with
// the endpoint set of a real run:
//   agent i: join writer, assignment/config/status readers, body reader in
//            partition "a<i>", state writer in its cell "c<k>" and state
//            reader on cells k-1..k+1, control writer;
//   world:   join reader, assignment/config/status writers, control reader,
//            and one body writer per agent, in partition "a<i>".
// Each child reports when all its expected matches are there. Then the world
// runs bare lock-step rounds: (1) status tick -> every agent replies with a
// Control, (2) a Body to each agent -> every agent replies.
//
// Everything is bounded in time; children are killed by PID.
//
//   cyclonedds_discovery_probe --n 120 [--domain D] [--stagger-ms 0]
//       [--timeout-s 60] [--round-s 5] [--cell-size 10] [--xml '<CycloneDDS>..']
//
// The parent claims its DDS domain as `flocktrack run` does (DomainLease:
// --domain D, else a free one of 1..82), so a probe never shares one with a
// run or another probe; the children join it.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <dirent.h>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "flocktrack/cyclonedds/cyclonedds_participant.hpp"
#include "flocktrack/transport/domain_lease.hpp"
#include "flocktrack/transport/participant.hpp"

namespace ft = flocktrack::transport;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {

struct Options {
  int n = 30;
  int domain = -1;  // parent: -1 claims a free one; children always get it
  int stagger_ms = 0;
  int timeout_s = 60;
  int round_s = 5;
  int cell_size = 10;
  int max_participants = 0;  // 0: n + 4
  std::string xml;           // extra Cyclone XML fragment for the children
  std::string traced_xml;    // ... and one for one child only (e.g. tracing)
  int traced_id = -1;        // which: -1 the world, else agent id
  // child-only
  std::string role;
  int id = -1;
  int report_fd = -1;
  int go_fd = -1;
};

// Builds "<prefix><number>" (avoids "literal" + std::string, which trips a
// GCC 12 -Wrestrict false positive).
std::string named(const char* prefix, int number) {
  std::string s(prefix);
  s += std::to_string(number);
  return s;
}

template <class... Ts>
std::string words(const Ts&... parts) {
  std::ostringstream out;
  ((out << parts << ' '), ...);
  std::string s = out.str();
  s.pop_back();
  return s;
}

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

void report(int fd, const std::string& line) {
  const std::string l = line + "\n";
  [[maybe_unused]] ssize_t w = ::write(fd, l.data(), l.size());  // < PIPE_BUF: atomic
}

long rss_kb(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/status");
  std::string k;
  long v = 0;
  while (f >> k) {
    if (k == "VmRSS:") {
      f >> v;
      return v;
    }
  }
  return 0;
}

int threads(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/status");
  std::string k;
  int v = 0;
  while (f >> k) {
    if (k == "Threads:") {
      f >> v;
      return v;
    }
  }
  return 0;
}

double cpu_s(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/stat");
  std::string s((std::istreambuf_iterator<char>(f)), {});
  const auto close = s.rfind(')');
  if (close == std::string::npos) return 0;
  std::istringstream in(s.substr(close + 2));
  std::string field;
  long utime = 0, stime = 0;
  for (int i = 3; i <= 15 && in >> field; ++i) {
    if (i == 14) utime = std::stol(field);
    if (i == 15) stime = std::stol(field);
  }
  return double(utime + stime) / double(sysconf(_SC_CLK_TCK));
}

int cell_of(int id, const Options& o) { return id / o.cell_size; }
int cells(const Options& o) { return (o.n + o.cell_size - 1) / o.cell_size; }
int agents_in_cell(int c, const Options& o) {
  if (c < 0 || c >= cells(o)) return 0;
  return std::min(o.n, (c + 1) * o.cell_size) - c * o.cell_size;
}
ft::Partitions reader_cells(int id, const Options& o) {
  ft::Partitions p;
  for (int c = cell_of(id, o) - 1; c <= cell_of(id, o) + 1; ++c)
    if (c >= 0 && c < cells(o)) p.push_back(named("c", c));
  return p;
}

ft::ParticipantConfig child_config(const Options& o, const std::string& name) {
  ft::ParticipantConfig c;
  c.domain_id = o.domain;
  c.name = name;
  c.max_participants = o.max_participants > 0 ? o.max_participants : o.n + 4;
  return c;
}

// ---- agent ---------------------------------------------------------------------

int run_agent(const Options& o) {
  const auto t0 = Clock::now();
  auto p = ft::create_cyclonedds_participant(child_config(o, named("agent-", o.id)));
  const double created_ms = ms_since(t0);
  const int cell = cell_of(o.id, o);
  auto join = p->create_writer<ft::JoinRequest>();
  auto assignment = p->create_reader<ft::Assignment>();
  auto config = p->create_reader<ft::RunConfig>();
  auto status = p->create_reader<ft::RunStatus>();
  auto body = p->create_reader<ft::Body>({named("a", o.id)});
  auto state_w = p->create_writer<ft::NeighbourState>({named("c", cell)});
  auto state_r = p->create_reader<ft::NeighbourState>(reader_cells(o.id, o));
  auto control = p->create_writer<ft::Control>();
  const int neighbours = agents_in_cell(cell - 1, o) + agents_in_cell(cell, o) + agents_in_cell(cell + 1, o);

  auto matched = [&] {
    return std::min(join->matched_readers(), 1) + std::min(assignment->matched_writers(), 1) +
           std::min(config->matched_writers(), 1) + std::min(status->matched_writers(), 1) +
           std::min(body->matched_writers(), 1) + std::min(control->matched_readers(), 1) +
           std::min(state_w->matched_readers(), neighbours) + std::min(state_r->matched_writers(), neighbours);
  };
  const int expected = 6 + 2 * neighbours;
  const int lifetime_s = o.timeout_s + 4 * o.round_s + 30;
  const auto deadline = t0 + std::chrono::seconds(lifetime_s);
  bool ready = false;
  auto last_progress = Clock::now();
  std::uint32_t last_status_step = 0, last_body_step = 0;
  std::vector<ft::RunStatus> st;
  std::vector<ft::Body> bodies;
  while (Clock::now() < deadline && getppid() != 1) {
    if (!ready) {
      const int m = matched();
      if (m >= expected) {
        ready = true;
        report(o.report_fd,
               words("ready agent", o.id, ms_since(t0), created_ms, p->counters().snapshot().discovery_events));
      } else if (Clock::now() - last_progress > 5s) {
        last_progress = Clock::now();
        report(o.report_fd, words("progress agent", o.id, m, expected));
      }
    }
    p->wait_for_data(ready ? 50ms : 20ms);
    st.clear();
    status->take(st);
    for (const auto& s : st) {
      if (s.phase != ft::RunPhase::Running) return 0;
      if (s.step > last_status_step) {
        last_status_step = s.step;
        control->write({o.id, s.step, {}, 0, 0, {}});
      }
    }
    bodies.clear();
    body->take(bodies);
    for (const auto& b : bodies) {
      if (b.step > last_body_step) {
        last_body_step = b.step;
        control->write({o.id, b.step, {}, 0, 0, {}});
      }
    }
  }
  return 0;
}

// ---- world ---------------------------------------------------------------------

int run_world(const Options& o) {
  const auto t0 = Clock::now();
  auto p = ft::create_cyclonedds_participant(child_config(o, "world"));
  const double created_ms = ms_since(t0);
  auto join = p->create_reader<ft::JoinRequest>();
  auto assignment = p->create_writer<ft::Assignment>();
  auto config = p->create_writer<ft::RunConfig>();
  auto status = p->create_writer<ft::RunStatus>();
  auto control = p->create_reader<ft::Control>();
  std::vector<std::unique_ptr<ft::Writer<ft::Body>>> body;
  for (int i = 0; i < o.n; ++i) body.push_back(p->create_writer<ft::Body>({named("a", i)}));

  auto matched = [&] {
    int m = std::min(join->matched_writers(), o.n) + std::min(assignment->matched_readers(), o.n) +
            std::min(config->matched_readers(), o.n) + std::min(status->matched_readers(), o.n) +
            std::min(control->matched_writers(), o.n);
    for (const auto& b : body) m += std::min(b->matched_readers(), 1);
    return m;
  };
  const int expected = 6 * o.n;
  const auto deadline = t0 + std::chrono::seconds(o.timeout_s + 5);
  auto last_progress = Clock::now();
  bool ready = false;
  while (Clock::now() < deadline && getppid() != 1) {
    const int m = matched();
    if (m >= expected) {
      ready = true;
      report(o.report_fd, words("ready world -1", ms_since(t0), created_ms, p->counters().snapshot().discovery_events));
      break;
    }
    if (Clock::now() - last_progress > 5s) {
      last_progress = Clock::now();
      report(o.report_fd, words("progress world -1", m, expected));
    }
    std::this_thread::sleep_for(20ms);
  }
  if (!ready) return 1;

  // Wait for the parent's go (everyone matched, or the parent gave up).
  pollfd pfd{o.go_fd, POLLIN, 0};
  if (poll(&pfd, 1, (o.timeout_s + 5) * 1000) <= 0) return 1;

  std::vector<ft::Control> got;
  auto run_rounds = [&](const char* mode, std::uint32_t first_step, auto&& tick) {
    std::uint32_t step = first_step;
    int rounds = 0, stalls = 0;
    const auto start = Clock::now();
    const auto end = start + std::chrono::seconds(o.round_s);
    while (Clock::now() < end) {
      ++step;
      tick(step);
      std::set<int> replied;
      const auto round_deadline = Clock::now() + 2s;
      while (static_cast<int>(replied.size()) < o.n && Clock::now() < round_deadline) {
        p->wait_for_data(5ms);
        got.clear();
        control->take(got);
        for (const auto& c : got)
          if (c.step == step) replied.insert(c.id);
      }
      if (static_cast<int>(replied.size()) < o.n) ++stalls;
      else ++rounds;
    }
    const double s = std::chrono::duration<double>(Clock::now() - start).count();
    char line[200];
    std::snprintf(line, sizeof line, "rounds %s %d %.3f %d", mode, rounds, s, stalls);
    report(o.report_fd, line);
  };
  run_rounds("status", 0, [&](std::uint32_t step) { status->write({1, ft::RunPhase::Running, step, ""}); });
  run_rounds("body", 0, [&](std::uint32_t step) {
    for (int i = 0; i < o.n; ++i) body[i]->write({i, step, 0.0, {}, {}, {}, {}, 0, o.n});
  });
  status->write({1, ft::RunPhase::Done, 0, "probe finished"});
  std::this_thread::sleep_for(300ms);  // let the Done reach the agents
  return 0;
}

// ---- parent --------------------------------------------------------------------

struct ChildInfo {
  pid_t pid = -1;
  std::string role;
  int id = 0;
  bool ready = false;
  double ready_ms = 0;  // since the parent's first spawn
  std::string progress;
};

// UDP sockets of the children bound to anything but 127.0.0.1 / 0.0.0.0.
int foreign_sockets(const std::vector<ChildInfo>& kids, int* total) {
  std::set<std::string> inodes;
  for (const auto& k : kids) {
    const std::string dir = "/proc/" + std::to_string(k.pid) + "/fd";
    DIR* d = opendir(dir.c_str());
    if (d == nullptr) continue;
    while (dirent* e = readdir(d)) {
      char target[128] = {};
      const std::string path = dir + "/" + e->d_name;
      const ssize_t n = readlink(path.c_str(), target, sizeof target - 1);
      if (n > 8 && std::strncmp(target, "socket:[", 8) == 0) inodes.insert(std::string(target + 8, target + n - 1));
    }
    closedir(d);
  }
  int bad = 0;
  *total = 0;
  for (const char* table : {"/proc/net/udp", "/proc/net/udp6"}) {
    std::ifstream f(table);
    std::string line;
    std::getline(f, line);
    while (std::getline(f, line)) {
      std::istringstream s(line);
      std::string sl, loc, rem, st, q, tr, rt, uid, to, inode;
      s >> sl >> loc >> rem >> st >> q >> tr >> rt >> uid >> to >> inode;
      if (!inodes.count(inode)) continue;
      ++*total;
      const std::string addr = loc.substr(0, loc.find(':'));
      if (addr != "0100007F" && addr != "00000000") ++bad;
    }
  }
  return bad;
}

// System-wide UDP counters (/proc/net/snmp): datagrams in, to closed ports,
// dropped for a full receive buffer.
struct UdpStats {
  long long in = 0, no_ports = 0, rcvbuf_errors = 0, out = 0;
};
UdpStats udp_stats() {
  std::ifstream f("/proc/net/snmp");
  std::string header, values, line;
  while (std::getline(f, line)) {
    if (line.rfind("Udp:", 0) != 0) continue;
    if (header.empty()) header = line;
    else values = line;
  }
  std::istringstream h(header), v(values);
  std::string name, value;
  UdpStats s;
  while (h >> name && v >> value) {
    if (name == "InDatagrams") s.in = std::stoll(value);
    if (name == "NoPorts") s.no_ports = std::stoll(value);
    if (name == "RcvbufErrors") s.rcvbuf_errors = std::stoll(value);
    if (name == "OutDatagrams") s.out = std::stoll(value);
  }
  return s;
}

long long eth0_tx_packets() {
  std::ifstream f("/sys/class/net/eth0/statistics/tx_packets");
  long long v = -1;
  f >> v;
  return v;
}

int run_parent(const Options& o, const std::string& self) {
  int rep[2], go[2];
  if (pipe(rep) != 0 || pipe(go) != 0) return 2;
  if (!o.xml.empty()) setenv("FLOCKTRACK_CYCLONEDDS_XML", o.xml.c_str(), 1);
  std::printf("cyclonedds discovery probe: n=%d domain=%d stagger=%d ms timeout=%d s\n", o.n, o.domain, o.stagger_ms,
              o.timeout_s);
  std::printf("config: %s%s%s\n", ft::cyclonedds_config_xml(child_config(o, "x")).c_str(),
              o.xml.empty() ? "" : " + ", o.xml.c_str());
  std::fflush(stdout);
  const long long tx0 = eth0_tx_packets();
  const UdpStats udp0 = udp_stats();
  UdpStats udp_ready{};
  double load1 = 0;
  {
    std::ifstream la("/proc/loadavg");
    la >> load1;
  }

  std::vector<ChildInfo> kids;
  const auto t0 = Clock::now();
  auto spawn = [&](const std::string& role, int id) {
    const pid_t pid = fork();
    if (pid == 0) {
      if (id == o.traced_id && !o.traced_xml.empty()) {
        std::string x = o.xml.empty() ? o.traced_xml : o.xml + "," + o.traced_xml;
        setenv("FLOCKTRACK_CYCLONEDDS_XML", x.c_str(), 1);
      }
      close(rep[0]);
      close(go[1]);
      std::vector<std::string> args = {self,
                                       "--child",
                                       role,
                                       "--id",
                                       std::to_string(id),
                                       "--report-fd",
                                       std::to_string(rep[1]),
                                       "--go-fd",
                                       std::to_string(go[0]),
                                       "--n",
                                       std::to_string(o.n),
                                       "--domain",
                                       std::to_string(o.domain),
                                       "--timeout-s",
                                       std::to_string(o.timeout_s),
                                       "--round-s",
                                       std::to_string(o.round_s),
                                       "--cell-size",
                                       std::to_string(o.cell_size),
                                       "--max-participants",
                                       std::to_string(o.max_participants)};
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(self.c_str(), argv.data());
      _exit(127);
    }
    ChildInfo k;
    k.pid = pid;
    k.role = role;
    k.id = id;
    kids.push_back(k);
  };
  spawn("world", -1);
  for (int i = 0; i < o.n; ++i) {
    // On an absolute schedule, so a starved parent does not stretch the start.
    if (o.stagger_ms > 0) std::this_thread::sleep_until(t0 + std::chrono::milliseconds(o.stagger_ms * (i + 1)));
    spawn("agent", i);
  }
  const double spawn_ms = ms_since(t0);
  close(rep[1]);
  close(go[0]);

  std::map<std::pair<std::string, int>, std::size_t> index;
  for (std::size_t i = 0; i < kids.size(); ++i) index[{kids[i].role, kids[i].id}] = i;
  std::map<std::string, std::vector<std::string>> rounds;
  std::string buf;
  int ready = 0;
  bool go_sent = false;
  double all_ready_ms = -1;
  double ready_cpu = 0;
  long ready_rss = 0;
  int ready_threads = 0;
  const auto deadline = t0 + std::chrono::seconds(o.timeout_s);
  const auto hard_deadline = deadline + std::chrono::seconds(4 * o.round_s + 15);
  bool eof = false;
  while (!eof && Clock::now() < hard_deadline && rounds.size() < 2) {
    if (!go_sent && (ready == static_cast<int>(kids.size()) || Clock::now() >= deadline)) {
      if (ready == static_cast<int>(kids.size())) {
        all_ready_ms = ms_since(t0);
        udp_ready = udp_stats();
        for (const auto& k : kids) {
          ready_cpu += cpu_s(k.pid);
          ready_rss += rss_kb(k.pid);
          ready_threads += threads(k.pid);
        }
        [[maybe_unused]] ssize_t w = ::write(go[1], "go\n", 3);
      }
      go_sent = true;
      if (ready != static_cast<int>(kids.size())) break;
    }
    pollfd pfd{rep[0], POLLIN, 0};
    if (poll(&pfd, 1, 100) <= 0) continue;
    char tmp[4096];
    const ssize_t n = read(rep[0], tmp, sizeof tmp);
    if (n <= 0) {
      eof = true;
      continue;
    }
    buf.append(tmp, n);
    for (std::size_t nl; (nl = buf.find('\n')) != std::string::npos; buf.erase(0, nl + 1)) {
      std::istringstream line(buf.substr(0, nl));
      std::string kind, role;
      int id = 0;
      line >> kind;
      if (kind == "rounds") {
        std::string mode;
        line >> mode;
        rounds[mode] = {buf.substr(0, nl)};
        continue;
      }
      line >> role >> id;
      auto it = index.find({role, id});
      if (it == index.end()) continue;
      ChildInfo& k = kids[it->second];
      if (kind == "ready" && !k.ready) {
        k.ready = true;
        k.ready_ms = ms_since(t0);
        ++ready;
      } else if (kind == "progress") {
        std::string a, b;
        line >> a >> b;
        k.progress = a + "/" + b;
      }
    }
  }

  int sockets = 0;
  const int foreign = foreign_sockets(kids, &sockets);
  std::vector<double> times;
  for (const auto& k : kids)
    if (k.ready) times.push_back(k.ready_ms);
  std::sort(times.begin(), times.end());
  std::printf("spawned %zu processes in %.0f ms\n", kids.size(), spawn_ms);
  if (all_ready_ms >= 0) {
    std::printf("ALL MATCHED: %d/%zu ready after %.0f ms (median %.0f ms)\n", ready, kids.size(), all_ready_ms,
                times[times.size() / 2]);
    std::printf("at all-matched: %.1f CPU-s total in children, RSS %.1f MiB avg, %.1f threads avg\n", ready_cpu,
                ready_rss / 1024.0 / kids.size(), double(ready_threads) / kids.size());
    std::printf("UDP until all-matched (system-wide): %lld datagrams out, %lld to closed ports, %lld receive-buffer drops\n",
                udp_ready.out - udp0.out, udp_ready.no_ports - udp0.no_ports,
                udp_ready.rcvbuf_errors - udp0.rcvbuf_errors);
  } else {
    std::printf("NOT ALL MATCHED: %d/%zu ready within %d s\n", ready, kids.size(), o.timeout_s);
    int shown = 0;
    for (const auto& k : kids)
      if (!k.ready && shown++ < 10)
        std::printf("  %s %d: matched %s\n", k.role.c_str(), k.id, k.progress.empty() ? "?" : k.progress.c_str());
  }
  for (const char* mode : {"status", "body"}) {
    auto it = rounds.find(mode);
    if (it == rounds.end()) continue;
    const std::string text = it->second[0];
    std::istringstream in(text);
    std::string kind, m;
    int count = 0, stalls = 0;
    double secs = 0;
    in >> kind >> m >> count >> secs >> stalls;
    std::printf("lock-step rounds (%s tick -> %d replies): %d rounds in %.2f s = %.1f rounds/s, %d stalled rounds\n",
                mode, o.n, count, secs, count / secs, stalls);
  }
  const long long tx1 = eth0_tx_packets();
  const UdpStats udp1 = udp_stats();
  std::printf("UDP whole run (system-wide): %lld datagrams out, %lld receive-buffer drops; load average at start %.1f\n",
              udp1.out - udp0.out, udp1.rcvbuf_errors - udp0.rcvbuf_errors, load1);
  std::printf("UDP sockets of children: %d, bound to a non-loopback address: %d; eth0 tx packets during run: %lld\n",
              sockets, foreign, tx1 - tx0);

  // Cleanup by PID: let them exit, then TERM, then KILL.
  const auto stop_deadline = Clock::now() + 3s;
  auto reap = [&] {
    int alive = 0;
    for (auto& k : kids) {
      if (k.pid <= 0) continue;
      if (waitpid(k.pid, nullptr, WNOHANG) == k.pid) k.pid = -1;
      else ++alive;
    }
    return alive;
  };
  while (reap() > 0 && Clock::now() < stop_deadline) std::this_thread::sleep_for(50ms);
  for (auto& k : kids)
    if (k.pid > 0) kill(k.pid, SIGTERM);
  const auto term_deadline = Clock::now() + 3s;
  while (reap() > 0 && Clock::now() < term_deadline) std::this_thread::sleep_for(50ms);
  for (auto& k : kids)
    if (k.pid > 0) kill(k.pid, SIGKILL), waitpid(k.pid, nullptr, 0);
  return all_ready_ms >= 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--n") o.n = std::stoi(next());
    else if (a == "--domain") o.domain = std::stoi(next());
    else if (a == "--stagger-ms") o.stagger_ms = std::stoi(next());
    else if (a == "--timeout-s") o.timeout_s = std::stoi(next());
    else if (a == "--round-s") o.round_s = std::stoi(next());
    else if (a == "--cell-size") o.cell_size = std::max(1, std::stoi(next()));
    else if (a == "--max-participants") o.max_participants = std::stoi(next());
    else if (a == "--xml") o.xml = next();
    else if (a == "--traced-xml") o.traced_xml = next();
    else if (a == "--traced-id") o.traced_id = std::stoi(next());
    else if (a == "--child") o.role = next();
    else if (a == "--id") o.id = std::stoi(next());
    else if (a == "--report-fd") o.report_fd = std::stoi(next());
    else if (a == "--go-fd") o.go_fd = std::stoi(next());
    else {
      std::fprintf(stderr,
                   "usage: %s [--n N] [--domain D] [--stagger-ms MS] [--timeout-s S] [--round-s S] [--cell-size K] "
                   "[--max-participants M] [--xml FRAGMENT] [--traced-xml FRAGMENT [--traced-id ID]]\n",
                   argv[0]);
      return 2;
    }
  }
  try {
    if (o.role == "agent") return run_agent(o);
    if (o.role == "world") return run_world(o);
    char self[4096] = {};
    const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
    const ft::DomainLease lease = o.domain < 0 ? ft::DomainLease::claim_free(ft::DomainLease::guess_for(getpid()))
                                               : ft::DomainLease::claim(o.domain);
    o.domain = lease.domain();
    return run_parent(o, n > 0 ? std::string(self, n) : std::string(argv[0]));
  } catch (const std::invalid_argument& e) {  // a bad --domain, named in the message
    std::fprintf(stderr, "probe: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s %d: %s\n", o.role.empty() ? "probe" : o.role.c_str(), o.id, e.what());
    return 3;
  }
}
