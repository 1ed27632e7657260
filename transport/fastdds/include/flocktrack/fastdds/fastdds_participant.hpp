// Fast DDS 2.9 backend of the transport interface. No Fast DDS header here:
// the vendor types stay inside transport/fastdds/src.
//
// Discovery defaults (docs/discovery-fastdds.md has the measurements):
//   * interface_address "127.0.0.1", multicast off, peers empty (local runs):
//     one UDPv4 transport allow-listed to 127.0.0.1, no built-in transports
//     (no SHM), no multicast locator anywhere. Each participant claims a
//     unique participant index on this host with a lock file
//     (default_lock_dir()/flocktrack-fastdds-d<domain>-p<index>.lock, 0644,
//     removed when the participant is gone), listens on the ports of that
//     index in the project's port plan (flocktrack/transport/domain_ports.hpp,
//     the Cyclone DDS backend's too), and announces itself by unicast to the
//     ports of indices 0..max_participants+7.
//   * Container mode: interface_address "" (any) or an address, peers by name
//     or address ("host" or "host:port"), multicast optional.
//
// Environment (all optional; the defaults are the measured best):
//   FLOCKTRACK_FASTDDS_DISCOVERY_SERVER=ip:port[,ip:port]  use Fast DDS
//       Discovery Server clients instead of SIMPLE discovery (the server is
//       started by start_discovery_server() below or by hand).
//   FLOCKTRACK_FASTDDS_TUNING=key=value,...  probe/bench knobs, see
//       docs/discovery-fastdds.md (lease, announce, init_count, init_period_ms,
//       rcvbuf, sndbuf, peer_slack, hb_ms, wlp, async).
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <memory>
#include <string>

#include "flocktrack/transport/backend.hpp"
#include "flocktrack/transport/participant.hpp"

namespace flocktrack::transport {

// The factory the backend select table calls (transport/select/backends.cpp.in).
std::unique_ptr<Participant> create_fastdds_participant(const ParticipantConfig& config);

// What the launcher starts for a Fast DDS run (see backend.hpp): a discovery
// server for runs of more than kDiscoveryServerFrom participants, unless
// FLOCKTRACK_FASTDDS_DISCOVERY says "peers" (or "server" to force it), the
// user already points FLOCKTRACK_FASTDDS_DISCOVERY_SERVER at a server, or
// other vendors take part (they cannot speak to a Fast DDS server).
inline constexpr int kDiscoveryServerFrom = 40;
std::unique_ptr<RunSupport> start_fastdds_run_support(const RunSupportRequest& request);

namespace fastdds {

// Starts /usr/bin/fast-discovery-server (fork/exec) with a UDPv4-only
// transport bound to `address`:`port` (default loopback, no SHM, no
// multicast) and returns once it listens there; its XML profile is removed
// then, so nothing is left behind however the run ends. Returns the child's
// PID (> 0) or throws std::runtime_error. Clients find it through
// FLOCKTRACK_FASTDDS_DISCOVERY_SERVER=address:port. A run's server uses
// domain_ports::discovery_server_port(domain), inside the domain's own ports.
// Fast DDS's own default server port: what a client uses for "host" without ":port".
inline constexpr std::uint16_t kDefaultDiscoveryServerPort = 11811;
pid_t start_discovery_server(const std::string& address = "127.0.0.1",
                             std::uint16_t port = kDefaultDiscoveryServerPort);

// SIGTERM, then SIGKILL after `grace_ms`; reaps the child. Safe on pid <= 0.
void stop_discovery_server(pid_t pid, int grace_ms = 1000);

}  // namespace fastdds
}  // namespace flocktrack::transport
