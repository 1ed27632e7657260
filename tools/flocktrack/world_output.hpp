// What the launcher learns from flocktrack-world's stdout (--progress):
// "joined <count> <n> <id> <pid>" as each agent joins, "progress <step>
// <steps> <alive>" as the run advances, and "waiting <step> <agents>
// <seconds>" while a step waits long (echoed on stderr).
#pragma once

#include <sys/types.h>

#include <functional>
#include <map>
#include <optional>
#include <string>

namespace flocktrack::cli {

class WorldOutput {
 public:
  // `fd`: the read end of the world's stdout pipe (not owned).
  WorldOutput(int fd, int agents) : fd_(fd), alive_(agents) {}

  // Waits up to `timeout_ms` for output, reads what is there and handles
  // every whole line; `on_progress(step)` for each progress line.
  void read(int timeout_ms, const std::function<void(int step)>& on_progress = {});

  int joined() const { return joined_; }
  int alive() const { return alive_; }
  std::size_t ids_known() const { return id_of_pid_.size(); }
  // The id the world gave the agent process `pid`, once it has joined.
  std::optional<int> id_of(pid_t pid) const;

 private:
  void handle(const std::string& text, const std::function<void(int)>& on_progress);

  int fd_;
  std::string buffer_;  // a line not yet whole
  int joined_ = 0, alive_;
  std::map<int, int> id_of_pid_;
};

}  // namespace flocktrack::cli
