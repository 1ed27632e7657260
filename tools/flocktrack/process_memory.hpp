// What a child process really costs in memory. Peak RSS (getrusage) counts
// every shared-library page the process touched, although all agents share
// them (libfastrtps alone is ~6.6 MiB of each agent's RSS); PSS divides shared
// pages among the processes that map them, and private pages are the
// process's own. Read from /proc/<pid>/smaps_rollup (Linux >= 4.14).
#pragma once

#include <sys/types.h>

#include <optional>

namespace flocktrack::cli {

struct ProcessMemory {
  long pss_kib = 0;
  long private_kib = 0;  // Private_Clean + Private_Dirty
};

// Nullopt when the process is gone or the kernel has no smaps_rollup.
std::optional<ProcessMemory> read_process_memory(pid_t pid);

}  // namespace flocktrack::cli
