// An agent's side of the neighbour-state exchange with range-limited
// discovery (cells.hpp): one writer in its own cell's partition on its
// region's subtopic, one reader per region its subscription touches, with the
// subscribed cells of that region as partitions. Single-CoM instead hears
// everyone on purpose: one writer and one reader in the partition "all".
//
// A state counts only from the participant the world gave its id: the world
// sends that table (a Roster, id_owners.hpp), and the exchange takes it only
// from the world's own participant, the one that answered our join.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "flocktrack/agent/cells.hpp"
#include "flocktrack/transport/id_owners.hpp"
#include "flocktrack/transport/participant.hpp"

namespace flocktrack::agent {

// A state the exchange did not hand out as a neighbour's: who sent it and why not.
struct RefusedState {
  transport::NeighbourState state;
  transport::ParticipantKey sender;
  transport::Ownership why;  // Impostor: another's id; Unknown: an id the roster does not give (yet)
};

class StateExchange {
 public:
  // `world`: the world's participant (the sender of our assignment); `run_id`
  // and `max_ids` bound the rosters taken from it.
  StateExchange(transport::Participant& participant, double r, CellScheme cells, bool everyone,
                const transport::ParticipantKey& world, std::uint64_t run_id, int max_ids);

  // Moves the writer and the readers to suit an agent at q (creates them on
  // the first call). Samples already received are kept for take().
  void follow(const Vec& q);
  void publish(const transport::NeighbourState& state);
  // Readers that have matched our state writer so far (all writers this
  // exchange had): when it grows, a late reader lacks our open step's state.
  std::uint64_t reader_matches() const;
  // Takes the newest roster the world sent; true once one has come. Throws
  // std::runtime_error for a roster of the world's that does not parse.
  bool update_roster();
  // True once the newest roster gives `id` to another participant than
  // `self`, or to none: the world took the id back (it dropped the agent).
  bool revoked(int id, const transport::ParticipantKey& self) const;
  // Rosters of this run from a participant other than the world (forged).
  std::uint64_t foreign_rosters() const { return foreign_rosters_; }

  // Appends every sample received since the last call that its id's holder
  // sent to `out`, the rest to `refused`. A state for an id the roster does
  // not name yet (below max_ids: a late joiner, or any id before the first
  // roster) is held until a roster names it (at most kMaxHeld). States from a
  // writer already gone (the backend can no longer tell who it was) are
  // dropped: only repeats of finished steps come from one.
  void take(std::vector<transport::NeighbourState>& out, std::vector<RefusedState>& refused);

  // Recreates every reader with its subtopic and partitions (samples already
  // received are kept): fresh endpoints are announced afresh, for when a
  // match is overdue.
  void renew();

  std::size_t reader_count() const { return readers_.size(); }

  static constexpr std::size_t kMaxHeld = 4096;

 private:
  bool not_yet_named(int id) const;

  using StateWriter = transport::Writer<transport::NeighbourState>;
  using StateReader = transport::Reader<transport::NeighbourState>;

  transport::Participant& participant_;
  CellScheme cells_;
  bool everyone_;
  Subscription subscription_;
  std::unique_ptr<StateWriter> writer_;
  std::string writer_region_, writer_cell_;
  std::uint64_t matches_of_replaced_writers_ = 0;
  std::map<std::string, std::unique_ptr<StateReader>> readers_;  // by region subtopic
  Interest interest_;
  std::vector<transport::NeighbourState> kept_;  // from readers that were closed, or held for the roster
  std::vector<transport::ParticipantKey> kept_senders_;
  std::vector<transport::NeighbourState> taken_;
  std::vector<transport::ParticipantKey> taken_senders_;

  const transport::ParticipantKey world_;
  const std::uint64_t run_id_;
  const int max_ids_;
  std::unique_ptr<transport::Reader<transport::Roster>> roster_reader_;
  std::vector<transport::Roster> rosters_;
  std::vector<transport::ParticipantKey> roster_senders_;
  std::optional<transport::IdOwners> owners_;
  std::uint64_t foreign_rosters_ = 0;
};

}  // namespace flocktrack::agent
