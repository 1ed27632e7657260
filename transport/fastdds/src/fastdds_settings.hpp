// How a flocktrack Fast DDS participant is configured: the network plan
// (interfaces, locators, peers, participant index) and the tuning knobs.
// Kept free of Fast DDS headers so it can be unit-tested.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "flocktrack/transport/domain_ports.hpp"
#include "flocktrack/transport/lock_file.hpp"
#include "flocktrack/transport/participant.hpp"

namespace flocktrack::transport::fastdds_impl {

// Knobs, parsed from FLOCKTRACK_FASTDDS_TUNING="key=value,...". Defaults are
// the measured best (docs/discovery-fastdds.md).
struct Tuning {
  double lease_s = 30.0;           // participant lease duration
  double announce_s = 2.0;         // periodic participant announcement
  int init_count = 5;              // initial announcements ...
  int init_period_ms = 200;        // ... and their period
  int rcvbuf = 0;                  // UDP socket buffers, 0 = OS default
  int sndbuf = 0;
  int peer_slack = domain_ports::kIndexSlack;  // extra participant indices probed beyond max_participants
  int hb_ms = 1000;                // reliable data-writer heartbeat period
  int nack_ms = 0;                 // writer nack response delay (Fast DDS default 5)
  int hbresp_ms = 0;               // reader heartbeat response delay (Fast DDS default 5)
  bool wlp = false;                // writer liveliness protocol endpoints
  bool async = false;              // asynchronous publish mode
  bool noack = false;              // readers send no positive ACKNACKs (Fast DDS extension); an
                                   // experiment only: it loses transient-local history (docs/discovery-fastdds.md)
  bool recreate = false;           // change partitions by recreating the endpoint, as Cyclone DDS must:
                                   // Cyclone 0.10 ignores a remote endpoint's live partition change
  bool lock_ids = true;            // claim participant indices with lock files
  int ds_sync_ms = 1000;           // discovery-server client sync period: how often a client re-sends its
                                   // participant announcement to the server, and the delay before its
                                   // endpoints are matched with the server's. With the thread-id cache,
                                   // 120 joined in 5.7-7.0 s against 9.1-9.9 s at 5000 (ladder row 33);
                                   // without it, 1000 stalled step 0 (rows 30 and 32b)
  bool tid_cache = true;           // answer libfastrtps's syscall(SYS_gettid) from a per-thread cache
                                   // (thread_id_cache.hpp); 0: every call goes to the kernel
  bool super_client = false;       // discovery-server clients as SUPER_CLIENTs: the server sends each one
                                   // every announcement it holds, not only those of participants it shares
                                   // a topic with (an experiment against the step-0 relay burst)
  int shm_kib = 0;                 // > 0: user data between participants of one host over shared
                                   // memory segments of this size (discovery stays on UDP)
  std::string id_dir;              // lock file directory, default default_lock_dir()

  static Tuning from_environment();  // throws std::invalid_argument on a bad knob
};

struct Endpoint {
  std::string address;  // dotted IPv4
  std::uint16_t port = 0;
};

// The RTPS ports of the project's plan (flocktrack/transport/domain_ports.hpp),
// which the Cyclone DDS backend uses too.
using domain_ports::metatraffic_multicast_port;
using domain_ports::metatraffic_unicast_port;
using domain_ports::user_unicast_port;

// Resolves "host" or "host:port" (IPv4) -> dotted address; throws std::invalid_argument.
std::string resolve_ipv4(const std::string& host);

// A participant index claimed on this host: the lock file
// <dir>/flocktrack-fastdds-d<domain>-p<index>.lock stays locked for the
// lifetime of the object (and of the process, if it dies) and is removed on
// release (see LockFile for why that keeps the claim exclusive).
class IndexLease {
 public:
  // Claims the lowest free index in [0, limit) whose two unicast ports are
  // free on `bind_address`. Returns -1 when none is free.
  int claim(int domain, int limit, const std::string& bind_address, const std::string& dir);
  int index() const { return index_; }
  const std::string& path() const { return lock_.path(); }

 private:
  LockFile lock_;
  int index_ = -1;
};

// The lock file of `index` on `domain` in `dir` ("" = default_lock_dir()).
std::string index_lock_path(const std::string& dir, int domain, int index);

}  // namespace flocktrack::transport::fastdds_impl
