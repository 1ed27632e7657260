// The world's dead-or-slow rule (agent_liveness.hpp) against real processes:
// a stopped process is alive, a killed one dead (zombie or reaped), and a
// process that is not flocktrack-agent, or on another host, is not local.
#include "flocktrack/world/agent_liveness.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

namespace flocktrack::world {
namespace {

std::string host() {
  char buf[256] = {0};
  gethostname(buf, sizeof buf - 1);
  return buf;
}

// A child that sleeps under the name `name` (as flocktrack-agent's /proc/comm would read).
pid_t sleeper(const char* name) {
  const pid_t pid = fork();
  if (pid == 0) {
    prctl(PR_SET_NAME, name);
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    for (int i = 0; i < 600; ++i) sleep(1);
    _exit(0);
  }
  // Wait until the child has renamed itself.
  for (int i = 0; i < 200 && !find_local_agent(pid, host()); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  return pid;
}

TEST(AgentLiveness, StoppedIsPausedContinuedIsAliveKilledIsDead) {
  const pid_t pid = sleeper("flocktrack-agent");
  const auto local = find_local_agent(pid, host());
  ASSERT_TRUE(local);
  EXPECT_EQ(probe(*local), Liveness::Alive);
  kill(pid, SIGSTOP);
  for (int i = 0; i < 200 && probe(*local) == Liveness::Alive; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_EQ(probe(*local), Liveness::Paused);  // paused costs time, not the agent
  kill(pid, SIGCONT);
  for (int i = 0; i < 200 && probe(*local) == Liveness::Paused; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_EQ(probe(*local), Liveness::Alive);
  kill(pid, SIGKILL);
  for (int i = 0; i < 200 && probe(*local) != Liveness::Dead; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_EQ(probe(*local), Liveness::Dead);  // a zombie, not yet reaped
  waitpid(pid, nullptr, 0);
  EXPECT_EQ(probe(*local), Liveness::Dead);  // gone
}

TEST(AgentLiveness, ARecycledPidIsNotTheAgent) {
  const pid_t pid = sleeper("flocktrack-agent");
  auto local = find_local_agent(pid, host());
  ASSERT_TRUE(local);
  local->start_time -= 1;  // as if the pid now belonged to a process started later
  EXPECT_EQ(probe(*local), Liveness::Dead);
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
}

TEST(AgentLiveness, OnlyAFlocktrackAgentOnThisHostIsLocal) {
  const pid_t other = sleeper("some-tool");
  EXPECT_FALSE(find_local_agent(other, host()));
  kill(other, SIGKILL);
  waitpid(other, nullptr, 0);
  const pid_t agent = sleeper("flocktrack-agent");
  EXPECT_FALSE(find_local_agent(agent, host() + "-elsewhere"));
  EXPECT_FALSE(find_local_agent(-1, host()));
  kill(agent, SIGKILL);
  waitpid(agent, nullptr, 0);
}

}  // namespace
}  // namespace flocktrack::world
