// The subcommands of the `flocktrack` CLI. Each returns the process exit
// code: 0 success, 1 run failure, 2 bad input.
#pragma once

namespace flocktrack::cli {

int sim_command(int argc, const char* const* argv);
int run_command(int argc, const char* const* argv, const char* self_path);
int report_command(int argc, const char* const* argv, const char* self_path);
int record_command(int argc, const char* const* argv);
int target_command(int argc, const char* const* argv);
int pki_command(int argc, const char* const* argv);  // pki_command.cpp (DDS Security key store)

}  // namespace flocktrack::cli
