#include "flocktrack/world/join_placement.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace flocktrack::world {

namespace {

// d beyond the flock's edge along its heading: behind the rearmost agent
// (direction -1) or ahead of the foremost (+1).
AgentState edge_join_state(std::span<const AgentState> flock, const TargetState& target, double spacing, int id,
                           int slot, double direction) {
  if (flock.empty()) throw std::invalid_argument("join placement: an empty flock has no edge to join at");
  Vec centre = Vec::Zero(), velocity = Vec::Zero();
  for (const AgentState& a : flock) {
    centre += a.q;
    velocity += a.p;
  }
  centre /= static_cast<double>(flock.size());
  velocity /= static_cast<double>(flock.size());
  constexpr double kAtRest = 1e-9;  // m/s
  Vec heading = velocity.norm() > kAtRest ? velocity : target.p.norm() > kAtRest ? target.p : Vec(1.0, 0.0, 0.0);
  heading.normalize();
  Vec side(-heading.y(), heading.x(), 0.0);
  if (side.norm() < 1e-9) side = Vec(0.0, 1.0, 0.0);
  side.normalize();
  double extent = 0.0;  // how far the edge agent is from the centre along `direction`
  for (const AgentState& a : flock) extent = std::max(extent, direction * (a.q - centre).dot(heading));
  const int offset = slot == 0 ? 0 : (slot % 2 == 1 ? (slot + 1) / 2 : -(slot / 2));
  AgentState s;
  s.id = id;
  s.q = centre + heading * (direction * (extent + spacing)) + side * (offset * spacing);
  s.p = velocity;
  return s;
}

}  // namespace

AgentState rear_join_state(std::span<const AgentState> flock, const TargetState& target, double spacing, int id,
                           int slot) {
  return edge_join_state(flock, target, spacing, id, slot, -1.0);
}

AgentState front_join_state(std::span<const AgentState> flock, const TargetState& target, double spacing, int id,
                            int slot) {
  return edge_join_state(flock, target, spacing, id, slot, 1.0);
}

AgentState join_state(JoinPlacement rule, std::span<const AgentState> flock, const TargetState& target, double spacing,
                      int id, int slot) {
  return rule == JoinPlacement::Front ? front_join_state(flock, target, spacing, id, slot)
                                      : rear_join_state(flock, target, spacing, id, slot);
}

const char* join_placement_name(JoinPlacement rule) { return rule == JoinPlacement::Front ? "front" : "rear"; }

int first_step_at(double t_s, double dt) {
  if (!(dt > 0.0)) throw std::invalid_argument("first_step_at: dt must be > 0");
  if (!(t_s > 0.0)) return 0;
  // From the rounded quotient, then exactly by the comparison the launcher
  // makes (k·dt >= t_s), so that no rounding puts the two a step apart.
  int k = static_cast<int>(std::ceil(t_s / dt));
  while (k > 0 && static_cast<double>(k - 1) * dt >= t_s) --k;
  while (static_cast<double>(k) * dt < t_s) ++k;
  return k;
}

}  // namespace flocktrack::world
