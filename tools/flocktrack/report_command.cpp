// `flocktrack report`: runs the report script (Python + Debian's matplotlib)
// with the same arguments. FLOCKTRACK_BIN tells the script this binary, whose
// `flocktrack record --json` reads a crashed run's record.pb.
#include <stdlib.h>
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "commands.hpp"

namespace flocktrack::cli {
namespace {

// Installed layouts put the script next to the binary; a build tree uses
// the source tree's copy (FLOCKTRACK_REPORT_SCRIPT, set by CMake).
std::filesystem::path find_report_script() {
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto beside = self.parent_path() / "flocktrack_report.py";
    if (std::filesystem::exists(beside)) return beside;
  }
  return FLOCKTRACK_REPORT_SCRIPT;
}

}  // namespace

int report_command(int argc, const char* const* argv, const char*) {
  const auto script = find_report_script();
  if (!std::filesystem::exists(script)) {
    std::cerr << "flocktrack report: report script not found at " << script << "\n";
    return 2;
  }
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) setenv("FLOCKTRACK_BIN", self.c_str(), 1);
  const char* python = "/usr/bin/python3";  // Debian's, which has python3-matplotlib
  std::vector<std::string> args = {python, script.string()};
  for (int i = 0; i < argc; ++i) args.emplace_back(argv[i]);
  std::vector<char*> c_args;
  c_args.reserve(args.size() + 1);
  for (auto& a : args) c_args.push_back(a.data());
  c_args.push_back(nullptr);
  execv(python, c_args.data());
  std::cerr << "flocktrack report: cannot run " << python << " (install python3-matplotlib: scripts/setup.sh)\n";
  return 2;
}

}  // namespace flocktrack::cli
