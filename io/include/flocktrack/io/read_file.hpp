// Reading an input file whole, with a cap on its size: a scenario, an
// initial-state CSV or a target replay CSV that is /dev/zero or a huge file
// gives a clear error instead of filling memory.
#pragma once

#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace flocktrack::io {

class InputFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The caps. The reference scenarios are ~1.5 KiB; a state CSV of the largest
// flock a scenario may ask for (100,000 agents, 7 columns of %.17g) is ~18 MiB.
inline constexpr std::size_t kMaxScenarioBytes = std::size_t{1} << 20;  // 1 MiB
inline constexpr std::size_t kMaxCsvBytes = std::size_t{64} << 20;      // 64 MiB

// The bytes of `path`. `what` names the kind of file in messages ("scenario
// file"). Throws InputFileError naming the file (and the cap) if it cannot be
// opened or read, is a folder, or holds more than max_bytes.
std::string read_file_capped(const std::filesystem::path& path, std::size_t max_bytes, const std::string& what);

}  // namespace flocktrack::io
