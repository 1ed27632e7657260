#include "flocktrack/world/world_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>

#include "flocktrack/common/initial_state.hpp"
#include "flocktrack/io/run_recorder.hpp"
#include "flocktrack/world/load_accounting.hpp"
#include "flocktrack/world/simulation.hpp"

namespace flocktrack::world {
namespace {

using Clock = std::chrono::steady_clock;
using transport::Body;
using transport::Control;
using transport::RunPhase;

transport::Vec3 to_vec3(const Vec& v) { return {v.x(), v.y(), v.z()}; }

bool finite(const transport::Vec3& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

}  // namespace

WorldNode::WorldNode(transport::Participant& participant, const io::Scenario& scenario, WorldOptions options)
    : participant_(participant), scenario_(scenario), options_(std::move(options)) {}

int WorldNode::run(const std::atomic<bool>& stop) {
  auto& p = participant_;
  const auto run_start = Clock::now();
  const int n = scenario_.agents;
  const std::uint64_t run_id = std::random_device{}();

  auto config_writer = p.create_writer<transport::RunConfig>();
  auto status_writer = p.create_writer<transport::RunStatus>();
  auto assignment_writer = p.create_writer<transport::Assignment>();
  auto join_reader = p.create_reader<transport::JoinRequest>();
  auto control_reader = p.create_reader<Control>();
  config_writer->write({run_id, scenario_.text, std::string(law_name(options_.law)), n});
  status_writer->write({run_id, RunPhase::Running, 0, ""});

  auto end_run = [&](RunPhase phase, std::uint32_t step, const std::string& reason) {
    status_writer->write({run_id, phase, step, reason});
    // Give the status a moment to reach the agents before the participant goes.
    const auto until = Clock::now() + std::chrono::milliseconds(500);
    while (Clock::now() < until) p.wait_for_data(std::chrono::milliseconds(50));
  };

  // 1. Joins: ids in join order, so identical agent processes need no flags.
  std::map<std::uint64_t, int> id_of_token;
  std::vector<std::unique_ptr<transport::Writer<Body>>> body_writers(n);
  std::vector<transport::JoinRequest> joins;
  const auto join_deadline = Clock::now() + options_.join_timeout;
  while (static_cast<int>(id_of_token.size()) < n) {
    if (stop.load()) {
      end_run(RunPhase::Aborted, 0, "world stopped");
      return 1;
    }
    if (Clock::now() >= join_deadline) {
      const std::string why = "only " + std::to_string(id_of_token.size()) + " of " + std::to_string(n) +
                              " agents joined within " + std::to_string(options_.join_timeout.count() / 1000) + " s";
      spdlog::error("world: {}", why);
      end_run(RunPhase::Aborted, 0, why);
      return 1;
    }
    p.wait_for_data(std::chrono::milliseconds(100));
    joins.clear();
    join_reader->take(joins);
    for (const auto& j : joins) {
      if (id_of_token.count(j.token) || static_cast<int>(id_of_token.size()) >= n) continue;
      const int id = static_cast<int>(id_of_token.size());
      id_of_token[j.token] = id;
      body_writers[id] = p.create_writer<Body>({}, "a" + std::to_string(id));  // agent id alone reads it
      assignment_writer->write({j.token, id});
      spdlog::info("world: agent pid {} on {} is id {} ({}/{})", j.pid, j.host, id, id + 1, n);
      if (options_.progress_lines) {
        std::printf("joined %d %d\n", id + 1, n);
        std::fflush(stdout);
      }
    }
  }
  spdlog::info("world: all {} agents joined in {:.2f} s", n, seconds_since(run_start));

  // 2. Lock-step.
  Simulation sim(scenario_, options_.law,
                 options_.initial.empty() ? random_initial_state(n, scenario_.dimensions, scenario_.seed,
                                                                 scenario_.box_lo, scenario_.box_hi)
                                          : options_.initial);
  io::RecorderOptions rec;
  rec.source = "world";
  rec.dds = options_.dds;
  rec.snapshot_every = options_.snapshot_every;
  io::RunRecorder recorder(options_.out, scenario_, options_.law, rec);
  recorder.record_initial(sim.agents(), sim.metrics());
  LoadAccounting load(options_.out);

  std::int64_t misses_total = 0;
  std::vector<int> dropped;
  std::vector<Control> incoming;
  std::map<int, Control> controls;
  std::vector<Vec> u;
  const auto stepping_start = Clock::now();
  auto world_counters = p.counters().snapshot();
  bool completed = true;
  std::string reason;
  double first_step_s = 0.0;  // step 0 waits for every agent to discover its neighbours

  for (int k = 0; k < scenario_.steps; ++k) {
    const auto step_start = Clock::now();
    const TargetState target = sim.target_now();
    const auto agents = sim.agents();
    const NeighbourLists& nb = sim.neighbours();
    const int alive = static_cast<int>(agents.size());
    for (int i = 0; i < alive; ++i) {
      Body b;
      b.id = agents[i].id;
      b.step = static_cast<std::uint32_t>(k);
      b.t = sim.time();
      b.q = to_vec3(agents[i].q);
      b.p = to_vec3(agents[i].p);
      b.target_q = to_vec3(target.q);
      b.target_p = to_vec3(target.p);
      b.expected_neighbours = nb.count(i);
      b.alive = alive;
      body_writers[b.id]->write(b);
    }

    // Every alive agent's control for step k, or its deadline.
    controls.clear();
    const auto deadline = Clock::now() + (k == 0 ? options_.first_step_timeout : options_.agent_timeout);
    while (static_cast<int>(controls.size()) < alive && Clock::now() < deadline && !stop.load()) {
      p.wait_for_data(std::chrono::milliseconds(50));
      incoming.clear();
      control_reader->take(incoming);
      for (const Control& c : incoming) {
        if (c.step != static_cast<std::uint32_t>(k) || !finite(c.u)) {
          if (!finite(c.u)) spdlog::warn("world: rejected a non-finite control from id {}", c.id);
          continue;
        }
        // agents are in ascending id order (Simulation keeps them so).
        const bool is_alive = std::binary_search(agents.begin(), agents.end(), AgentState{c.id},
                                                 [](const AgentState& a, const AgentState& b) { return a.id < b.id; });
        if (is_alive) controls[c.id] = c;
      }
    }
    if (stop.load()) {
      completed = false;
      reason = "stopped at step " + std::to_string(k);
      break;
    }

    // Neighbour recall against ground truth; drop the silent agents.
    int step_misses = 0;
    std::vector<int> silent;
    for (int i = 0; i < alive; ++i) {
      const int id = agents[i].id;
      const auto it = controls.find(id);
      if (it == controls.end()) {
        silent.push_back(id);
        continue;
      }
      std::uint64_t truth = 0;
      for (int j : nb.of(i)) truth += id_fingerprint(agents[j].id);
      const Control& c = it->second;
      if (c.neighbour_count != nb.count(i) || c.neighbour_checksum != truth) {
        const int missed = std::max(1, nb.count(i) - c.neighbour_count);
        step_misses += missed;
        spdlog::warn("world: step {}: agent {} used {} neighbours, ground truth has {}", k, id, c.neighbour_count,
                     nb.count(i));
      }
      load.add(c.load, nb.count(i));
    }
    misses_total += step_misses;
    const auto now_counters = p.counters().snapshot();
    load.end_step(k, now_counters - world_counters);
    world_counters = now_counters;

    u.clear();
    for (const AgentState& a : agents)
      if (const auto it = controls.find(a.id); it != controls.end())
        u.push_back(Vec(it->second.u[0], it->second.u[1], it->second.u[2]));
    if (!silent.empty()) {
      // Integrate only the agents that answered; the silent ones leave the flock.
      for (int id : silent) {
        spdlog::warn("world: agent {} sent no control for step {} within the deadline: dropped", id, k);
        recorder.record_dropped(id, k, "no control within the deadline");
        dropped.push_back(id);
        sim.remove_agent(id);
        body_writers[id].reset();
      }
      if (sim.agents().empty()) {
        completed = false;
        reason = "no agent left at step " + std::to_string(k);
        break;
      }
    }
    sim.advance(u);

    io::StepExtras extras;
    extras.alive = static_cast<int>(sim.agents().size());
    extras.neighbour_misses = step_misses;
    extras.step_wall_s = seconds_since(step_start);
    if (k == 0) first_step_s = extras.step_wall_s;
    recorder.record_step(sim.step_index(), sim.time(), sim.metrics(), scenario_.target->position(sim.time()),
                         sim.agents(), extras);
    if (options_.progress_lines) {
      std::printf("progress %d %d %zu\n", sim.step_index(), scenario_.steps, sim.agents().size());
      std::fflush(stdout);
    }
  }

  const double stepping_s = seconds_since(stepping_start);
  end_run(completed ? RunPhase::Done : RunPhase::Aborted, static_cast<std::uint32_t>(sim.step_index()), reason);

  io::JsonObject& extras = recorder.summary_extras();
  extras.integer("neighbour_misses", misses_total);
  std::string dropped_json = "[";
  for (std::size_t i = 0; i < dropped.size(); ++i) dropped_json += (i ? ", " : "") + std::to_string(dropped[i]);
  extras.raw("dropped_agents", dropped_json + "]");
  extras.integer("agents_final", static_cast<std::int64_t>(sim.agents().size()));
  extras.number("join_s", std::chrono::duration<double>(stepping_start - run_start).count());
  extras.number("first_step_s", first_step_s);
  extras.number("stepping_s", stepping_s);
  extras.number("steps_per_s", sim.step_index() / stepping_s);
  // Steady stepping rate, without step 0's discovery wait.
  extras.number("steps_per_s_after_first", sim.step_index() > 1 ? (sim.step_index() - 1) / (stepping_s - first_step_s) : 0.0);
  load.write_summary(extras);
  recorder.finish(sim.agents(), completed, reason, seconds_since(run_start));
  spdlog::info("world: {} {} steps in {:.2f} s ({:.1f} steps/s), neighbour misses {}, dropped {}",
               completed ? "completed" : "stopped after", sim.step_index(), stepping_s, sim.step_index() / stepping_s,
               misses_total, dropped.size());
  return completed ? 0 : 1;
}

}  // namespace flocktrack::world
