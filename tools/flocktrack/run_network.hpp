// `flocktrack run --loss` and `--delay`: the launcher (and so every child)
// moves to a network namespace of its own, with only a loopback, where
// iptables drops or holds UDP datagrams. The host's interfaces are never
// touched.
#pragma once

#include <filesystem>

#include "delay_queue.hpp"
#include "run_options.hpp"

namespace flocktrack::cli {

// Enters the namespace and adds the --loss and --delay rules the plan asks
// for, printing what it did; the returned holding process (pid -1 without
// --delay) is the caller's to stop. Logs go to logs/netns.log and the delay
// queue's counts to logs/delay.txt. Throws std::runtime_error with the
// reason (e.g. not root, no iptables).
DelayQueue set_up_network(const RunPlan& plan, const std::filesystem::path& logs);

// After the run: the rules' counters to logs/iptables.txt, the holding
// process stopped (its counts then in logs/delay.txt).
void tear_down_network(const RunPlan& plan, DelayQueue& delay_queue, const std::filesystem::path& logs);

}  // namespace flocktrack::cli
