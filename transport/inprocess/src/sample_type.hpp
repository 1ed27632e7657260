// What the bus needs to know about each Topic's message type, behind the
// type-erased endpoints: how to keep a copy of a sample, its instance key,
// and how to hand a copy back into a reader's std::vector<T>.
#pragma once

#include <cstdint>
#include <memory>

#include "flocktrack/transport/topics.hpp"

namespace flocktrack::inprocess::detail {

struct SampleType {
  std::shared_ptr<const void> (*copy)(const void* sample);
  // The IDL @key field as a number; null when the type has none.
  std::uint64_t (*key)(const void* sample);
  // Appends a copy of *sample to *out, a std::vector of the same type.
  void (*append)(const void* sample, void* out);
};

const SampleType& sample_type(transport::Topic topic);

}  // namespace flocktrack::inprocess::detail
