// SIGINT/SIGTERM end a flocktrack process cleanly: the handler only sets a
// flag that the main loops poll. (A signal handler can reach nothing but
// static storage, so this is the one process-wide flag of the project.)
#pragma once

#include <atomic>

namespace flocktrack::io {

// Installs the handlers (once) and returns the flag they set.
const std::atomic<bool>& install_stop_handler();

}  // namespace flocktrack::io
