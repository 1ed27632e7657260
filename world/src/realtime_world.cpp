#include "flocktrack/world/realtime_world.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>

#include "flocktrack/common/age_histogram.hpp"
#include "flocktrack/common/control_law.hpp"
#include "flocktrack/common/initial_state.hpp"
#include "flocktrack/io/append_file.hpp"
#include "flocktrack/io/run_recorder.hpp"
#include "flocktrack/target/motion.hpp"
#include "flocktrack/transport/id_owners.hpp"
#include "flocktrack/world/agent_liveness.hpp"
#include "identity_checks.hpp"
#include "run_end.hpp"
#include "flocktrack/world/load_accounting.hpp"
#include "flocktrack/world/simulation.hpp"

namespace flocktrack::world {

int body_every_steps(double control_hz, double dt) {
  const double steps = 1.0 / (control_hz * dt);
  const double whole = std::round(steps);
  if (!(control_hz > 0.0) || !std::isfinite(steps) || whole < 1.0 || std::abs(steps - whole) > 1e-6 * whole) {
    std::ostringstream why;
    why << "--control-hz " << control_hz << " is not a whole divisor of the scenario's step rate 1/dt = " << 1.0 / dt
        << " Hz (1/(H*dt) = " << steps << " steps)";
    throw std::invalid_argument(why.str());
  }
  return static_cast<int>(whole);
}

namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;
using transport::Body;
using transport::Control;
using transport::Ownership;
using transport::ParticipantKey;
using transport::RunPhase;

transport::Vec3 to_vec3(const Vec& v) { return {v.x(), v.y(), v.z()}; }
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
bool finite(const transport::Vec3& v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }

constexpr milliseconds kHeartbeat{500};
constexpr milliseconds kLivenessEvery{250};
constexpr double kMaxControl = 1e6;  // |u| component beyond this cannot come from an honest agent

struct Slot {
  int pid = 0;
  std::string host;
  std::optional<LocalProcess> local;
  std::unique_ptr<transport::Writer<Body>> body_writer;
  std::optional<Control> held;     // the newest control: applied until a newer one arrives
  bool fresh = false;              // a new control since the last body
  Clock::time_point last_control;  // wall time of the newest control (or of the first body)
  bool dropped = false;
  int joined_at = -1;  // the step a late joiner entered the flock (-1: joined before the start)
  bool first_control_logged = false;
};

class RealtimeSession {
 public:
  RealtimeSession(transport::Participant& p, const RunModel& scenario, const WorldOptions& options,
                  const RealtimeWorldOptions& rt, const std::atomic<bool>& stop)
      : p_(p), scenario_(scenario), options_(options), rt_(rt), stop_(stop), n_(scenario.agents),
        body_every_(body_every_steps(rt.control_hz, scenario.dt)),
        run_id_(std::random_device{}() | (static_cast<std::uint64_t>(std::random_device{}()) << 32)) {}

  int run() {
    run_start_ = Clock::now();
    open();
    if (join_all() != Ok || start_simulation() != Ok) {
      end_run(RunPhase::Aborted, 0);
      return 1;
    }
    stepping_start_ = Clock::now();
    world_counters_ = p_.counters().snapshot();
    while (step_index() < scenario_.steps && step() == Ok) {}
    return finish();
  }

 private:
  enum Outcome { Ok, Ended };

  int step_index() const { return sim_->step_index(); }
  double sim_time() const { return step_index() * scenario_.dt; }

  // ---- joining (as in lock-step) ----------------------------------------------------

  void open() {
    config_reader_ = p_.create_reader<transport::RunConfig>();
    config_writer_ = p_.create_writer<transport::RunConfig>();
    status_writer_ = p_.create_writer<transport::RunStatus>();
    assignment_writer_ = p_.create_writer<transport::Assignment>();
    join_reader_ = p_.create_reader<transport::JoinRequest>();
    control_reader_ = p_.create_reader<Control>();
    roster_writer_ = p_.create_writer<transport::Roster>();
    config_writer_->write({run_id_, scenario_.text, std::string(law_name(options_.law)), n_});
    heartbeat(0, true);
  }

