#include "world_output.hpp"

#include <poll.h>
#include <unistd.h>

#include <iostream>
#include <sstream>

namespace flocktrack::cli {

void WorldOutput::read(int timeout_ms, const std::function<void(int)>& on_progress) {
  pollfd pfd{fd_, POLLIN, 0};
  if (poll(&pfd, 1, timeout_ms) <= 0) return;
  char chunk[4096];
  const ssize_t got = ::read(fd_, chunk, sizeof chunk);
  if (got > 0) buffer_.append(chunk, static_cast<std::size_t>(got));
  for (std::size_t nl; (nl = buffer_.find('\n')) != std::string::npos; buffer_.erase(0, nl + 1))
    handle(buffer_.substr(0, nl), on_progress);
}

void WorldOutput::handle(const std::string& text, const std::function<void(int)>& on_progress) {
  std::istringstream line(text);
  std::string word;
  int a = 0, b = 0;
  line >> word >> a >> b;
  if (word == "joined") {
    joined_ = a;
    int id = -1, pid = -1;
    if (line >> id >> pid) id_of_pid_[pid] = id;
  }
  if (word == "progress" && line >> alive_ && on_progress) on_progress(a);
  // A step that waits long is said where the user looks, not only in
  // world.log: a run that stands still must not look like a silent hang.
  long seconds = 0;
  // On a terminal the message replaces the progress bar's line whole (\r, then
  // erase to its end), so no tail of the bar is left beside it.
  if (word == "waiting" && line >> seconds) {
    const bool terminal = isatty(STDERR_FILENO) != 0;
    std::cerr << (terminal ? "\r" : "") << "flocktrack run: step " << a << " waits for " << b << " agent(s) after "
              << seconds << " s (world.log in the logs folder names them)" << (terminal ? "\033[K\n" : "\n");
  }
}

std::optional<int> WorldOutput::id_of(pid_t pid) const {
  const auto it = id_of_pid_.find(pid);
  if (it == id_of_pid_.end()) return std::nullopt;
  return it->second;
}

}  // namespace flocktrack::cli
