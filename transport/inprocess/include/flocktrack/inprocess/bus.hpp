// The shared medium of the in-process backend: what one DDS domain is to the
// vendor backends. Every participant created on a Bus sees every other one's
// endpoints, with the QoS of topics.hpp: a writer reaches each reader of its
// DDS topic name (topic + subtopic) whose partitions intersect its own,
// readers of its own participant included; keep-last `depth` per instance;
// transient-local writers hand their history to readers that match later;
// best-effort deliveries go through the bus's loss model, reliable ones never
// do. Delivery is synchronous (a write returns once every matched reader holds
// the sample), so tests are deterministic; the bus is thread-safe, so nodes
// may also run in threads of their own.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "flocktrack/transport/participant.hpp"
#include "flocktrack/transport/topics.hpp"

namespace flocktrack::inprocess {

namespace detail {
class BusCore;
}

// One delivery of one sample from a writer to a reader, as the loss model sees it.
struct DeliveryInfo {
  transport::Topic topic;
  std::string dds_topic;           // dds_topic_name(topic, subtopic)
  std::string writer_participant;  // the participants' names
  std::string reader_participant;
  std::uint64_t sample_index = 0;  // 0 for the writer's first sample, 1 for its second, ...
};

// Which deliveries of best-effort topics (TopicQos::reliable == false) are
// lost: those `drop` returns true for, and of the others each with
// probability `drop_probability`, drawn from a generator seeded by `seed`.
// Reliable topics never lose a sample, whatever the model says.
struct LossModel {
  double drop_probability = 0.0;
  std::uint64_t seed = 1;
  std::function<bool(const DeliveryInfo&)> drop;
};

// An endpoint as it is now, for tests that check which topics and partitions
// a node uses.
struct EndpointInfo {
  std::string participant;
  transport::Topic topic;
  std::string dds_topic;
  transport::Partitions partitions;
  int matched = 0;  // readers matched by a writer, writers matched by a reader
};

// Totals since the bus was made.
struct BusStats {
  int writers_created = 0;
  int readers_created = 0;
  int partition_changes = 0;  // set_partitions calls, writers' and readers'
  std::uint64_t samples_delivered = 0;
  std::uint64_t samples_lost = 0;  // by the loss model
};

class Bus {
 public:
  // Throws std::invalid_argument unless 0 <= drop_probability <= 1.
  explicit Bus(LossModel loss = {});
  ~Bus();
  Bus(const Bus&) = delete;
  Bus& operator=(const Bus&) = delete;

  // Replaces the loss model (and reseeds its generator) for what is written from now on.
  void set_loss(LossModel loss);

  std::vector<EndpointInfo> writers() const;
  std::vector<EndpointInfo> readers() const;
  std::vector<EndpointInfo> writers_on(const std::string& dds_topic) const;
  std::vector<EndpointInfo> readers_on(const std::string& dds_topic) const;
  BusStats stats() const;

 private:
  friend class InProcessParticipant;
  // Shared with every participant and endpoint, so that any destruction order is safe.
  std::shared_ptr<detail::BusCore> core_;
};

}  // namespace flocktrack::inprocess
