#include <cstdlib>
#include <stdexcept>
#include <string>

#include "flocktrack/fastdds/fastdds_participant.hpp"
#include "flocktrack/transport/domain_ports.hpp"

namespace flocktrack::transport {
namespace {

class DiscoveryServerSupport final : public RunSupport {
 public:
  DiscoveryServerSupport(std::string address, std::uint16_t port)
      : locator_(address + ":" + std::to_string(port)), pid_(fastdds::start_discovery_server(address, port)) {}
  ~DiscoveryServerSupport() override { fastdds::stop_discovery_server(pid_); }

  std::vector<std::pair<std::string, std::string>> environment() const override {
    return {{"FLOCKTRACK_FASTDDS_DISCOVERY_SERVER", locator_}};
  }
  std::string describe() const override {
    return "Fast DDS discovery server " + locator_ + " (pid " + std::to_string(pid_) + ")";
  }

 private:
  std::string locator_;
  pid_t pid_;
};

// Runs with Cyclone DDS participants: Fast DDS endpoints change partitions by
// recreation, because Cyclone 0.10 ignores a remote endpoint's live change.
class InteropSupport final : public RunSupport {
 public:
  std::vector<std::pair<std::string, std::string>> environment() const override {
    const char* tuning = std::getenv("FLOCKTRACK_FASTDDS_TUNING");
    const std::string knob = "recreate=1";
    return {{"FLOCKTRACK_FASTDDS_TUNING", tuning != nullptr && *tuning != '\0' ? std::string(tuning) + "," + knob : knob}};
  }
  std::string describe() const override { return "Fast DDS endpoints recreated on partition changes (mixed vendors)"; }
};

}  // namespace

std::unique_ptr<RunSupport> start_fastdds_run_support(const RunSupportRequest& request) {
  const char* mode_env = std::getenv("FLOCKTRACK_FASTDDS_DISCOVERY");
  const std::string mode = mode_env ? mode_env : "auto";
  if (mode != "auto" && mode != "server" && mode != "peers")
    throw std::runtime_error("FLOCKTRACK_FASTDDS_DISCOVERY must be auto, server or peers, got '" + mode + "'");
  if (std::getenv("FLOCKTRACK_FASTDDS_DISCOVERY_SERVER") != nullptr) return nullptr;  // the user's own server
  const bool wanted = mode == "server" || (mode == "auto" && request.participants > kDiscoveryServerFrom);
  if (request.mixed_vendors) return std::make_unique<InteropSupport>();
  if (!wanted) return nullptr;
  // The server's ports are the last two of the domain's own slice, so runs on
  // different domains never share one and no participant index reaches them.
  domain_ports::check_plan(request.domain_id, request.participants);
  const std::uint16_t port = domain_ports::discovery_server_port(request.domain_id);
  return std::make_unique<DiscoveryServerSupport>("127.0.0.1", port);
}

}  // namespace flocktrack::transport
