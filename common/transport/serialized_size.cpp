#include "flocktrack/transport/serialized_size.hpp"

#include <string>

namespace flocktrack::transport {
namespace {

// Accumulates an XCDR1 stream: each primitive is aligned to its own size
// (at most 8), relative to the start of the body after the 4-byte
// encapsulation header.
class CdrSize {
 public:
  CdrSize& prim(std::uint64_t size) {
    body_ = (body_ + size - 1) / size * size + size;
    return *this;
  }
  CdrSize& doubles(int count) {
    for (int i = 0; i < count; ++i) prim(8);
    return *this;
  }
  CdrSize& string(const std::string& s) {
    prim(4);                  // length, including the terminating NUL
    body_ += s.size() + 1;    // chars are 1-byte aligned
    return *this;
  }
  std::uint64_t total() const { return 4 + body_; }

 private:
  std::uint64_t body_ = 0;
};

}  // namespace

std::uint64_t serialized_size(const JoinRequest& m) {
  return CdrSize().prim(8).prim(4).string(m.host).total();
}

std::uint64_t serialized_size(const Assignment&) { return CdrSize().prim(8).prim(4).total(); }

std::uint64_t serialized_size(const RunConfig& m) {
  return CdrSize().prim(8).string(m.scenario_text).string(m.law).prim(4).total();
}

std::uint64_t serialized_size(const RunStatus& m) {
  return CdrSize().prim(8).prim(1).prim(4).string(m.reason).total();
}

std::uint64_t serialized_size(const Body&) {
  return CdrSize().prim(4).prim(4).doubles(1 + 4 * 3).prim(4).prim(4).total();
}

std::uint64_t serialized_size(const NeighborState&) {
  return CdrSize().prim(4).prim(4).doubles(4 * 3).prim(4).total();
}

std::uint64_t serialized_size(const Control&) {
  CdrSize s;
  s.prim(4).prim(4).doubles(3).prim(4).prim(8);
  // StepLoad, inlined: @final structs add no header.
  s.prim(4).prim(4).prim(8).prim(4).prim(8).prim(4).prim(4);
  return s.total();
}

std::uint64_t serialized_size(const TargetSample&) { return CdrSize().prim(8).prim(4).doubles(1 + 2 * 3).total(); }

}  // namespace flocktrack::transport