  Outcome join_all() {
    const auto deadline = Clock::now() + options_.join_timeout;
    while (static_cast<int>(slots_.size()) < n_) {
      if (housekeeping() == Ended) return Ended;
      if (Clock::now() >= deadline) {
        reason_ = "only " + std::to_string(slots_.size()) + " of " + std::to_string(n_) + " agents joined within " +
                  std::to_string(options_.join_timeout.count() / 1000) + " s";
        spdlog::error("world: {}", reason_);
        return Ended;
      }
      p_.wait_for_data(milliseconds(100));
      take_joins();
    }
    write_roster();
    spdlog::info(
        "world: all {} agents joined in {:.2f} s (real-time: {} Hz controls, a body every {} steps, "
        "time scale {}; the control reader has matched {} writers)",
        n_, seconds_since(run_start_), rt_.control_hz, body_every_, rt_.time_scale, control_reader_->matched_writers());
    return Ok;
  }

  void take_joins() {
    world::take_joins(*join_reader_, [&](const transport::JoinRequest& j, const ParticipantKey& sender) { admit(j, sender); });
  }

  // The id goes to the participant that asked (its key), one id per participant.
  void admit(const transport::JoinRequest& j, const ParticipantKey& sender) {
    if (tokens_.count(j.token)) return;
    if (join_refused(owners_, refused_, j, sender)) return;
    const int capacity = n_ + (sim_ ? rt_.late_joins : 0);
    if (static_cast<int>(slots_.size()) >= capacity) {
      if (refused_.insert(j.token).second)
        spdlog::warn("world: refused a join request from pid {} on {}: all {} slots are taken{}", j.pid, j.host,
                     capacity, sim_ ? "" : " (late joins are admitted only once the run has started)");
      return;
    }
    const int id = static_cast<int>(slots_.size());
    tokens_[j.token] = id;
    Slot slot;
    slot.pid = j.pid;
    slot.host = j.host;
    slot.local = find_local_agent(j.pid, j.host);
    slot.body_writer = p_.create_writer<Body>({}, transport::body_subtopic(id));
    slots_.push_back(std::move(slot));
    if (sim_ && !add_late_agent(id)) {
      slots_.pop_back();
      tokens_.erase(j.token);
      refused_.insert(j.token);
      return;
    }
    owners_.assign(id, sender);
    if (sim_) write_roster();  // a late joiner: the flock must know it
    assignment_writer_->write({j.token, id});
    spdlog::info("world: agent pid {} on {} is id {} ({}/{})", j.pid, j.host, id, id + 1, n_);
    print_line("joined " + std::to_string(id + 1) + " " + std::to_string(n_) + " " + std::to_string(id) + " " +
               std::to_string(j.pid));
  }

  // A late joiner enters the flock where the scenario says (join_state),
  // placed from the flock as it stands, earlier joiners of this step
  // included, beside them. False (and logged) if the new state is refused.
  bool add_late_agent(int id) {
    const int k = step_index();
    AgentState joiner;
    try {
      joiner = sim_->add_agents(std::span<const int>(&id, 1), late_batch_index(k)).front();
    } catch (const std::exception& e) {
      spdlog::error("world: cannot add late agent {} at step {}: {}", id, k, e.what());
      return false;
    }
    slots_[id].last_control = Clock::now();
    slots_[id].joined_at = k;
    joined_late_.push_back(id);
    spdlog::warn(
        "world: agent {} joined late at step {}, placed at the flock's {}: q = [{:.3f}, {:.3f}, {:.3f}], "
        "p = [{:.3f}, {:.3f}, {:.3f}]",
        id, k, join_placement_name(scenario_.join_placement), joiner.q.x(), joiner.q.y(), joiner.q.z(), joiner.p.x(), joiner.p.y(), joiner.p.z());
    return true;
  }

