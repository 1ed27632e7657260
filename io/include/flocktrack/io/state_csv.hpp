// Agent states as CSV: id,qx,qy[,qz],px,py[,pz] with full-precision numbers.
#pragma once

#include <filesystem>
#include <span>
#include <stdexcept>
#include <vector>

#include "flocktrack/common/control_law.hpp"
#include "flocktrack/target/motion.hpp"

namespace flocktrack::io {

class CsvError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Reads an initial state; ids must be exactly 0..rows−1 (any order). Throws
// CsvError naming the file, line and problem.
std::vector<AgentState> read_state_csv(const std::filesystem::path& path, int dimensions);
void write_state_csv(const std::filesystem::path& path, std::span<const AgentState> agents, int dimensions);

// Target replay file: header t,qx,qy[,qz].
std::vector<target::Waypoint> read_target_csv(const std::filesystem::path& path, int dimensions);

}  // namespace flocktrack::io
