// Progress of a long run on stderr: a redrawn bar on a terminal, otherwise
// (a log file, CI) a plain line every few seconds, so a run is never silent
// until its end.
#pragma once

#include <chrono>
#include <string>

namespace flocktrack::cli {

class Progress {
 public:
  explicit Progress(int total_steps);
  // Redraws the bar at most every 200 ms, or prints a line every 5 s.
  void update(int step, const std::string& extra = "");
  void finish() const;

 private:
  int total_;
  bool terminal_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace flocktrack::cli
