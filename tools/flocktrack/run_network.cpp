#include "run_network.hpp"

#include <sched.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <stdexcept>
#include <string>

#include "child_processes.hpp"

namespace flocktrack::cli {
namespace {

namespace fs = std::filesystem;

void enter_own_namespace(const fs::path& log) {
  if (unshare(CLONE_NEWNET) != 0)
    throw std::runtime_error(std::string("--loss and --delay need a network namespace of their own: "
                                         "unshare(CLONE_NEWNET): ") +
                             std::strerror(errno) + " (run as root)");
  if (run_tool({"ip", "link", "set", "lo", "up"}, log) != 0)
    throw std::runtime_error("'ip link set lo up' failed in the run's namespace; see " + log.string());
}

// --loss: iptables drops `probability` of every UDP datagram into lo.
void add_loss_rule(double probability, const fs::path& log) {
  char p[32];
  std::snprintf(p, sizeof p, "%.6f", probability);
  if (run_tool({"iptables", "-A", "INPUT", "-i", "lo", "-p", "udp", "-m", "statistic", "--mode", "random",
                "--probability", p, "-j", "DROP"},
               log) != 0)
    throw std::runtime_error("--loss: iptables could not add the statistic DROP rule (Debian package iptables); see " +
                             log.string());
}

// --delay: every UDP datagram arriving on lo goes to the holding process
// (delay_queue.hpp), already bound to the queue. On INPUT, not OUTPUT: lo has
// already taken the datagram off its sender's account there, as a network in
// between would. Held on OUTPUT, it stayed charged to the sending socket, and
// at n = 120 the world's sends blocked on a full send buffer for seconds.
void add_delay_rule(int queue_num, const fs::path& log) {
  if (run_tool({"iptables", "-A", "INPUT", "-i", "lo", "-p", "udp", "-j", "NFQUEUE", "--queue-num",
                std::to_string(queue_num)},
               log) != 0)
    throw std::runtime_error("--delay: iptables could not add the NFQUEUE rule; see " + log.string());
}

}  // namespace

DelayQueue set_up_network(const RunPlan& plan, const fs::path& logs) {
  DelayQueue delay_queue;
  if (!plan.own_network()) return delay_queue;
  enter_own_namespace(logs / "netns.log");
  if (plan.loss > 0.0) {
    add_loss_rule(plan.loss, logs / "netns.log");
    std::cerr << "flocktrack run: in a network namespace of its own, dropping " << plan.loss
              << " of UDP datagrams on loopback\n";
  }
  if (plan.delay) {
    // Simulated ms in real time: the flock's samples are held MS / S wall
    // ms. Discovery is held MS wall ms: its timers (heartbeats, resends,
    // leases) run on the wall clock, unscaled, and held MS / S (400 ms at
    // --delay 20 and S = 0.05) its reliable exchanges piled up faster than
    // they completed at n = 120. In lock-step (S = 1) the two are the same.
    const WallHold data{plan.delay->delay_ms / plan.time_scale, plan.delay->jitter_ms / plan.time_scale};
    const WallHold protocol{plan.delay->delay_ms, plan.delay->jitter_ms};
    delay_queue = start_delay_queue(data, protocol, 0, logs / "delay.txt");
    add_delay_rule(0, logs / "netns.log");
    std::cerr << "flocktrack run: in a network namespace of its own, holding every UDP datagram " << data.delay_ms
              << " +- " << data.jitter_ms << " wall ms, discovery's " << protocol.delay_ms << " +- "
              << protocol.jitter_ms << " wall ms (pid " << delay_queue.pid << ")\n";
  }
  return delay_queue;
}

void tear_down_network(const RunPlan& plan, DelayQueue& delay_queue, const fs::path& logs) {
  if (plan.own_network()) run_tool({"iptables", "-n", "-v", "-x", "-L"}, logs / "iptables.txt");
  stop_delay_queue(delay_queue);
}

}  // namespace flocktrack::cli
