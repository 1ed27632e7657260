#include "flocktrack/agent/cells.hpp"

#include <algorithm>
#include <cmath>

namespace flocktrack::agent {
namespace {

std::string cell_name(const long long c[3], int dims) {
  std::string s = "c" + std::to_string(c[0]) + "_" + std::to_string(c[1]);
  if (dims == 3) s += "_" + std::to_string(c[2]);
  return s;
}

}  // namespace

std::string cell_of(const Vec& q, const CellScheme& scheme) {
  long long c[3] = {0, 0, 0};
  for (int d = 0; d < scheme.dimensions; ++d) c[d] = static_cast<long long>(std::floor(q[d] / scheme.side));
  return cell_name(c, scheme.dimensions);
}

std::vector<std::string> cells_within(const Vec& q, double radius, const CellScheme& scheme) {
  long long lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  for (int d = 0; d < scheme.dimensions; ++d) {
    lo[d] = static_cast<long long>(std::floor((q[d] - radius) / scheme.side));
    hi[d] = static_cast<long long>(std::floor((q[d] + radius) / scheme.side));
  }
  std::vector<std::string> cells;
  long long c[3];
  for (c[2] = lo[2]; c[2] <= hi[2]; ++c[2])
    for (c[1] = lo[1]; c[1] <= hi[1]; ++c[1])
      for (c[0] = lo[0]; c[0] <= hi[0]; ++c[0]) {
        // Skip cells the ball does not reach: distance from q to the cell box.
        double gap2 = 0;
        for (int d = 0; d < scheme.dimensions; ++d) {
          const double a = c[d] * scheme.side, b = a + scheme.side;
          const double g = q[d] < a ? a - q[d] : (q[d] > b ? q[d] - b : 0.0);
          gap2 += g * g;
        }
        if (gap2 <= radius * radius) cells.push_back(cell_name(c, scheme.dimensions));
      }
  std::sort(cells.begin(), cells.end());
  return cells;
}

bool Subscription::update(const Vec& q, std::vector<std::string>& cells) {
  const auto needed = cells_within(q, r_ + scheme_.margin, scheme_);
  const bool covered = std::includes(current_.begin(), current_.end(), needed.begin(), needed.end());
  if (covered && !current_.empty()) return false;
  current_ = cells_within(q, r_ + scheme_.margin + scheme_.slack, scheme_);
  cells = current_;
  return true;
}

}  // namespace flocktrack::agent
