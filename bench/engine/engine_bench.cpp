// bench_engine: how fast is the in-process engine?
//
//   bench_engine [--scenario FILE] [--repeat N] [--small-only]
//
// For each law (No-CoM, Single-CoM, Multi-CoM), side by side:
//   small: the scenario as written (sine: 120 agents, 4250 steps); best of N runs
//   large: the same scenario with 10,000 agents and initial box [0, 820]²
//          (the density of 120 agents in [0, 90]²), 1000 steps; one run
// Each run is world::Simulation::step() plus metrics() every step, as
// `flocktrack sim` does, without any file output. Targets: small ≤ 50 ms,
// large ≤ 10 s.
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "flocktrack/common/initial_state.hpp"
#include "flocktrack/common/run_model.hpp"
#include "flocktrack/io/scenario.hpp"
#include "flocktrack/world/simulation.hpp"

namespace {

using namespace flocktrack;

struct Timing {
  double wall_s = 0;
  double final_err = 0;  // printed so the work cannot be optimised away
  long long agent_steps = 0;
};

Timing run_once(const RunModel& s, Law law) {
  const std::vector<AgentState> initial = random_initial_state(s.agents, s.dimensions, s.seed, s.box_lo, s.box_hi);
  const auto start = std::chrono::steady_clock::now();
  world::Simulation sim(s, law, initial);
  double err = 0;
  for (int k = 0; k < s.steps; ++k) {
    sim.step();
    err = sim.metrics().err;
  }
  Timing t;
  t.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  t.final_err = err;
  t.agent_steps = static_cast<long long>(s.agents) * s.steps;
  return t;
}

Timing best_of(const RunModel& s, Law law, int repeat) {
  Timing best;
  for (int r = 0; r < repeat; ++r) {
    const Timing t = run_once(s, law);
    if (r == 0 || t.wall_s < best.wall_s) best = t;
  }
  return best;
}

void print_row(const char* law, const char* size, const Timing& t, double target_s) {
  std::printf("%-7s %-6s %10.1f ms %12.3g agent-steps/s   target <= %6.0f ms  %-7s (final err %.6g)\n", law, size,
              t.wall_s * 1e3, static_cast<double>(t.agent_steps) / t.wall_s, target_s * 1e3,
              t.wall_s <= target_s ? "MET" : "MISSED", t.final_err);
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenario_file = std::string(FLOCKTRACK_SCENARIOS_DIR) + "/sine.pbtxt";
  int repeat = 5;
  bool small_only = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--scenario") == 0 && i + 1 < argc) {
      scenario_file = argv[++i];
    } else if (std::strcmp(argv[i], "--repeat") == 0 && i + 1 < argc) {
      repeat = std::max(1, std::atoi(argv[++i]));
    } else if (std::strcmp(argv[i], "--small-only") == 0) {
      small_only = true;
    } else {
      std::fprintf(stderr, "usage: bench_engine [--scenario FILE] [--repeat N] [--small-only]\n");
      return 2;
    }
  }

  RunModel small;
  try {
    small = io::load_scenario_file(scenario_file);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_engine: %s\n", e.what());
    return 2;
  }
  RunModel large = small;
  large.agents = 10000;
  large.box_lo = 0;
  large.box_hi = 820;
  large.steps = 1000;

  constexpr double kSmallTarget = 0.050, kLargeTarget = 10.0;
  std::printf("bench_engine: Simulation::step() + metrics() per step, no file output\n");
  std::printf("  small: '%s' as written: %d agents, %d steps, box [%g, %g]^%d (best of %d)\n", small.name.c_str(),
              small.agents, small.steps, small.box_lo, small.box_hi, small.dimensions, repeat);
  if (!small_only)
    std::printf("  large: the same with %d agents, %d steps, box [%g, %g]^%d (about the same density; 1 run)\n",
                large.agents, large.steps, large.box_lo, large.box_hi, large.dimensions);
  std::printf("\n%-7s %-6s %13s %26s\n", "law", "size", "wall", "throughput");

  bool all_met = true;
  for (Law law : {Law::NoCom, Law::SingleCom, Law::MultiCom}) {
    const std::string name(law_name(law));
    const Timing s = best_of(small, law, repeat);
    print_row(name.c_str(), "small", s, kSmallTarget);
    all_met &= s.wall_s <= kSmallTarget;
    if (!small_only) {
      const Timing l = run_once(large, law);
      print_row(name.c_str(), "large", l, kLargeTarget);
      all_met &= l.wall_s <= kLargeTarget;
    }
    std::fflush(stdout);
  }
  std::printf("\n%s\n", all_met ? "all targets met" : "some targets MISSED");
  return 0;
}
