// Fast DDS 2.9 implementation of flocktrack::transport::Participant.
#include "flocktrack/fastdds/fastdds_participant.hpp"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "fastdds_security.hpp"
#include "fastdds_settings.hpp"
#include "thread_id_cache.hpp"
#include "type_bindings.hpp"

namespace flocktrack::transport {
namespace fastdds_impl {
namespace {

namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;
using eprosima::fastrtps::Duration_t;

// Fast DDS keyed topics default to max_instances = 10 and silently drop every
// instance (agent id) past the 10th.
constexpr int kMaxInstances = 2048;
// Readers' room for changes known to be missing (reader_qos).
constexpr int kMissingChangesRoom = 1 << 20;

Duration_t seconds(double s) {
  const auto whole = static_cast<int32_t>(s);
  return Duration_t(whole, static_cast<uint32_t>((s - whole) * 1e9));
}
Duration_t millis(int ms) { return seconds(ms / 1000.0); }

rtps::Locator_t udp_locator(const std::string& address, std::uint16_t port) {
  rtps::Locator_t l;
  l.kind = LOCATOR_KIND_UDPv4;
  rtps::IPLocator::setIPv4(l, address);
  l.port = port;
  return l;
}

// "host[:port]" -> (host, port or 0)
std::pair<std::string, std::uint16_t> split_host_port(const std::string& s) {
  const auto colon = s.rfind(':');
  if (colon == std::string::npos) return {s, 0};
  const std::string port = s.substr(colon + 1);
  char* end = nullptr;
  const long p = std::strtol(port.c_str(), &end, 10);
  if (port.empty() || *end != '\0' || p <= 0 || p > 65535)
    throw std::invalid_argument("bad DDS peer '" + s + "': port must be 1..65535");
  return {s.substr(0, colon), static_cast<std::uint16_t>(p)};
}

bool is_loopback(const std::string& address) { return address.rfind("127.", 0) == 0; }

template <class Q>
void set_partition(Q& qos, const Partitions& partitions) {
  qos.partition().clear();
  for (const std::string& p : partitions) qos.partition().push_back(p.c_str());
}

}  // namespace

class FastParticipant;

// Owns the DomainParticipant; shared by the participant object and every
// endpoint so the entities are deleted in a valid order whatever the
// caller destroys first.
class Core {
 public:
  Core(dds::DomainParticipant* dp, Tuning tuning, std::unique_ptr<IndexLease> lease)
      : lease_(std::move(lease)), dp_(dp), tuning_(std::move(tuning)) {}
  ~Core() {
    dp_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(dp_);
  }

  dds::DomainParticipant* dp() const { return dp_; }
  const Tuning& tuning() const { return tuning_; }

  // The DDS topic `name` carrying T's type (T's own topic or a subtopic of it).
  template <Topic T>
  dds::Topic* topic(const std::string& name) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = topics_.find(name);
    if (it != topics_.end()) return it->second;
    auto type_it = type_names_.find(T);
    if (type_it == type_names_.end()) {
      dds::TypeSupport type(new typename Binding<T>::PubSub());
      // No type objects are generated (no -typeobject), so nothing is
      // auto-filled that could stop Cyclone DDS from matching.
      if (type.register_type(dp_) != ReturnCode_t::RETCODE_OK)
        throw std::runtime_error("fastdds: cannot register type " + type.get_type_name());
      type_it = type_names_.emplace(T, type.get_type_name()).first;
    }
    dds::Topic* t = dp_->create_topic(name, type_it->second, dds::TOPIC_QOS_DEFAULT);
    if (t == nullptr) throw std::runtime_error("fastdds: cannot create topic " + name);
    topics_[name] = t;
    return t;
  }

  void attach(FastParticipant* owner) {
    std::lock_guard<std::mutex> lock(owner_mutex_);
    owner_ = owner;
  }
  void on_data();
  void on_discovery();

