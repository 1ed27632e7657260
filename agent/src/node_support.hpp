// Small pieces both agent loops (lock-step agent_node.cpp, real-time
// realtime_agent.cpp) need: the wire's 3-vectors as Eigen vectors and back,
// and what an agent says about itself when it asks to join.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <random>
#include <string>

#include "flocktrack/common/vec.hpp"
#include "flocktrack/transport/messages.hpp"

namespace flocktrack::agent {

inline Vec to_vec(const transport::Vec3& v) { return Vec(v[0], v[1], v[2]); }
inline transport::Vec3 to_vec3(const Vec& v) { return {v.x(), v.y(), v.z()}; }

// Tells this agent's Assignment from the others' (several agents may share a pid across hosts).
inline std::uint64_t random_token() {
  std::random_device rd;
  return (static_cast<std::uint64_t>(rd()) << 32) ^ rd() ^ static_cast<std::uint64_t>(getpid());
}

inline std::string host_name() {
  char buf[256] = {0};
  gethostname(buf, sizeof buf - 1);
  return buf;
}

}  // namespace flocktrack::agent
