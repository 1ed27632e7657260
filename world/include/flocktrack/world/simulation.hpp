// The physics of the whole flock, and the in-process engine built on it.
// The world process uses advance() with the controls its agents send; the
// engine computes them itself with step(). Same code path, same bits.
#pragma once

#include <span>
#include <vector>

#include "flocktrack/common/flock.hpp"
#include "flocktrack/common/flock_metrics.hpp"
#include "flocktrack/io/scenario.hpp"

namespace flocktrack::world {

class Simulation {
 public:
  // `initial` in ascending id order. The scenario must have a target.
  Simulation(const io::Scenario& scenario, Law law, std::vector<AgentState> initial);

  int step_index() const { return step_; }  // steps taken so far
  double time() const { return step_ * scenario_.dt; }
  std::span<const AgentState> agents() const { return agents_; }
  const NeighbourLists& neighbours() const { return neighbours_; }
  const FlockModel& model() const { return model_; }

  // The target state the next step's controls use (at time()).
  TargetState target_now() const;

  // Computes every control with the flocking law, then advance().
  void step();
  // Integrates one step with the given controls (u[i] for agents()[i]) and
  // refreshes the neighbour lists.
  void advance(std::span<const Vec> u);
  // Removes an agent (a dropped process) from the flock.
  void remove_agent(int id);

  FlockMetrics metrics() const;

 private:
  void refresh_neighbours();

  const io::Scenario& scenario_;
  FlockModel model_;
  std::vector<AgentState> agents_;
  NeighbourGrid grid_;
  NeighbourLists neighbours_;
  std::vector<Vec> u_;
  std::vector<AgentState> scratch_;
  int step_ = 0;
};

}  // namespace flocktrack::world
