#include "bus_core.hpp"

#include <algorithm>
#include <stdexcept>

#include "flocktrack/inprocess/inprocess_participant.hpp"

namespace flocktrack::inprocess::detail {
namespace {

using transport::Partitions;

// DDS: an empty partition list is the default partition, the name "".
bool contains(const Partitions& partitions, const std::string& name) {
  if (partitions.empty()) return name.empty();
  return std::find(partitions.begin(), partitions.end(), name) != partitions.end();
}

bool intersect(const Partitions& a, const Partitions& b) {
  if (a.empty()) return contains(b, "");
  return std::any_of(a.begin(), a.end(), [&](const std::string& name) { return contains(b, name); });
}

// DDS partition names may be fnmatch patterns; this backend only matches
// names literally, so it refuses a pattern rather than misread it.
void check_partitions(const Partitions& partitions, const std::string& dds_topic) {
  for (const std::string& p : partitions)
    if (p.find_first_of("*?[]\\") != std::string::npos)
      throw std::invalid_argument("inprocess: partition '" + p + "' on " + dds_topic +
                                  " is a DDS wildcard pattern; only literal names are supported");
}

void check_loss(const LossModel& loss) {
  if (!(loss.drop_probability >= 0.0 && loss.drop_probability <= 1.0))
    throw std::invalid_argument("inprocess: drop_probability must be in [0, 1], got " +
                                std::to_string(loss.drop_probability));
}

}  // namespace

BusCore::BusCore(LossModel loss) { set_loss(std::move(loss)); }

void BusCore::set_loss(LossModel loss) {
  check_loss(loss);
  std::lock_guard<std::mutex> lock(mutex_);
  random_.seed(loss.seed);
  loss_ = std::move(loss);
}

// ---- participants -------------------------------------------------------------

std::uint64_t BusCore::add_participant(InProcessParticipant* participant, const std::string& name) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::uint64_t id = next_id_++;
  participants_[id] = {participant, name};
  return id;
}

void BusCore::remove_participant(std::uint64_t participant) {
  std::lock_guard<std::mutex> lock(mutex_);
  participants_.erase(participant);  // first: its own endpoints get no events while they go
  std::vector<std::uint64_t> writers, readers;
  for (const auto& [id, w] : writers_)
    if (w.participant == participant) writers.push_back(id);
  for (const auto& [id, r] : readers_)
    if (r.participant == participant) readers.push_back(id);
  for (const std::uint64_t id : writers) erase_writer(id);
  for (const std::uint64_t id : readers) erase_reader(id);
}

void BusCore::data_arrived(std::uint64_t participant) const {
  auto it = participants_.find(participant);
  if (it != participants_.end()) it->second.participant->data_arrived();
}

void BusCore::discovery_event(std::uint64_t participant) const {
  auto it = participants_.find(participant);
  if (it != participants_.end()) it->second.participant->discovery_event();
}

transport::ParticipantKey participant_key(std::uint64_t participant) {
  transport::ParticipantKey k{'i', 'n', 'p', 'r'};  // never all zero
  for (int b = 0; b < 8; ++b) k[4 + b] = static_cast<std::uint8_t>(participant >> (8 * (7 - b)));
  return k;
}

std::string BusCore::participant_name(std::uint64_t participant) const {
  auto it = participants_.find(participant);
  return it != participants_.end() ? it->second.name : "(destroyed)";
}

// ---- endpoints ----------------------------------------------------------------

BusCore::Endpoint BusCore::make_endpoint(std::uint64_t participant, transport::Topic topic,
                                         const std::string& dds_topic, const Partitions& partitions) const {
  if (participants_.count(participant) == 0)
    throw std::logic_error("inprocess: endpoint on " + dds_topic + " created for a destroyed participant");
  check_partitions(partitions, dds_topic);
  Endpoint e;
  e.participant = participant;
  e.topic = topic;
  e.dds_topic = dds_topic;
  e.partitions = partitions;
  e.qos = transport::topic_qos(topic);
  e.type = &sample_type(topic);
  if (e.qos.keyed && e.type->key == nullptr)
    throw std::logic_error("inprocess: topic " + dds_topic + " is keyed but its message has no key field");
  if (e.qos.depth < 1)
    throw std::logic_error("inprocess: topic " + dds_topic + " has history depth " + std::to_string(e.qos.depth));
  return e;
}

