#include "flocktrack/agent/state_exchange.hpp"

#include <stdexcept>

namespace flocktrack::agent {

using transport::NeighbourState;
using transport::Ownership;
using transport::ParticipantKey;

StateExchange::StateExchange(transport::Participant& participant, double r, CellScheme cells, bool everyone,
                             const ParticipantKey& world, std::uint64_t run_id, int max_ids)
    : participant_(participant), cells_(cells), everyone_(everyone), subscription_(r, cells), world_(world),
      run_id_(run_id), max_ids_(max_ids), roster_reader_(participant.create_reader<transport::Roster>()) {}

bool StateExchange::not_yet_named(int id) const {
  return id >= 0 && id < max_ids_ && (!owners_ || id >= owners_->size());
}

bool StateExchange::update_roster() {
  rosters_.clear();
  roster_senders_.clear();
  roster_reader_->take(rosters_, &roster_senders_);
  for (std::size_t i = 0; i < rosters_.size(); ++i) {
    if (rosters_[i].run_id != run_id_) continue;  // another run's world: the run's own checks tell
    if (roster_senders_[i] != world_) {
      ++foreign_rosters_;
      continue;
    }
    try {
      owners_ = transport::IdOwners::from_roster(rosters_[i], max_ids_);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(std::string("the world sent a roster that does not parse: ") + e.what());
    }
  }
  return owners_.has_value();
}

bool StateExchange::revoked(int id, const ParticipantKey& self) const {
  return owners_ && owners_->check(id, self) != Ownership::Owner;
}

void StateExchange::follow(const Vec& q) {
  if (everyone_) {
    if (!writer_) {
      writer_ = participant_.create_writer<NeighbourState>({"all"});
      readers_[""] = participant_.create_reader<NeighbourState>({"all"});
    }
    return;
  }

  // The writer: a new region is a new topic, so a new writer; a new cell in
  // the same region is a partition change.
  const CellIndex cell = cell_index(q, cells_);
  const std::string region = region_name(cell, cells_), name = cell_name(cell, cells_);
  if (!writer_ || region != writer_region_) {
    if (writer_) matches_of_replaced_writers_ += writer_->reader_matches();
    writer_.reset();
    writer_ = participant_.create_writer<NeighbourState>({name}, region);
  } else if (name != writer_cell_) {
    writer_->set_partitions({name});
  }
  writer_region_ = region;
  writer_cell_ = name;

  // The readers: one per region of interest.
  Interest wanted;
  if (!subscription_.update(q, wanted)) return;
  for (auto it = readers_.begin(); it != readers_.end();) {
    if (wanted.count(it->first) == 0) {
      it->second->take(kept_, &kept_senders_);  // nothing received is lost with the reader
      it = readers_.erase(it);
    } else {
      ++it;
    }
  }
  for (const auto& [subtopic, partitions] : wanted) {
    auto it = readers_.find(subtopic);
    if (it == readers_.end())
      readers_[subtopic] = participant_.create_reader<NeighbourState>(partitions, subtopic);
    else if (interest_[subtopic] != partitions)
      it->second->set_partitions(partitions);
  }
  interest_ = std::move(wanted);
}

void StateExchange::renew() {
  for (auto& [subtopic, reader] : readers_) {
    reader->take(kept_, &kept_senders_);
    reader.reset();
    reader = everyone_ ? participant_.create_reader<NeighbourState>({"all"})
                       : participant_.create_reader<NeighbourState>(interest_.at(subtopic), subtopic);
  }
}

void StateExchange::publish(const NeighbourState& state) { writer_->write(state); }

std::uint64_t StateExchange::reader_matches() const {
  return matches_of_replaced_writers_ + (writer_ ? writer_->reader_matches() : 0);
}

void StateExchange::take(std::vector<NeighbourState>& out, std::vector<RefusedState>& refused) {
  taken_.swap(kept_);
  taken_senders_.swap(kept_senders_);
  kept_.clear();
  kept_senders_.clear();
  for (auto& [subtopic, reader] : readers_) reader->take(taken_, &taken_senders_);
  for (std::size_t i = 0; i < taken_.size(); ++i) {
    const ParticipantKey& sender = taken_senders_[i];
    if (sender == ParticipantKey{}) continue;
    const NeighbourState& s = taken_[i];
    const Ownership o = owners_ ? owners_->check(s.id, sender) : Ownership::Unknown;
    if (o == Ownership::Owner) {
      out.push_back(s);
    } else if (o == Ownership::Unknown && not_yet_named(s.id) && kept_.size() < kMaxHeld) {
      kept_.push_back(s);  // a joiner the world's next roster will name: judged then
      kept_senders_.push_back(sender);
    } else {
      refused.push_back({s, sender, o});
    }
  }
  taken_.clear();
  taken_senders_.clear();
}

}  // namespace flocktrack::agent
