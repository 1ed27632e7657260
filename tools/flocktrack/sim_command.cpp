// `flocktrack sim`: the in-process reference engine.
#include <chrono>
#include <iostream>
#include <optional>
#include <span>

#include "commands.hpp"
#include "flocktrack/common/initial_state.hpp"
#include "flocktrack/common/run_model.hpp"
#include "flocktrack/io/cli.hpp"
#include "flocktrack/io/run_recorder.hpp"
#include "flocktrack/io/scenario.hpp"
#include "flocktrack/io/state_csv.hpp"
#include "flocktrack/world/join_placement.hpp"
#include "flocktrack/world/simulation.hpp"
#include "launcher_faults.hpp"
#include "progress.hpp"

namespace flocktrack::cli {
namespace {

struct SimSetup {
  RunModel scenario;
  Law law = Law::MultiCom;
  std::vector<AgentState> initial;
  std::filesystem::path out;
  int snapshot_every = 50;
  // --join K@T: K agents (ids n..n+K-1) join at the rear at step join_step.
  int join_count = 0, join_step = -1;
};

// --join K@T: K joiners at the first step at or after T, as `flocktrack run` does.
void read_join(const std::string& text, SimSetup& s) {
  if (s.law == Law::Consensus) throw io::UsageError("--join does not work with law consensus (not modelled)");
  const Fault f = parse_fault("join", text, false, 10000, " (at most 10000 joiners)", s.scenario.steps * s.scenario.dt);
  if (f.at_s <= 0.0) throw io::UsageError("--join " + text + ": T must be > 0 (at 0, use --agents)");
  s.join_count = f.count;
  s.join_step = world::first_step_at(f.at_s, s.scenario.dt);
  if (s.join_step >= s.scenario.steps) throw io::UsageError("--join " + text + ": T falls after the run's last step");
}

// Throws io::UsageError, io::ScenarioError or io::CsvError.
SimSetup parse_sim_args(int argc, const char* const* argv, bool& help_shown) {
  io::CommandLine cl("flocktrack sim",
                     "Runs a scenario in the in-process reference engine (all agents in one process) and writes\n"
                     "metrics.csv, summary.json, final_state.csv, snapshots.csv and record.pb to --out.");
  cl.option("scenario", "FILE", "scenario file (protobuf text, e.g. scenarios/sine.pbtxt)")
      .option("law", "LAW",
              "control law: nocom (eq. 9), single (eq. 13), multi (eq. 14) or consensus (eq. 13 with a consensus "
              "estimate of the CoM)",
              "multi")
      .option("agents", "N", "number of agents (overrides the scenario's n)")
      .option("seed", "S", "seed of the initial state (overrides the scenario's seed)")
      .option("initial", "FILE.csv", "start from this state (id,qx,qy[,qz],px,py[,pz]) instead of the seed")
      .option("steps", "K", "stop after K steps (default: the scenario's duration)")
      .option("snapshot-every", "K", "write every agent's state every K steps (0: first and last only)", "50")
      .option("join", "K@T",
              "K agents join the running flock at simulated time T (at its rear, as `flocktrack run --join` "
              "places them; not with law consensus)")
      .option("out", "DIR", "output folder (default: out/sim-<scenario>-<law>)");
  help_shown = !cl.parse(argc, argv);
  SimSetup s;
  if (help_shown) return s;

  s.scenario = io::load_scenario_file(cl.get("scenario"));
  const std::string law = cl.get("law");
  const auto parsed = parse_law(law);
  if (!parsed) throw io::UsageError("--law must be " + std::string(kLawChoices) + ", got '" + law + "'");
  s.law = *parsed;
  if (auto n = cl.get_int_optional("agents", 1, 1000000)) s.scenario.agents = static_cast<int>(*n);
  if (auto seed = cl.get_int_optional("seed", 0, INT64_MAX)) s.scenario.seed = static_cast<std::uint64_t>(*seed);
  if (auto k = cl.get_int_optional("steps", 1, 1000000000)) {
    if (*k > s.scenario.steps)
      throw io::UsageError("--steps must be <= the scenario's " + std::to_string(s.scenario.steps) + " steps, got " +
                           std::to_string(*k));
    s.scenario.steps = static_cast<int>(*k);
  }
  s.snapshot_every = static_cast<int>(cl.get_int("snapshot-every", 0, 1000000000));

  if (auto initial = cl.get_optional("initial")) {
    s.initial = io::read_state_csv(*initial, s.scenario.dimensions);
    if (cl.has("agents") && static_cast<int>(s.initial.size()) != s.scenario.agents)
      throw io::UsageError("--agents " + std::to_string(s.scenario.agents) + " disagrees with the " +
                           std::to_string(s.initial.size()) + " agents of --initial " + *initial);
    s.scenario.agents = static_cast<int>(s.initial.size());
    io::check_run_size(s.scenario.agents, s.scenario.steps);
  } else {
    // --agents may ask for more than the scenario file could: the same bounds
    io::check_run_size(s.scenario.agents, s.scenario.steps);
    io::check_initial_density(s.scenario);
    s.initial = random_initial_state(s.scenario.agents, s.scenario.dimensions, s.scenario.seed, s.scenario.box_lo,
                                     s.scenario.box_hi);
  }
  if (auto j = cl.get_optional("join")) read_join(*j, s);
  s.out = cl.get_optional("out").value_or("out/sim-" + s.scenario.name + "-" + std::string(law_name(s.law)));
  return s;
}

}  // namespace

int sim_command(int argc, const char* const* argv) {
  SimSetup setup;
  try {
    bool help_shown = false;
    setup = parse_sim_args(argc, argv, help_shown);
    if (help_shown) return 0;
  } catch (const std::exception& e) {
    std::cerr << "flocktrack sim: " << e.what() << "\n";
    return 2;
  }

  try {
    const auto start = std::chrono::steady_clock::now();
    const auto wall = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
    io::RecorderOptions options;
    options.source = "sim";
    options.snapshot_every = setup.snapshot_every;
    io::RunRecorder recorder(setup.out, setup.scenario, setup.law, options);
    // A diverged state ends the run: every file stays whole up to the last
    // good step, and summary.json says why (completed: false).
    const auto diverged = [&](std::span<const AgentState> last_good, const world::StateDiverged& e) {
      recorder.finish(last_good, false, e.what(), wall());
      std::cerr << "flocktrack sim: " << e.what() << " -> " << setup.out.string() << "\n";
      return 1;
    };

    std::optional<world::Simulation> sim;
    try {
      sim.emplace(setup.scenario, setup.law, setup.initial);
    } catch (const world::StateDiverged& e) {
      return diverged(setup.initial, e);
    }
    recorder.record_initial(sim->agents(), sim->metrics());

    Progress progress(setup.scenario.steps);
    std::vector<int> joiners;
    for (int j = 0; j < setup.join_count; ++j) joiners.push_back(setup.scenario.agents + j);
    for (int k = 1; k <= setup.scenario.steps; ++k) {
      if (k - 1 == setup.join_step) sim->add_agents(joiners);
      try {
        sim->step();
      } catch (const world::StateDiverged& e) {
        progress.finish();
        return diverged(sim->agents(), e);  // advance() left the state at step k - 1
      }
      recorder.record_step(k, sim->time(), sim->metrics(), setup.scenario.target->position(sim->time()), sim->agents());
      progress.update(k);
    }
    progress.finish();
    const double wall_s = wall();
    if (setup.join_count > 0) recorder.summary_extras().integers("joined_late", joiners);
    recorder.finish(sim->agents(), true, "", wall_s);
    std::cout << "flocktrack sim: " << setup.scenario.steps << " steps of " << setup.scenario.agents << " agents ("
              << law_name(setup.law) << ") in " << wall_s << " s -> " << setup.out.string() << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "flocktrack sim: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace flocktrack::cli
