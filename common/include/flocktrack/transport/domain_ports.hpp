// The UDP ports of a DDS domain, one plan for both backends (Fast DDS sets it
// in wire_protocol().port, Cyclone DDS in Discovery/Ports), so that
// mixed-vendor runs meet and runs on different domains never do.
//
// RTPS (DDSI-RTPS 2.x §9.6.1.1) maps domain d and participant index i to
//   port = base + domain_gain·d + offset + participant_gain·i.
// With the spec's domain gain of 250 a domain holds 119 participant indices;
// a run of n agents probes n + 10 + slack of them, so larger runs spilled
// into the next domain's ports and a participant on domain d − 1 answered
// domain d's discovery (an agent on domain 190 joined a world on 191). Here
// the domain gain is 700: domain d owns the ports [7400 + 700·d,
// 7400 + 700·d + 699], the participant indices of up to kMaxParticipants fit
// in it, and its last two ports are its Fast DDS discovery server's.
#pragma once

#include <cstdint>
#include <string>

namespace flocktrack::transport::domain_ports {

inline constexpr int kPortBase = 7400;
inline constexpr int kDomainGain = 700;
inline constexpr int kParticipantGain = 2;
inline constexpr int kMulticastMetaOffset = 0;  // the spec's d0
inline constexpr int kMulticastUserOffset = 1;  // d2
inline constexpr int kUnicastMetaOffset = 10;   // d1
inline constexpr int kUnicastUserOffset = 11;   // d3
inline constexpr int kServerOffset = kDomainGain - 2;  // discovery server: metatraffic, then user traffic

// Participant indices probed beyond max_participants: an index stays taken
// while its ports are busy (another DDS application, a participant not yet
// gone), so a run needs a few more indices than participants.
inline constexpr int kIndexSlack = 8;

// Indices 0 .. kMaxIndices − 1 have both unicast ports below kServerOffset.
inline constexpr int kMaxIndices = (kServerOffset - kUnicastUserOffset - 1) / kParticipantGain + 1;  // 344
inline constexpr int kMaxParticipants = kMaxIndices - kIndexSlack;                                   // 336

struct DomainRange {
  int first;
  int last;
};

// The domain ids whose ports all lie below 65536: 0..82. The same for every
// max_participants up to kMaxParticipants (each domain owns a whole slice).
constexpr DomainRange valid_domain_range() { return {0, (65536 - kPortBase) / kDomainGain - 1}; }

// The participant indices a run of max_participants probes and may claim.
constexpr int index_count(int max_participants) { return max_participants + kIndexSlack; }

// Empty when `domain` with `max_participants` participants (and so
// index_count(max_participants) indices) fits the plan; else a message naming
// the values and the valid ranges, e.g. for a --domain option check.
std::string plan_error(int domain, int max_participants);

// Throws std::invalid_argument with plan_error's message.
void check_plan(int domain, int max_participants);

// Empty when `count` participant indices fit in one domain (a backend that
// probes a different slack checks it with this).
std::string index_count_error(int count);

// The ports. Callers have checked the plan: the values fit in 16 bits.
constexpr std::uint16_t port(int domain, int offset) {
  return static_cast<std::uint16_t>(kPortBase + kDomainGain * domain + offset);
}
constexpr std::uint16_t metatraffic_multicast_port(int domain) { return port(domain, kMulticastMetaOffset); }
constexpr std::uint16_t user_multicast_port(int domain) { return port(domain, kMulticastUserOffset); }
constexpr std::uint16_t metatraffic_unicast_port(int domain, int index) {
  return port(domain, kUnicastMetaOffset + kParticipantGain * index);
}
constexpr std::uint16_t user_unicast_port(int domain, int index) {
  return port(domain, kUnicastUserOffset + kParticipantGain * index);
}
constexpr std::uint16_t discovery_server_port(int domain) { return port(domain, kServerOffset); }
constexpr std::uint16_t first_port(int domain) { return port(domain, 0); }
constexpr std::uint16_t last_port(int domain) { return port(domain, kDomainGain - 1); }

// A datagram to an odd port is user traffic (samples), to an even one
// metatraffic (discovery): the base and both gains are even, the user
// offsets odd and the metatraffic offsets even. --delay holds the two apart.
constexpr bool is_user_traffic_port(std::uint16_t port) { return port % 2 == 1; }
static_assert(kPortBase % 2 == 0 && kDomainGain % 2 == 0 && kParticipantGain % 2 == 0);
static_assert(kUnicastUserOffset % 2 == 1 && kMulticastUserOffset % 2 == 1 && (kServerOffset + 1) % 2 == 1);
static_assert(kUnicastMetaOffset % 2 == 0 && kMulticastMetaOffset % 2 == 0 && kServerOffset % 2 == 0);

}  // namespace flocktrack::transport::domain_ports
