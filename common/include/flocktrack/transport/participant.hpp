// The small transport interface that world and agent see. One implementation
// per DDS vendor (fastdds/, cyclonedds/) and an in-process one (transport/inprocess/);
// no vendor header is ever included from here.
//
// Counting lives in this layer, not in the backends: every typed write and
// take goes through Writer<T>/Reader<T> below, which add the sample and its
// XCDR1 serialized size to the participant's Counters. So both vendors report
// identical counts for identical traffic.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "flocktrack/transport/counters.hpp"
#include "flocktrack/transport/serialized_size.hpp"
#include "flocktrack/transport/topics.hpp"

namespace flocktrack::transport {

// Partition names select which readers a writer reaches (a writer reaches a
// reader when their partition sets intersect). Empty = the default partition.
using Partitions = std::vector<std::string>;

// ---- what a backend implements ---------------------------------------------

// Type-erased endpoints: `sample` points to the message type of the endpoint's
// Topic (see TopicTraits); `out` to a std::vector of it. The typed wrappers
// below are the only callers, so the cast in the backend is always right.
class RawWriter {
 public:
  virtual ~RawWriter() = default;
  virtual void write(const void* sample) = 0;
  virtual void set_partitions(const Partitions& partitions) = 0;
  virtual int matched_readers() const = 0;
  // How many times a reader has matched this writer so far, across partition
  // changes (never decreases). Best-effort topics have no history for a late
  // reader, so a node re-sends its open step's sample when this grows (a
  // backend that keeps 0 leaves late readers to the nodes' timed repeats).
  virtual std::uint64_t reader_matches() const { return 0; }
  // Blocks until every matched reliable reader has acknowledged every sample
  // written, or `timeout` has passed; true if all did. For a best-effort
  // writer, true at once.
  virtual bool wait_for_acknowledgments(std::chrono::milliseconds timeout) = 0;
};

class RawReader {
 public:
  virtual ~RawReader() = default;
  // Appends every sample received since the last call to *out; returns how
  // many. When `senders` is not null, appends each sample's sender to it too,
  // in the same order (a zero key where the backend cannot tell).
  virtual std::size_t take(void* out, std::vector<ParticipantKey>* senders) = 0;
  virtual void set_partitions(const Partitions& partitions) = 0;
  virtual int matched_writers() const = 0;
};

class Participant;

// ---- what world and agent use -----------------------------------------------

template <class T>
class Writer {
 public:
  Writer(std::unique_ptr<RawWriter> raw, Counters& counters)
      : raw_(std::move(raw)), counters_(counters) {}
  void write(const T& sample) {
    raw_->write(&sample);
    counters_.add_sent(TopicTraits<T>::id, serialized_size(sample));
  }
  void set_partitions(const Partitions& partitions) {
    raw_->set_partitions(partitions);
    counters_.add_partition_change();
  }
  int matched_readers() const { return raw_->matched_readers(); }
  std::uint64_t reader_matches() const { return raw_->reader_matches(); }
  bool wait_for_acknowledgments(std::chrono::milliseconds timeout) { return raw_->wait_for_acknowledgments(timeout); }

 private:
  std::unique_ptr<RawWriter> raw_;
  Counters& counters_;
};

template <class T>
class Reader {
 public:
  Reader(std::unique_ptr<RawReader> raw, Counters& counters)
      : raw_(std::move(raw)), counters_(counters) {}
  // Appends the new samples to out (and, if given, who sent each to
  // senders); returns how many were appended.
  std::size_t take(std::vector<T>& out, std::vector<ParticipantKey>* senders = nullptr) {
    const std::size_t before = out.size();
    const std::size_t n = raw_->take(&out, senders);
    for (std::size_t i = before; i < out.size(); ++i)
      counters_.add_received(TopicTraits<T>::id, serialized_size(out[i]));
    return n;
  }
  void set_partitions(const Partitions& partitions) {
    raw_->set_partitions(partitions);
    counters_.add_partition_change();
  }
  int matched_writers() const { return raw_->matched_writers(); }

