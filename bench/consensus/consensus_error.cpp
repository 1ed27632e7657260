// bench_consensus_error: how far is each agent's consensus estimate of the
// flock's CoM from the true CoM, step by step?
//
//   bench_consensus_error --scenario FILE [--every N]
//
// Runs the scenario with law consensus in world::Simulation (the engine
// `flocktrack sim` uses) and prints CSV to stdout, one row every N steps
// (default 1): t, the CoM's distance to the target, and over the agents the
// mean and max of ‖x̂_i,q − q̄‖ [m] and ‖x̂_i,p − p̄‖ [m/s].
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "flocktrack/common/initial_state.hpp"
#include "flocktrack/common/run_model.hpp"
#include "flocktrack/io/scenario.hpp"
#include "flocktrack/world/simulation.hpp"

namespace {

using namespace flocktrack;

void print_row(const world::Simulation& sim) {
  const CentreOfMass truth = flock_centre_of_mass(sim.agents());
  double q_sum = 0, q_max = 0, p_sum = 0, p_max = 0;
  for (const CentreOfMass& x : sim.com_estimates()) {
    const double eq = (x.q - truth.q).norm(), ep = (x.p - truth.p).norm();
    q_sum += eq, p_sum += ep;
    q_max = std::max(q_max, eq), p_max = std::max(p_max, ep);
  }
  const double n = static_cast<double>(sim.agents().size());
  std::printf("%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", sim.time(), sim.metrics().err, q_sum / n, q_max, p_sum / n,
              p_max);
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenario_file;
  int every = 1;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--scenario") == 0 && i + 1 < argc) {
      scenario_file = argv[++i];
    } else if (std::strcmp(argv[i], "--every") == 0 && i + 1 < argc) {
      every = std::atoi(argv[++i]);
      if (every < 1) {
        std::fprintf(stderr, "--every must be a positive integer, got '%s'\n", argv[i]);
        return 2;
      }
    } else {
      std::fprintf(stderr, "usage: bench_consensus_error --scenario FILE [--every N]\n");
      return 2;
    }
  }
  if (scenario_file.empty()) {
    std::fprintf(stderr, "usage: bench_consensus_error --scenario FILE [--every N]\n");
    return 2;
  }
  try {
    const RunModel s = io::load_scenario_file(scenario_file);
    world::Simulation sim(s, Law::Consensus,
                          random_initial_state(s.agents, s.dimensions, s.seed, s.box_lo, s.box_hi));
    std::printf("t,com_err,est_q_mean,est_q_max,est_p_mean,est_p_max\n");
    print_row(sim);
    for (int k = 1; k <= s.steps; ++k) {
      sim.step();
      if (k % every == 0 || k == s.steps) print_row(sim);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_consensus_error: %s\n", e.what());
    return 2;
  }
  return 0;
}
