// DDS Security for the Cyclone DDS 0.10 backend (issue 14, docs/security.md).
// FLOCKTRACK_DDS_SECURITY=DIR names a key store made by `flocktrack pki init`;
// the domain is then configured with Debian's plugins libdds_security_auth
// (PKI-DH), _ac (signed governance and permissions) and _crypto
// (AES-GCM-GMAC), through the <Security> section of the Cyclone XML.
#pragma once

#include <string>

#include "flocktrack/transport/participant.hpp"

namespace flocktrack::transport::cyclonedds_impl {

// The files of one identity of a key store, as absolute paths.
struct SecurityFiles {
  std::string identity;  // e.g. "world", "agent_3"
  std::string ca, certificate, private_key, governance, permissions;
};

// Which identity of `store` a participant named `participant_name` uses, by
// the same rule and with the same lock files as the Fast DDS backend
// (fastdds_security.hpp), so agents of both vendors share one pool:
// FLOCKTRACK_DDS_IDENTITY if set; else "world" or "target" by name; else the
// lowest agent_i not claimed on `domain` on this host (held until exit).
// Throws std::invalid_argument naming the missing file or identity.
SecurityFiles security_files(const std::string& store, const std::string& participant_name, int domain);

// The <Security> section for `files` as a whole Cyclone configuration
// fragment ("<CycloneDDS><Domain Id="any"><Security>...").
std::string security_xml(const SecurityFiles& files);

// "," + security_xml() of the participant's identity when
// FLOCKTRACK_DDS_SECURITY is set (to append to the domain's configuration),
// else "".
std::string security_fragment_from_environment(const ParticipantConfig& config);

}  // namespace flocktrack::transport::cyclonedds_impl
