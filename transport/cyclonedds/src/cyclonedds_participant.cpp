// Cyclone DDS 0.10 backend: one dds participant per flocktrack Participant,
// one publisher/subscriber per endpoint (partitions live on those), samples
// mapped between the neutral structs and idlc's C structs by the field lists
// of message_fields.hpp.
#include "flocktrack/cyclonedds/cyclonedds_participant.hpp"

#include <dds/dds.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <vector>

#include "bind_pin.hpp"
#include "cyclonedds_security.hpp"
#include "type_mapping.hpp"
#include "flocktrack/transport/domain_ports.hpp"

namespace flocktrack::transport {
namespace {

using cyclonedds_impl::Mapping;

[[noreturn]] void fail(const std::string& what, dds_return_t rc) {
  throw std::runtime_error("cyclonedds: " + what + ": " + dds_strretcode(rc) + " (" + std::to_string(rc) + ")");
}

dds_entity_t check(dds_entity_t e, const std::string& what) {
  if (e < 0) fail(what, e);
  return e;
}

const dds_topic_descriptor_t& descriptor(Topic t) {
  switch (t) {
    case Topic::Join: return Mapping<Topic::Join>::desc();
    case Topic::Assignment: return Mapping<Topic::Assignment>::desc();
    case Topic::Config: return Mapping<Topic::Config>::desc();
    case Topic::Status: return Mapping<Topic::Status>::desc();
    case Topic::Body: return Mapping<Topic::Body>::desc();
    case Topic::State: return Mapping<Topic::State>::desc();
    case Topic::Control: return Mapping<Topic::Control>::desc();
    case Topic::Target: return Mapping<Topic::Target>::desc();
    case Topic::Roster: return Mapping<Topic::Roster>::desc();
  }
  throw std::out_of_range("cyclonedds: unknown topic " + std::to_string(static_cast<int>(t)));
}

// ---- QoS, strictly from topic_qos() ------------------------------------------

struct QosDeleter {
  void operator()(dds_qos_t* q) const { dds_delete_qos(q); }
};
using QosPtr = std::unique_ptr<dds_qos_t, QosDeleter>;

QosPtr endpoint_qos(Topic topic, bool writer) {
  const TopicQos q = topic_qos(topic);
  QosPtr qos(dds_create_qos());
  dds_qset_reliability(qos.get(), q.reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT, DDS_SECS(1));
  dds_qset_durability(qos.get(), q.transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, q.depth);
  dds_qset_resource_limits(qos.get(), DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  if (writer) {
    // What a late-joining reader gets is the durability-service history
    // (default keep-last 1), not the writer history: give it the same depth.
    if (q.transient_local)
      dds_qset_durability_service(qos.get(), 0, DDS_HISTORY_KEEP_LAST, q.depth, DDS_LENGTH_UNLIMITED,
                                  DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
    // Deleting a writer (set_partitions recreates it) only unregisters its
    // instances; it must not dispose what readers hold.
    dds_qset_writer_data_lifecycle(qos.get(), false);
    const dds_data_representation_id_t rep[] = {DDS_DATA_REPRESENTATION_XCDR1};
    dds_qset_data_representation(qos.get(), 1, rep);
  } else {
    // Readers accept XCDR1 (what every flocktrack writer sends) and XCDR2, so
    // a foreign writer that defaults to XCDR2 still matches.
    const dds_data_representation_id_t rep[] = {DDS_DATA_REPRESENTATION_XCDR1, DDS_DATA_REPRESENTATION_XCDR2};
    dds_qset_data_representation(qos.get(), 2, rep);
  }
  return qos;
}

QosPtr partition_qos(const Partitions& partitions) {
  QosPtr qos(dds_create_qos());
  if (!partitions.empty()) {  // empty = the default partition, Cyclone's default too
    std::vector<const char*> names;
    names.reserve(partitions.size());
    for (const std::string& p : partitions) names.push_back(p.c_str());
    dds_qset_partition(qos.get(), static_cast<uint32_t>(names.size()), names.data());
  }
  return qos;
}

// ---- process-wide domains -----------------------------------------------------

// dds_create_domain may be called once per domain id and process; participants
// of one process in one domain share it (and its configuration).
class DomainRegistry {
 public:
  void acquire(int domain_id, const std::string& xml, std::optional<in_addr> pin) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = domains_.find(domain_id);
    if (it != domains_.end()) {
      ++it->second.users;
      if (it->second.xml != xml)
        std::fprintf(stderr,
                     "flocktrack cyclonedds: domain %d already exists in this process; a participant with a "
                     "different network configuration shares the first one's\n",
                     domain_id);
      return;
    }
    const cyclonedds_impl::BindPin bind_pin(pin);  // the domain's sockets are made in this call
    const dds_entity_t d = dds_create_domain(static_cast<dds_domainid_t>(domain_id), xml.c_str());
    if (d < 0 && d != DDS_RETCODE_PRECONDITION_NOT_MET) fail("dds_create_domain " + std::to_string(domain_id), d);
    if (d > 0 && bind_pin.active() && bind_pin.count() == 0)
      std::fprintf(stderr,
                   "flocktrack cyclonedds: domain %d: no socket was pinned to the interface address; its receive "
                   "sockets are bound to 0.0.0.0 (see transport/cyclonedds/src/bind_pin.hpp)\n",
                   domain_id);
    // PRECONDITION_NOT_MET: created outside this backend; use it, don't own it.
    domains_.emplace(domain_id, Entry{d > 0 ? d : 0, 1, xml});
  }
  void release(int domain_id) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = domains_.find(domain_id);
    if (it == domains_.end()) return;
    if (--it->second.users == 0) {
      if (it->second.handle > 0) dds_delete(it->second.handle);
      domains_.erase(it);
    }
  }

 private:
  struct Entry {
    dds_entity_t handle;
    int users;
    std::string xml;
  };
  std::mutex mutex_;
  std::map<int, Entry> domains_;
};

DomainRegistry& domains() {
  static DomainRegistry* registry = new DomainRegistry;  // never destroyed: no exit-order races
  return *registry;
}

std::string full_config_xml(const ParticipantConfig& config) {
  std::string xml = cyclonedds_config_xml(config);
  xml += cyclonedds_impl::security_fragment_from_environment(config);  // FLOCKTRACK_DDS_SECURITY
  // A user fragment (tracing, tuning) is appended; later fragments override.
  if (const char* extra = std::getenv("FLOCKTRACK_CYCLONEDDS_XML"); extra != nullptr && *extra != '\0') {
    xml += ',';
    xml += extra;
  }
  return xml;
}

// ---- participant --------------------------------------------------------------

class CycloneParticipant final : public Participant {
 public:
  explicit CycloneParticipant(const ParticipantConfig& config);
  ~CycloneParticipant() override;

