// flocktrack: the command-line front door.
//   flocktrack sim     in-process reference engine
//   flocktrack run     world + N agent processes over DDS
//   flocktrack report  figures from run folders
//   flocktrack record  checks and summarises a run record (record.pb)
#include <cstring>
#include <iostream>
#include <string>

#include "commands.hpp"

namespace {

const char* kUsage =
    "usage: flocktrack <command> [options]\n\n"
    "Flocking control of a mobile sensor network tracking a moving target\n"
    "(La & Sheng): No-CoM, Single-CoM and Multi-CoM laws.\n\n"
    "commands:\n"
    "  sim      run a scenario in the in-process reference engine\n"
    "  run      run a scenario as a world process and one process per agent over DDS\n"
    "  report   draw the figures of one or more run folders\n"
    "  record   check a run record (record.pb) and print a summary\n"
    "  target   publish a target motion on DDS for a world run with --target-from-topic\n"
    "  pki      create a DDS Security key store (docs/security.md)\n\n"
    "`flocktrack <command> --help` describes each command's options.\n";

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0) {
    std::cout << kUsage;
    return argc < 2 ? 2 : 0;
  }
  const std::string command = argv[1];
  if (command == "sim") return flocktrack::cli::sim_command(argc - 2, argv + 2);
  if (command == "run") return flocktrack::cli::run_command(argc - 2, argv + 2, argv[0]);
  if (command == "report") return flocktrack::cli::report_command(argc - 2, argv + 2, argv[0]);
  if (command == "record") return flocktrack::cli::record_command(argc - 2, argv + 2);
  if (command == "target") return flocktrack::cli::target_command(argc - 2, argv + 2);
  if (command == "pki") return flocktrack::cli::pki_command(argc - 2, argv + 2);
  std::cerr << "flocktrack: unknown command '" << command << "'\n\n" << kUsage;
  return 2;
}