 private:
  std::unique_ptr<IndexLease> lease_;  // participant index lock, released after the participant
  dds::DomainParticipant* dp_;
  Tuning tuning_;
  std::mutex mutex_;
  std::map<Topic, std::string> type_names_;
  std::map<std::string, dds::Topic*> topics_;
  std::mutex owner_mutex_;
  FastParticipant* owner_ = nullptr;
};

// ---- QoS strictly from topic_qos(topic) ---------------------------------------

template <class Q>
void apply_common_qos(Q& q, const TopicQos& t) {
  q.reliability().kind = t.reliable ? dds::RELIABLE_RELIABILITY_QOS : dds::BEST_EFFORT_RELIABILITY_QOS;
  q.durability().kind = t.transient_local ? dds::TRANSIENT_LOCAL_DURABILITY_QOS : dds::VOLATILE_DURABILITY_QOS;
  q.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = t.depth;
  // Keep-last depth per instance; generous instance limits on every endpoint.
  q.resource_limits().max_instances = t.keyed ? kMaxInstances : 1;
  q.resource_limits().max_samples_per_instance = t.depth;
  q.resource_limits().max_samples = (t.keyed ? kMaxInstances : 1) * t.depth;
  q.resource_limits().allocated_samples = t.keyed ? 4 * t.depth : t.depth;
  q.resource_limits().extra_samples = 1;
  q.data_sharing().off();  // no SHM: at n = 120 it left participants unready or aborted
  q.endpoint().history_memory_policy = rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
}

dds::DataWriterQos writer_qos(Topic topic, const Tuning& tuning) {
  dds::DataWriterQos q = dds::DATAWRITER_QOS_DEFAULT;
  const TopicQos t = topic_qos(topic);
  apply_common_qos(q, t);
  q.reliability().max_blocking_time = seconds(1.0);
  q.publish_mode().kind = tuning.async ? dds::ASYNCHRONOUS_PUBLISH_MODE : dds::SYNCHRONOUS_PUBLISH_MODE;
  if (tuning.hb_ms > 0) q.reliable_writer_qos().times.heartbeatPeriod = millis(tuning.hb_ms);
  if (tuning.nack_ms > 0) q.reliable_writer_qos().times.nackResponseDelay = millis(tuning.nack_ms);
  if (tuning.noack && t.reliable) {
    q.reliable_writer_qos().disable_positive_acks.enabled = true;
    q.reliable_writer_qos().disable_positive_acks.duration = seconds(1.0);
  }
  return q;
}

dds::DataReaderQos reader_qos(Topic topic, const Tuning& tuning) {
  dds::DataReaderQos q = dds::DATAREADER_QOS_DEFAULT;
  const TopicQos t = topic_qos(topic);
  apply_common_qos(q, t);
  // Fast DDS 2.9 refuses a reliable sample while the changes missing below it
  // would not fit in max_samples too (DataReaderHistory::can_change_be_added_nts),
  // although keep-last would make room. At max_samples = depth = 1 (status,
  // roster) sample N is refused while N - 1 is missing; the writer keeps only
  // N + 1 by the time the request for N reaches it, and when its writes come
  // faster than a round trip (a 500 ms status under --delay's 800 ms) the
  // reader never takes one again: all 120 agents got no status in a whole
  // run. The room is only a bound: keep-last still holds depth per instance,
  // and the pools grow on demand from allocated_samples.
  q.resource_limits().max_samples += kMissingChangesRoom;
  if (tuning.hbresp_ms > 0) q.reliable_reader_qos().times.heartbeatResponseDelay = millis(tuning.hbresp_ms);
  if (tuning.noack && t.reliable) q.reliable_reader_qos().disable_positive_ACKs.enabled = true;
  return q;
}

// ---- participant --------------------------------------------------------------

class FastParticipant final : public Participant {
 public:
  explicit FastParticipant(std::shared_ptr<Core> core) : core_(std::move(core)) {
    core_->attach(this);
  }
  ~FastParticipant() override { core_->attach(nullptr); }

  std::string vendor() const override { return "fastdds"; }
  ParticipantKey key() const override {
    ParticipantKey k;
    const auto& prefix = core_->dp()->guid().guidPrefix.value;
    std::copy(std::begin(prefix), std::end(prefix), k.begin());
    return k;
  }
  void data_arrived() { notify_data(); }
  void discovery_event() { notify_discovery_event(); }

 protected:
  std::unique_ptr<RawWriter> make_writer(Topic topic, const std::string& name, const Partitions& partitions) override;
  std::unique_ptr<RawReader> make_reader(Topic topic, const std::string& name, const Partitions& partitions) override;

 private:
  std::shared_ptr<Core> core_;
};

void Core::on_data() {
  std::lock_guard<std::mutex> lock(owner_mutex_);
  if (owner_ != nullptr) owner_->data_arrived();
}
void Core::on_discovery() {
  std::lock_guard<std::mutex> lock(owner_mutex_);
  if (owner_ != nullptr) owner_->discovery_event();
}

// ---- endpoints ----------------------------------------------------------------

template <Topic T>
class FastWriter final : public RawWriter, private dds::DataWriterListener {
 public:
  using B = Binding<T>;

