// DDS Security for the Fast DDS 2.9 backend (issue 14, docs/security.md).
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

namespace flocktrack::transport::fastdds_impl {

// The files of one identity of a key store, as absolute paths.
struct SecurityFiles {
  std::string identity;  // e.g. "world", "agent_3"
  std::string ca, certificate, private_key, governance, permissions;
};

// Which identity of `store` a participant named `participant_name` uses:
// FLOCKTRACK_DDS_IDENTITY if set; else "world" or "target" for the
// participants of those names; else (agents) the lowest agent_i of the store
// not claimed by another participant of `domain` on this host (a lock file
// held until the process exits). Throws std::invalid_argument naming the
// missing file or identity.
SecurityFiles security_files(const std::string& store, const std::string& participant_name, int domain);

// Adds the dds.sec.* properties to `qos` when FLOCKTRACK_DDS_SECURITY is set.
// Fast DDS 2.9's discovery-server client has no security (it came in 2.10):
// with `discovery_server` true this throws std::invalid_argument instead of
// starting a participant that would never authenticate.
// Returns the identity used, or nullopt without security.
std::optional<std::string> apply_dds_security(eprosima::fastdds::dds::DomainParticipantQos& qos,
                                              const ParticipantConfig& config, bool discovery_server);

}  // namespace flocktrack::transport::fastdds_impl
