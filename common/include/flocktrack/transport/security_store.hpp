// A DDS Security key store made by `flocktrack pki init` (docs/security.md),
// as both vendors' backends read it: which identity a participant uses and
// the files of that identity. The vendors differ only in how they hand the
// files to their plugins (fastdds_security.hpp, cyclonedds_security.hpp).
#pragma once

#include <string>

namespace flocktrack::transport {

// The files of one identity of a key store, as absolute paths.
struct SecurityFiles {
  std::string identity;  // e.g. "world", "agent_3"
  std::string ca, certificate, private_key, governance, permissions;
};

// Which identity of `store` a participant named `participant_name` uses:
// FLOCKTRACK_DDS_IDENTITY if set; else "world" or "target" for the
// participants of those names; else (agents) the lowest agent_i of the store
// not claimed by another participant of `domain` on this host, whatever its
// vendor (a lock file held until the process exits). Throws
// std::invalid_argument naming the missing file or identity.
SecurityFiles security_files(const std::string& store, const std::string& participant_name, int domain);

// FLOCKTRACK_DDS_SECURITY: the key store's directory, "" without security.
std::string security_store_from_environment();

}  // namespace flocktrack::transport
