// An agent's side of the neighbour-state exchange with range-limited
// discovery (cells.hpp): one writer in its own cell's partition on its
// region's subtopic, one reader per region its subscription touches, with the
// subscribed cells of that region as partitions. Single-CoM instead hears
// everyone on purpose: one writer and one reader in the partition "all".
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "flocktrack/agent/cells.hpp"
#include "flocktrack/transport/participant.hpp"

namespace flocktrack::agent {

class StateExchange {
 public:
  StateExchange(transport::Participant& participant, double r, CellScheme cells, bool everyone);

  // Moves the writer and the readers to suit an agent at q (creates them on
  // the first call). Samples already received are kept for take().
  void follow(const Vec& q);
  void publish(const transport::NeighborState& state);
  // Readers that have matched our state writer so far (all writers this
  // exchange had): when it grows, a late reader lacks our open step's state.
  std::uint64_t reader_matches() const;
  // Appends every sample received since the last call.
  void take(std::vector<transport::NeighborState>& out);

  // Recreates every reader with its subtopic and partitions (samples already
  // received are kept): fresh endpoints are announced afresh, for when a
  // match is overdue.
  void renew();

  std::size_t reader_count() const { return readers_.size(); }

 private:
  using StateWriter = transport::Writer<transport::NeighborState>;
  using StateReader = transport::Reader<transport::NeighborState>;

  transport::Participant& participant_;
  CellScheme cells_;
  bool everyone_;
  Subscription subscription_;
  std::unique_ptr<StateWriter> writer_;
  std::string writer_region_, writer_cell_;
  std::uint64_t matches_of_replaced_writers_ = 0;
  std::map<std::string, std::unique_ptr<StateReader>> readers_;  // by region subtopic
  Interest interest_;
  std::vector<transport::NeighborState> kept_;  // taken from readers that were closed
};

}  // namespace flocktrack::agent