  // Joiners of the same step stand side by side: the j-th of that step.
  int late_batch_index(int k) {
    if (k != batch_step_) {
      batch_step_ = k;
      batch_count_ = 0;
    }
    return batch_count_++;
  }

  Outcome start_simulation() {
    try {
      sim_.emplace(scenario_, options_.law,
                   options_.initial.empty() ? random_initial_state(n_, scenario_.dimensions, scenario_.seed,
                                                                   scenario_.box_lo, scenario_.box_hi)
                                            : options_.initial);
    } catch (const std::exception& e) {
      reason_ = e.what();
      spdlog::error("world: {}", reason_);
      return Ended;
    }
    io::RecorderOptions rec;
    rec.source = "world";
    rec.dds = options_.dds;
    rec.snapshot_every = options_.snapshot_every;
    recorder_.emplace(options_.out, scenario_, options_.law, rec);
    recorder_->record_initial(sim_->agents(), sim_->metrics());
    load_.emplace(options_.out);
    realtime_csv_.emplace(options_.out / "realtime.csv");
    realtime_csv_->append("step,t,alive,controls_fresh,controls_missed,recall_mean,lag_ms\n");
    for (Slot& s : slots_) s.last_control = Clock::now();
    return Ok;
  }

  // ---- one step on the wall clock ---------------------------------------------------------

  Outcome step() {
    const int k = step_index();
    const auto due = stepping_start_ + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(k * scenario_.dt / rt_.time_scale));
    // Until the step is due: take controls, watch liveness.
    for (;;) {
      if (housekeeping() == Ended) return Ended;
      take_controls(k);
      const auto now = Clock::now();
      if (now >= next_liveness_) {
        if (drop_the_silent(k, now) == Ended) return Ended;
        next_liveness_ = now + kLivenessEvery;
      }
      if (now >= due) break;
      p_.wait_for_data(
          std::max(milliseconds(1), std::min(milliseconds(50), std::chrono::ceil<milliseconds>(due - now))));
    }
    const double lag_ms = std::chrono::duration<double, std::milli>(Clock::now() - due).count();
    lag_.add(lag_ms);
    const auto step_start = Clock::now();
    if (k % body_every_ == 0) send_bodies(k, lag_ms);

    std::vector<Vec> u;
    for (const AgentState& a : sim_->agents()) {
      const Slot& slot = slots_[a.id];
      if (!slot.held) {
        u.emplace_back(Vec::Zero());
        continue;
      }
      control_age_.add((k - static_cast<double>(slot.held->step)) * scenario_.dt * 1000.0);
      u.emplace_back(slot.held->u[0], slot.held->u[1], slot.held->u[2]);
    }
    try {
      sim_->advance(u);
    } catch (const std::exception& e) {
      reason_ = "step " + std::to_string(k) + ": " + e.what();
      spdlog::error("world: {}", reason_);
      return Ended;
    }
    io::StepExtras extras;
    extras.alive = static_cast<int>(sim_->agents().size());
    extras.step_wall_s = seconds_since(step_start);
    recorder_->record_step(step_index(), sim_time(), sim_->metrics(), scenario_.target->position(sim_time()),
                           sim_->agents(), extras);
    if (step_index() % body_every_ == 0 || step_index() == scenario_.steps)
      print_line("progress " + std::to_string(step_index()) + " " + std::to_string(scenario_.steps) + " " +
                 std::to_string(sim_->agents().size()));
    return Ok;
  }

