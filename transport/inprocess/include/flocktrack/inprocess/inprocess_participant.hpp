// The in-process backend of the transport interface: participants on a Bus
// (bus.hpp) instead of a DDS domain, so a world and N agents run in one
// process, each node in its own thread or stepped in turn, in milliseconds.
//
// It gives every Topic the QoS of topics.hpp (read at run time) as DDS does:
//   * a writer reaches every reader of the same DDS topic name whose
//     partitions intersect its own (empty = the default partition; names are
//     literal: DDS wildcards are rejected), readers of its own participant too;
//   * keep-last `depth` per instance (per key on keyed topics, see the @key
//     fields of idl/flocktrack.idl), in the reader as in the writer;
//   * transient-local: a reader that matches a writer later (created later,
//     or either side's partitions changed) gets that writer's last `depth`
//     samples per key, but never one it already got from that writer;
//     destroying a writer takes its history with it;
//   * best-effort topics lose what the bus's LossModel says;
//   * each match and unmatch is one discovery event on the participant of
//     each endpoint still alive, as with the vendors' matched listeners;
//   * a delivery wakes wait_for_data() of the reader's participant.
// Partition changes keep the endpoint (DDS's live change: the writer keeps its
// history); endpoints outliving their participant are detached and throw when used.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "flocktrack/inprocess/bus.hpp"
#include "flocktrack/transport/participant.hpp"

namespace flocktrack::inprocess {

class InProcessParticipant final : public transport::Participant {
 public:
  // `name` shows in the loss model's DeliveryInfo and in Bus::writers()/readers().
  InProcessParticipant(Bus& bus, std::string name);
  ~InProcessParticipant() override;

  std::string vendor() const override { return "inprocess"; }
  transport::ParticipantKey key() const override;
  const std::string& name() const { return name_; }

 protected:
  std::unique_ptr<transport::RawWriter> make_writer(transport::Topic topic, const std::string& name,
                                                    const transport::Partitions& partitions) override;
  std::unique_ptr<transport::RawReader> make_reader(transport::Topic topic, const std::string& name,
                                                    const transport::Partitions& partitions) override;

 private:
  friend class detail::BusCore;
  void data_arrived() { notify_data(); }
  void discovery_event() { notify_discovery_event(); }

  std::shared_ptr<detail::BusCore> core_;
  std::string name_;
  std::uint64_t id_ = 0;
};

// The factory in the shape of the vendors' (the config's name is the
// participant's; its network fields mean nothing here).
std::unique_ptr<transport::Participant> create_inprocess_participant(Bus& bus,
                                                                     const transport::ParticipantConfig& config);

}  // namespace flocktrack::inprocess
