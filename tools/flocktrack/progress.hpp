// A one-line progress display on stderr, only when stderr is a terminal.
#pragma once

#include <chrono>
#include <string>

namespace flocktrack::cli {

class Progress {
 public:
  explicit Progress(int total_steps);
  // Redraws at most every 200 ms.
  void update(int step, const std::string& extra = "");
  void finish();

 private:
  int total_;
  bool enabled_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace flocktrack::cli
