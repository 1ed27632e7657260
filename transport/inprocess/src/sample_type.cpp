#include "sample_type.hpp"

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include "flocktrack/transport/messages.hpp"

namespace flocktrack::inprocess::detail {
namespace {

using namespace transport;

// The @key fields of idl/flocktrack.idl. RunConfig, RunStatus, TargetSample and Roster have none.
std::uint64_t instance_key(const JoinRequest& m) { return m.token; }
std::uint64_t instance_key(const Assignment& m) { return m.token; }
std::uint64_t instance_key(const Body& m) { return static_cast<std::uint32_t>(m.id); }
std::uint64_t instance_key(const NeighbourState& m) { return static_cast<std::uint32_t>(m.id); }
std::uint64_t instance_key(const Control& m) { return static_cast<std::uint32_t>(m.id); }

template <class T>
SampleType make() {
  SampleType t{};
  t.copy = [](const void* s) -> std::shared_ptr<const void> {
    return std::make_shared<const T>(*static_cast<const T*>(s));
  };
  if constexpr (requires(const T& m) { instance_key(m); })
    t.key = [](const void* s) { return instance_key(*static_cast<const T*>(s)); };
  t.append = [](const void* s, void* out) { static_cast<std::vector<T>*>(out)->push_back(*static_cast<const T*>(s)); };
  return t;
}

// Indexed by Topic.
template <class... T>
std::array<SampleType, kTopicCount> table() {
  std::array<SampleType, kTopicCount> types{};
  ((types[static_cast<int>(TopicTraits<T>::id)] = make<T>()), ...);
  return types;
}
const std::array<SampleType, kTopicCount> kTypes =
    table<JoinRequest, Assignment, RunConfig, RunStatus, Body, NeighbourState, Control, TargetSample, Roster>();

}  // namespace

const SampleType& sample_type(Topic topic) {
  const int i = static_cast<int>(topic);
  if (i < 0 || i >= kTopicCount) throw std::out_of_range("inprocess: unknown topic id " + std::to_string(i));
  return kTypes[i];
}

}  // namespace flocktrack::inprocess::detail
