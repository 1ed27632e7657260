// The thread-id cache that stands in front of libc's syscall()
// (transport/fastdds/src/thread_id_cache.hpp): linked into the executable,
// right in every thread and in a forked child, and every other system call
// still reaches the kernel.
#include <gtest/gtest.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <string>
#include <thread>

#include "thread_id_cache.hpp"

namespace {

using flocktrack::transport::fastdds_impl::install_thread_id_cache;
using flocktrack::transport::fastdds_impl::thread_id_cache_interposed;

// The kernel's id of the calling thread, not through syscall(): /proc/thread-self -> "<pid>/task/<tid>".
long kernel_tid() {
  const std::string link = std::filesystem::read_symlink("/proc/thread-self").string();
  return std::stol(link.substr(link.rfind('/') + 1));
}

TEST(ThreadIdCache, ThisExecutablesSyscallIsTheCache) {
  install_thread_id_cache();
  EXPECT_TRUE(thread_id_cache_interposed());
}

TEST(ThreadIdCache, EveryThreadGetsItsOwnId) {
  install_thread_id_cache();
  EXPECT_EQ(syscall(SYS_gettid), kernel_tid());
  EXPECT_EQ(syscall(SYS_gettid), kernel_tid());  // the second answer is the cached one
  long in_thread = 0, kernel_in_thread = 0;
  std::thread t([&] {
    syscall(SYS_gettid);
    in_thread = syscall(SYS_gettid);
    kernel_in_thread = kernel_tid();
  });
  t.join();
  EXPECT_EQ(in_thread, kernel_in_thread);
  EXPECT_NE(in_thread, syscall(SYS_gettid));
}

TEST(ThreadIdCache, AForkedChildAsksAgain) {
  install_thread_id_cache();
  const long parent = syscall(SYS_gettid);  // cached in this thread now
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // A single-threaded child: its thread id is its pid.
    const long tid = syscall(SYS_gettid);
    _exit(tid == getpid() && tid != parent ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "the child got its parent's cached thread id";
}

TEST(ThreadIdCache, OtherCallsReachTheKernel) {
  install_thread_id_cache();
  EXPECT_EQ(syscall(SYS_getpid), getpid());
  int fds[2];
  ASSERT_EQ(syscall(SYS_pipe2, fds, 0), 0);  // arguments passed on
  const char byte = 'x';
  EXPECT_EQ(syscall(SYS_write, fds[1], &byte, 1), 1);
  char got = 0;
  EXPECT_EQ(syscall(SYS_read, fds[0], &got, 1), 1);
  EXPECT_EQ(got, 'x');
  close(fds[0]);
  close(fds[1]);
  errno = 0;
  EXPECT_EQ(syscall(SYS_close, -1), -1);  // errors as libc reports them
  EXPECT_EQ(errno, EBADF);
}

}  // namespace