  FastWriter(std::shared_ptr<Core> core, const std::string& name, const Partitions& partitions)
      : core_(std::move(core)), name_(name) {
    create(partitions);
  }
  ~FastWriter() override { destroy(); }

  void write(const void* sample) override {
    to_dds(*static_cast<const typename B::Msg*>(sample), buffer_);
    if (!writer_->write(&buffer_)) throw std::runtime_error("fastdds: write on " + name_ + " failed");
  }

  void set_partitions(const Partitions& partitions) override {
    if (core_->tuning().recreate) {
      destroy();
      create(partitions);
      return;
    }
    dds::PublisherQos pq = publisher_->get_qos();
    set_partition(pq, partitions);
    if (publisher_->set_qos(pq) != ReturnCode_t::RETCODE_OK)
      throw std::runtime_error("fastdds: cannot change partitions of a " + name_ + " writer");
  }

  int matched_readers() const override { return matched_.load(std::memory_order_relaxed); }
  std::uint64_t reader_matches() const override { return matches_.load(std::memory_order_relaxed); }

  bool wait_for_acknowledgments(std::chrono::milliseconds timeout) override {
    return writer_->wait_for_acknowledgments(millis(static_cast<int>(timeout.count()))) == ReturnCode_t::RETCODE_OK;
  }

 private:
  void create(const Partitions& partitions) {
    matched_.store(0, std::memory_order_relaxed);
    dds::PublisherQos pq = dds::PUBLISHER_QOS_DEFAULT;
    set_partition(pq, partitions);
    publisher_ = core_->dp()->create_publisher(pq);
    if (publisher_ == nullptr) throw std::runtime_error("fastdds: cannot create publisher");
    writer_ = publisher_->create_datawriter(core_->topic<T>(name_), writer_qos(T, core_->tuning()), this,
                                            dds::StatusMask::publication_matched());
    if (writer_ == nullptr) {
      core_->dp()->delete_publisher(publisher_);
      throw std::runtime_error("fastdds: cannot create writer on " + name_);
    }
  }
  void destroy() {  // idempotent: a failed re-creation leaves nothing to delete twice
    if (writer_ != nullptr) {
      writer_->set_listener(nullptr);
      publisher_->delete_datawriter(writer_);
      core_->dp()->delete_publisher(publisher_);
    }
    writer_ = nullptr;
    publisher_ = nullptr;
  }

  void on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus& info) override {
    matched_.store(info.current_count, std::memory_order_relaxed);
    if (info.current_count_change > 0)
      matches_.fetch_add(static_cast<std::uint64_t>(info.current_count_change), std::memory_order_relaxed);
    core_->on_discovery();
  }

  std::shared_ptr<Core> core_;
  const std::string name_;
  dds::Publisher* publisher_ = nullptr;
  dds::DataWriter* writer_ = nullptr;
  typename B::Dds buffer_;
  std::atomic<int> matched_{0};
  std::atomic<std::uint64_t> matches_{0};  // survives recreation
};

template <Topic T>
class FastReader final : public RawReader, private dds::DataReaderListener {
 public:
  using B = Binding<T>;

  FastReader(std::shared_ptr<Core> core, const std::string& name, const Partitions& partitions)
      : core_(std::move(core)), name_(name) {
    create(partitions);
  }
  ~FastReader() override { destroy(); }

  std::size_t take(void* out, std::vector<ParticipantKey>* senders) override {
    auto& vec = *static_cast<std::vector<typename B::Msg>*>(out);
    std::size_t n = stash_.size();
    for (auto& m : stash_) vec.push_back(std::move(m));
    if (senders != nullptr) senders->insert(senders->end(), stash_senders_.begin(), stash_senders_.end());
    stash_.clear();
    stash_senders_.clear();
    return n + take_into(vec, senders);
  }

  void set_partitions(const Partitions& partitions) override {
    if (core_->tuning().recreate) {
      take_into(stash_, &stash_senders_);  // what arrived stays for the next take()
      destroy();
      create(partitions);
      return;
    }
    dds::SubscriberQos sq = subscriber_->get_qos();
    set_partition(sq, partitions);
    if (subscriber_->set_qos(sq) != ReturnCode_t::RETCODE_OK)
      throw std::runtime_error("fastdds: cannot change partitions of a " + name_ + " reader");
  }