  std::string vendor() const override { return "cyclonedds"; }
  ParticipantKey key() const override {
    dds_guid_t guid;
    if (const dds_return_t rc = dds_get_guid(participant_, &guid); rc < 0) fail("get the participant's GUID", rc);
    ParticipantKey k;
    std::copy(guid.v, guid.v + k.size(), k.begin());
    return k;
  }

  dds_entity_t handle() const { return participant_; }
  dds_entity_t topic(Topic t, const std::string& name);

  // Listener entry points (Cyclone's threads).
  void on_data() { notify_data(); }
  void on_discovery(int32_t change) {
    for (int32_t i = 0, n = change < 0 ? -change : change; i < n; ++i) notify_discovery_event();
  }

 protected:
  std::unique_ptr<RawWriter> make_writer(Topic topic, const std::string& name, const Partitions& partitions) override;
  std::unique_ptr<RawReader> make_reader(Topic topic, const std::string& name, const Partitions& partitions) override;

 private:
  int domain_id_;
  dds_entity_t participant_ = 0;
  std::mutex topics_mutex_;
  std::map<std::string, dds_entity_t> topics_;  // by DDS topic name
};

void on_data_available_cb(dds_entity_t, void* arg) { static_cast<CycloneParticipant*>(arg)->on_data(); }
void on_publication_matched_cb(dds_entity_t, const dds_publication_matched_status_t status, void* arg) {
  static_cast<CycloneParticipant*>(arg)->on_discovery(status.current_count_change);
}
void on_subscription_matched_cb(dds_entity_t, const dds_subscription_matched_status_t status, void* arg) {
  static_cast<CycloneParticipant*>(arg)->on_discovery(status.current_count_change);
}

struct ListenerDeleter {
  void operator()(dds_listener_t* l) const { dds_delete_listener(l); }
};
using ListenerPtr = std::unique_ptr<dds_listener_t, ListenerDeleter>;

// ---- writer -------------------------------------------------------------------

template <Topic T>
class CycloneWriter final : public RawWriter {
  using M = Mapping<T>;