std::uint64_t BusCore::add_writer(std::uint64_t participant, transport::Topic topic, const std::string& dds_topic,
                                  const Partitions& partitions) {
  std::lock_guard<std::mutex> lock(mutex_);
  Writer w;
  static_cast<Endpoint&>(w) = make_endpoint(participant, topic, dds_topic, partitions);
  const std::uint64_t id = next_id_++;
  Writer& entry = writers_.emplace(id, std::move(w)).first->second;
  writers_by_topic_[dds_topic].insert(id);
  ++stats_.writers_created;
  for (const std::uint64_t rid : readers_by_topic_[dds_topic]) rematch(id, entry, rid, readers_.at(rid));
  return id;
}

std::uint64_t BusCore::add_reader(std::uint64_t participant, transport::Topic topic, const std::string& dds_topic,
                                  const Partitions& partitions) {
  std::lock_guard<std::mutex> lock(mutex_);
  Reader r;
  static_cast<Endpoint&>(r) = make_endpoint(participant, topic, dds_topic, partitions);
  const std::uint64_t id = next_id_++;
  Reader& entry = readers_.emplace(id, std::move(r)).first->second;
  readers_by_topic_[dds_topic].insert(id);
  ++stats_.readers_created;
  for (const std::uint64_t wid : writers_by_topic_[dds_topic]) rematch(wid, writers_.at(wid), id, entry);
  return id;
}

void BusCore::remove_writer(std::uint64_t writer) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (writers_.count(writer) != 0) erase_writer(writer);
}

void BusCore::remove_reader(std::uint64_t reader) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (readers_.count(reader) != 0) erase_reader(reader);
}

// A destroyed endpoint's own participant hears nothing (its listener is gone);
// the other side sees the unmatch. The history goes with the writer.
void BusCore::erase_writer(std::uint64_t id) {
  Writer& w = writers_.at(id);
  for (const std::uint64_t rid : readers_by_topic_[w.dds_topic]) {
    Reader& r = readers_.at(rid);
    if (r.matched.erase(id) != 0) discovery_event(r.participant);
    r.next_from.erase(id);  // ids are never reused
  }
  writers_by_topic_[w.dds_topic].erase(id);
  writers_.erase(id);
}

void BusCore::erase_reader(std::uint64_t id) {
  Reader& r = readers_.at(id);
  for (const std::uint64_t wid : r.matched) {
    Writer& w = writers_.at(wid);
    w.matched.erase(id);
    discovery_event(w.participant);
  }
  readers_by_topic_[r.dds_topic].erase(id);
  readers_.erase(id);
}

BusCore::Writer& BusCore::writer(std::uint64_t id, const char* what) {
  auto it = writers_.find(id);
  if (it == writers_.end())
    throw std::logic_error(std::string("inprocess: ") + what + " on a writer whose participant was destroyed");
  return it->second;
}

BusCore::Reader& BusCore::reader(std::uint64_t id, const char* what) {
  auto it = readers_.find(id);
  if (it == readers_.end())
    throw std::logic_error(std::string("inprocess: ") + what + " on a reader whose participant was destroyed");
  return it->second;
}

// ---- matching -----------------------------------------------------------------

void BusCore::rematch(std::uint64_t writer_id, Writer& w, std::uint64_t reader_id, Reader& r) {
  const bool should = intersect(w.partitions, r.partitions);
  const bool is = w.matched.count(reader_id) != 0;
  if (should && !is) match(writer_id, w, reader_id, r);
  if (!should && is) unmatch(writer_id, w, reader_id, r);
}

void BusCore::match(std::uint64_t writer_id, Writer& w, std::uint64_t reader_id, Reader& r) {
  w.matched.insert(reader_id);
  r.matched.insert(writer_id);
  discovery_event(w.participant);
  discovery_event(r.participant);
  if (!(w.qos.transient_local && r.qos.transient_local)) return;
  // The history in the order it was written, across keys.
  std::vector<const Sample*> history;
  for (const auto& [key, samples] : w.history)
    for (const Sample& s : samples) history.push_back(&s);
  std::sort(history.begin(), history.end(), [](const Sample* a, const Sample* b) { return a->index < b->index; });
  bool any = false;
  for (const Sample* s : history) any |= deliver(writer_id, w, r, *s);
  if (any) data_arrived(r.participant);
}

void BusCore::unmatch(std::uint64_t writer_id, Writer& w, std::uint64_t reader_id, Reader& r) {
  w.matched.erase(reader_id);
  r.matched.erase(writer_id);
  discovery_event(w.participant);
  discovery_event(r.participant);
}

void BusCore::set_writer_partitions(std::uint64_t writer_id, const Partitions& partitions) {
  std::lock_guard<std::mutex> lock(mutex_);
  Writer& w = writer(writer_id, "set_partitions");
  check_partitions(partitions, w.dds_topic);
  w.partitions = partitions;
  ++stats_.partition_changes;
  for (const std::uint64_t rid : readers_by_topic_[w.dds_topic]) rematch(writer_id, w, rid, readers_.at(rid));
}

