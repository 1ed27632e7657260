#include "flocktrack/io/record_file.hpp"

#include <fcntl.h>
#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl.h>
#include <google/protobuf/stubs/logging.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "record.pb.h"

namespace flocktrack::io {
namespace {

using Status = RecordCheck::Status;

std::string at(int frame, std::uint64_t offset) {
  return "frame " + std::to_string(frame) + " (byte " + std::to_string(offset) + ")";
}

// Takes one whole, parsed frame; false (with r.status/problem set) if it
// breaks the order header, steps and drops, end.
bool accept(RecordCheck& r, const proto::Frame& f, int index, std::uint64_t offset) {
  const auto bad = [&](const std::string& why) {
    r.status = Status::NotARecord;
    r.problem = at(index, offset) + ": " + why;
    return false;
  };
  if (f.kind_case() == proto::Frame::KIND_NOT_SET) return bad("an empty frame (no header, step, drop or end)");
  if (!r.has_header) {
    if (!f.has_header()) return bad("the first frame is not a header");
    const proto::RecordHeader& h = f.header();
    r.has_header = true;
    r.source = h.source();
    r.scenario_name = h.scenario_name();
    r.scenario_text = h.scenario_text();
    r.law = h.law();
    r.dds = h.dds();
    r.agents = static_cast<int>(h.agents());
    r.dimensions = static_cast<int>(h.dimensions());
    r.planned_steps = static_cast<int>(h.steps());
    r.seed = h.seed();
    r.dt = h.dt();
    return true;
  }
  switch (f.kind_case()) {
    case proto::Frame::kHeader:
      return bad("a second header");
    case proto::Frame::kStep: {
      const int step = static_cast<int>(f.step().step());
      if (step != r.last_step + 1)
        return bad("step " + std::to_string(step) + " after step " + std::to_string(r.last_step));
      if (r.step_frames == 0) r.first_step = step;
      ++r.step_frames;
      r.last_step = step;
      r.alive_at_last_step = static_cast<int>(f.step().alive());
      return true;
    }
    case proto::Frame::kDropped:
      r.dropped_ids.push_back(f.dropped().id());
      return true;
    case proto::Frame::kEnd:
      r.has_end = true;
      r.completed = f.end().completed();
      r.end_reason = f.end().reason();
      return true;
    case proto::Frame::KIND_NOT_SET:
      break;
  }
  return bad("an unknown frame");
}

}  // namespace

RecordCheck check_record(const std::filesystem::path& path) {
  RecordCheck r;
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    r.problem = "cannot open '" + path.string() + "': " + std::strerror(errno);
    return r;
  }
  std::error_code ec;
  if (std::filesystem::is_regular_file(path, ec)) r.file_bytes = std::filesystem::file_size(path, ec);
  google::protobuf::io::FileInputStream raw(fd);
  raw.SetCloseOnDelete(true);
  for (int index = 1;; ++index) {
    // A fresh CodedInputStream per frame: its byte limit counts per stream.
    google::protobuf::io::CodedInputStream in(&raw);
    std::uint32_t size = 0;
    const bool read_size = in.ReadVarint32(&size);
    const bool at_end = r.file_bytes > 0 ? r.valid_bytes >= r.file_bytes : !read_size && in.CurrentPosition() == 0;
    if (at_end) {  // between frames
      if (!r.has_header) {
        r.problem = "empty: no header frame";
      } else if (!r.has_end) {
        r.status = Status::Truncated;
        r.problem = "no end frame: stops after step " + std::to_string(r.last_step);
      } else {
        r.status = Status::Whole;
      }
      return r;
    }
    if (r.has_end) {
      r.problem = "bytes after the end frame, at byte " + std::to_string(r.valid_bytes);
      return r;
    }
    // A cut frame is a crash's last frame if what came before is a record.
    const auto cut = [&](const std::string& how) {
      r.status = r.has_header ? Status::Truncated : Status::NotARecord;
      r.problem = at(index, r.valid_bytes) + " is cut " + how + ": stops after step " + std::to_string(r.last_step);
      return r;
    };
    if (!read_size) return cut("inside its size");
    if (size > kMaxFrameBytes) {
      r.status = Status::NotARecord;
      r.problem = at(index, r.valid_bytes) + ": a size of " + std::to_string(size) + " bytes, more than any frame (" +
                  std::to_string(kMaxFrameBytes) + ")";
      return r;
    }
    const auto head = static_cast<std::uint64_t>(in.CurrentPosition());
    std::string body;
    if (!in.ReadString(&body, static_cast<int>(size))) {
      const std::uint64_t have = r.file_bytes > r.valid_bytes + head ? r.file_bytes - r.valid_bytes - head : 0;
      return cut("(" + std::to_string(have) + " of its " + std::to_string(size) + " bytes)");
    }
    proto::Frame frame;
    // Not a frame is said below, once; protobuf would also log each bad
    // string field (invalid UTF-8) to stderr.
    const google::protobuf::LogSilencer quiet;
    if (!frame.ParseFromString(body)) {
      r.status = Status::NotARecord;
      r.problem = at(index, r.valid_bytes) + ": " + std::to_string(size) + " bytes that are not a frame";
      return r;
    }
    if (!accept(r, frame, index, r.valid_bytes)) return r;
    ++r.frames;
    r.valid_bytes += head + size;
  }
}

}  // namespace flocktrack::io
