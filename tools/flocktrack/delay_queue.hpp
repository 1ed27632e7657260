// `flocktrack run --delay MS[,JITTER]`: this kernel has no netem qdisc
// ("Specified qdisc kind is unknown"), but it has nfnetlink_queue. So the
// launcher, inside the network namespace of its own (as for --loss), sends
// every UDP datagram on lo to NFQUEUE and a child process holds each one for
// MS ± JITTER (uniform) before it lets it through: a real delay on the wire
// (and, with jitter, reordering, as netem does), seen by both vendors alike.
// Spoken directly over an AF_NETLINK socket (no libnetfilter-queue needed).
//
// Two holds, told apart by the datagram's destination port (domain_ports.hpp:
// user-traffic ports are odd, metatraffic ports even): the flock's samples
// get the data hold, DDS's discovery the protocol hold. In real time they
// differ: the data hold is MS / S wall ms, MS simulated; the protocol hold is
// MS wall ms, because discovery's timers run on the wall clock, unscaled.
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <string>

namespace flocktrack::cli {

struct DelaySpec {
  double delay_ms = 0.0;   // as given (simulated ms in real-time mode)
  double jitter_ms = 0.0;  // 0 <= jitter <= delay
};

// "MS" or "MS,JITTER"; throws io::UsageError naming the value.
DelaySpec parse_delay(const std::string& text);

// One hold, in wall ms: uniform in [delay - jitter, delay + jitter].
struct WallHold {
  double delay_ms = 0.0;
  double jitter_ms = 0.0;
};

struct DelayQueue {
  pid_t pid = -1;  // the holding process (a child of the launcher)
};

// Forks the holding process (`data` for datagrams to user-traffic ports,
// `protocol` for those to metatraffic ports) and returns once it has bound
// queue `queue_num`; the caller
// then adds the iptables NFQUEUE rule (before the bind, queued datagrams
// would be dropped). Must run inside the run's own network namespace. At exit
// (SIGTERM) the child writes its counts to `stats`. Throws
// std::runtime_error with the reason.
DelayQueue start_delay_queue(WallHold data, WallHold protocol, int queue_num, const std::filesystem::path& stats);

// SIGTERM and reap (bounded; SIGKILL after 2 s).
void stop_delay_queue(DelayQueue& queue);

}  // namespace flocktrack::cli
