#include "flocktrack/transport/counters.hpp"

namespace flocktrack::transport {

TopicCount CountersSnapshot::total() const {
  TopicCount sum;
  for (const TopicCount& t : topics) {
    sum.samples_sent += t.samples_sent;
    sum.bytes_sent += t.bytes_sent;
    sum.samples_received += t.samples_received;
    sum.bytes_received += t.bytes_received;
  }
  return sum;
}

CountersSnapshot CountersSnapshot::operator-(const CountersSnapshot& earlier) const {
  CountersSnapshot d;
  for (int i = 0; i < kTopicCount; ++i) {
    d.topics[i].samples_sent = topics[i].samples_sent - earlier.topics[i].samples_sent;
    d.topics[i].bytes_sent = topics[i].bytes_sent - earlier.topics[i].bytes_sent;
    d.topics[i].samples_received = topics[i].samples_received - earlier.topics[i].samples_received;
    d.topics[i].bytes_received = topics[i].bytes_received - earlier.topics[i].bytes_received;
  }
  d.discovery_events = discovery_events - earlier.discovery_events;
  d.partition_changes = partition_changes - earlier.partition_changes;
  return d;
}

void Counters::add_sent(Topic topic, std::uint64_t bytes) {
  Atomic& a = topics_[static_cast<int>(topic)];
  a.samples_sent.fetch_add(1, std::memory_order_relaxed);
  a.bytes_sent.fetch_add(bytes, std::memory_order_relaxed);
}

void Counters::add_received(Topic topic, std::uint64_t bytes) {
  Atomic& a = topics_[static_cast<int>(topic)];
  a.samples_received.fetch_add(1, std::memory_order_relaxed);
  a.bytes_received.fetch_add(bytes, std::memory_order_relaxed);
}

CountersSnapshot Counters::snapshot() const {
  CountersSnapshot s;
  for (int i = 0; i < kTopicCount; ++i) {
    s.topics[i].samples_sent = topics_[i].samples_sent.load(std::memory_order_relaxed);
    s.topics[i].bytes_sent = topics_[i].bytes_sent.load(std::memory_order_relaxed);
    s.topics[i].samples_received = topics_[i].samples_received.load(std::memory_order_relaxed);
    s.topics[i].bytes_received = topics_[i].bytes_received.load(std::memory_order_relaxed);
  }
  s.discovery_events = discovery_events_.load(std::memory_order_relaxed);
  s.partition_changes = partition_changes_.load(std::memory_order_relaxed);
  return s;
}

}  // namespace flocktrack::transport
