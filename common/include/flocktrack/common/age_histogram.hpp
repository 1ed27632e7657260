// Ages (of neighbour states, of controls) counted in whole milliseconds, so
// that many processes' ages can be merged and a percentile taken without
// keeping every sample. Pure: no I/O, no clock.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>

namespace flocktrack {

class AgeHistogram {
 public:
  // Rounds to the nearest millisecond; a negative age (clocks a tick apart) counts as 0.
  void add(double age_ms, std::uint64_t count = 1) {
    const auto bin = static_cast<std::int64_t>(std::llround(std::max(0.0, age_ms)));
    bins_[bin] += count;
    total_ += count;
  }
  void merge(const AgeHistogram& other) {
    for (const auto& [bin, count] : other.bins_) add(static_cast<double>(bin), count);
  }
  std::uint64_t total() const { return total_; }
  // The smallest age at least `fraction` of the samples do not exceed; none without samples.
  std::optional<double> percentile(double fraction) const {
    if (total_ == 0) return std::nullopt;
    const double needed = fraction * static_cast<double>(total_);
    std::uint64_t seen = 0;
    for (const auto& [bin, count] : bins_) {
      seen += count;
      if (static_cast<double>(seen) >= needed) return static_cast<double>(bin);
    }
    return static_cast<double>(bins_.rbegin()->first);
  }
  const std::map<std::int64_t, std::uint64_t>& bins() const { return bins_; }

 private:
  std::map<std::int64_t, std::uint64_t> bins_;  // ms -> samples
  std::uint64_t total_ = 0;
};

}  // namespace flocktrack
