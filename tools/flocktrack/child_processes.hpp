// The launcher's child processes: started by PID, reaped, measured and
// stopped by PID, never by name.
#pragma once

#include <sys/resource.h>
#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

namespace flocktrack::cli {

struct Child {
  pid_t pid = -1;
  std::string name;
  int exit_code = -1;                         // -1 while running
  rusage usage{};                             // CPU time and peak RSS, once exited
  long max_pss_kib = 0, max_private_kib = 0;  // sampled while it runs (process_memory.hpp)
};

// Spawns `argv` with stdout to `stdout_fd` (or the log) and stderr to the log
// file. The child gets SIGTERM when the launcher dies, however it dies
// (PR_SET_PDEATHSIG, set between fork and exec), so no agent outlives a
// SIGKILLed launcher. Throws std::runtime_error if fork fails.
pid_t spawn(const std::vector<std::string>& argv, const std::filesystem::path& log, int stdout_fd);

// Records the exit code and resource usage of every child that has exited.
void reap(std::vector<Child>& children);

// How many children are still running.
int running(const std::vector<Child>& children);

// SIGTERM, then SIGKILL after `grace`, to every child still running.
void stop_all(std::vector<Child>& children, std::chrono::milliseconds grace);

// Samples every running child's memory, keeping the peaks.
void sample_memory(std::vector<Child>& children);

// Runs a tool (no shell, found on PATH) to its end and returns its exit code;
// its output goes to `log`.
int run_tool(const std::vector<std::string>& argv, const std::filesystem::path& log);

// The program `name` in this executable's folder (the build puts every
// program in one bin/).
std::filesystem::path sibling(const char* name);

}  // namespace flocktrack::cli
