// Reading and checking a run record (record.pb, written by RunRecorder):
// length-delimited Frames, a header first, step frames 1, 2, 3, ..., drop
// events between them, an end frame last. A crashed run's record is whole up
// to its last frame; anything else that is not this shape is not a record
// (an all-zero file is not 1,000 empty frames: the first frame must be a header).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace flocktrack::io {

struct RecordCheck {
  enum class Status {
    Whole,      // header, steps, end frame, nothing after
    Truncated,  // valid up to where it stops: no end frame, or a partial last frame
    NotARecord  // no header first, a frame that does not parse, frames out of order
  };
  Status status = Status::NotARecord;
  std::string problem;  // why it is not whole: where it stops or what is wrong

  // The header (valid when a header was read).
  bool has_header = false;
  std::string source, scenario_name, scenario_text, law, dds;
  int agents = 0, dimensions = 0, planned_steps = 0;
  std::uint64_t seed = 0;
  double dt = 0.0;

  int frames = 0;  // whole, valid frames
  int step_frames = 0, first_step = 0, last_step = 0;
  int alive_at_last_step = 0;
  std::vector<int> dropped_ids;
  std::uint64_t valid_bytes = 0;  // the record is valid up to this offset
  std::uint64_t file_bytes = 0;

  bool has_end = false, completed = false;
  std::string end_reason;
};

// Frames larger than this are taken as garbage: the largest real frame is a
// snapshot step of 100,000 agents in 3-D, ~7 MiB.
inline constexpr std::uint32_t kMaxFrameBytes = 64u << 20;

// Never throws for a bad file; a file that cannot be opened is NotARecord
// with the reason in `problem`.
RecordCheck check_record(const std::filesystem::path& path);

}  // namespace flocktrack::io