  int matched_writers() const override { return matched_.load(std::memory_order_relaxed); }

 private:
  std::size_t take_into(std::vector<typename B::Msg>& vec, std::vector<ParticipantKey>* senders) {
    std::size_t n = 0;
    dds::SampleInfo info;
    while (reader_->take_next_sample(&buffer_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;  // dispose / unregister notifications
      vec.emplace_back();
      from_dds(buffer_, vec.back());
      if (senders != nullptr) senders->push_back(sender_of(info));
      ++n;
    }
    return n;
  }
  // The writer's GUID is the publication handle; its prefix names the participant.
  static ParticipantKey sender_of(const dds::SampleInfo& info) {
    const rtps::GUID_t writer = rtps::iHandle2GUID(info.publication_handle);
    ParticipantKey k;
    std::copy(std::begin(writer.guidPrefix.value), std::end(writer.guidPrefix.value), k.begin());
    return k;
  }
  void create(const Partitions& partitions) {
    matched_.store(0, std::memory_order_relaxed);
    dds::SubscriberQos sq = dds::SUBSCRIBER_QOS_DEFAULT;
    set_partition(sq, partitions);
    subscriber_ = core_->dp()->create_subscriber(sq);
    if (subscriber_ == nullptr) throw std::runtime_error("fastdds: cannot create subscriber");
    reader_ = subscriber_->create_datareader(
        core_->topic<T>(name_), reader_qos(T, core_->tuning()), this,
        dds::StatusMask::data_available() << dds::StatusMask::subscription_matched());
    if (reader_ == nullptr) {
      core_->dp()->delete_subscriber(subscriber_);
      throw std::runtime_error("fastdds: cannot create reader on " + name_);
    }
  }
  void destroy() {  // idempotent: a failed re-creation leaves nothing to delete twice
    if (reader_ != nullptr) {
      reader_->set_listener(nullptr);
      subscriber_->delete_datareader(reader_);
      core_->dp()->delete_subscriber(subscriber_);
    }
    reader_ = nullptr;
    subscriber_ = nullptr;
  }

  void on_data_available(dds::DataReader*) override { core_->on_data(); }
  void on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus& info) override {
    matched_.store(info.current_count, std::memory_order_relaxed);
    core_->on_discovery();
  }

  std::shared_ptr<Core> core_;
  const std::string name_;
  dds::Subscriber* subscriber_ = nullptr;
  dds::DataReader* reader_ = nullptr;
  typename B::Dds buffer_;
  std::vector<typename B::Msg> stash_;  // taken before a recreation, not yet handed out
  std::vector<ParticipantKey> stash_senders_;
  std::atomic<int> matched_{0};
};

template <template <Topic> class E, class Base>
std::unique_ptr<Base> make_endpoint(Topic topic, const std::shared_ptr<Core>& core, const std::string& name,
                                    const Partitions& partitions) {
  switch (topic) {
    case Topic::Join: return std::make_unique<E<Topic::Join>>(core, name, partitions);
    case Topic::Assignment: return std::make_unique<E<Topic::Assignment>>(core, name, partitions);
    case Topic::Config: return std::make_unique<E<Topic::Config>>(core, name, partitions);
    case Topic::Status: return std::make_unique<E<Topic::Status>>(core, name, partitions);
    case Topic::Body: return std::make_unique<E<Topic::Body>>(core, name, partitions);
    case Topic::State: return std::make_unique<E<Topic::State>>(core, name, partitions);
    case Topic::Control: return std::make_unique<E<Topic::Control>>(core, name, partitions);
    case Topic::Target: return std::make_unique<E<Topic::Target>>(core, name, partitions);
    case Topic::Roster: return std::make_unique<E<Topic::Roster>>(core, name, partitions);
  }
  throw std::invalid_argument("fastdds: unknown topic " + std::to_string(static_cast<int>(topic)));
}

std::unique_ptr<RawWriter> FastParticipant::make_writer(Topic topic, const std::string& name,
                                                        const Partitions& partitions) {
  return make_endpoint<FastWriter, RawWriter>(topic, core_, name, partitions);
}
std::unique_ptr<RawReader> FastParticipant::make_reader(Topic topic, const std::string& name,
                                                        const Partitions& partitions) {
  return make_endpoint<FastReader, RawReader>(topic, core_, name, partitions);
}

