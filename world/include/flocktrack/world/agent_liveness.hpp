// How the world tells a dead agent from a slow one. Lock-step must trade
// time, never correctness: a slow, starved or paused (SIGSTOP) agent is
// waited for, only a dead one is dropped. For an agent process on this
// host (same host name, and /proc shows that pid running flocktrack-agent
// since it joined) the kernel says which it is; for a remote agent (another
// host or container) nothing on the wire tells a paused process from a dead
// one, so the world falls back to a deadline (--agent-timeout).
#pragma once

#include <optional>
#include <string>

namespace flocktrack::world {

// Paused: stopped by a signal (SIGSTOP, or a debugger), waited for.
enum class Liveness { Alive, Paused, Dead };

// A process as /proc showed it when it joined; pid reuse cannot fool it.
struct LocalProcess {
  int pid = 0;
  unsigned long long start_time = 0;  // field 22 of /proc/<pid>/stat, clock ticks since boot
};

// The agent's process, if `host` is this host's name and `pid` runs
// flocktrack-agent here; nullopt for a remote (or unrecognisable) agent.
std::optional<LocalProcess> find_local_agent(int pid, const std::string& host);

// Dead: gone, a zombie, or a new process with a recycled pid.
Liveness probe(const LocalProcess& process);

}  // namespace flocktrack::world
