// An output file written in whole pieces: each append() is one write(2) of
// the whole text, unbuffered, so a crash (even SIGKILL) leaves the file
// ending where a piece ends: no torn line, no half frame.
#pragma once

#include <filesystem>
#include <string_view>

namespace flocktrack::io {

class AppendFile {
 public:
  // Creates or truncates `path`. Throws std::runtime_error naming it.
  explicit AppendFile(const std::filesystem::path& path);
  ~AppendFile();
  AppendFile(const AppendFile&) = delete;
  AppendFile& operator=(const AppendFile&) = delete;

  // Throws std::runtime_error naming the file if the write fails.
  void append(std::string_view text);

 private:
  std::filesystem::path path_;
  int fd_ = -1;
};

}  // namespace flocktrack::io
