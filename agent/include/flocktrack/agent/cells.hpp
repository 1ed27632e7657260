// Range-limited discovery: space is cut into cubic cells; an
// agent writes its state in its own cell's partition and reads the cells
// that a ball of radius r + margin around it touches, so it hears the agents
// that can be within r of it and not the whole flock.
//
// Cells are grouped into regions of `region_cells`^dims cells, and each region
// is its own DDS topic (a subtopic of ft_state). Partitions filter within a
// topic, but every participant with an endpoint on the topic still learns of
// every partition change; regions keep that discovery traffic local too:
// Fast DDS's discovery server only forwards an endpoint to the participants
// that have one on the same topic.
#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

#include "flocktrack/common/vec.hpp"

namespace flocktrack::agent {

struct CellScheme {
  // Defaults measured with 120 agents (docs/architecture.md): the heard set is
  // ~1.8x the true neighbours.
  double side = 3.0;     // cell side, r/3
  double margin = 0.0;   // subscribe this far beyond r; 0 suffices in lock-step, as a
                         // reader matched late still gets the step's state (transient-local)
  double slack = 1.0;    // when re-subscribing, cover this much more, so small moves need no change
  int region_cells = 6;  // cells per region side (one DDS topic per region): 18 m; 0: one topic for all
  int dimensions = 2;
};

// "SIDE,MARGIN,SLACK[,REGION]" (metres, metres, metres, cells), e.g. "4.5,0.5,1"
// or "3,0.5,1,8"; throws std::invalid_argument naming the bad value (side must
// be > 0, margin and slack >= 0, region a whole number >= 0).
CellScheme parse_cell_scheme(const std::string& text);
// The scheme as parse_cell_scheme() reads it, e.g. "3,0,1,6".
std::string cell_scheme_text(const CellScheme& scheme);

using CellIndex = std::array<long long, 3>;  // unused axes are 0

CellIndex cell_index(const Vec& q, const CellScheme& scheme);
// Partition name: "c<x>_<y>" or "c<x>_<y>_<z>".
std::string cell_name(const CellIndex& cell, const CellScheme& scheme);
// Subtopic name of the cell's region: "r<x>_<y>[_<z>]", minus signs as 'm';
// "rall" when the scheme has one region (region_cells 0).
std::string region_name(const CellIndex& cell, const CellScheme& scheme);

// Every cell that the ball of `radius` around q touches, sorted.
std::vector<CellIndex> cells_within(const Vec& q, double radius, const CellScheme& scheme);

// Cell partition names grouped by region subtopic, each list sorted.
using Interest = std::map<std::string, std::vector<std::string>>;
Interest interest_of(const std::vector<CellIndex>& cells, const CellScheme& scheme);

// Keeps an agent's reader subscription: changes it only when the cells
// within r + margin are no longer all covered, and then covers r + margin + slack.
class Subscription {
 public:
  Subscription(double r, CellScheme scheme) : r_(r), scheme_(scheme) {}
  // Returns true (and fills `interest`) when the subscription must change.
  bool update(const Vec& q, Interest& interest);
  const std::vector<CellIndex>& current() const { return current_; }

 private:
  double r_;
  CellScheme scheme_;
  std::vector<CellIndex> current_;
};

}  // namespace flocktrack::agent
