// DDS Security for the Cyclone DDS 0.10 backend (docs/security.md).
// FLOCKTRACK_DDS_SECURITY=DIR names a key store made by `flocktrack pki init`;
// the domain is then configured with Debian's plugins libdds_security_auth
// (PKI-DH), _ac (signed governance and permissions) and _crypto
// (AES-GCM-GMAC), through the <Security> section of the Cyclone XML.
#pragma once

#include <string>

#include "flocktrack/transport/participant.hpp"
#include "flocktrack/transport/security_store.hpp"

namespace flocktrack::transport::cyclonedds_impl {

// The <Security> section for `files` as a whole Cyclone configuration
// fragment ("<CycloneDDS><Domain Id="any"><Security>...").
std::string security_xml(const SecurityFiles& files);

// "," + security_xml() of the participant's identity when
// FLOCKTRACK_DDS_SECURITY is set (to append to the domain's configuration),
// else "".
std::string security_fragment_from_environment(const ParticipantConfig& config);

}  // namespace flocktrack::transport::cyclonedds_impl
