// The state behind a Bus: participants, endpoints, their matches, writer
// histories and reader inboxes, all under one mutex. Endpoints are named by
// ids that are never reused, so an endpoint whose entry is gone (its
// participant was destroyed) is recognised and refused.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "flocktrack/inprocess/bus.hpp"
#include "sample_type.hpp"

namespace flocktrack::inprocess {
class InProcessParticipant;
}

namespace flocktrack::inprocess::detail {

// Participant ids are never reused, so the id makes a key of its own.
transport::ParticipantKey participant_key(std::uint64_t participant);

class BusCore {
 public:
  explicit BusCore(LossModel loss);
  void set_loss(LossModel loss);

  std::uint64_t add_participant(InProcessParticipant* participant, const std::string& name);
  // Removes the participant's endpoints too (the ones matched with them see an unmatch).
  void remove_participant(std::uint64_t participant);

  std::uint64_t add_writer(std::uint64_t participant, transport::Topic topic, const std::string& dds_topic,
                           const transport::Partitions& partitions);
  std::uint64_t add_reader(std::uint64_t participant, transport::Topic topic, const std::string& dds_topic,
                           const transport::Partitions& partitions);
  // Do nothing for an endpoint already removed with its participant.
  void remove_writer(std::uint64_t writer);
  void remove_reader(std::uint64_t reader);

  // These throw std::logic_error for an endpoint whose participant is gone.
  void write(std::uint64_t writer, const void* sample);
  std::size_t take(std::uint64_t reader, void* out, std::vector<transport::ParticipantKey>* senders);
  void set_writer_partitions(std::uint64_t writer, const transport::Partitions& partitions);
  void set_reader_partitions(std::uint64_t reader, const transport::Partitions& partitions);
  int matched_readers(std::uint64_t writer) const;
  int matched_writers(std::uint64_t reader) const;

  // Null dds_topic: every topic.
  std::vector<EndpointInfo> writers(const std::string* dds_topic) const;
  std::vector<EndpointInfo> readers(const std::string* dds_topic) const;
  BusStats stats() const;

 private:
  struct Sample {
    std::shared_ptr<const void> data;
    std::uint64_t key = 0;    // 0 on unkeyed topics: one instance
    std::uint64_t index = 0;  // the writer's count of samples before this one
  };
  struct Received {
    std::uint64_t arrival = 0;  // bus-wide order of delivery, the order take() returns
    std::shared_ptr<const void> data;
    std::uint64_t sender = 0;  // the writer's participant
  };
  struct Endpoint {
    std::uint64_t participant = 0;
    transport::Topic topic{};
    std::string dds_topic;
    transport::Partitions partitions;
    transport::TopicQos qos;
    const SampleType* type = nullptr;
    std::set<std::uint64_t> matched;  // the other side's ids
  };
  struct Writer : Endpoint {
    std::uint64_t written = 0;
    std::map<std::uint64_t, std::deque<Sample>> history;  // by key; transient-local only
  };
  struct Reader : Endpoint {
    std::map<std::uint64_t, std::deque<Received>> inbox;  // by key, at most depth each
    // Per writer, the index after the last sample delivered from it: what a
    // rematch replays is what this reader has not had yet.
    std::map<std::uint64_t, std::uint64_t> next_from;
  };
  struct ParticipantEntry {
    InProcessParticipant* participant = nullptr;
    std::string name;
  };

  Endpoint make_endpoint(std::uint64_t participant, transport::Topic topic, const std::string& dds_topic,
                         const transport::Partitions& partitions) const;
  Writer& writer(std::uint64_t id, const char* what);
  Reader& reader(std::uint64_t id, const char* what);
  void match(std::uint64_t writer_id, Writer& w, std::uint64_t reader_id, Reader& r);
  void unmatch(std::uint64_t writer_id, Writer& w, std::uint64_t reader_id, Reader& r);
  // Matches or unmatches the pair as their partitions now say.
  void rematch(std::uint64_t writer_id, Writer& w, std::uint64_t reader_id, Reader& r);
  bool deliver(std::uint64_t writer_id, const Writer& w, Reader& r, const Sample& s);
  bool lost(const Writer& w, const Reader& r, const Sample& s);
  void erase_writer(std::uint64_t id);
  void erase_reader(std::uint64_t id);
  void data_arrived(std::uint64_t participant) const;
  void discovery_event(std::uint64_t participant) const;
  std::string participant_name(std::uint64_t participant) const;
  template <class E>
  std::vector<EndpointInfo> list(const std::map<std::uint64_t, E>& endpoints, const std::string* dds_topic) const;

  mutable std::mutex mutex_;
  LossModel loss_;
  std::mt19937_64 random_;
  std::uint64_t next_id_ = 1;
  std::uint64_t next_arrival_ = 0;
  std::map<std::uint64_t, ParticipantEntry> participants_;
  std::map<std::uint64_t, Writer> writers_;
  std::map<std::uint64_t, Reader> readers_;
  std::map<std::string, std::set<std::uint64_t>> writers_by_topic_, readers_by_topic_;  // by DDS topic name
  BusStats stats_;
};

}  // namespace flocktrack::inprocess::detail
