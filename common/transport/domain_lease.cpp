#include "flocktrack/transport/domain_lease.hpp"

#include "flocktrack/transport/domain_ports.hpp"

namespace flocktrack::transport {
namespace {

std::string domain_lock_path(const std::string& dir, int domain) {
  return dir + "/flocktrack-domain-" + std::to_string(domain) + ".lock";
}

void check_domain(int domain, const char* what) {
  const auto range = domain_ports::valid_domain_range();
  if (domain < range.first || domain > range.last)
    throw std::invalid_argument(std::string(what) + " " + std::to_string(domain) + " is outside the valid DDS domain ids " +
                                std::to_string(range.first) + ".." + std::to_string(range.last));
}

// Domain 0 is the default of every DDS tool (and of a hand-started world or
// agent): a derived domain never takes it.
domain_ports::DomainRange derived_range() { return {1, domain_ports::valid_domain_range().last}; }

}  // namespace

DomainLease DomainLease::claim(int domain, const std::string& lock_dir) {
  check_domain(domain, "domain id");
  LockFile lock;
  if (!lock.try_claim(domain_lock_path(lock_dir, domain)))
    throw DomainTaken("DDS domain " + std::to_string(domain) + " is in use by another flocktrack run on this host (" +
                      domain_lock_path(lock_dir, domain) + " is locked); pick another --domain or leave it out");
  return DomainLease(domain, std::move(lock));
}

DomainLease DomainLease::claim_free(int first_guess, const std::string& lock_dir) {
  const auto range = derived_range();
  if (first_guess < range.first || first_guess > range.last)
    throw std::invalid_argument("first domain guess " + std::to_string(first_guess) + " is outside " +
                                std::to_string(range.first) + ".." + std::to_string(range.last));
  const int count = range.last - range.first + 1;
  for (int k = 0; k < count; ++k) {
    const int domain = range.first + (first_guess - range.first + k) % count;
    LockFile lock;
    if (lock.try_claim(domain_lock_path(lock_dir, domain))) return DomainLease(domain, std::move(lock));
  }
  throw DomainTaken("every DDS domain " + std::to_string(range.first) + ".." + std::to_string(range.last) +
                    " is in use by another flocktrack run on this host (lock files in " + lock_dir + ")");
}

int DomainLease::guess_for(long pid) {
  const auto range = derived_range();
  const long count = range.last - range.first + 1;
  return range.first + static_cast<int>(((pid % count) + count) % count);
}

}  // namespace flocktrack::transport
