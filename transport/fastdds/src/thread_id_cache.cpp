#include "thread_id_cache.hpp"

#include <dlfcn.h>
#include <pthread.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <cstdarg>
#include <mutex>

namespace {

using SyscallFn = long (*)(long, ...);

SyscallFn libc_syscall() {
  static const SyscallFn next = reinterpret_cast<SyscallFn>(dlsym(RTLD_NEXT, "syscall"));
  return next;
}

// Process-wide by nature: the interposed syscall() has no other place to
// learn whether the fork handler that keeps the cache right is registered.
std::atomic<bool> cache_on{false};
thread_local long cached_tid = 0;

void forget_inherited_tid() { cached_tid = 0; }

}  // namespace

// The declaration in <unistd.h> is `extern "C" long syscall(long, ...) noexcept`.
// Up to six arguments are passed on, as libc's own syscall() reads them.
extern "C" long syscall(long number, ...) noexcept {
  if (number == SYS_gettid && cache_on.load(std::memory_order_acquire)) {
    if (cached_tid == 0) cached_tid = libc_syscall()(SYS_gettid);
    return cached_tid;
  }
  va_list args;
  va_start(args, number);
  long a[6];
  for (long& x : a) x = va_arg(args, long);
  va_end(args);
  return libc_syscall()(number, a[0], a[1], a[2], a[3], a[4], a[5]);
}

namespace flocktrack::transport::fastdds_impl {

void install_thread_id_cache() {
  static std::once_flag once;
  std::call_once(once, [] {
    // The only thread of a forked child is the one that called fork(): it
    // must ask the kernel again. Without the handler, no cache.
    if (pthread_atfork(nullptr, nullptr, &forget_inherited_tid) == 0) cache_on.store(true, std::memory_order_release);
  });
}

bool thread_id_cache_interposed() {
  return reinterpret_cast<void*>(dlsym(RTLD_DEFAULT, "syscall")) == reinterpret_cast<void*>(&::syscall);
}

}  // namespace flocktrack::transport::fastdds_impl
