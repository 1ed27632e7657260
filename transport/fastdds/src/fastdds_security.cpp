// DDS Security for the Fast DDS 2.9 backend: see fastdds_security.hpp.
// Property names: Fast DDS docs, "Security" / "Property policies".
#include "fastdds_security.hpp"

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "flocktrack/transport/lock_file.hpp"

namespace flocktrack::transport::fastdds_impl {
namespace {

namespace fs = std::filesystem;

std::string env(const char* name) {
  const char* v = std::getenv(name);
  return v != nullptr ? v : "";
}

// Agent identity claims live as long as the process: a participant's
// identity must not pass to another agent while it still runs. (One process
// holds one flocktrack participant; the kernel drops the locks at exit.)
void keep_until_exit(LockFile lock) {
  static std::mutex mutex;
  static auto* held = new std::vector<LockFile>;  // never destroyed: released by the kernel at exit
  std::lock_guard<std::mutex> guard(mutex);
  held->push_back(std::move(lock));
}

std::string claim_agent_identity(const fs::path& store, int domain) {
  for (int i = 0;; ++i) {
    const std::string name = "agent_" + std::to_string(i);
    if (!fs::exists(store / "identities" / name))
      throw std::invalid_argument("DDS security: every agent identity of " + store.string() + " (agent_0..agent_" +
                                  std::to_string(i - 1) + ") is in use on domain " + std::to_string(domain) +
                                  " on this host; create more with flocktrack pki init --agents");
    LockFile lock;
    if (lock.try_claim(default_lock_dir() + "/flocktrack-security-d" + std::to_string(domain) + "-" + name + ".lock")) {
      keep_until_exit(std::move(lock));
      return name;
    }
  }
}

std::string need(const fs::path& file) {
  if (!fs::is_regular_file(file))
    throw std::invalid_argument("DDS security: missing " + file.string() + " (make the key store with flocktrack pki init)");
  return file.string();
}

}  // namespace

SecurityFiles security_files(const std::string& store_dir, const std::string& participant_name, int domain) {
  const fs::path store = fs::absolute(store_dir);
  if (!fs::is_directory(store))
    throw std::invalid_argument("DDS security: FLOCKTRACK_DDS_SECURITY=" + store_dir + " is not a directory");
  std::string identity = env("FLOCKTRACK_DDS_IDENTITY");
  if (identity.empty()) {
    if (participant_name == "world" || participant_name == "target") identity = participant_name;
    else if (participant_name.rfind("agent", 0) == 0) identity = claim_agent_identity(store, domain);
    else
      throw std::invalid_argument("DDS security: participant '" + participant_name +
                                  "' has no default identity: set FLOCKTRACK_DDS_IDENTITY (e.g. observer)");
  }
  const fs::path id = store / "identities" / identity;
  if (!fs::is_directory(id))
    throw std::invalid_argument("DDS security: no identity '" + identity + "' in " + store.string() + " (" +
                                id.string() + " missing)");
  return {identity,
          need(store / "ca.cert.pem"),
          need(id / "cert.pem"),
          need(id / "key.pem"),
          need(store / "governance.p7s"),
          need(id / "permissions.p7s")};
}

std::optional<std::string> apply_dds_security(eprosima::fastdds::dds::DomainParticipantQos& qos,
                                              const ParticipantConfig& config, bool discovery_server) {
  const std::string store = env("FLOCKTRACK_DDS_SECURITY");
  if (store.empty()) return std::nullopt;
  if (discovery_server)
    throw std::invalid_argument(
        "DDS security: Fast DDS 2.9's discovery-server client has no security (it came in Fast DDS 2.10); "
        "secured runs use simple discovery: unset FLOCKTRACK_FASTDDS_DISCOVERY_SERVER "
        "(and set FLOCKTRACK_FASTDDS_DISCOVERY=peers for flocktrack run)");
  const SecurityFiles f = security_files(store, config.name, config.domain_id);
  auto uri = [](const std::string& path) { return "file://" + path; };  // Fast DDS wants "file://" + path
  auto& p = qos.properties().properties();
  p.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", uri(f.ca));
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", uri(f.certificate));
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", uri(f.private_key));
  p.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca", uri(f.ca));
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", uri(f.governance));
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", uri(f.permissions));
  p.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
  return f.identity;
}

}  // namespace flocktrack::transport::fastdds_impl
