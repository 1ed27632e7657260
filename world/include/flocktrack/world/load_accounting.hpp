// Message-load accounting of a distributed run: per step, aggregated over
// agents, from the StepLoad each agent reports with its control, beside the
// true neighbour count from ground truth (the ideal a range-limited law's
// received samples are measured against).
#pragma once

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <vector>

#include "flocktrack/io/json.hpp"
#include "flocktrack/transport/counters.hpp"
#include "flocktrack/transport/messages.hpp"

namespace flocktrack::world {

class LoadAccounting {
 public:
  // Writes load.csv in dir, a row per step.
  explicit LoadAccounting(const std::filesystem::path& dir);

  // One agent's report for a step, with its true neighbour count.
  void add(const transport::StepLoad& load, int true_neighbours);
  // Closes the step: writes its row. `world` is the world participant's
  // traffic during the step.
  void end_step(int step, const transport::CountersSnapshot& world);

  // Headline figures for summary.json.
  void write_summary(io::JsonObject& summary) const;

 private:
  std::unique_ptr<FILE, int (*)(FILE*)> csv_;
  std::vector<transport::StepLoad> step_;
  std::vector<int> step_true_;
  // Over the whole run, every (agent, step): histogram of received state
  // samples (exact percentiles), sums of the rest.
  std::map<std::uint32_t, std::uint64_t> rx_histogram_;
  std::uint64_t agent_steps_ = 0;
  double rx_sum_ = 0, used_sum_ = 0, true_sum_ = 0, rx_bytes_sum_ = 0, tx_samples_sum_ = 0, tx_bytes_sum_ = 0;
  std::uint64_t agent_discovery_ = 0, rejected_ = 0, world_discovery_ = 0;
};

}  // namespace flocktrack::world
