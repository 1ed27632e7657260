#include "process_memory.hpp"

#include <fstream>
#include <sstream>
#include <string>

namespace flocktrack::cli {

std::optional<ProcessMemory> read_process_memory(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/smaps_rollup");
  if (!in) return std::nullopt;
  ProcessMemory m;
  bool seen = false;
  for (std::string line; std::getline(in, line);) {
    std::istringstream fields(line);
    std::string key;
    long kib = 0;
    if (!(fields >> key >> kib)) continue;
    if (key == "Pss:") {
      m.pss_kib = kib;
      seen = true;
    } else if (key == "Private_Clean:" || key == "Private_Dirty:") {
      m.private_kib += kib;
    }
  }
  if (!seen) return std::nullopt;
  return m;
}

}  // namespace flocktrack::cli
