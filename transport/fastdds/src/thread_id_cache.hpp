// The thread id that Debian's libfastrtps asks the kernel for at every
// sequence number it marks, asked once per thread instead.
//
// Debian builds Fast DDS 2.9 with assertions on, and WriterProxy asserts at
// every sequence number it marks received or irrelevant that the calling
// thread holds the proxy's mutex, taking the thread id from
// syscall(SYS_gettid) each time. A GAP over 250,000 numbers (the discovery
// server sends such ones when the step-0 relays pile up) then costs 250,000
// or more system calls, ~0.9 us each on a 2-core VM: the clients fall behind,
// acknowledge late, and the server relays again (docs/lockstep-ladder.md,
// sixteenth session). syscall() defined in the executable comes first in
// the dynamic linker's search order, so libfastrtps's calls land in
// thread_id_cache.cpp: SYS_gettid is answered from a per-thread cache, every
// other number goes on to libc's syscall().
#pragma once

namespace flocktrack::transport::fastdds_impl {

// Turns the cache on (idempotent, thread-safe): from then on a forked
// child's thread forgets the id it inherited. Until then every call goes to
// the kernel. Fast DDS participants call it when they are created.
void install_thread_id_cache();

// Whether this process's syscall() is the cache's (the executable linked it
// and nothing earlier in the search order defines syscall).
bool thread_id_cache_interposed();

}  // namespace flocktrack::transport::fastdds_impl
