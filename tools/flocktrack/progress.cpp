#include "progress.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>

namespace flocktrack::cli {
namespace {

std::string eta_text(int step, int total, double rate) {
  if (rate <= 0.0 || step >= total) return "";
  const int s = static_cast<int>(std::lround((total - step) / rate));
  char buf[32];
  if (s >= 3600) std::snprintf(buf, sizeof buf, "ETA %dh%02dm", s / 3600, s % 3600 / 60);
  else std::snprintf(buf, sizeof buf, "ETA %dm%02ds", s / 60, s % 60);
  return buf;
}

}  // namespace

Progress::Progress(int total_steps)
    : total_(total_steps), terminal_(isatty(STDERR_FILENO) != 0), start_(std::chrono::steady_clock::now()),
      last_(start_) {}

void Progress::update(int step, const std::string& extra) {
  const auto now = std::chrono::steady_clock::now();
  const auto every = terminal_ ? std::chrono::milliseconds(200) : std::chrono::milliseconds(5000);
  if (now - last_ < every && (terminal_ ? step != total_ : true)) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed > 0 ? step / elapsed : 0.0;
  const std::string eta = eta_text(step, total_, rate);
  if (!terminal_) {
    std::fprintf(stderr, "progress: step %d/%d, %.1f steps/s, %s%s%s\n", step, total_, rate, eta.c_str(),
                 eta.empty() || extra.empty() ? "" : ", ", extra.c_str());
    std::fflush(stderr);
    return;
  }
  const int width = 30;
  const int filled = total_ > 0 ? width * step / total_ : width;
  std::string bar(filled, '#');
  bar.resize(width, '.');
  std::fprintf(stderr, "\r[%s] step %d/%d  %.0f steps/s  %s  %s\033[K", bar.c_str(), step, total_, rate, eta.c_str(),
               extra.c_str());
  std::fflush(stderr);
}

void Progress::finish() const {
  if (terminal_) std::fputc('\n', stderr);
}

}  // namespace flocktrack::cli