  void send_bodies(int k, double lag_ms) {
    const TargetState target = sim_->target_now();
    int fresh = 0, missed = 0;
    for (const AgentState& a : sim_->agents()) {
      Slot& slot = slots_[a.id];
      if (k > 0) (slot.fresh ? fresh : missed) += 1;
      slot.fresh = false;
    }
    controls_missed_ += missed;
    // Ground truth for the recall of the controls that will answer these bodies.
    std::vector<int>& truth = truth_[static_cast<std::uint32_t>(k)];
    truth.assign(slots_.size(), 0);
    const auto agents = sim_->agents();
    const NeighbourLists& nb = sim_->neighbours();
    for (std::size_t i = 0; i < agents.size(); ++i)
      truth[agents[i].id] = static_cast<int>(nb.of(static_cast<int>(i)).size());
    while (truth_.size() > 256) truth_.erase(truth_.begin());
    // Discovery cells in the flock's own frame, as in lock-step: in the
    // target's frame a converging flock changes cells about ten times as often.
    const transport::Vec3 cell_origin = to_vec3(flock_centre_of_mass(agents).q);
    for (const AgentState& a : agents) {
      Body b;
      b.id = a.id;
      b.step = static_cast<std::uint32_t>(k);
      b.t = sim_time();
      b.q = to_vec3(a.q);
      b.p = to_vec3(a.p);
      b.target_q = to_vec3(target.q);
      b.target_p = to_vec3(target.p);
      b.expected_neighbours = 0;  // real-time: a sensor does not know how many neighbours it has
      b.alive = static_cast<std::int32_t>(agents.size());
      b.cell_origin = cell_origin;
      slots_[a.id].body_writer->write(b);
    }
    const double tick_recall = tick_recall_n_ ? tick_recall_sum_ / tick_recall_n_ : std::nan("");
    char line[200];
    std::snprintf(line, sizeof line, "%d,%.17g,%zu,%d,%d,%.6g,%.3f\n", k, sim_time(), agents.size(), fresh, missed,
                  tick_recall, lag_ms);
    realtime_csv_->append(line);
    tick_recall_sum_ = 0;
    tick_recall_n_ = 0;
    const auto now_counters = p_.counters().snapshot();
    if (k > 0) load_->end_step(k, now_counters - world_counters_);
    world_counters_ = now_counters;
  }


  void take_controls(int k) {
    incoming_.clear();
    control_senders_.clear();
    control_reader_->take(incoming_, &control_senders_);
    for (std::size_t i = 0; i < incoming_.size(); ++i) {
      const Control& c = incoming_[i];
      if (owners_.check(c.id, control_senders_[i]) == Ownership::Impostor) {
        ++rejected_;
        impostors_.reject(c, control_senders_[i]);
        continue;
      }
      if (c.id < 0 || c.id >= static_cast<int>(slots_.size()) || slots_[c.id].dropped) continue;  // gone or unknown
      Slot& slot = slots_[c.id];
      if (c.step > static_cast<std::uint32_t>(k) || !finite(c.u) || std::abs(c.u[0]) > kMaxControl ||
          std::abs(c.u[1]) > kMaxControl || std::abs(c.u[2]) > kMaxControl) {
        ++rejected_;
        if (reported_bad_.insert(c.id).second)
          spdlog::warn("world: rejected a control from id {} (step {} at world step {}, u = [{}, {}, {}])", c.id,
                       c.step, k, c.u[0], c.u[1], c.u[2]);
        continue;
      }
      if (slot.held && c.step <= slot.held->step) continue;  // late or repeated
      if (slot.joined_at >= 0 && !slot.first_control_logged) {
        slot.first_control_logged = true;
        spdlog::info("world: late agent {} sent its first control at step {}", c.id, k);
      }
      slot.held = c;
      slot.fresh = true;
      slot.last_control = Clock::now();
      ++controls_received_;
      const auto t = truth_.find(c.step);
      if (t != truth_.end() && c.id < static_cast<int>(t->second.size()) && t->second[c.id] > 0) {
        const double recall = std::min(c.neighbour_count, t->second[c.id]) / static_cast<double>(t->second[c.id]);
        recall_sum_ += recall;
        ++recall_n_;
        tick_recall_sum_ += recall;
        ++tick_recall_n_;
      }
      load_->add(c.load, t != truth_.end() && c.id < static_cast<int>(t->second.size()) ? t->second[c.id] : 0);
    }
  }

