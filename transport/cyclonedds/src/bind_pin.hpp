// Keeps Cyclone DDS's sockets on the configured interface address.
//
// Cyclone DDS 0.10 binds its unicast receive sockets (discovery and data) to
// INADDR_ANY whatever General/Interfaces says: ddsi_udp_create_conn sets
// bind_to_any for every DDSI_TRAN_QOS_RECV_UC socket, and 0.10.2 has no
// option to change it (the older Internal/BindUnicastToInterfaceAddr is
// gone: the string is not in libddsc.so.0.10.2). Only its transmit socket is
// bound to the interface. So a loopback-only participant still listened on
// every interface (10 of 15 UDP sockets were bound to 0.0.0.0).
//
// libddsc calls its own exported ddsrt_bind() through its PLT, so a
// definition in the executable (bind_pin.cpp) takes its place. While a BindPin
// is alive on the calling thread, that definition turns an IPv4 bind to
// INADDR_ANY into a bind to the pinned address, and forwards everything else
// unchanged to libddsc's ddsrt_bind. Cyclone creates its sockets in the
// thread that creates the domain (and, in ManySocketsMode, the participant),
// so a BindPin around those calls covers every socket; count() says whether
// it really did (0 means libddsc no longer binds through ddsrt_bind's PLT
// slot and the sockets are wildcard again; tests/process/loopback_only.sh
// checks the binds).
#pragma once

#include <netinet/in.h>

#include <optional>
#include <string>

#include "flocktrack/transport/participant.hpp"

namespace flocktrack::transport::cyclonedds_impl {

// The address to pin for `config`: its interface address when that is an
// IPv4 address (or "lo") and multicast is off (a multicast receive socket
// must stay on INADDR_ANY to receive group traffic); nothing otherwise.
std::optional<in_addr> pinned_address(const ParticipantConfig& config);

class BindPin {
 public:
  explicit BindPin(std::optional<in_addr> address);  // nullopt: pins nothing
  ~BindPin();
  BindPin(const BindPin&) = delete;
  BindPin& operator=(const BindPin&) = delete;

  bool active() const { return active_; }
  // Wildcard binds rewritten on this thread since the pin was made.
  int count() const;

 private:
  bool active_;
  int count_at_start_;
};

}  // namespace flocktrack::transport::cyclonedds_impl
