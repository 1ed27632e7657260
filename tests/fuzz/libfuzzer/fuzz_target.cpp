// libFuzzer entry point on one of fuzz_inputs.hpp's checks, chosen at build
// time (FLOCKTRACK_FUZZ_<name>, tests/fuzz/CMakeLists.txt). A Broken
// invariant aborts, so libFuzzer saves the input as a crash. Run e.g.
//   build-fuzz/bin/fuzz_record -max_total_time=60 -max_len=65536
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <span>
#include <string>

#include "../fuzz_inputs.hpp"
#include "flocktrack/common/run_model.hpp"

namespace {

// A scratch folder of this process for the readers that take a path.
const std::filesystem::path& scratch() {
  static const std::filesystem::path dir = [] {
    const auto d = std::filesystem::temp_directory_path() / ("flocktrack-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

[[maybe_unused]] const flocktrack::RunModel& tiny() {
  static const auto s = flocktrack::io::load_scenario_file(FLOCKTRACK_SOURCE_DIR "/tests/data/tiny.pbtxt");
  return s;
}

void run(std::span<const std::uint8_t> bytes) {
  using namespace flocktrack::fuzz;
  [[maybe_unused]] const std::string text(bytes.begin(), bytes.end());
#if defined(FLOCKTRACK_FUZZ_scenario)
  scenario_text(text, scratch());
#elif defined(FLOCKTRACK_FUZZ_scenario_wire)
  scenario_from_the_wire(text);
#elif defined(FLOCKTRACK_FUZZ_initial_csv)
  initial_csv(text, scratch(), tiny(), 2);
#elif defined(FLOCKTRACK_FUZZ_record)
  record_bytes(text, scratch());
#elif defined(FLOCKTRACK_FUZZ_inbox)
  inbox_script(bytes);
#elif defined(FLOCKTRACK_FUZZ_control)
  control_script(bytes);
#else
#error "define FLOCKTRACK_FUZZ_<target>"
#endif
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    run({data, size});
  } catch (const flocktrack::fuzz::Broken& e) {
    std::fprintf(stderr, "broken invariant: %s\n", e.what());
    std::abort();
  }
  return 0;
}
