#include "flocktrack/world/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "flocktrack/target/motion.hpp"
#include "flocktrack/world/join_placement.hpp"

namespace flocktrack::world {

namespace {

struct Bound {
  const char* quantity;  // "position" or "velocity"
  char symbol;           // q or p
  double limit;
  const char* unit;
};

// The message of the first component of `v` out of `bound`, or "".
std::string out_of_bound(const Vec& v, const Bound& bound, int id, int step) {
  for (int d = 0; d < 3; ++d) {  // a 2-D state has z = 0
    if (std::isfinite(v[d]) && std::abs(v[d]) <= bound.limit) continue;
    char text[256];
    std::snprintf(text, sizeof text, "state diverged at step %d: agent %d %s %c%c = %.17g is %s (bound: |%c| <= %g %s)",
                  step, id, bound.quantity, bound.symbol, "xyz"[d], v[d],
                  std::isfinite(v[d]) ? "beyond its bound" : "not finite", bound.symbol, bound.limit, bound.unit);
    return text;
  }
  return "";
}

}  // namespace

Simulation::Simulation(const RunModel& scenario, Law law, std::vector<AgentState> initial)
    : scenario_(scenario), model_(scenario.model(law)), agents_(std::move(initial)) {
  if (!scenario_.target) throw std::invalid_argument("Simulation needs a scenario with its target loaded");
  for (std::size_t i = 0; i < agents_.size(); ++i)
    if (i > 0 && agents_[i].id <= agents_[i - 1].id)
      throw std::invalid_argument("Simulation: agents must be in ascending id order");
  check_bounds(agents_, 0);
  refresh_neighbours();
}

TargetState Simulation::target_now() const { return target::state_at(*scenario_.target, time(), scenario_.dt); }

void Simulation::step() {
  compute_controls(model_, agents_, neighbours_, target_now(), u_, scratch_, consensus_.estimates());
  advance(u_);
}

void Simulation::advance(std::span<const Vec> u) {
  if (u.size() != agents_.size())
    throw std::invalid_argument("advance: " + std::to_string(u.size()) + " controls for " +
                                std::to_string(agents_.size()) + " agents");
  next_.assign(agents_.begin(), agents_.end());
  for (std::size_t i = 0; i < next_.size(); ++i) integrate(next_[i], u[i], scenario_.dt);
  check_bounds(next_, step_ + 1);
  agents_.swap(next_);
  ++step_;
  refresh_neighbours();
}

void Simulation::remove_agent(int id) {
  const auto it = std::find_if(agents_.begin(), agents_.end(), [&](const AgentState& a) { return a.id == id; });
  if (it == agents_.end()) return;
  consensus_.forget(it->id);  // this step's estimates stand; no second round
  agents_.erase(it);
  grid_.find(agents_, model_.params.r, model_.dimensions, neighbours_);
}

std::vector<AgentState> Simulation::add_agents(std::span<const int> ids, int first_slot) {
  if (model_.law == Law::Consensus)
    throw std::invalid_argument("law consensus: agents joining a running flock are not modelled");
  if (agents_.empty()) throw std::invalid_argument("no agent left to join at the rear of");
  std::vector<AgentState> joiners;
  int last = agents_.back().id;
  for (std::size_t j = 0; j < ids.size(); ++j) {
    if (ids[j] <= last)
      throw std::invalid_argument("a joining agent's id " + std::to_string(ids[j]) + " is not above " +
                                  std::to_string(last));
    last = ids[j];
    joiners.push_back(
        join_state(scenario_.join_placement, agents_, target_now(), model_.params.d, ids[j], first_slot + static_cast<int>(j)));
  }
  check_bounds(joiners, step_);
  agents_.insert(agents_.end(), joiners.begin(), joiners.end());
  grid_.find(agents_, model_.params.r, model_.dimensions, neighbours_);
  return joiners;
}

FlockMetrics Simulation::metrics() const {
  return measure_flock(agents_, neighbours_, model_.obstacles, scenario_.target->position(time()));
}

void Simulation::check_bounds(std::span<const AgentState> state, int step) {
  static constexpr Bound kPosition{"position", 'q', StateDiverged::kMaxPosition, "m"};
  static constexpr Bound kVelocity{"velocity", 'p', StateDiverged::kMaxVelocity, "m/s"};
  for (const AgentState& a : state) {
    // velocity first: a runaway velocity is the cause of a runaway position
    std::string message = out_of_bound(a.p, kVelocity, a.id, step);
    if (message.empty()) message = out_of_bound(a.q, kPosition, a.id, step);
    if (!message.empty()) throw StateDiverged(a.id, step, message);
  }
}

void Simulation::refresh_neighbours() {
  grid_.find(agents_, model_.params.r, model_.dimensions, neighbours_);
  if (model_.law == Law::Consensus) consensus_.update(agents_, neighbours_);
}

}  // namespace flocktrack::world
