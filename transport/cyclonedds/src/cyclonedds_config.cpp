// The Cyclone DDS XML configuration a participant's domain is created with.
// See docs/discovery-cyclonedds.md for why each value is what it is.
#include <algorithm>
#include <arpa/inet.h>
#include <sstream>
#include <string>

#include "flocktrack/cyclonedds/cyclonedds_participant.hpp"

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
  // index on every peer, so the range is as small as the run allows.
  const int max_index = std::max(9, config.max_participants + 1);
  const bool unicast_discovery = !config.multicast || !config.peers.empty();

  std::ostringstream x;
  x << "<CycloneDDS><Domain Id=\"any\">";

  x << "<General>";
  if (!config.interface_address.empty()) {
    x << "<Interfaces><NetworkInterface "
      << (is_ip_address(config.interface_address) ? "address" : "name") << "=\""
      << xml_escape(config.interface_address) << "\"/></Interfaces>";
  }
  x << "<AllowMulticast>" << (config.multicast ? "true" : "false") << "</AllowMulticast>";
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
  // Periodic SPDP re-announcements repair participant announcements lost in
  // the start-up burst (receive-buffer overflow) long before the 30 s default.
  x << "<SPDPInterval>2s</SPDPInterval>";
  // A saturated 2-core machine must not expire leases of live participants.
  x << "<LeaseDuration>30s</LeaseDuration>";
  x << "</Discovery>";

  x << "<Internal>";
  // Discovery at n = 120 arrives as a burst; the kernel caps at
  // net.core.rmem_max (4 MiB here), Cyclone takes what it gets above 'min'.
  x << "<SocketReceiveBufferSize min=\"default\" max=\"4MiB\"/>";
  x << "</Internal>";

  // iceoryx shared memory needs RouDi, which Debian does not ship.
  x << "<SharedMemory><Enable>false</Enable></SharedMemory>";

  x << "</Domain></CycloneDDS>";
  return x.str();
}

}  // namespace flocktrack::transport