 public:
  CycloneWriter(CycloneParticipant& participant, const std::string& name, const Partitions& partitions)
      : participant_(participant), name_(name), topic_(participant.topic(T, name)) {
    std::tie(publisher_, writer_) = create(partitions);
  }
  ~CycloneWriter() override {
    if (publisher_ > 0) dds_delete(publisher_);  // deletes the writer with it
  }

  void write(const void* sample) override {
    typename M::C c{};
    M::to_c(*static_cast<const typename M::Msg*>(sample), c);
    std::lock_guard<std::mutex> lock(mutex_);
    const dds_return_t rc = dds_write(writer_, &c);
    if (rc < 0) fail("write on " + name_, rc);
  }

  // Cyclone 0.10 cannot change the partitions of a live publisher: make a
  // new publisher + writer, then drop the old ones. The new writer starts
  // with an empty history (see docs/discovery-cyclonedds.md).
  void set_partitions(const Partitions& partitions) override {
    std::lock_guard<std::mutex> lock(mutex_);
    auto [publisher, writer] = create(partitions);
    matches_before_ += matches_of(writer_);
    dds_delete(publisher_);
    publisher_ = publisher;
    writer_ = writer;
  }

  int matched_readers() const override {
    std::lock_guard<std::mutex> lock(mutex_);
    const dds_return_t n = dds_get_matched_subscriptions(writer_, nullptr, 0);
    return n < 0 ? 0 : static_cast<int>(n);
  }

  std::uint64_t reader_matches() const override {
    std::lock_guard<std::mutex> lock(mutex_);
    return matches_before_ + matches_of(writer_);
  }

  // Not under the lock, which a write from another thread would wait on for
  // the whole timeout; a writer deleted meanwhile fails the wait, no more.
  bool wait_for_acknowledgments(std::chrono::milliseconds timeout) override {
    dds_entity_t writer = 0;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      writer = writer_;
    }
    return dds_wait_for_acks(writer, DDS_MSECS(timeout.count())) == DDS_RETCODE_OK;
  }

 private:
  static std::uint64_t matches_of(dds_entity_t writer) {
    dds_publication_matched_status_t status{};
    return dds_get_publication_matched_status(writer, &status) == DDS_RETCODE_OK ? status.total_count : 0;
  }

  std::pair<dds_entity_t, dds_entity_t> create(const Partitions& partitions) {
    const QosPtr pqos = partition_qos(partitions);
    const dds_entity_t publisher =
        check(dds_create_publisher(participant_.handle(), pqos.get(), nullptr), "create publisher");
    const QosPtr wqos = endpoint_qos(T, true);
    ListenerPtr listener(dds_create_listener(&participant_));
    dds_lset_publication_matched(listener.get(), on_publication_matched_cb);
    const dds_entity_t writer = dds_create_writer(publisher, topic_, wqos.get(), listener.get());
    if (writer < 0) {
      dds_delete(publisher);
      fail("create writer on " + name_, writer);
    }
    return {publisher, writer};
  }

