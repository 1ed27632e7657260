#include "flocktrack/agent/cells.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace flocktrack::agent {
namespace {

long long floor_div(long long a, long long b) { return a / b - ((a % b != 0) && ((a < 0) != (b < 0))); }

// Appends "<v>" with the minus sign as 'm' (subtopic names allow only [A-Za-z0-9_]).
void append_signed(std::string& s, long long v) {
  if (v < 0) s += 'm';
  s += std::to_string(v < 0 ? -v : v);
}

}  // namespace

CellScheme parse_cell_scheme(const std::string& text) {
  std::stringstream in(text);
  std::vector<double> v;
  for (std::string item; std::getline(in, item, ',');) {
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !std::isfinite(x))
      throw std::invalid_argument("--cells: '" + item + "' is not a number (expected SIDE,MARGIN,SLACK[,REGION])");
    v.push_back(x);
  }
  if (v.size() != 3 && v.size() != 4)
    throw std::invalid_argument("--cells expects SIDE,MARGIN,SLACK[,REGION], got '" + text + "'");
  if (v[0] <= 0) throw std::invalid_argument("--cells: side must be > 0, got " + std::to_string(v[0]));
  if (v[1] < 0) throw std::invalid_argument("--cells: margin must be >= 0, got " + std::to_string(v[1]));
  if (v[2] < 0) throw std::invalid_argument("--cells: slack must be >= 0, got " + std::to_string(v[2]));
  CellScheme s;
  s.side = v[0];
  s.margin = v[1];
  s.slack = v[2];
  if (v.size() == 4) {
    if (v[3] < 0 || v[3] != std::floor(v[3]) || v[3] > 1e6)
      throw std::invalid_argument("--cells: region must be a whole number of cells >= 0 (0: one topic), got " +
                                  std::to_string(v[3]));
    s.region_cells = static_cast<int>(v[3]);
  }
  return s;
}

std::string cell_scheme_text(const CellScheme& s) {
  std::ostringstream out;
  out << s.side << ',' << s.margin << ',' << s.slack << ',' << s.region_cells;
  return out.str();
}

CellIndex cell_index(const Vec& q, const CellScheme& scheme) {
  CellIndex c = {0, 0, 0};
  for (int d = 0; d < scheme.dimensions; ++d) c[d] = static_cast<long long>(std::floor(q[d] / scheme.side));
  return c;
}

std::string cell_name(const CellIndex& c, const CellScheme& scheme) {
  std::string s = "c";
  for (int d = 0; d < std::max(scheme.dimensions, 2); ++d) {
    if (d > 0) s += '_';
    s += std::to_string(c[d]);
  }
  return s;
}

std::string region_name(const CellIndex& c, const CellScheme& scheme) {
  if (scheme.region_cells == 0) return "rall";
  std::string s = "r";
  for (int d = 0; d < std::max(scheme.dimensions, 2); ++d) {
    if (d > 0) s += '_';
    append_signed(s, floor_div(c[d], scheme.region_cells));
  }
  return s;
}

std::vector<CellIndex> cells_within(const Vec& q, double radius, const CellScheme& scheme) {
  CellIndex lo = {0, 0, 0}, hi = {0, 0, 0};
  for (int d = 0; d < scheme.dimensions; ++d) {
    lo[d] = static_cast<long long>(std::floor((q[d] - radius) / scheme.side));
    hi[d] = static_cast<long long>(std::floor((q[d] + radius) / scheme.side));
  }
  std::vector<CellIndex> cells;
  CellIndex c;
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
        if (gap2 <= radius * radius) cells.push_back(c);
      }
  std::sort(cells.begin(), cells.end());
  return cells;
}

Interest interest_of(const std::vector<CellIndex>& cells, const CellScheme& scheme) {
  Interest interest;
  for (const CellIndex& c : cells) interest[region_name(c, scheme)].push_back(cell_name(c, scheme));
  for (auto& [region, names] : interest) std::sort(names.begin(), names.end());
  return interest;
}

bool Subscription::update(const Vec& q, Interest& interest) {
  const auto needed = cells_within(q, r_ + scheme_.margin, scheme_);
  const bool covered = std::includes(current_.begin(), current_.end(), needed.begin(), needed.end());
  if (covered && !current_.empty()) return false;
  current_ = cells_within(q, r_ + scheme_.margin + scheme_.slack, scheme_);
  interest = interest_of(current_, scheme_);
  return true;
}

}  // namespace flocktrack::agent
