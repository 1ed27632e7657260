// The physics of the whole flock, and the in-process engine built on it.
// The world process uses advance() with the controls its agents send; the
// engine computes them itself with step(). Same code path, same bits.
#pragma once

#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "flocktrack/common/com_consensus.hpp"
#include "flocktrack/common/flock.hpp"
#include "flocktrack/common/flock_metrics.hpp"
#include "flocktrack/common/run_model.hpp"

namespace flocktrack::world {

// The flock's state left every plausible range: a position or velocity
// component that is not finite or beyond its bound. Thrown by the Simulation
// constructor (initial state) and by advance() (which then leaves the state
// at the last good step).
//
// Bounds: |q| <= 1e9 m and |p| <= 1e6 m/s per component. The paper's runs stay
// within |q| < 1e3 m and |p| < 1e2 m/s, so a state past them has diverged (or
// was never a flock). They also keep every squared distance (1e18) and the
// neighbour grid's arithmetic far from overflow.
class StateDiverged : public std::runtime_error {
 public:
  static constexpr double kMaxPosition = 1e9;  // m
  static constexpr double kMaxVelocity = 1e6;  // m/s

  StateDiverged(int agent_id, int step, const std::string& what)
      : std::runtime_error(what), agent_id(agent_id), step(step) {}
  int agent_id;
  int step;  // the step whose state it is (0: the initial state)
};

class Simulation {
 public:
  // `initial` in ascending id order. The scenario must have a target.
  // Throws StateDiverged if `initial` is out of bounds.
  Simulation(const RunModel& scenario, Law law, std::vector<AgentState> initial);

  int step_index() const { return step_; }  // steps taken so far
  double time() const { return step_ * scenario_.dt; }
  std::span<const AgentState> agents() const { return agents_; }
  const NeighbourLists& neighbours() const { return neighbours_; }
  const FlockModel& model() const { return model_; }
  // Law Consensus: every agent's CoM estimate for the current step, by index
  // into agents() (empty for the other laws).
  std::span<const CentreOfMass> com_estimates() const { return consensus_.estimates(); }

  // The target state the next step's controls use (at time()).
  TargetState target_now() const;

  // Computes every control with the flocking law, then advance().
  void step();
  // Integrates one step with the given controls (u[i] for agents()[i]) and
  // refreshes the neighbour lists. Throws StateDiverged, the state unchanged,
  // if the new state is out of bounds.
  void advance(std::span<const Vec> u);
  // Removes an agent (a dropped process) from the flock.
  void remove_agent(int id);
  // Agents joining the running flock now (before this step's controls), one
  // per id (ascending, above every id in the flock), placed by the
  // scenario's rule (join_state, join_placement.hpp) from the flock as it
  // stands, the j-th at slot first_slot + j (first_slot: how many joined
  // this step already, one call at a time as in real time); returns their
  // states. Throws std::invalid_argument for ids out of order, an empty
  // flock, or law Consensus (whose estimates a mid-step join would put a
  // round ahead: not modelled).
  std::vector<AgentState> add_agents(std::span<const int> ids, int first_slot = 0);

  FlockMetrics metrics() const;

 private:
  void refresh_neighbours();  // and, for Consensus, the estimates
  // Throws StateDiverged naming the first agent of `state` out of bounds.
  static void check_bounds(std::span<const AgentState> state, int step);

  const RunModel scenario_;  // a copy: no caller's scenario has to outlive the engine
  FlockModel model_;
  std::vector<AgentState> agents_;
  NeighbourGrid grid_;
  NeighbourLists neighbours_;
  FlockConsensus consensus_;
  std::vector<Vec> u_;
  std::vector<AgentState> scratch_;
  std::vector<AgentState> next_;  // advance() integrates here, then swaps
  int step_ = 0;
};

}  // namespace flocktrack::world
