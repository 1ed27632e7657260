#include "flocktrack/inprocess/inprocess_participant.hpp"

#include "bus_core.hpp"

namespace flocktrack::inprocess {
namespace {

using detail::BusCore;

// Endpoints are handles on the bus's entries; the bus does the work.
class BusWriter final : public transport::RawWriter {
 public:
  BusWriter(std::shared_ptr<BusCore> core, std::uint64_t id) : core_(std::move(core)), id_(id) {}
  ~BusWriter() override { core_->remove_writer(id_); }
  void write(const void* sample) override { core_->write(id_, sample); }
  void set_partitions(const transport::Partitions& partitions) override {
    core_->set_writer_partitions(id_, partitions);
  }
  int matched_readers() const override { return core_->matched_readers(id_); }
  // The bus delivers in write(): nothing is ever outstanding.
  bool wait_for_acknowledgments(std::chrono::milliseconds) override { return true; }

 private:
  std::shared_ptr<BusCore> core_;
  std::uint64_t id_;
};

class BusReader final : public transport::RawReader {
 public:
  BusReader(std::shared_ptr<BusCore> core, std::uint64_t id) : core_(std::move(core)), id_(id) {}
  ~BusReader() override { core_->remove_reader(id_); }
  std::size_t take(void* out, std::vector<transport::ParticipantKey>* senders) override {
    return core_->take(id_, out, senders);
  }
  void set_partitions(const transport::Partitions& partitions) override {
    core_->set_reader_partitions(id_, partitions);
  }
  int matched_writers() const override { return core_->matched_writers(id_); }

 private:
  std::shared_ptr<BusCore> core_;
  std::uint64_t id_;
};

}  // namespace

InProcessParticipant::InProcessParticipant(Bus& bus, std::string name)
    : core_(bus.core_), name_(std::move(name)), id_(core_->add_participant(this, name_)) {}

InProcessParticipant::~InProcessParticipant() { core_->remove_participant(id_); }

transport::ParticipantKey InProcessParticipant::key() const { return detail::participant_key(id_); }

std::unique_ptr<transport::RawWriter> InProcessParticipant::make_writer(transport::Topic topic,
                                                                        const std::string& name,
                                                                        const transport::Partitions& partitions) {
  return std::make_unique<BusWriter>(core_, core_->add_writer(id_, topic, name, partitions));
}

std::unique_ptr<transport::RawReader> InProcessParticipant::make_reader(transport::Topic topic,
                                                                        const std::string& name,
                                                                        const transport::Partitions& partitions) {
  return std::make_unique<BusReader>(core_, core_->add_reader(id_, topic, name, partitions));
}

std::unique_ptr<transport::Participant> create_inprocess_participant(Bus& bus,
                                                                     const transport::ParticipantConfig& config) {
  return std::make_unique<InProcessParticipant>(bus, config.name);
}

}  // namespace flocktrack::inprocess
