#include "launch.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <thread>

namespace flocktrack::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

int open_pipe(int (&fds)[2]) {
  if (pipe(fds) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  fcntl(fds[0], F_SETFD, FD_CLOEXEC);
  return fds[0];
}

}  // namespace

Launch::Launch(const RunPlan& plan, fs::path logs)
    : plan_(plan), logs_(std::move(logs)), output_(open_pipe(pipe_), plan.agents) {}

Launch::~Launch() {
  for (const int fd : pipe_)
    if (fd >= 0) close(fd);
}

void Launch::start(const std::atomic<bool>& stop) {
  std::cerr << "flocktrack run: " << plan_.agents << " agents, " << plan_.law << ", " << plan_.dds << " on domain "
            << plan_.domain << ", cells " << plan_.cells << ", logs in " << logs_.string() << "\n";
  children_.push_back({spawn(plan_.world_args, logs_ / "world.log", pipe_[1]), "world"});
  close(pipe_[1]);
  pipe_[1] = -1;
  for (int i = 0; i < plan_.agents && !stop.load(); ++i) {
    if (plan_.wave > 0 && i > 0 && i % plan_.wave == 0) wait_for_joins(i, stop);
    spawn_agent(i);
  }
}

void Launch::wait_for_joins(int count, const std::atomic<bool>& stop) {
  const auto until = Clock::now() + std::chrono::seconds(plan_.join_timeout_s);
  while (output_.joined() < count && Clock::now() < until && !stop.load()) {
    output_.read(200);
    reap(children_);
    if (world().exit_code >= 0) throw std::runtime_error("the world exited while agents were joining");
  }
  std::cerr << "flocktrack run: " << output_.joined() << " of " << plan_.agents << " agents joined\n";
}

pid_t Launch::spawn_agent(int i) {
  const std::string name = "agent-" + std::to_string(i);
  const std::string vendor = plan_.agent_dds[i % plan_.agent_dds.size()];
  std::vector<std::string> args = {sibling("flocktrack-agent").string(),
                                   "--dds",
                                   vendor,
                                   "--domain",
                                   std::to_string(plan_.domain),
                                   "--max-participants",
                                   std::to_string(plan_.agents + plan_.late + 10)};
  args.insert(args.end(), plan_.agent_options.begin(), plan_.agent_options.end());
  if (plan_.realtime()) args.insert(args.end(), {"--stats", (logs_ / (name + ".stats")).string()});
  children_.push_back({spawn(args, logs_ / (name + ".log"), -1), name});
  if (plan_.stagger_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(plan_.stagger_ms));
  return children_.back().pid;
}

void Launch::write_pids() const {
  std::ofstream pids(logs_ / "pids.txt");
  for (const Child& c : children_) {
    const auto id = output_.id_of(c.pid);
    pids << c.name << " " << c.pid << " " << (id ? std::to_string(*id) : std::string("-")) << "\n";
    if (id) {
      const fs::path link = logs_ / ("id-" + std::to_string(*id) + ".log");
      std::error_code ignored;
      fs::remove(link, ignored);
      fs::create_symlink(c.name + ".log", link, ignored);
    }
  }
}

void Launch::close_world_output() {
  if (pipe_[0] >= 0) close(pipe_[0]);
  pipe_[0] = -1;
}

}  // namespace flocktrack::cli
