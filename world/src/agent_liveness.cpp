#include "flocktrack/world/agent_liveness.hpp"

#include <unistd.h>

#include <fstream>
#include <sstream>

namespace flocktrack::world {
namespace {

struct ProcStat {
  char state = '?';
  unsigned long long start_time = 0;
};

std::optional<ProcStat> read_stat(int pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(in, line)) return std::nullopt;
  // "pid (comm) state ...": comm may hold spaces and parentheses, so parse from the last ')'.
  const auto close = line.rfind(')');
  if (close == std::string::npos) return std::nullopt;
  std::istringstream rest(line.substr(close + 1));
  ProcStat s;
  rest >> s.state;
  std::string field;
  for (int i = 4; i < 22 && rest >> field; ++i) {}  // fields 4..21
  if (!(rest >> s.start_time)) return std::nullopt;
  return s;
}

std::string this_host() {
  char buf[256] = {0};
  gethostname(buf, sizeof buf - 1);
  return buf;
}

}  // namespace

std::optional<LocalProcess> find_local_agent(int pid, const std::string& host) {
  if (pid <= 0 || host != this_host()) return std::nullopt;
  std::ifstream comm("/proc/" + std::to_string(pid) + "/comm");
  std::string name;
  // The kernel keeps 15 characters of the name: "flocktrack-agen".
  if (!std::getline(comm, name) || std::string("flocktrack-agent").rfind(name, 0) != 0 || name.size() < 15)
    return std::nullopt;
  const auto stat = read_stat(pid);
  if (!stat) return std::nullopt;
  return LocalProcess{pid, stat->start_time};
}

Liveness probe(const LocalProcess& process) {
  const auto stat = read_stat(process.pid);
  if (!stat || stat->state == 'Z' || stat->state == 'X' || stat->start_time != process.start_time)
    return Liveness::Dead;
  if (stat->state == 'T' || stat->state == 't') return Liveness::Paused;
  return Liveness::Alive;
}

}  // namespace flocktrack::world
