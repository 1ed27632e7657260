// Per-topic sample and byte counters of one participant. Written from the
// caller's thread and from backend listener threads, so every field is atomic.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>

#include "flocktrack/transport/topics.hpp"

namespace flocktrack::transport {

struct TopicCount {
  std::uint64_t samples_sent = 0;
  std::uint64_t bytes_sent = 0;
  std::uint64_t samples_received = 0;
  std::uint64_t bytes_received = 0;
};

// A copy of the counters at one instant; subtract two to get a step's load.
struct CountersSnapshot {
  std::array<TopicCount, kTopicCount> topics{};
  std::uint64_t discovery_events = 0;  // endpoint matched / unmatched callbacks
  std::uint64_t partition_changes = 0;

  const TopicCount& operator[](Topic t) const { return topics[static_cast<int>(t)]; }
  TopicCount total() const;
  CountersSnapshot operator-(const CountersSnapshot& earlier) const;
};

class Counters {
 public:
  void add_sent(Topic topic, std::uint64_t bytes);
  void add_received(Topic topic, std::uint64_t bytes);
  void add_discovery_event() { discovery_events_.fetch_add(1, std::memory_order_relaxed); }
  void add_partition_change() { partition_changes_.fetch_add(1, std::memory_order_relaxed); }
  CountersSnapshot snapshot() const;

 private:
  struct Atomic {
    std::atomic<std::uint64_t> samples_sent{0}, bytes_sent{0}, samples_received{0}, bytes_received{0};
  };
  std::array<Atomic, kTopicCount> topics_;
  std::atomic<std::uint64_t> discovery_events_{0};
  std::atomic<std::uint64_t> partition_changes_{0};
};

}  // namespace flocktrack::transport