// ---- participant QoS: the network plan ------------------------------------------

std::vector<std::string> discovery_servers_from_environment() {
  std::vector<std::string> out;
  if (const char* v = std::getenv("FLOCKTRACK_FASTDDS_DISCOVERY_SERVER")) {
    std::stringstream list(v);
    for (std::string s; std::getline(list, s, ',');)
      if (!s.empty()) out.push_back(s);
  }
  return out;
}

dds::DomainParticipantQos participant_qos(const ParticipantConfig& config, const Tuning& tuning, int index,
                                          const std::vector<std::string>& servers) {
  dds::DomainParticipantQos pq = dds::PARTICIPANT_QOS_DEFAULT;
  pq.name(config.name.empty() ? "flocktrack" : config.name);

  // Transport: one UDPv4 transport, allow-listed to the interface; no SHM.
  const std::string iface = config.interface_address.empty() ? "" : resolve_ipv4(config.interface_address);
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  if (!iface.empty()) udp->interfaceWhiteList.push_back(iface);
  if (config.receive_buffer_bytes > 0) udp->receiveBufferSize = static_cast<uint32_t>(config.receive_buffer_bytes);
  if (tuning.rcvbuf > 0) udp->receiveBufferSize = static_cast<uint32_t>(tuning.rcvbuf);
  if (tuning.sndbuf > 0) udp->sendBufferSize = static_cast<uint32_t>(tuning.sndbuf);
  pq.transport().use_builtin_transports = false;
  pq.transport().user_transports.clear();
  pq.transport().user_transports.push_back(udp);
  const bool shm = tuning.shm_kib > 0;
  if (shm && iface.empty())  // the UDP user locators Fast DDS would then make cover every interface
    throw std::invalid_argument("FLOCKTRACK_FASTDDS_TUNING: shm_kib needs an interface (FLOCKTRACK_DDS_INTERFACE), "
                                "not \"\" (any)");
  if (shm) {
    auto mem = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
    mem->segment_size(static_cast<uint32_t>(tuning.shm_kib) * 1024u);
    pq.transport().user_transports.push_back(mem);
  }

  auto& wire = pq.wire_protocol();
  auto& builtin = wire.builtin;
  const std::string bind = iface.empty() ? "0.0.0.0" : iface;
  const int domain = config.domain_id;
  // The project's port plan (domain_ports.hpp), also where Fast DDS computes
  // ports itself (an index it picks, multicast locators).
  wire.port.portBase = domain_ports::kPortBase;
  wire.port.domainIDGain = domain_ports::kDomainGain;
  wire.port.participantIDGain = domain_ports::kParticipantGain;
  wire.port.offsetd0 = domain_ports::kMulticastMetaOffset;
  wire.port.offsetd1 = domain_ports::kUnicastMetaOffset;
  wire.port.offsetd2 = domain_ports::kMulticastUserOffset;
  wire.port.offsetd3 = domain_ports::kUnicastUserOffset;
  if (index >= 0) {
    wire.participant_id = index;
    builtin.metatrafficUnicastLocatorList.clear();
    builtin.metatrafficUnicastLocatorList.push_back(udp_locator(bind, metatraffic_unicast_port(domain, index)));
    wire.default_unicast_locator_list.clear();
    // With shared memory, Fast DDS makes the user locators itself: a UDP one
    // on the allow-listed interface at this index's well-known port, and a
    // shared-memory one it prefers for peers on this host.
    if (!shm) wire.default_unicast_locator_list.push_back(udp_locator(bind, user_unicast_port(domain, index)));
  }
  builtin.metatrafficMulticastLocatorList.clear();
  if (config.multicast)
    builtin.metatrafficMulticastLocatorList.push_back(udp_locator("239.255.0.1", metatraffic_multicast_port(domain)));
  builtin.avoid_builtin_multicast = true;
  builtin.use_WriterLivelinessProtocol = tuning.wlp;
  builtin.mutation_tries = 400;

  auto& disc = builtin.discovery_config;
  disc.leaseDuration = seconds(tuning.lease_s);
  disc.leaseDuration_announcementperiod = seconds(tuning.announce_s);
  disc.initial_announcements.count = static_cast<uint32_t>(tuning.init_count);
  disc.initial_announcements.period = millis(tuning.init_period_ms);

  if (!servers.empty()) {
    disc.discoveryProtocol = tuning.super_client ? rtps::DiscoveryProtocol_t::SUPER_CLIENT
                                                 : rtps::DiscoveryProtocol_t::CLIENT;
    disc.discoveryServer_client_syncperiod = millis(tuning.ds_sync_ms);
    int server_id = 0;
    for (const std::string& s : servers) {
      auto [host, port] = split_host_port(s);
      eprosima::fastdds::rtps::RemoteServerAttributes server;
      eprosima::fastdds::rtps::get_server_client_default_guidPrefix(server_id++, server.guidPrefix);
      server.metatrafficUnicastLocatorList.push_back(udp_locator(resolve_ipv4(host), port == 0 ? fastdds::kDefaultDiscoveryServerPort : port));
      disc.m_DiscoveryServers.push_back(server);
    }
    return pq;
  }

  disc.discoveryProtocol = rtps::DiscoveryProtocol_t::SIMPLE;
  // Unicast initial peers: the well-known metatraffic ports of every
  // participant index a host can hold.
  builtin.initialPeersList.clear();
  const int local_span = config.max_participants + tuning.peer_slack;
  auto add_host = [&](const std::string& address, std::uint16_t port, int span) {
    if (port != 0) {
      builtin.initialPeersList.push_back(udp_locator(address, port));
      return;
    }
    for (int i = 0; i < span; ++i)
      builtin.initialPeersList.push_back(udp_locator(address, metatraffic_unicast_port(domain, i)));
  };
  if (config.peers.empty()) {
    add_host(iface.empty() ? "127.0.0.1" : iface, 0, local_span);
  } else {
    for (const std::string& peer : config.peers) {
      auto [host, port] = split_host_port(peer);
      const std::string address = resolve_ipv4(host);
      // A named remote host runs a handful of participants; this host or a
      // loopback address may run the whole flock.
      add_host(address, port, (is_loopback(address) || address == iface) ? local_span : 4);
    }
  }
  if (config.multicast) builtin.initialPeersList.push_back(udp_locator("239.255.0.1", metatraffic_multicast_port(domain)));
  return pq;
}

}  // namespace fastdds_impl

