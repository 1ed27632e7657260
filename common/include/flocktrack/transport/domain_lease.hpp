// Claims a DDS domain id for one run on this host, so that two concurrent
// launches never share a domain (two runs on one domain interfered silently:
// one "completed" with most of its agents dropped): the claim is an flock()
// on <lock dir>/flocktrack-domain-<d>.lock (see LockFile), held as long as
// the lease lives and dropped by the kernel if the launcher dies; the file is
// removed on release. Only launchers take leases: a world or agent started
// by hand joins whatever domain it is told.
#pragma once

#include <stdexcept>
#include <string>

#include "flocktrack/transport/lock_file.hpp"

namespace flocktrack::transport {

// Thrown when a requested domain is held by another run.
class DomainTaken : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class DomainLease {
 public:
  // `domain` itself. Throws std::invalid_argument for an id outside
  // domain_ports::valid_domain_range(), DomainTaken if another run holds it.
  static DomainLease claim(int domain, const std::string& lock_dir = default_lock_dir());

  // The first free domain from `first_guess` on, wrapping around 1..last of
  // the valid range (domain 0, every DDS tool's default, is never derived).
  // Throws std::invalid_argument for a guess outside it, DomainTaken when
  // every domain is held.
  static DomainLease claim_free(int first_guess, const std::string& lock_dir = default_lock_dir());

  // A first guess that differs between concurrent launchers: a domain of
  // 1..last chosen by `pid`.
  static int guess_for(long pid);

  int domain() const { return domain_; }
  const std::string& lock_path() const { return lock_.path(); }

 private:
  DomainLease(int domain, LockFile lock) : domain_(domain), lock_(std::move(lock)) {}
  int domain_;
  LockFile lock_;
};

}  // namespace flocktrack::transport
