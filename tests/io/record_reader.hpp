// Reads record.pb: length-delimited flocktrack.proto.Frame messages (varint
// size, then the frame). Stops at the end or at a truncated last frame.
#pragma once

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>

#include <string>
#include <vector>

#include "record.pb.h"

namespace flocktrack::testing_files {

struct Record {
  std::vector<proto::Frame> frames;
  std::vector<std::size_t> frame_ends;  // byte offset after each whole frame
  bool truncated = false;               // bytes left over that are not a whole frame
  bool corrupt = false;                 // a whole frame that does not parse
};

inline Record read_record(const std::string& bytes) {
  Record r;
  google::protobuf::io::ArrayInputStream raw(bytes.data(), static_cast<int>(bytes.size()));
  google::protobuf::io::CodedInputStream in(&raw);
  for (;;) {
    const auto start = static_cast<std::size_t>(in.CurrentPosition());
    if (start == bytes.size()) break;
    std::uint32_t size = 0;
    std::string body;
    if (!in.ReadVarint32(&size) || !in.ReadString(&body, static_cast<int>(size))) {
      r.truncated = true;
      break;
    }
    proto::Frame frame;
    if (!frame.ParseFromString(body)) {
      r.corrupt = true;
      break;
    }
    r.frames.push_back(std::move(frame));
    r.frame_ends.push_back(static_cast<std::size_t>(in.CurrentPosition()));
  }
  return r;
}

}  // namespace flocktrack::testing_files