std::unique_ptr<Participant> create_fastdds_participant(const ParticipantConfig& config) {
  using namespace fastdds_impl;
  static std::once_flag log_once;
  std::call_once(log_once, [] { dds::Log::SetVerbosity(dds::Log::Kind::Error); });

  const Tuning tuning = Tuning::from_environment();
  if (tuning.tid_cache) install_thread_id_cache();
  const std::vector<std::string> servers = discovery_servers_from_environment();
  // Every port of the domain, for every index a participant may claim, must
  // stay inside the domain's own slice: the next domain's participants must
  // never hear this one.
  domain_ports::check_plan(config.domain_id, config.max_participants);
  const int limit = config.max_participants + tuning.peer_slack;
  if (std::string e = domain_ports::index_count_error(limit); !e.empty())
    throw std::invalid_argument("fastdds: max participants " + std::to_string(config.max_participants) +
                                " + peer_slack " + std::to_string(tuning.peer_slack) + ": " + e);

  // Participant index: claimed per host so that the unicast ports are the
  // well-known ones the peers announce to.
  auto lease = std::make_unique<IndexLease>();
  int index = -1;
  if (tuning.lock_ids) {
    const std::string bind = config.interface_address.empty() ? "" : resolve_ipv4(config.interface_address);
    index = lease->claim(config.domain_id, limit, bind, tuning.id_dir);
    if (index < 0)
      throw std::runtime_error("fastdds: no free participant index in 0.." + std::to_string(limit - 1) +
                               " on domain " + std::to_string(config.domain_id) +
                               " (raise max_participants or free the ports)");
  }

  dds::DomainParticipantQos pq = participant_qos(config, tuning, index, servers);
  apply_dds_security(pq, config, !servers.empty());  // FLOCKTRACK_DDS_SECURITY: fastdds_security.hpp
  dds::DomainParticipant* dp = dds::DomainParticipantFactory::get_instance()->create_participant(
      static_cast<dds::DomainId_t>(config.domain_id), pq, nullptr, dds::StatusMask::none());
  if (dp == nullptr)
    throw std::runtime_error("fastdds: cannot create participant on domain " + std::to_string(config.domain_id));
  auto core = std::make_shared<Core>(dp, tuning, std::move(lease));
  return std::make_unique<FastParticipant>(std::move(core));
}

}  // namespace flocktrack::transport
