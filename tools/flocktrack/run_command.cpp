#include <iostream>

#include "commands.hpp"

namespace flocktrack::cli {
int run_command(int, const char* const*, const char*) {
  std::cerr << "flocktrack run: not built yet\n";
  return 1;
}
}  // namespace flocktrack::cli
