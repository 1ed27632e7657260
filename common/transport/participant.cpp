#include "flocktrack/transport/participant.hpp"

#include <algorithm>

namespace flocktrack::transport {

bool Participant::wait_for_data(std::chrono::milliseconds timeout, std::uint64_t at_least) {
  std::unique_lock<std::mutex> lock(wake_mutex_);
  wanted_ = std::max<std::uint64_t>(1, at_least);
  const bool woke = wake_.wait_for(lock, timeout, [&] { return data_generation_ - seen_generation_ >= wanted_; });
  seen_generation_ = data_generation_;
  wanted_ = 1;
  return woke;
}

void Participant::notify_data() {
  bool wake = false;
  {
    std::lock_guard<std::mutex> lock(wake_mutex_);
    ++data_generation_;
    wake = data_generation_ - seen_generation_ >= wanted_;
  }
  if (wake) wake_.notify_all();
}

}  // namespace flocktrack::transport

#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace flocktrack::transport {

ParticipantConfig ParticipantConfig::from_environment(int domain_id, std::string name, int max_participants) {
  ParticipantConfig c;
  c.domain_id = domain_id;
  c.name = std::move(name);
  c.max_participants = max_participants;
  if (const char* v = std::getenv("FLOCKTRACK_DDS_INTERFACE")) c.interface_address = v;
  if (const char* v = std::getenv("FLOCKTRACK_DDS_PEERS")) {
    std::stringstream list(v);
    for (std::string peer; std::getline(list, peer, ',');)
      if (!peer.empty()) c.peers.push_back(peer);
  }
  if (const char* v = std::getenv("FLOCKTRACK_DDS_MULTICAST")) {
    const std::string s = v;
    if (s == "1" || s == "true") c.multicast = true;
    else if (s == "0" || s == "false" || s.empty()) c.multicast = false;
    else throw std::invalid_argument("FLOCKTRACK_DDS_MULTICAST must be 0 or 1, got '" + s + "'");
  }
  return c;
}

}  // namespace flocktrack::transport
