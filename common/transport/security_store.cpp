#include "flocktrack/transport/security_store.hpp"

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "flocktrack/transport/lock_file.hpp"

namespace flocktrack::transport {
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

std::string security_store_from_environment() { return env("FLOCKTRACK_DDS_SECURITY"); }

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

}  // namespace flocktrack::transport
