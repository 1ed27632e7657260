#include "flocktrack/inprocess/bus.hpp"

#include "bus_core.hpp"

namespace flocktrack::inprocess {

Bus::Bus(LossModel loss) : core_(std::make_shared<detail::BusCore>(std::move(loss))) {}
Bus::~Bus() = default;

void Bus::set_loss(LossModel loss) { core_->set_loss(std::move(loss)); }

std::vector<EndpointInfo> Bus::writers() const { return core_->writers(nullptr); }
std::vector<EndpointInfo> Bus::readers() const { return core_->readers(nullptr); }
std::vector<EndpointInfo> Bus::writers_on(const std::string& dds_topic) const { return core_->writers(&dds_topic); }
std::vector<EndpointInfo> Bus::readers_on(const std::string& dds_topic) const { return core_->readers(&dds_topic); }
BusStats Bus::stats() const { return core_->stats(); }

}  // namespace flocktrack::inprocess
