// The launcher's faults (--kill, --pause, --join): parsed from K@T[,D] and
// applied as the world's progress lines reach simulated time T. Victims are
// the highest ids still running and not yet faulted.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace flocktrack::cli {

class Launch;

// A launcher fault: K agents at simulated time T (kill, join), stopped for D
// wall seconds (pause).
struct Fault {
  int count = 0;
  double at_s = 0.0;
  double duration_s = 0.0;  // pause only
  bool done = false;
};

// "K@T" (kill, join) or "K@T,D" (pause), 1 <= K <= max_count, 0 <= T < end_s;
// throws io::UsageError naming the value (`count_why` says why K is bounded).
Fault parse_fault(const std::string& option, const std::string& text, bool with_duration, int max_count,
                  const std::string& count_why, double end_s);

class FaultInjector {
 public:
  FaultInjector(std::optional<Fault> kill, std::optional<Fault> pause, std::optional<Fault> join, double dt);

  // Applies every fault due at `step` (each once): starts the joiners,
  // SIGKILLs or SIGSTOPs the victims, printing each on stderr.
  void apply(int step, Launch& launch);
  // SIGCONTs the paused agents whose D is over; resume_all: every one.
  void resume_due();
  void resume_all();

  const std::vector<int>& killed() const { return killed_; }
  const std::vector<int>& paused() const { return paused_; }
  const std::vector<pid_t>& joiner_pids() const { return joiner_pids_; }

 private:
  using Clock = std::chrono::steady_clock;
  static bool due(std::optional<Fault>& fault, double t);
  void start_joiners(int step, Launch& launch);
  void kill_victims(int step, const Launch& launch);
  void pause_victims(int step, const Launch& launch);
  std::vector<std::pair<int, pid_t>> victims(int count, const Launch& launch) const;  // (id, pid)

  std::optional<Fault> kill_, pause_, join_;
  double dt_;
  std::vector<int> killed_, paused_;
  std::vector<pid_t> joiner_pids_;
  std::vector<std::pair<pid_t, Clock::time_point>> to_resume_;
};

}  // namespace flocktrack::cli
