// XCDR1 serialized size of each message, as the IDL in idl/flocktrack.idl
// lays it out (4-byte encapsulation header, natural alignment up to 8).
// Computed here, not asked from a vendor, so the counted bytes are the same
// on every backend.
#pragma once

#include <cstdint>

#include "flocktrack/transport/messages.hpp"

namespace flocktrack::transport {

std::uint64_t serialized_size(const JoinRequest& m);
std::uint64_t serialized_size(const Assignment& m);
std::uint64_t serialized_size(const RunConfig& m);
std::uint64_t serialized_size(const RunStatus& m);
std::uint64_t serialized_size(const Body& m);
std::uint64_t serialized_size(const NeighbourState& m);
std::uint64_t serialized_size(const Control& m);
std::uint64_t serialized_size(const TargetSample& m);
std::uint64_t serialized_size(const Roster& m);

}  // namespace flocktrack::transport
