#include "flocktrack/world/load_accounting.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace flocktrack::world {
namespace {

// Nearest-rank percentile of sorted values.
double percentile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t rank = static_cast<std::size_t>(std::ceil(q * v.size()));
  return v[std::max<std::size_t>(rank, 1) - 1];
}

}  // namespace

LoadAccounting::LoadAccounting(const std::filesystem::path& dir)
    : csv_(std::fopen((dir / "load.csv").c_str(), "w"), &std::fclose) {
  if (!csv_) throw std::runtime_error("cannot write '" + (dir / "load.csv").string() + "'");
  std::fputs(
      "step,agents,state_rx_mean,state_rx_p50,state_rx_p95,state_rx_max,state_used_mean,true_neighbours_mean,"
      "rx_bytes_mean,tx_samples_mean,tx_bytes_mean,agent_discovery_events,rejected_samples,"
      "world_tx_samples,world_tx_bytes,world_rx_samples,world_rx_bytes,world_discovery_events\n",
      csv_.get());
}

void LoadAccounting::add(const transport::StepLoad& load, int true_neighbours) {
  step_.push_back(load);
  step_true_.push_back(true_neighbours);
}

void LoadAccounting::end_step(int step, const transport::CountersSnapshot& world) {
  const std::size_t n = step_.size();
  std::vector<double> rx;
  double used = 0, truth = 0, rx_bytes = 0, tx_samples = 0, tx_bytes = 0;
  std::uint64_t discovery = 0, rejected = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& l = step_[i];
    rx.push_back(l.state_rx_samples);
    used += l.state_rx_in_range;
    truth += step_true_[i];
    rx_bytes += static_cast<double>(l.rx_bytes);
    tx_samples += l.tx_samples;
    tx_bytes += static_cast<double>(l.tx_bytes);
    discovery += l.discovery_events;
    rejected += l.rejected_samples;
    ++rx_histogram_[l.state_rx_samples];
    rx_sum_ += l.state_rx_samples;
  }
  agent_steps_ += n;
  used_sum_ += used;
  true_sum_ += truth;
  rx_bytes_sum_ += rx_bytes;
  tx_samples_sum_ += tx_samples;
  tx_bytes_sum_ += tx_bytes;
  agent_discovery_ += discovery;
  rejected_ += rejected;
  world_discovery_ += world.discovery_events + world.partition_changes;

  const double d = n > 0 ? static_cast<double>(n) : std::nan("");
  const auto total = world.total();
  std::fprintf(csv_.get(), "%d,%zu,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%llu,%llu,%llu,%llu,%llu,%llu,%llu\n",
               step, n, [&] { double s = 0; for (double x : rx) s += x; return s / d; }(), percentile(rx, 0.5),
               percentile(rx, 0.95), rx.empty() ? std::nan("") : *std::max_element(rx.begin(), rx.end()), used / d,
               truth / d, rx_bytes / d, tx_samples / d, tx_bytes / d, static_cast<unsigned long long>(discovery),
               static_cast<unsigned long long>(rejected), static_cast<unsigned long long>(total.samples_sent),
               static_cast<unsigned long long>(total.bytes_sent), static_cast<unsigned long long>(total.samples_received),
               static_cast<unsigned long long>(total.bytes_received),
               static_cast<unsigned long long>(world.discovery_events + world.partition_changes));
  if (step % 256 == 0) std::fflush(csv_.get());
  step_.clear();
  step_true_.clear();
}

void LoadAccounting::write_summary(io::JsonObject& summary) const {
  std::fflush(csv_.get());
  const double n = agent_steps_ > 0 ? static_cast<double>(agent_steps_) : std::nan("");
  double p95 = std::nan("");
  std::uint64_t seen = 0;
  const std::uint64_t rank = static_cast<std::uint64_t>(std::ceil(0.95 * static_cast<double>(agent_steps_)));
  for (const auto& [value, count] : rx_histogram_) {
    seen += count;
    if (seen >= std::max<std::uint64_t>(rank, 1)) {
      p95 = value;
      break;
    }
  }
  io::JsonObject rx;
  rx.number("mean", rx_sum_ / n).number("p95", p95);
  summary.raw("neighbour_samples_rx_per_agent_step", rx.compact());
  summary.number("neighbour_samples_used_per_agent_step", used_sum_ / n)
      .number("true_neighbours_per_agent_step", true_sum_ / n)
      .number("bytes_rx_per_agent_step", rx_bytes_sum_ / n)
      .number("samples_tx_per_agent_step", tx_samples_sum_ / n)
      .number("bytes_tx_per_agent_step", tx_bytes_sum_ / n)
      .integer("discovery_events", static_cast<std::int64_t>(agent_discovery_ + world_discovery_))
      .integer("rejected_samples", static_cast<std::int64_t>(rejected_));
}

}  // namespace flocktrack::world