  CycloneParticipant& participant_;
  const std::string name_;
  const dds_entity_t topic_;
  mutable std::mutex mutex_;
  dds_entity_t publisher_ = 0;
  dds_entity_t writer_ = 0;
  std::uint64_t matches_before_ = 0;  // of the writers replaced by set_partitions
};

// ---- reader -------------------------------------------------------------------

template <Topic T>
class CycloneReader final : public RawReader {
  using M = Mapping<T>;
  using Msg = typename M::Msg;
  static constexpr int kBatch = 64;
  static constexpr int kMaxBatchesPerTake = 1024;  // bounds one take() at 65536 samples

 public:
  CycloneReader(CycloneParticipant& participant, const std::string& name, const Partitions& partitions)
      : participant_(participant), name_(name), topic_(participant.topic(T, name)), buffer_(kBatch) {
    std::tie(subscriber_, reader_) = create(partitions);
  }
  ~CycloneReader() override {
    if (subscriber_ > 0) dds_delete(subscriber_);
    if constexpr (M::has_heap)
      for (auto& c : buffer_) dds_sample_free(&c, &M::desc(), DDS_FREE_CONTENTS);
  }

  std::size_t take(void* out, std::vector<ParticipantKey>* senders) override {
    auto& samples = *static_cast<std::vector<Msg>*>(out);
    std::lock_guard<std::mutex> lock(mutex_);
    std::size_t n = stash_.size();
    for (Msg& m : stash_) samples.push_back(std::move(m));
    if (senders != nullptr) senders->insert(senders->end(), stash_senders_.begin(), stash_senders_.end());
    stash_.clear();
    stash_senders_.clear();
    n += drain(reader_, samples, senders);
    return n;
  }

  // Cyclone 0.10 cannot change the partitions of a live subscriber: make a
  // new subscriber + reader (so remote writers start matching it at once),
  // move what the old reader holds into the stash, then drop the old one.
  // Transient-local writers the new reader matches resend their history;
  // what the old reader already delivered is recognised by writer and
  // source timestamp and not delivered twice.
  void set_partitions(const Partitions& partitions) override {
    std::unique_lock<std::mutex> lock(mutex_);
    auto [subscriber, reader] = create(partitions);
    drain(reader_, stash_, &stash_senders_);
    dds_delete(subscriber_);
    subscriber_ = subscriber;
    reader_ = reader;
    retire_incarnation();
    const bool pending = !stash_.empty();
    lock.unlock();
    if (pending) participant_.on_data();
  }

  int matched_writers() const override {
    std::lock_guard<std::mutex> lock(mutex_);
    const dds_return_t n = dds_get_matched_publications(reader_, nullptr, 0);
    return n < 0 ? 0 : static_cast<int>(n);
  }

 private:
  std::pair<dds_entity_t, dds_entity_t> create(const Partitions& partitions) {
    const QosPtr sqos = partition_qos(partitions);
    const dds_entity_t subscriber =
        check(dds_create_subscriber(participant_.handle(), sqos.get(), nullptr), "create subscriber");
    const QosPtr rqos = endpoint_qos(T, false);
    ListenerPtr listener(dds_create_listener(&participant_));
    dds_lset_data_available(listener.get(), on_data_available_cb);
    dds_lset_subscription_matched(listener.get(), on_subscription_matched_cb);
    const dds_entity_t reader = dds_create_reader(subscriber, topic_, rqos.get(), listener.get());
    if (reader < 0) {
      dds_delete(subscriber);
      fail("create reader on " + name_, reader);
    }
    return {subscriber, reader};
  }

