#include "flocktrack/world/simulation.hpp"

#include <algorithm>
#include <stdexcept>

namespace flocktrack::world {

Simulation::Simulation(const io::Scenario& scenario, Law law, std::vector<AgentState> initial)
    : scenario_(scenario), model_(scenario.model(law)), agents_(std::move(initial)) {
  if (!scenario_.target) throw std::invalid_argument("Simulation needs a scenario with its target loaded");
  for (std::size_t i = 0; i < agents_.size(); ++i)
    if (i > 0 && agents_[i].id <= agents_[i - 1].id)
      throw std::invalid_argument("Simulation: agents must be in ascending id order");
  refresh_neighbours();
}

TargetState Simulation::target_now() const { return target::state_at(*scenario_.target, time(), scenario_.dt); }

void Simulation::step() {
  compute_controls(model_, agents_, neighbours_, target_now(), u_, scratch_);
  advance(u_);
}

void Simulation::advance(std::span<const Vec> u) {
  if (u.size() != agents_.size())
    throw std::invalid_argument("advance: " + std::to_string(u.size()) + " controls for " +
                                std::to_string(agents_.size()) + " agents");
  for (std::size_t i = 0; i < agents_.size(); ++i) integrate(agents_[i], u[i], scenario_.dt);
  ++step_;
  refresh_neighbours();
}

void Simulation::remove_agent(int id) {
  const auto it = std::find_if(agents_.begin(), agents_.end(), [&](const AgentState& a) { return a.id == id; });
  if (it == agents_.end()) return;
  agents_.erase(it);
  refresh_neighbours();
}

FlockMetrics Simulation::metrics() const {
  return measure_flock(agents_, neighbours_, model_.obstacles, scenario_.target->position(time()));
}

void Simulation::refresh_neighbours() { grid_.find(agents_, model_.params.r, model_.dimensions, neighbours_); }

}  // namespace flocktrack::world
