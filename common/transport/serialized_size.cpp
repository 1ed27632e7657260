#include "flocktrack/transport/serialized_size.hpp"

#include <string>
#include <type_traits>
#include <vector>

#include "flocktrack/transport/message_fields.hpp"

namespace flocktrack::transport {
namespace {

// Accumulates an XCDR1 stream: each primitive is aligned to its own size
// (at most 8), relative to the start of the body after the 4-byte
// encapsulation header. A nested @final struct adds no header of its own.
class CdrSize {
 public:
  template <class T>
    requires std::is_arithmetic_v<T> || std::is_enum_v<T>
  void add(const T&) {
    prim(sizeof(T));
  }
  void add(const Vec3& v) {
    for (double x : v) add(x);
  }
  void add(const std::string& s) {
    prim(4);                // length, including the terminating NUL
    body_ += s.size() + 1;  // chars are 1-byte aligned
  }
  void add(const std::vector<std::uint8_t>& octets) {
    prim(4);  // length
    body_ += octets.size();
  }
  void add(const StepLoad& m);
  std::uint64_t total() const { return 4 + body_; }

 private:
  void prim(std::uint64_t size) { body_ = (body_ + size - 1) / size * size + size; }
  std::uint64_t body_ = 0;
};

#define FLOCKTRACK_ADD_FIELD(f) add(m.f);
void CdrSize::add(const StepLoad& m) { FLOCKTRACK_STEP_LOAD_FIELDS(FLOCKTRACK_ADD_FIELD) }
#undef FLOCKTRACK_ADD_FIELD

}  // namespace

#define FLOCKTRACK_ADD_FIELD(f) s.add(m.f);
#define FLOCKTRACK_SIZE_OF(Type, FIELDS)             \
  std::uint64_t serialized_size(const Type& m) {     \
    CdrSize s;                                       \
    FIELDS(FLOCKTRACK_ADD_FIELD)                     \
    return s.total();                                \
  }
FLOCKTRACK_SIZE_OF(JoinRequest, FLOCKTRACK_JOIN_REQUEST_FIELDS)
FLOCKTRACK_SIZE_OF(Assignment, FLOCKTRACK_ASSIGNMENT_FIELDS)
FLOCKTRACK_SIZE_OF(RunConfig, FLOCKTRACK_RUN_CONFIG_FIELDS)
FLOCKTRACK_SIZE_OF(RunStatus, FLOCKTRACK_RUN_STATUS_FIELDS)
FLOCKTRACK_SIZE_OF(Roster, FLOCKTRACK_ROSTER_FIELDS)
FLOCKTRACK_SIZE_OF(Body, FLOCKTRACK_BODY_FIELDS)
FLOCKTRACK_SIZE_OF(NeighbourState, FLOCKTRACK_NEIGHBOUR_STATE_FIELDS)
FLOCKTRACK_SIZE_OF(Control, FLOCKTRACK_CONTROL_FIELDS)
FLOCKTRACK_SIZE_OF(TargetSample, FLOCKTRACK_TARGET_SAMPLE_FIELDS)
#undef FLOCKTRACK_SIZE_OF
#undef FLOCKTRACK_ADD_FIELD

}  // namespace flocktrack::transport
