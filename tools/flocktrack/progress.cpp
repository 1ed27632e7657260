#include "progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace flocktrack::cli {

Progress::Progress(int total_steps)
    : total_(total_steps),
      enabled_(isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

void Progress::update(int step, const std::string& extra) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < std::chrono::milliseconds(200) && step != total_) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed > 0 ? step / elapsed : 0.0;
  const int width = 30;
  const int filled = total_ > 0 ? width * step / total_ : width;
  std::string bar(filled, '#');
  bar.resize(width, '.');
  std::fprintf(stderr, "\r[%s] step %d/%d  %.0f steps/s  %s\033[K", bar.c_str(), step, total_, rate, extra.c_str());
  std::fflush(stderr);
}

void Progress::finish() {
  if (enabled_) std::fputc('\n', stderr);
}

}  // namespace flocktrack::cli