 private:
  std::unique_ptr<RawReader> raw_;
  Counters& counters_;
};

struct ParticipantConfig {
  int domain_id = 0;
  std::string name;  // for logs and discovery names, e.g. "world", "agent-1234"
  // How many participants the run will have at most (sizes unicast peer lists
  // and participant indices where the backend needs it).
  int max_participants = 130;
  // Network. The default keeps every packet on loopback: bind to 127.0.0.1,
  // no multicast, unicast discovery among localhost peers (the host's other
  // interfaces reach a real network; a run must not announce itself on it).
  // Containers set interface_address to their own interface (or "" for the
  // vendor's choice) and list peers by host name or address, or enable
  // multicast on the container bridge.
  std::string interface_address = "127.0.0.1";
  std::vector<std::string> peers;  // empty: localhost peers
  bool multicast = false;
  // UDP receive buffer to ask for (bytes, 0 = the vendor's or OS default). A
  // hub that every agent answers at once (the world) needs more than the
  // default 208 KiB; the kernel caps it at net.core.rmem_max.
  int receive_buffer_bytes = 0;

  // Fills the network fields from FLOCKTRACK_DDS_INTERFACE,
  // FLOCKTRACK_DDS_PEERS (comma-separated) and FLOCKTRACK_DDS_MULTICAST (0/1),
  // keeping the defaults above for unset variables. Throws
  // std::invalid_argument on a malformed value.
  static ParticipantConfig from_environment(int domain_id, std::string name, int max_participants);
};

class Participant {
 public:
  virtual ~Participant() = default;
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  // `subtopic` splits a topic into separate DDS topics (see dds_topic_name);
  // they carry the same type and count as the same Topic.
  template <class T>
  std::unique_ptr<Writer<T>> create_writer(const Partitions& partitions = {}, const std::string& subtopic = {}) {
    const Topic id = TopicTraits<T>::id;
    return std::make_unique<Writer<T>>(make_writer(id, dds_topic_name(id, subtopic), partitions), counters_);
  }
  template <class T>
  std::unique_ptr<Reader<T>> create_reader(const Partitions& partitions = {}, const std::string& subtopic = {}) {
    const Topic id = TopicTraits<T>::id;
    return std::make_unique<Reader<T>>(make_reader(id, dds_topic_name(id, subtopic), partitions), counters_);
  }

  // Blocks until readers of this participant got `at_least` samples since
  // the last call returned, or the timeout passed. Returns false on timeout.
  // Spurious true is allowed: callers re-check what they wait for. A caller
  // that knows it needs k more samples passes k, so that the k - 1 before
  // the last do not each wake it (every wake is a context switch, and at 120
  // agents on 2 cores the switches are most of the cost). Backends notify
  // once per sample; one that notified once for several would only make the
  // caller wait for its timeout.
  bool wait_for_data(std::chrono::milliseconds timeout, std::uint64_t at_least = 1);

  Counters& counters() { return counters_; }
  const Counters& counters() const { return counters_; }
  virtual std::string vendor() const = 0;
  // This participant's key: what readers elsewhere see as the sender of its samples.
  virtual ParticipantKey key() const = 0;

 protected:
  Participant() = default;
  // `name` is the DDS topic name: dds_topic_name(topic, subtopic).
  virtual std::unique_ptr<RawWriter> make_writer(Topic topic, const std::string& name,
                                                 const Partitions& partitions) = 0;
  virtual std::unique_ptr<RawReader> make_reader(Topic topic, const std::string& name,
                                                 const Partitions& partitions) = 0;

  // Backends call these from their listener threads.
  void notify_data();
  void notify_discovery_event() { counters_.add_discovery_event(); }

 private:
  Counters counters_;
  std::mutex wake_mutex_;
  std::condition_variable wake_;
  std::uint64_t data_generation_ = 0;
  std::uint64_t seen_generation_ = 0;
  std::uint64_t wanted_ = 1;  // samples the waiting caller needs before a wake helps it
};

}  // namespace flocktrack::transport
