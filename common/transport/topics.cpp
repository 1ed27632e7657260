#include "flocktrack/transport/topics.hpp"

#include <cctype>
#include <stdexcept>

namespace flocktrack::transport {
namespace {

struct TopicRow {
  std::string_view name;
  TopicQos qos;
};

template <class T>
constexpr TopicRow row() {
  return {TopicTraits<T>::name, TopicTraits<T>::qos};
}

// Indexed by Topic.
constexpr TopicRow kTopics[kTopicCount] = {
    row<JoinRequest>(), row<Assignment>(), row<RunConfig>(), row<RunStatus>(),
    row<Body>(),        row<NeighbourState>(), row<Control>(), row<TargetSample>(),
    row<Roster>(),
};

const TopicRow& lookup(Topic topic) {
  const int i = static_cast<int>(topic);
  if (i < 0 || i >= kTopicCount) throw std::out_of_range("unknown topic id " + std::to_string(i));
  return kTopics[i];
}

}  // namespace

std::string_view topic_name(Topic topic) { return lookup(topic).name; }
TopicQos topic_qos(Topic topic) { return lookup(topic).qos; }

std::string dds_topic_name(Topic topic, const std::string& subtopic) {
  std::string name(topic_name(topic));
  if (subtopic.empty()) return name;
  for (const char c : subtopic)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_')
      throw std::invalid_argument("subtopic '" + subtopic + "' of " + name + " may hold only letters, digits and _");
  return name + "_" + subtopic;
}

}  // namespace flocktrack::transport
