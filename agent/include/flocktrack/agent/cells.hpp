// Range-limited discovery (DESIGN §4): space is cut into cubic cells; an
// agent writes its state in its own cell's partition and reads the cells
// that a ball of radius r + margin around it touches, so it hears the agents
// that can be within r of it and not the whole flock.
#pragma once

#include <string>
#include <vector>

#include "flocktrack/common/vec.hpp"

namespace flocktrack::agent {

struct CellScheme {
  double side = 4.5;    // cell side; r/2 keeps the heard set within ~2× the true neighbours
  double margin = 0.5;  // subscribe this far beyond r, so a neighbour is heard before it is in range
  double slack = 1.0;   // when re-subscribing, cover this much more, so small moves need no change
  int dimensions = 2;
};

// "c<x>_<y>" or "c<x>_<y>_<z>" for the cell holding q.
std::string cell_of(const Vec& q, const CellScheme& scheme);

// Partitions of every cell that the ball of `radius` around q touches, sorted.
std::vector<std::string> cells_within(const Vec& q, double radius, const CellScheme& scheme);

// Keeps an agent's reader subscription: changes it only when the cells
// within r + margin are no longer all covered, and then covers r + margin + slack.
class Subscription {
 public:
  Subscription(double r, CellScheme scheme) : r_(r), scheme_(scheme) {}
  // Returns true (and fills `cells`) when the subscription must change.
  bool update(const Vec& q, std::vector<std::string>& cells);
  const std::vector<std::string>& current() const { return current_; }

 private:
  double r_;
  CellScheme scheme_;
  std::vector<std::string> current_;
};

}  // namespace flocktrack::agent
