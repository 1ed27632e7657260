// One hostile input through one reader or check, with the invariants it must
// keep. Shared by the bounded mutation harness (fuzz_test.cpp, run in CI) and
// the libFuzzer targets (libfuzzer/, clang only): each function either
// returns how the input ended or throws Broken, which is what a crash would
// be (a wrong exception type, an unclear error, a broken invariant).
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <stdexcept>
#include <string>

#include "flocktrack/common/run_model.hpp"
#include "flocktrack/io/scenario.hpp"

namespace flocktrack::fuzz {

// An invariant that does not hold, with the input's story.
class Broken : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

enum class Outcome {
  Accepted,  // read (or judged) as valid
  Rejected,  // refused with the reader's own, clear error
  Diverged,  // the engine stopped the flock with StateDiverged (a valid state that runs away)
};

// The scenario parser, as `flocktrack sim` reads a file (replay CSVs inside
// dir) and as an agent reads the world's RunConfig (target skipped).
Outcome scenario_text(const std::string& text, const std::filesystem::path& dir);
Outcome scenario_from_the_wire(const std::string& text);

// `--initial` CSV (2-D; 3-D with dimensions 3) written to dir, then 3 engine
// steps of `scenario` from it.
Outcome initial_csv(const std::string& text, const std::filesystem::path& dir, const RunModel& scenario,
                    int dimensions);

// record.pb bytes written to dir and checked (io::check_record).
Outcome record_bytes(const std::string& bytes, const std::filesystem::path& dir);

// A script of NeighbourState samples and step changes (decoded from bytes:
// hostile ids, steps and values) offered to an agent's NeighbourInbox; what
// it keeps is then fed to each control law, whose u must be finite.
Outcome inbox_script(std::span<const std::uint8_t> bytes);

// Controls (decoded from bytes: an honest one with hostile edits) judged by
// the world's check_control against a small flock's truth.
Outcome control_script(std::span<const std::uint8_t> bytes);

// A clear error: says something, and not the input's raw bytes (at most 300
// characters, printable). Throws Broken otherwise.
void expect_clear_error(const std::string& what, const std::string& kind);

}  // namespace flocktrack::fuzz