void BusCore::set_reader_partitions(std::uint64_t reader_id, const Partitions& partitions) {
  std::lock_guard<std::mutex> lock(mutex_);
  Reader& r = reader(reader_id, "set_partitions");
  check_partitions(partitions, r.dds_topic);
  r.partitions = partitions;
  ++stats_.partition_changes;
  for (const std::uint64_t wid : writers_by_topic_[r.dds_topic]) rematch(wid, writers_.at(wid), reader_id, r);
}

int BusCore::matched_readers(std::uint64_t writer) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = writers_.find(writer);
  return it == writers_.end() ? 0 : static_cast<int>(it->second.matched.size());
}

int BusCore::matched_writers(std::uint64_t reader) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = readers_.find(reader);
  return it == readers_.end() ? 0 : static_cast<int>(it->second.matched.size());
}

// ---- data ---------------------------------------------------------------------

void BusCore::write(std::uint64_t writer_id, const void* sample) {
  std::lock_guard<std::mutex> lock(mutex_);
  Writer& w = writer(writer_id, "write");
  Sample s{w.type->copy(sample), w.qos.keyed ? w.type->key(sample) : 0, w.written++};
  if (w.qos.transient_local) {
    std::deque<Sample>& kept = w.history[s.key];
    kept.push_back(s);
    if (kept.size() > static_cast<std::size_t>(w.qos.depth)) kept.pop_front();
  }
  std::vector<std::uint64_t> woken;  // participants, each woken once
  for (const std::uint64_t rid : w.matched) {
    Reader& r = readers_.at(rid);
    if (deliver(writer_id, w, r, s) && std::find(woken.begin(), woken.end(), r.participant) == woken.end())
      woken.push_back(r.participant);
  }
  for (const std::uint64_t p : woken) data_arrived(p);
}

bool BusCore::deliver(std::uint64_t writer_id, const Writer& w, Reader& r, const Sample& s) {
  std::uint64_t& next = r.next_from[writer_id];
  if (s.index < next) return false;  // this reader had it already
  if (!w.qos.reliable && lost(w, r, s)) {
    ++stats_.samples_lost;
    return false;
  }
  next = s.index + 1;
  std::deque<Received>& kept = r.inbox[s.key];
  kept.push_back({next_arrival_++, s.data, w.participant});
  if (kept.size() > static_cast<std::size_t>(r.qos.depth)) kept.pop_front();  // keep-last, per instance
  ++stats_.samples_delivered;
  return true;
}

bool BusCore::lost(const Writer& w, const Reader& r, const Sample& s) {
  if (!loss_.drop && loss_.drop_probability <= 0.0) return false;
  if (loss_.drop) {
    const DeliveryInfo info{w.topic, w.dds_topic, participant_name(w.participant), participant_name(r.participant),
                            s.index};
    if (loss_.drop(info)) return true;
  }
  return loss_.drop_probability > 0.0 && std::bernoulli_distribution(loss_.drop_probability)(random_);
}

std::size_t BusCore::take(std::uint64_t reader_id, void* out, std::vector<transport::ParticipantKey>* senders) {
  std::lock_guard<std::mutex> lock(mutex_);
  Reader& r = reader(reader_id, "take");
  std::vector<const Received*> arrived;
  for (const auto& [key, samples] : r.inbox)
    for (const Received& s : samples) arrived.push_back(&s);
  std::sort(arrived.begin(), arrived.end(),
            [](const Received* a, const Received* b) { return a->arrival < b->arrival; });
  for (const Received* s : arrived) {
    r.type->append(s->data.get(), out);
    if (senders != nullptr) senders->push_back(participant_key(s->sender));
  }
  for (auto& [key, samples] : r.inbox) samples.clear();  // keeps the instances' storage for the next step
  return arrived.size();
}

// ---- inspection ---------------------------------------------------------------

template <class E>
std::vector<EndpointInfo> BusCore::list(const std::map<std::uint64_t, E>& endpoints,
                                        const std::string* dds_topic) const {
  std::vector<EndpointInfo> out;
  for (const auto& [id, e] : endpoints)
    if (dds_topic == nullptr || e.dds_topic == *dds_topic)
      out.push_back({participant_name(e.participant), e.topic, e.dds_topic, e.partitions,
                     static_cast<int>(e.matched.size())});
  return out;
}

std::vector<EndpointInfo> BusCore::writers(const std::string* dds_topic) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return list(writers_, dds_topic);
}

std::vector<EndpointInfo> BusCore::readers(const std::string* dds_topic) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return list(readers_, dds_topic);
}

BusStats BusCore::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

}  // namespace flocktrack::inprocess::detail