  // The dead, and (local or not) the silent past --agent-timeout: a paused
  // agent's last control is held until then.
  Outcome drop_the_silent(int k, Clock::time_point now) {
    for (const AgentState& a : std::vector<AgentState>(sim_->agents().begin(), sim_->agents().end())) {
      Slot& slot = slots_[a.id];
      std::string why;
      if (slot.local && probe(*slot.local) == Liveness::Dead)
        why = "its process (pid " + std::to_string(slot.pid) + ") is gone";
      else if (now - slot.last_control > (slot.held ? options_.agent_timeout : options_.join_timeout))
        why = "no new control for " +
              std::to_string(std::chrono::duration_cast<milliseconds>(now - slot.last_control).count()) + " ms";
      if (why.empty()) continue;
      if (sim_->agents().size() == 1) {
        reason_ = "no agent left at step " + std::to_string(k) + " (the last one: " + why + ")";
        spdlog::error("world: {}", reason_);
        return Ended;
      }
      spdlog::warn("world: agent {} dropped at step {}: {}", a.id, k, why);
      recorder_->record_dropped(a.id, k, why);
      dropped_.push_back(a.id);
      sim_->remove_agent(a.id);
      slot.dropped = true;
      slot.body_writer.reset();
      write_roster();
    }
    return Ok;
  }

  // Who holds which id, the dropped as not given: an agent closes its Assignment
  // reader once it has its id (as in lock-step; kept open, 120 of them drew
  // the world's Assignment writer into a HEARTBEAT/ACKNACK/repair exchange of
  // ~17,000 datagrams/s that crowded the controls out of the world's socket),
  // and learns from the roster that it was dropped.
  void write_roster() { roster_writer_->write(owners_.to_roster(run_id_, dropped_)); }

  // ---- all phases (as in lock-step) -----------------------------------------------------

  Outcome housekeeping() {
    if (stop_.load()) {
      reason_ = "stopped at step " + std::to_string(sim_ ? step_index() : 0);
      return Ended;
    }
    heartbeat(sim_ ? step_index() : 0, false);
    if (sim_) take_joins();
    foreign_.clear();
    config_reader_->take(foreign_);
    for (const auto& c : foreign_) {
      if (c.run_id == run_id_) continue;
      reason_ = "another flocktrack world (run id " + std::to_string(c.run_id) +
                ") publishes on this DDS domain; refusing to share it (give each run its own --domain)";
      spdlog::error("world: {}", reason_);
      return Ended;
    }
    return Ok;
  }

  void heartbeat(int k, bool now) {
    if (!now && Clock::now() < next_heartbeat_) return;
    status_writer_->write({run_id_, RunPhase::Running, static_cast<std::uint32_t>(k), ""});
    next_heartbeat_ = Clock::now() + kHeartbeat;
  }

  void end_run(RunPhase phase, int step) {
    world::end_run(*status_writer_, {run_id_, phase, static_cast<std::uint32_t>(step), reason_}, stop_.load());
  }

  void print_line(const std::string& line) const {
    if (!options_.progress_lines) return;
    std::fputs((line + "\n").c_str(), stdout);
    std::fflush(stdout);
  }

  static std::string optional_number(std::optional<double> v) {
    return v ? io::JsonObject::format_number(*v) : std::string("null");
  }

