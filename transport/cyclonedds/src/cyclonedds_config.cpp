// The Cyclone DDS XML configuration a participant's domain is created with.
// See docs/discovery-cyclonedds.md for why each value is what it is.
#include <arpa/inet.h>
#include <sstream>
#include <string>

#include "flocktrack/cyclonedds/cyclonedds_participant.hpp"
#include "flocktrack/transport/domain_ports.hpp"

namespace flocktrack::transport {
namespace {

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

bool is_ip_address(const std::string& s) {
  unsigned char buf[16];
  return inet_pton(AF_INET, s.c_str(), buf) == 1 || inet_pton(AF_INET6, s.c_str(), buf) == 1;
}

}  // namespace

std::string cyclonedds_config_xml(const ParticipantConfig& config) {
  // Participant indices 0..max_index are probed by unicast discovery: each
  // participant sends its SPDP announcement to the discovery port of every
  // index on every peer. The same indices as the Fast DDS backend's, so that
  // in mixed runs each vendor announces to every index the other may take.
  const int max_index = domain_ports::index_count(config.max_participants) - 1;
  const bool unicast_discovery = !config.multicast || !config.peers.empty();
  const bool loopback = config.interface_address == "127.0.0.1" || config.interface_address == "lo";

  std::ostringstream x;
  x << "<CycloneDDS><Domain Id=\"any\">";

  x << "<General>";
  if (!config.interface_address.empty()) {
    x << "<Interfaces><NetworkInterface "
      << (is_ip_address(config.interface_address) ? "address" : "name") << "=\""
      << xml_escape(config.interface_address) << "\"/></Interfaces>";
  }
  x << "<AllowMulticast>" << (config.multicast ? "true" : "false") << "</AllowMulticast>";
  // Loopback's MTU is 64 KiB: let retransmits (how the discovery history
  // reaches a new peer) pack a whole message instead of 1456 bytes. Other
  // interfaces keep the default, which avoids IP fragmentation.
  if (loopback) x << "<MaxRexmitMessageSize>14720B</MaxRexmitMessageSize>";
  x << "</General>";

  x << "<Discovery>";
  if (unicast_discovery) {
    x << "<ParticipantIndex>auto</ParticipantIndex>";
    x << "<MaxAutoParticipantIndex>" << max_index << "</MaxAutoParticipantIndex>";
    x << "<Peers>";
    if (config.peers.empty()) {
      x << "<Peer address=\"127.0.0.1\"/>";
    } else {
      for (const std::string& peer : config.peers) x << "<Peer address=\"" << xml_escape(peer) << "\"/>";
    }
    x << "</Peers>";
  }
  // The project's port plan (domain_ports.hpp), the Fast DDS backend's too:
  // every domain owns a slice that holds all of its participant indices.
  namespace dp = domain_ports;
  x << "<Ports><Base>" << dp::kPortBase << "</Base><DomainGain>" << dp::kDomainGain << "</DomainGain>"
    << "<ParticipantGain>" << dp::kParticipantGain << "</ParticipantGain>"
    << "<MulticastMetaOffset>" << dp::kMulticastMetaOffset << "</MulticastMetaOffset>"
    << "<UnicastMetaOffset>" << dp::kUnicastMetaOffset << "</UnicastMetaOffset>"
    << "<MulticastDataOffset>" << dp::kMulticastUserOffset << "</MulticastDataOffset>"
    << "<UnicastDataOffset>" << dp::kUnicastUserOffset << "</UnicastDataOffset></Ports>";
  // Periodic participant announcements go to every participant index of
  // every peer: (max_index + 1) datagrams per participant per interval. Keep
  // Cyclone's 30 s; a shorter interval (2 s was tried) multiplied the
  // receive-buffer drops at n = 120 instead of repairing them.
  x << "<SPDPInterval>30s</SPDPInterval>";
  // A saturated 2-core machine must not expire leases of live participants
  // (the world has its own per-step deadline for dead agents).
  x << "<LeaseDuration>30s</LeaseDuration>";
  x << "</Discovery>";

  x << "<Internal>";
  // Without multicast a heartbeat goes to every matched reader one by one;
  // with 120 peers and 5 reliable built-in writers each, the 100 ms default
  // turned discovery into a heartbeat/ACKNACK storm that never converged.
  // Small runs keep the default: the interval is also how soon a late-matched
  // transient-local reader (a new cell) gets its writer's history, which the
  // lock-step barrier waits for (1 s made 30-agent steps crawl).
  x << "<HeartbeatInterval>" << (config.max_participants > 45 ? "1s" : "100ms") << "</HeartbeatInterval>";
  // One receive thread instead of one per socket: fewer threads and wake-ups
  // for 120 processes on 2 cores.
  x << "<MultipleReceiveThreads>false</MultipleReceiveThreads>";
  // Discovery at n = 120 arrives as a burst: 4 MiB unless the participant
  // asks for a size; the kernel caps at net.core.rmem_max (4 MiB here),
  // Cyclone takes what it gets above 'min'.
  const int receive_bytes = config.receive_buffer_bytes > 0 ? config.receive_buffer_bytes : 4 << 20;
  x << "<SocketReceiveBufferSize min=\"default\" max=\"" << receive_bytes << "B\"/>";
  x << "</Internal>";

  // iceoryx shared memory needs RouDi, which Debian does not ship.
  x << "<SharedMemory><Enable>false</Enable></SharedMemory>";

  x << "</Domain></CycloneDDS>";
  return x.str();
}

}  // namespace flocktrack::transport
