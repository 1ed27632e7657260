#include "flocktrack/io/read_file.hpp"

#include <fstream>
#include <vector>

namespace flocktrack::io {
namespace {

std::string size_text(std::size_t bytes) {
  if (bytes % (std::size_t{1} << 20) == 0) return std::to_string(bytes >> 20) + " MiB";
  if (bytes % (std::size_t{1} << 10) == 0) return std::to_string(bytes >> 10) + " KiB";
  return std::to_string(bytes) + " bytes";
}

}  // namespace

std::string read_file_capped(const std::filesystem::path& path, std::size_t max_bytes, const std::string& what) {
  const std::string name = what + " '" + path.string() + "'";
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputFileError("cannot read " + name + ": it is a folder");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputFileError("cannot open " + name);
  // Read in chunks up to one byte past the cap: the size a special file
  // (/dev/zero, a pipe) reports says nothing about what it holds.
  std::string bytes;
  std::vector<char> chunk(64 * 1024);
  while (in) {
    in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    bytes.append(chunk.data(), static_cast<std::size_t>(in.gcount()));
    if (bytes.size() > max_bytes)
      throw InputFileError(name + " is larger than " + size_text(max_bytes) + ", the cap of a " + what);
  }
  if (in.bad()) throw InputFileError("cannot read " + name);
  return bytes;
}

}  // namespace flocktrack::io
