// DDS Security for the Fast DDS 2.9 backend (docs/security.md).
// FLOCKTRACK_DDS_SECURITY=DIR names a key store made by `flocktrack pki init`;
// the participant then authenticates with one of its identities (builtin
// PKI-DH), enforces its signed governance and permissions (builtin
// Access-Permissions) and encrypts (builtin AES-GCM-GMAC). Unset or empty:
// no security, the QoS is left as it was.
#pragma once

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include <optional>
#include <string>

#include "flocktrack/transport/participant.hpp"
#include "flocktrack/transport/security_store.hpp"

namespace flocktrack::transport::fastdds_impl {

// Adds the dds.sec.* properties to `qos` when FLOCKTRACK_DDS_SECURITY is set.
// Fast DDS 2.9's discovery-server client has no security (it came in 2.10):
// with `discovery_server` true this throws std::invalid_argument instead of
// starting a participant that would never authenticate.
// Returns the identity used, or nullopt without security.
std::optional<std::string> apply_dds_security(eprosima::fastdds::dds::DomainParticipantQos& qos,
                                              const ParticipantConfig& config, bool discovery_server);

}  // namespace flocktrack::transport::fastdds_impl