  int finish() {
    const bool completed = step_index() >= scenario_.steps;
    const double stepping_s = seconds_since(stepping_start_);
    end_run(completed ? RunPhase::Done : RunPhase::Aborted, step_index());
    io::JsonObject& extras = recorder_->summary_extras();
    extras.string("mode", "realtime");
    extras.number("time_scale", rt_.time_scale);
    extras.number("control_hz", rt_.control_hz);
    extras.integer("body_every_steps", body_every_);
    extras.raw("neighbour_recall_mean", recall_n_ ? io::JsonObject::format_number(recall_sum_ / recall_n_) : "null");
    extras.raw("control_age_ms_p05", optional_number(control_age_.percentile(0.05)));
    extras.raw("control_age_ms_p50", optional_number(control_age_.percentile(0.5)));
    extras.raw("control_age_ms_p95", optional_number(control_age_.percentile(0.95)));
    extras.integer("controls_received", controls_received_);
    extras.integer("controls_missed", controls_missed_);
    extras.integer("controls_rejected", rejected_);
    extras.integer("controls_from_impostors", impostors_.count());
    extras.raw("world_lag_ms_p95", optional_number(lag_.percentile(0.95)));
    extras.raw("world_lag_ms_max", optional_number(lag_.percentile(1.0)));
    extras.integers("dropped_agents", dropped_);
    extras.integer("agents_final", static_cast<std::int64_t>(sim_->agents().size()));
    extras.integers("joined_late", joined_late_);
    extras.integer("join_requests_refused", static_cast<std::int64_t>(refused_.size()));
    extras.number("join_s", std::chrono::duration<double>(stepping_start_ - run_start_).count());
    extras.number("stepping_s", stepping_s);
    extras.number("steps_per_s", step_index() / stepping_s);
    load_->write_summary(extras);
    recorder_->finish(sim_->agents(), completed, reason_, seconds_since(run_start_));
    spdlog::info(
        "world: real-time run {} {} steps in {:.2f} s, recall {:.3f}, controls received {}, missed {}, dropped {} "
        "(the control reader has matched {} writers)",
        completed ? "completed" : "stopped after", step_index(), stepping_s, recall_n_ ? recall_sum_ / recall_n_ : 0.0,
        controls_received_, controls_missed_, dropped_.size(), control_reader_->matched_writers());
    return completed ? 0 : 1;
  }

  transport::Participant& p_;
  const RunModel scenario_;
  const WorldOptions& options_;
  const RealtimeWorldOptions& rt_;
  const std::atomic<bool>& stop_;
  const int n_;
  const int body_every_;
  const std::uint64_t run_id_;

  std::unique_ptr<transport::Reader<transport::RunConfig>> config_reader_;
  std::unique_ptr<transport::Writer<transport::RunConfig>> config_writer_;
  std::unique_ptr<transport::Writer<transport::RunStatus>> status_writer_;
  std::unique_ptr<transport::Writer<transport::Assignment>> assignment_writer_;
  std::unique_ptr<transport::Reader<transport::JoinRequest>> join_reader_;
  std::unique_ptr<transport::Reader<Control>> control_reader_;
  std::unique_ptr<transport::Writer<transport::Roster>> roster_writer_;

  std::vector<Slot> slots_;
  std::map<std::uint64_t, int> tokens_;
  std::set<std::uint64_t> refused_;
  std::vector<transport::RunConfig> foreign_;
  transport::IdOwners owners_;
  ImpostorControls impostors_;
  std::vector<ParticipantKey> control_senders_;
  std::vector<Control> incoming_;
  std::map<std::uint32_t, std::vector<int>> truth_;  // body step -> true neighbour count by id

  std::optional<Simulation> sim_;
  int batch_step_ = -1, batch_count_ = 0;
  std::vector<int> joined_late_;
  std::optional<io::RunRecorder> recorder_;
  std::optional<LoadAccounting> load_;
  std::optional<io::AppendFile> realtime_csv_;
  transport::CountersSnapshot world_counters_;

  Clock::time_point run_start_, stepping_start_, next_heartbeat_, next_liveness_;
  std::string reason_;
  AgeHistogram control_age_, lag_;
  double recall_sum_ = 0, tick_recall_sum_ = 0;
  std::int64_t recall_n_ = 0, tick_recall_n_ = 0;
  std::int64_t controls_received_ = 0, controls_missed_ = 0, rejected_ = 0;
  std::vector<int> dropped_;
  std::set<int> reported_bad_;
};

}  // namespace

int run_realtime_world(transport::Participant& participant, const RunModel& scenario, const WorldOptions& options,
                       const RealtimeWorldOptions& realtime, const std::atomic<bool>& stop) {
  return RealtimeSession(participant, scenario, options, realtime, stop).run();
}

}  // namespace flocktrack::world
