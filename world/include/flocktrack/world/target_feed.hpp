// The target taken from outside: the world's side of the ft_target topic
// (world option --target-from-topic). Another program (a tracker, a
// joystick, a replay, `flocktrack target`) writes one TargetSample per step;
// in lock-step the world takes the sample of step k before it sends the
// bodies of step k, so a slow source costs time, never a bit of the result.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "flocktrack/common/control_law.hpp"
#include "flocktrack/transport/participant.hpp"

namespace flocktrack::world {

// A sample that is not a target state of this run: the run ends with it.
class BadTargetSample : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "" when `s` is a plausible target state for its step, else why not:
// every component finite, |q| <= 1e9 m and |p| <= 1e6 m/s (the flock's own
// bounds, simulation.hpp), z = 0 in a 2-D run, and t within dt/2 of step·dt.
std::string target_sample_problem(const transport::TargetSample& s, int dimensions, double dt);

class TargetFeed {
 public:
  // Reads ft_target; keeps only samples stamped with `run_id`.
  TargetFeed(transport::Participant& participant, std::uint64_t run_id, int dimensions, double dt);

  // Takes what has arrived. Throws BadTargetSample for an implausible sample.
  void poll();
  // The target state of `step`, once its sample has arrived.
  std::optional<TargetState> at(int step) const;
  // Drops the samples of the steps before `step` (taken already).
  void forget_before(int step);
  // Samples stamped with another run id, ignored.
  std::uint64_t foreign_samples() const { return foreign_; }

 private:
  std::unique_ptr<transport::Reader<transport::TargetSample>> reader_;
  std::uint64_t run_id_;
  int dimensions_;
  double dt_;
  std::map<int, TargetState> samples_;  // by step
  std::vector<transport::TargetSample> incoming_;
  std::uint64_t foreign_ = 0;
};

}  // namespace flocktrack::world
