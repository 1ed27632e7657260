// Small pieces both agent loops (lock-step agent_node.cpp, real-time
// realtime_agent.cpp) need: the wire's 3-vectors as Eigen vectors and back,
// what an agent says about itself when it asks to join, and taking only the
// world's samples.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "flocktrack/common/vec.hpp"
#include "flocktrack/transport/messages.hpp"
#include "flocktrack/transport/participant.hpp"

namespace flocktrack::agent {

inline Vec to_vec(const transport::Vec3& v) { return Vec(v[0], v[1], v[2]); }
inline transport::Vec3 to_vec3(const Vec& v) { return {v.x(), v.y(), v.z()}; }

// Tells this agent's Assignment from the others' (several agents may share a pid across hosts).
inline std::uint64_t random_token() {
  std::random_device rd;
  return (static_cast<std::uint64_t>(rd()) << 32) ^ rd() ^ static_cast<std::uint64_t>(getpid());
}

// Takes what `reader` holds into `out` (cleared first) and keeps the samples
// `sender` wrote, dropping the rest: the run's ids and steps are public, so
// Body, Assignment and RunStatus count only from the world's participant.
// `senders` is scratch.
template <class T>
void take_from(transport::Reader<T>& reader, const transport::ParticipantKey& sender, std::vector<T>& out,
               std::vector<transport::ParticipantKey>& senders) {
  out.clear();
  senders.clear();
  reader.take(out, &senders);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (senders[i] != sender) continue;
    if (kept != i) out[kept] = std::move(out[i]);
    ++kept;
  }
  out.resize(kept);
}

inline std::string host_name() {
  char buf[256] = {0};
  gethostname(buf, sizeof buf - 1);
  return buf;
}

}  // namespace flocktrack::agent
