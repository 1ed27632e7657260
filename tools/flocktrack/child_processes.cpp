#include "child_processes.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <thread>

#include "process_memory.hpp"

namespace flocktrack::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// execve's argv: pointers into `argv`, null-terminated.
std::vector<char*> exec_args(const std::vector<std::string>& argv) {
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  return args;
}

int exit_code_of(int status) { return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status); }

}  // namespace

pid_t spawn(const std::vector<std::string>& argv, const fs::path& log, int stdout_fd) {
  std::vector<char*> args = exec_args(argv);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("cannot start " + argv[0] + ": fork: " + std::strerror(errno));
  if (pid == 0) {  // only async-signal-safe calls until exec
    if (prctl(PR_SET_PDEATHSIG, SIGTERM) != 0 || getppid() != parent) _exit(127);  // the launcher is already gone
    const int err = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    const int in = open("/dev/null", O_RDONLY | O_CLOEXEC);
    if (err < 0 || in < 0) _exit(127);
    dup2(err, STDERR_FILENO);
    dup2(stdout_fd >= 0 ? stdout_fd : err, STDOUT_FILENO);
    dup2(in, STDIN_FILENO);
    execve(args[0], args.data(), environ);
    _exit(127);
  }
  return pid;
}

void reap(std::vector<Child>& children) {
  for (Child& c : children) {
    if (c.exit_code >= 0) continue;
    int status = 0;
    if (wait4(c.pid, &status, WNOHANG, &c.usage) == c.pid) c.exit_code = exit_code_of(status);
  }
}

int running(const std::vector<Child>& children) {
  int n = 0;
  for (const Child& c : children) n += c.exit_code < 0;
  return n;
}

void stop_all(std::vector<Child>& children, std::chrono::milliseconds grace) {
  for (const Child& c : children)
    if (c.exit_code < 0) {
      kill(c.pid, SIGTERM);
      kill(c.pid, SIGCONT);  // a paused (--pause) child acts on SIGTERM only once resumed
    }
  const auto until = Clock::now() + grace;
  while (running(children) > 0 && Clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    reap(children);
  }
  for (Child& c : children)
    if (c.exit_code < 0) {
      kill(c.pid, SIGKILL);
      int status = 0;
      wait4(c.pid, &status, 0, &c.usage);
      c.exit_code = 128 + SIGKILL;
    }
}

void sample_memory(std::vector<Child>& children) {
  for (Child& c : children) {
    if (c.exit_code >= 0) continue;
    if (const auto m = read_process_memory(c.pid)) {
      c.max_pss_kib = std::max(c.max_pss_kib, m->pss_kib);
      c.max_private_kib = std::max(c.max_private_kib, m->private_kib);
    }
  }
}

int run_tool(const std::vector<std::string>& argv, const fs::path& log) {
  std::vector<char*> args = exec_args(argv);
  const pid_t pid = fork();
  if (pid < 0) return 127;
  if (pid == 0) {
    const int out = open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (out >= 0) {
      dup2(out, STDOUT_FILENO);
      dup2(out, STDERR_FILENO);
    }
    execvp(args[0], args.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return exit_code_of(status);
}

fs::path sibling(const char* name) {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return (ec ? fs::path(".") : self.parent_path()) / name;
}

}  // namespace flocktrack::cli