  // Takes everything `reader` holds into samples we own (no loans), appends
  // the valid, not-yet-delivered ones to out; returns how many it appended.
  std::size_t drain(dds_entity_t reader, std::vector<Msg>& out, std::vector<ParticipantKey>* senders) {
    std::size_t added = 0;
    std::array<void*, kBatch> ptrs;
    std::array<dds_sample_info_t, kBatch> infos;
    for (int batch = 0; batch < kMaxBatchesPerTake; ++batch) {
      for (int i = 0; i < kBatch; ++i) ptrs[i] = &buffer_[i];
      const dds_return_t n = dds_take(reader, ptrs.data(), infos.data(), kBatch, kBatch);
      if (n < 0) fail("take on " + name_, n);
      for (int i = 0; i < n; ++i) {
        const dds_sample_info_t& info = infos[i];
        if (info.valid_data) {
          const dds_time_t ts = info.source_timestamp;
          if (!seen_before(info.publication_handle, ts)) {
            Msg m;
            M::from_c(buffer_[i], m);
            out.push_back(std::move(m));
            if (senders != nullptr) senders->push_back(sender_of(reader, info.publication_handle));
            ++added;
          }
          if (ts > 0) {
            dds_time_t& newest = current_newest_[info.publication_handle];
            newest = std::max(newest, ts);
          }
        }
        if constexpr (M::has_heap) {
          dds_sample_free(&buffer_[i], &M::desc(), DDS_FREE_CONTENTS);
          buffer_[i] = typename M::C{};
        }
      }
      if (n < kBatch) break;
    }
    return added;
  }

  // A sample names its writer by a local handle; the writer's participant
  // comes from its discovery data, asked once per writer (the handle stays
  // the writer's while it lives). Zero when the writer is already gone.
  ParticipantKey sender_of(dds_entity_t reader, dds_instance_handle_t writer) {
    if (auto it = senders_.find(writer); it != senders_.end()) return it->second;
    ParticipantKey k{};
    dds_builtintopic_endpoint_t* data = dds_get_matched_publication_data(reader, writer);
    if (data == nullptr) return k;  // not cached: asked again for the writer's next sample
    std::copy(data->participant_key.v, data->participant_key.v + k.size(), k.begin());
    dds_builtintopic_free_endpoint(data);
    if (senders_.size() > 4096) senders_.clear();  // writers come and go with partition switches
    senders_.emplace(writer, k);
    return k;
  }

  // True if a previous reader incarnation already delivered a sample of this
  // writer at least this new: every writer delivers in order, so the rest is
  // re-sent history. Only applies to samples with a real source timestamp.
  bool seen_before(dds_instance_handle_t writer, dds_time_t ts) const {
    if (ts <= 0 || retired_newest_.empty()) return false;
    auto it = retired_newest_.find(writer);
    return it != retired_newest_.end() && ts <= it->second;
  }

  void retire_incarnation() {
    dds_time_t latest = 0;
    for (const auto& [writer, ts] : current_newest_) {
      dds_time_t& r = retired_newest_[writer];
      r = std::max(r, ts);
    }
    current_newest_.clear();
    // Bound the memory: writers (a new one per remote partition switch) not
    // heard of for 10 min are forgotten.
    if (retired_newest_.size() > 4096) {
      for (const auto& [writer, ts] : retired_newest_) latest = std::max(latest, ts);
      for (auto it = retired_newest_.begin(); it != retired_newest_.end();)
        it = (it->second < latest - DDS_SECS(600)) ? retired_newest_.erase(it) : std::next(it);
    }
  }

