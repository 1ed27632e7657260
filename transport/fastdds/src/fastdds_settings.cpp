#include "fastdds_settings.hpp"

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace flocktrack::transport::fastdds_impl {
namespace {

bool parse_bool(const std::string& key, const std::string& v) {
  if (v == "1" || v == "true" || v == "on") return true;
  if (v == "0" || v == "false" || v == "off") return false;
  throw std::invalid_argument("FLOCKTRACK_FASTDDS_TUNING: " + key + " must be 0 or 1, got '" + v + "'");
}

double parse_double(const std::string& key, const std::string& v) {
  try {
    std::size_t used = 0;
    const double d = std::stod(v, &used);
    if (used == v.size() && d >= 0) return d;
  } catch (const std::exception&) {
  }
  throw std::invalid_argument("FLOCKTRACK_FASTDDS_TUNING: " + key + " must be a number >= 0, got '" + v + "'");
}

int parse_int(const std::string& key, const std::string& v) { return static_cast<int>(parse_double(key, v)); }

// True when nobody has bound UDP `port` on `address` (or on any address).
bool udp_port_free(const std::string& address, std::uint16_t port) {
  const int s = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (s < 0) return true;  // cannot check: let Fast DDS try
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  if (address.empty() || ::inet_pton(AF_INET, address.c_str(), &a.sin_addr) != 1) a.sin_addr.s_addr = htonl(INADDR_ANY);
  const bool ok = ::bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  ::close(s);
  return ok;
}

}  // namespace

Tuning Tuning::from_environment() {
  Tuning t;
  const char* env = std::getenv("FLOCKTRACK_FASTDDS_TUNING");
  if (env == nullptr) return t;
  std::stringstream list(env);
  for (std::string item; std::getline(list, item, ',');) {
    if (item.empty()) continue;
    const auto eq = item.find('=');
    if (eq == std::string::npos)
      throw std::invalid_argument("FLOCKTRACK_FASTDDS_TUNING: expected key=value, got '" + item + "'");
    const std::string k = item.substr(0, eq), v = item.substr(eq + 1);
    if (k == "lease") t.lease_s = parse_double(k, v);
    else if (k == "announce") t.announce_s = parse_double(k, v);
    else if (k == "init_count") t.init_count = parse_int(k, v);
    else if (k == "init_period_ms") t.init_period_ms = parse_int(k, v);
    else if (k == "rcvbuf") t.rcvbuf = parse_int(k, v);
    else if (k == "sndbuf") t.sndbuf = parse_int(k, v);
    else if (k == "peer_slack") t.peer_slack = parse_int(k, v);
    else if (k == "hb_ms") t.hb_ms = parse_int(k, v);
    else if (k == "nack_ms") t.nack_ms = parse_int(k, v);
    else if (k == "hbresp_ms") t.hbresp_ms = parse_int(k, v);
    else if (k == "wlp") t.wlp = parse_bool(k, v);
    else if (k == "async") t.async = parse_bool(k, v);
    else if (k == "noack") t.noack = parse_bool(k, v);
    else if (k == "recreate") t.recreate = parse_bool(k, v);
    else if (k == "lock_ids") t.lock_ids = parse_bool(k, v);
    else if (k == "ds_sync_ms") t.ds_sync_ms = parse_int(k, v);
    else if (k == "id_dir") t.id_dir = v;
    else if (k == "tid_cache") t.tid_cache = parse_bool(k, v);
    else if (k == "super_client") t.super_client = parse_bool(k, v);
    else if (k == "shm_kib") t.shm_kib = parse_int(k, v);
    else throw std::invalid_argument("FLOCKTRACK_FASTDDS_TUNING: unknown knob '" + k + "'");
  }
  return t;
}

std::string resolve_ipv4(const std::string& host) {
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* res = nullptr;
  const int rc = ::getaddrinfo(host.c_str(), nullptr, &hints, &res);
  if (rc != 0 || res == nullptr)
    throw std::invalid_argument("cannot resolve DDS peer '" + host + "': " + ::gai_strerror(rc));
  char buf[INET_ADDRSTRLEN] = {};
  ::inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(res->ai_addr)->sin_addr, buf, sizeof buf);
  ::freeaddrinfo(res);
  return buf;
}

std::string index_lock_path(const std::string& dir, int domain, int index) {
  return (dir.empty() ? default_lock_dir() : dir) + "/flocktrack-fastdds-d" + std::to_string(domain) + "-p" +
         std::to_string(index) + ".lock";
}

int IndexLease::claim(int domain, int limit, const std::string& bind_address, const std::string& dir) {
  for (int i = 0; i < limit; ++i) {
    LockFile lock;
    if (!lock.try_claim(index_lock_path(dir, domain, i))) continue;
    // Locked: no flocktrack process of this host has index i. Something
    // else (another DDS application, a Cyclone DDS participant) may still
    // hold its ports.
    if (!udp_port_free(bind_address, metatraffic_unicast_port(domain, i)) ||
        !udp_port_free(bind_address, user_unicast_port(domain, i)))
      continue;  // the lock and its file go with `lock`
    lock_ = std::move(lock);
    index_ = i;
    return i;
  }
  return -1;
}

}  // namespace flocktrack::transport::fastdds_impl
