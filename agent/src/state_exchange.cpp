#include "flocktrack/agent/state_exchange.hpp"

namespace flocktrack::agent {

using transport::NeighborState;

StateExchange::StateExchange(transport::Participant& participant, double r, CellScheme cells, bool everyone)
    : participant_(participant), cells_(cells), everyone_(everyone), subscription_(r, cells) {}

void StateExchange::follow(const Vec& q) {
  if (everyone_) {
    if (!writer_) {
      writer_ = participant_.create_writer<NeighborState>({"all"});
      readers_[""] = participant_.create_reader<NeighborState>({"all"});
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
    writer_ = participant_.create_writer<NeighborState>({name}, region);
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
      it->second->take(kept_);  // nothing received is lost with the reader
      it = readers_.erase(it);
    } else {
      ++it;
    }
  }
  for (const auto& [subtopic, partitions] : wanted) {
    auto it = readers_.find(subtopic);
    if (it == readers_.end())
      readers_[subtopic] = participant_.create_reader<NeighborState>(partitions, subtopic);
    else if (interest_[subtopic] != partitions)
      it->second->set_partitions(partitions);
  }
  interest_ = std::move(wanted);
}

void StateExchange::renew() {
  for (auto& [subtopic, reader] : readers_) {
    reader->take(kept_);
    reader.reset();
    reader = everyone_ ? participant_.create_reader<NeighborState>({"all"})
                       : participant_.create_reader<NeighborState>(interest_.at(subtopic), subtopic);
  }
}

void StateExchange::publish(const NeighborState& state) { writer_->write(state); }

std::uint64_t StateExchange::reader_matches() const {
  return matches_of_replaced_writers_ + (writer_ ? writer_->reader_matches() : 0);
}

void StateExchange::take(std::vector<NeighborState>& out) {
  out.insert(out.end(), kept_.begin(), kept_.end());
  kept_.clear();
  for (auto& [subtopic, reader] : readers_) reader->take(out);
}

}  // namespace flocktrack::agent