  CycloneParticipant& participant_;
  const std::string name_;
  const dds_entity_t topic_;
  mutable std::mutex mutex_;
  dds_entity_t subscriber_ = 0;
  dds_entity_t reader_ = 0;
  std::vector<typename M::C> buffer_;  // zero-initialised; strings freed after each take
  std::vector<Msg> stash_;              // taken from a replaced reader, not yet returned
  std::vector<ParticipantKey> stash_senders_;
  std::unordered_map<dds_instance_handle_t, ParticipantKey> senders_;  // by writer handle
  std::unordered_map<dds_instance_handle_t, dds_time_t> current_newest_;
  std::unordered_map<dds_instance_handle_t, dds_time_t> retired_newest_;
};

// ---- participant implementation -----------------------------------------------

CycloneParticipant::CycloneParticipant(const ParticipantConfig& config) : domain_id_(config.domain_id) {
  // Every port of every participant index must stay in the domain's own
  // slice (domain_ports.hpp): the next domain's participants never hear it.
  domain_ports::check_plan(config.domain_id, config.max_participants);
  const std::optional<in_addr> pin = cyclonedds_impl::pinned_address(config);
  domains().acquire(domain_id_, full_config_xml(config), pin);
  QosPtr qos(dds_create_qos());
  if (!config.name.empty()) dds_qset_entity_name(qos.get(), config.name.c_str());
  {
    const cyclonedds_impl::BindPin bind_pin(pin);  // ManySocketsMode makes a socket per participant
    participant_ = dds_create_participant(static_cast<dds_domainid_t>(domain_id_), qos.get(), nullptr);
  }
  if (participant_ < 0) {
    const dds_return_t rc = participant_;
    domains().release(domain_id_);
    fail("create participant in domain " + std::to_string(domain_id_), rc);
  }
}

CycloneParticipant::~CycloneParticipant() {
  dds_delete(participant_);  // endpoints still alive lose their handles; their dds_delete then fails harmlessly
  domains().release(domain_id_);
}

dds_entity_t CycloneParticipant::topic(Topic t, const std::string& name) {
  std::lock_guard<std::mutex> lock(topics_mutex_);
  dds_entity_t& topic = topics_[name];
  if (topic <= 0) {
    const dds_topic_descriptor_t& desc = descriptor(t);
    if ((desc.m_nkeys > 0) != topic_qos(t).keyed)
      throw std::logic_error("cyclonedds: topic " + name + " keyed flag disagrees with the IDL");
    topic = check(dds_create_topic(participant_, &desc, name.c_str(), nullptr, nullptr), "create topic " + name);
  }
  return topic;
}

template <template <Topic> class Endpoint, class Base>
std::unique_ptr<Base> make_endpoint(Topic topic, CycloneParticipant& p, const std::string& name,
                                    const Partitions& partitions) {
  switch (topic) {
    case Topic::Join: return std::make_unique<Endpoint<Topic::Join>>(p, name, partitions);
    case Topic::Assignment: return std::make_unique<Endpoint<Topic::Assignment>>(p, name, partitions);
    case Topic::Config: return std::make_unique<Endpoint<Topic::Config>>(p, name, partitions);
    case Topic::Status: return std::make_unique<Endpoint<Topic::Status>>(p, name, partitions);
    case Topic::Body: return std::make_unique<Endpoint<Topic::Body>>(p, name, partitions);
    case Topic::State: return std::make_unique<Endpoint<Topic::State>>(p, name, partitions);
    case Topic::Control: return std::make_unique<Endpoint<Topic::Control>>(p, name, partitions);
    case Topic::Target: return std::make_unique<Endpoint<Topic::Target>>(p, name, partitions);
    case Topic::Roster: return std::make_unique<Endpoint<Topic::Roster>>(p, name, partitions);
  }
  throw std::out_of_range("cyclonedds: unknown topic " + std::to_string(static_cast<int>(topic)));
}

std::unique_ptr<RawWriter> CycloneParticipant::make_writer(Topic topic, const std::string& name,
                                                           const Partitions& partitions) {
  return make_endpoint<CycloneWriter, RawWriter>(topic, *this, name, partitions);
}

std::unique_ptr<RawReader> CycloneParticipant::make_reader(Topic topic, const std::string& name,
                                                           const Partitions& partitions) {
  return make_endpoint<CycloneReader, RawReader>(topic, *this, name, partitions);
}

}  // namespace

std::unique_ptr<Participant> create_cyclonedds_participant(const ParticipantConfig& config) {
  return std::make_unique<CycloneParticipant>(config);
}

}  // namespace flocktrack::transport
