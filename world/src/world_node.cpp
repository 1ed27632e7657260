#include "flocktrack/world/world_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <optional>
#include <random>
#include <set>

#include "flocktrack/common/backoff.hpp"
#include "flocktrack/common/initial_state.hpp"
#include "flocktrack/io/run_recorder.hpp"
#include "flocktrack/target/motion.hpp"
#include "flocktrack/transport/id_owners.hpp"
#include "flocktrack/world/agent_liveness.hpp"
#include "identity_checks.hpp"
#include "run_end.hpp"
#include "flocktrack/world/control_check.hpp"
#include "flocktrack/world/join_placement.hpp"
#include "flocktrack/world/load_accounting.hpp"
#include "flocktrack/world/simulation.hpp"
#include "flocktrack/world/target_feed.hpp"

namespace flocktrack::world {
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

constexpr milliseconds kHeartbeat{500};  // agents give up on a world silent for --world-timeout (5 s)
constexpr milliseconds kLivenessEvery{250};

// One joined agent.
struct Slot {
  std::uint64_t token = 0;
  int pid = 0;
  std::string host;
  std::optional<LocalProcess> local;  // watched through the kernel when set
  std::unique_ptr<transport::Writer<Body>> body_writer;
  std::uint64_t matches_seen = 0;  // reader matches of body_writer already answered with a body
};

// Where one step stands while the world collects its controls.
struct StepState {
  std::vector<AgentState> agents;  // the step's flock, ascending id
  StepTruth truth;
  std::vector<int> expected;       // neighbours each agent waits for (revised on drops)
  Vec cell_origin = Vec::Zero();   // the flock's CoM: where every agent lays out its discovery cells
  std::vector<std::optional<Control>> control;
  std::vector<Backoff> resend;
  std::vector<LateMatchResend> late_resend;
  std::vector<std::optional<Clock::time_point>> rejected_since;
  // When each agent last showed it is alive this step: a repeat of its step
  // k - 1 control, which an agent still waiting for its neighbours sends.
  std::vector<Clock::time_point> alive_at;
  std::vector<std::string> drop_reason;  // non-empty: dropped during this step
  int answered = 0, dropped = 0;
  Backoff::Duration first_repeat{0};
  // A control it took was marked repaired: a timed repeat completed this
  // step, so its length is the repair's, not a healthy step's.
  bool repaired = false;

  int index_of(int id) const {
    const auto it = std::lower_bound(agents.begin(), agents.end(), id,
                                     [](const AgentState& a, int v) { return a.id < v; });
    return it != agents.end() && it->id == id ? static_cast<int>(it - agents.begin()) : -1;
  }
  bool waiting_for(int i) const { return !control[i] && drop_reason[i].empty(); }
  int alive() const { return static_cast<int>(agents.size()) - dropped; }
};

enum class Outcome { Continue, Ended };

class WorldSession {
 public:
  WorldSession(transport::Participant& p, const RunModel& scenario, const WorldOptions& options,
               const std::atomic<bool>& stop)
      : p_(p), scenario_(scenario), options_(options), stop_(stop), n_(scenario.agents),
        run_id_(std::random_device{}() | (static_cast<std::uint64_t>(std::random_device{}()) << 32)) {}

  int run() {
    run_start_ = Clock::now();
    open();
    if (join_all() == Outcome::Ended) {
      end_run(RunPhase::Aborted, 0);
      return 1;
    }
    if (start_simulation() == Outcome::Ended) {
      end_run(RunPhase::Aborted, 0);
      return 1;
    }
    stepping_start_ = Clock::now();
    world_counters_ = p_.counters().snapshot();
    while (sim_->step_index() < scenario_.steps && step() == Outcome::Continue) {}
    return finish();
  }

 private:
  // ---- join ---------------------------------------------------------------------

  void open() {
    config_reader_ = p_.create_reader<transport::RunConfig>();
    config_writer_ = p_.create_writer<transport::RunConfig>();
    status_writer_ = p_.create_writer<transport::RunStatus>();
    assignment_writer_ = p_.create_writer<transport::Assignment>();
    join_reader_ = p_.create_reader<transport::JoinRequest>();
    control_reader_ = p_.create_reader<Control>();
    roster_writer_ = p_.create_writer<transport::Roster>();
    if (options_.target_from_topic) feed_.emplace(p_, run_id_, scenario_.dimensions, scenario_.dt);
    // agents: the most the flock will hold (joiners included), which bounds the ids agents accept.
    config_writer_->write({run_id_, scenario_.text, std::string(law_name(options_.law)), n_ + options_.late_joins});
    heartbeat(0, true);
  }

  Outcome join_all() {
    const auto deadline = Clock::now() + options_.join_timeout;
    while (static_cast<int>(slots_.size()) < n_) {
      if (housekeeping(0) == Outcome::Ended) return Outcome::Ended;
      if (Clock::now() >= deadline) {
        reason_ = "only " + std::to_string(slots_.size()) + " of " + std::to_string(n_) + " agents joined within " +
                  std::to_string(options_.join_timeout.count() / 1000) + " s";
        spdlog::error("world: {}", reason_);
        return Outcome::Ended;
      }
      p_.wait_for_data(milliseconds(100));
      take_joins();
    }
    spdlog::info("world: all {} agents joined in {:.2f} s", n_, seconds_since(run_start_));
    // Before the first body: an agent takes no neighbour state until it has this.
    roster_writer_->write(owners_.to_roster(run_id_));
    return Outcome::Continue;
  }

  void take_joins() {
    world::take_joins(*join_reader_, [&](const transport::JoinRequest& j, const ParticipantKey& sender) { admit(j, sender); });
  }

  // The id goes to the participant that asked (its key), one id per participant.
  void admit(const transport::JoinRequest& j, const ParticipantKey& sender) {
    if (tokens_.count(j.token)) return;
    if (join_refused(owners_, refused_, j, sender)) return;
    if (static_cast<int>(slots_.size()) >= capacity()) {
      if (refused_.insert(j.token).second)
        spdlog::warn("world: refused a join request from pid {} on {}: all {} slots are taken ({} refused so far)",
                     j.pid, j.host, capacity(), refused_.size());
      return;
    }
    const int id = static_cast<int>(slots_.size());
    tokens_[j.token] = id;
    owners_.assign(id, sender);
    Slot slot;
    slot.token = j.token;
    slot.pid = j.pid;
    slot.host = j.host;
    slot.local = find_local_agent(j.pid, j.host);
    slot.body_writer = p_.create_writer<Body>({}, transport::body_subtopic(id));  // agent id alone reads it
    slots_.push_back(std::move(slot));
    assignment_writer_->write({j.token, id});
    spdlog::info("world: agent pid {} on {} is id {} ({}/{}){}", j.pid, j.host, id, id + 1, n_,
                 slots_.back().local ? "" : ", remote: dropped after --agent-timeout of silence");
    print_line("joined " + std::to_string(id + 1) + " " + std::to_string(n_) + " " + std::to_string(id) + " " +
               std::to_string(j.pid));
  }

  // The slots open now: n, and from the join step on the late joiners too.
  int capacity() const {
    const bool joining = options_.late_joins > 0 && sim_ && sim_->step_index() >= options_.join_step;
    return n_ + (joining ? options_.late_joins : 0);
  }

  // Step join_step waits for its joiners (slow is waited for, up to
  // --join-timeout) and puts them where the scenario says, as `flocktrack sim
  // --join` does at the same step; the roster then names them.
  Outcome admit_late_joiners(int k) {
    const auto deadline = Clock::now() + options_.join_timeout;
    while (static_cast<int>(slots_.size()) < capacity()) {
      if (housekeeping(k) == Outcome::Ended) return Outcome::Ended;
      if (Clock::now() >= deadline) {
        reason_ = "only " + std::to_string(static_cast<int>(slots_.size()) - n_) + " of " +
                  std::to_string(options_.late_joins) + " late agents joined at step " + std::to_string(k) +
                  " within " + std::to_string(options_.join_timeout.count() / 1000) + " s";
        spdlog::error("world: {}", reason_);
        return Outcome::Ended;
      }
      p_.wait_for_data(milliseconds(100));
    }
    for (int id = n_; id < capacity(); ++id) joined_late_.push_back(id);
    try {
      for (const AgentState& a : sim_->add_agents(joined_late_))
        spdlog::info("world: agent {} joined at step {} at the flock's {}: q = [{:.3f}, {:.3f}, {:.3f}]", a.id, k,
                     join_placement_name(scenario_.join_placement), a.q.x(), a.q.y(), a.q.z());
    } catch (const std::exception& e) {
      reason_ = "cannot add the late agents at step " + std::to_string(k) + ": " + e.what();
      spdlog::error("world: {}", reason_);
      return Outcome::Ended;
    }
    roster_writer_->write(owners_.to_roster(run_id_));
    return Outcome::Continue;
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
      return Outcome::Ended;
    }
    if (await_target(0) == Outcome::Ended) return Outcome::Ended;
    io::RecorderOptions rec;
    rec.source = "world";
    rec.dds = options_.dds;
    rec.snapshot_every = options_.snapshot_every;
    recorder_.emplace(options_.out, scenario_, options_.law, rec);
    recorder_->record_initial(sim_->agents(), metrics_now());
    load_.emplace(options_.out);
    return Outcome::Continue;
  }

  // ---- one lock-step step ---------------------------------------------------------

  // One lock-step step: bodies out, controls in, judged against ground
  // truth, then the physics advances and the step is recorded.
  Outcome step() {
    const int k = sim_->step_index();
    const auto step_start = Clock::now();
    if (k == options_.join_step && options_.late_joins > 0 && admit_late_joiners(k) == Outcome::Ended)
      return Outcome::Ended;
    const TargetState target = feed_ ? *feed_->at(k) : sim_->target_now();
    StepState s = open_step(target, k);
    if (collect(s, target, k) == Outcome::Ended) return Outcome::Ended;
    if (await_target(k + 1) == Outcome::Ended) return Outcome::Ended;  // the metrics of step k + 1 need it
    const int misses = judge_controls(s, k);
    if (advance(s, k) == Outcome::Ended) return Outcome::Ended;
    record_step(misses, step_start, k, s.repaired);
    return Outcome::Continue;
  }

  // The step's ground truth and bookkeeping; every agent's body sent once.
  StepState open_step(const TargetState& target, int k) {
    StepState s;
    s.agents.assign(sim_->agents().begin(), sim_->agents().end());
    s.truth = step_truth(sim_->model(), s.agents, sim_->neighbours(), target, sim_->com_estimates());
    const std::size_t n = s.agents.size();
    s.expected = s.truth.neighbour_count;
    s.cell_origin = flock_centre_of_mass(s.agents).q;
    s.control.resize(n);
    s.rejected_since.resize(n);
    s.alive_at.assign(n, Clock::now());
    s.drop_reason.resize(n);
    s.first_repeat = Backoff::first_repeat(step_time_.get(), options_.repeat_first, options_.repeat_cap);
    s.resend.assign(n, Backoff(s.first_repeat, options_.repeat_cap));
    first_repeat_max_ = std::max(first_repeat_max_, s.first_repeat);
    s.late_resend.assign(n, LateMatchResend{});
    for (std::size_t i = 0; i < n; ++i) {
      send_body(s, static_cast<int>(i), target, k, false);
      s.resend[i].restart(Clock::now());
    }
    return s;
  }

  // Recall against ground truth and the step's load; returns the misses.
  int judge_controls(const StepState& s, int k) {
    int misses = 0;
    for (std::size_t i = 0; i < s.agents.size(); ++i) {
      if (!s.control[i]) continue;
      const Control& c = *s.control[i];
      if (c.neighbour_count != s.truth.neighbour_count[i] || c.neighbour_checksum != s.truth.neighbour_checksum[i]) {
        misses += std::max(1, s.truth.neighbour_count[i] - c.neighbour_count);
        spdlog::warn("world: step {}: agent {} used {} neighbour states, ground truth has {}{}", k, c.id,
                     c.neighbour_count, s.truth.neighbour_count[i],
                     c.neighbour_count == s.truth.neighbour_count[i] ? " (other states)" : "");
      }
      load_->add(c.load, s.truth.neighbour_count[i]);
    }
    misses_ += misses;
    const auto now_counters = p_.counters().snapshot();
    load_->end_step(k, now_counters - world_counters_);
    world_counters_ = now_counters;
    return misses;
  }

  // Agents without a control this step are dropped; the rest move.
  Outcome advance(const StepState& s, int k) {
    std::vector<Vec> u;
    for (std::size_t i = 0; i < s.agents.size(); ++i) {
      if (s.control[i]) {
        u.push_back(Vec(s.control[i]->u[0], s.control[i]->u[1], s.control[i]->u[2]));
        continue;
      }
      const int id = s.agents[i].id;
      recorder_->record_dropped(id, k, s.drop_reason[i]);
      dropped_.push_back(id);
      sim_->remove_agent(id);
      slots_[id].body_writer.reset();
    }
    if (sim_->agents().empty()) {
      reason_ = "no agent left at step " + std::to_string(k);
      return Outcome::Ended;
    }
    try {
      sim_->advance(u);
    } catch (const std::exception& e) {
      reason_ = "step " + std::to_string(k) + ": " + e.what();
      spdlog::error("world: {}", reason_);
      return Outcome::Ended;
    }
    return Outcome::Continue;
  }

  void record_step(int misses, Clock::time_point step_start, int k, bool repaired) {
    io::StepExtras extras;
    extras.alive = static_cast<int>(sim_->agents().size());
    extras.neighbour_misses = misses;
    extras.step_wall_s = seconds_since(step_start);
    if (k == 0) first_step_s_ = extras.step_wall_s;
    else step_time_.record(Clock::now() - step_start, repaired);
    if (repaired) ++repaired_steps_;
    recorder_->record_step(sim_->step_index(), sim_->time(), metrics_now(),
                           feed_ ? feed_->at(sim_->step_index())->q : scenario_.target->position(sim_->time()),
                           sim_->agents(), extras);
    print_line("progress " + std::to_string(sim_->step_index()) + " " + std::to_string(scenario_.steps) + " " +
               std::to_string(sim_->agents().size()));
  }

  // `repeat`: a timed re-send (the agent then marks its control repaired).
  void send_body(StepState& s, int i, const TargetState& target, int k, bool repeat) {
    const AgentState& a = s.agents[i];
    Body b;
    b.id = a.id;
    b.step = static_cast<std::uint32_t>(k);
    b.t = sim_->time();
    b.q = to_vec3(a.q);
    b.p = to_vec3(a.p);
    b.target_q = to_vec3(target.q);
    b.target_p = to_vec3(target.p);
    b.expected_neighbours = s.expected[i];
    b.alive = s.alive();
    b.cell_origin = to_vec3(s.cell_origin);
    b.repeat = repeat;
    b.first_repeat_us = static_cast<std::uint32_t>(s.first_repeat.count());
    slots_[a.id].body_writer->write(b);
  }

  // Takes controls until every agent of the step answered or was dropped.
  Outcome collect(StepState& s, const TargetState& target, int k) {
    std::vector<Control> incoming;
    auto next_liveness = Clock::now() + kLivenessEvery;
    const auto step_start = Clock::now();
    auto next_report = step_start + std::chrono::seconds(5);
    int settled = 0;  // answered + dropped when last seen to change
    auto last_change = step_start;
    while (s.answered + s.dropped < static_cast<int>(s.agents.size())) {
      if (housekeeping(k) == Outcome::Ended) return Outcome::Ended;
      incoming.clear();
      control_senders_.clear();
      control_reader_->take(incoming, &control_senders_);
      for (std::size_t i = 0; i < incoming.size(); ++i) judge(s, incoming[i], control_senders_[i], k);

      const auto now = Clock::now();
      bool revised = false;
      if (now >= next_liveness) {
        revised = drop_the_dead(s);
        next_liveness = now + kLivenessEvery;
        // A step that waits for a paused agent is slow by the user's will, not stuck.
        if (s.answered + s.dropped != settled || waits_for_a_paused_agent(s)) {
          settled = s.answered + s.dropped;
          last_change = now;
        } else if (now - last_change >= options_.stall_timeout) {
          return stalled(s, k, now - last_change);
        }
      }
      if (now >= next_report) {
        report_waiting(s, k, now - step_start);
        next_report = now + std::chrono::seconds(5);
      }
      auto wake = now + milliseconds(50);
      for (std::size_t i = 0; i < s.agents.size(); ++i) {
        if (!s.waiting_for(static_cast<int>(i))) continue;
        // An agent's body reader that matched after we wrote gets its body at once.
        Slot& slot = slots_[s.agents[i].id];
        const std::uint64_t matches = slot.body_writer->reader_matches();
        const bool late_match = matches != slot.matches_seen;
        slot.matches_seen = matches;
        if (late_match) s.late_resend[i].start(now);
        const bool repeat = s.resend[i].due(now), burst = s.late_resend[i].due(now);
        if (revised || repeat || burst) {
          ++body_resends_;
          send_body(s, static_cast<int>(i), target, k, repeat);
          if (repeat) s.resend[i].sent(now);
          if (burst) s.late_resend[i].sent(now);
        }
        wake = std::min({wake, s.resend[i].next_due(), s.late_resend[i].next_due()});
      }
      // Woken when the last control may be here, not by each one (a wake hint:
      // the timeout still bounds the wait for liveness checks and re-sends).
      if (const int waiting = static_cast<int>(s.agents.size()) - s.answered - s.dropped; waiting > 0)
        p_.wait_for_data(std::max(milliseconds(1), std::chrono::ceil<milliseconds>(wake - Clock::now())),
                         static_cast<std::uint64_t>(waiting));
    }
    return Outcome::Continue;
  }

  // ---- the target from outside (--target-from-topic) -------------------------------

  // Waits for the target sample of step k (at once without a feed). Slow is
  // waited for; silent for --target-timeout ends the run.
  Outcome await_target(int k) {
    if (!feed_) return Outcome::Continue;
    const auto start = Clock::now();
    bool told = false;
    for (;;) {
      if (housekeeping(k) == Outcome::Ended) return Outcome::Ended;
      try {
        feed_->poll();
      } catch (const BadTargetSample& e) {
        reason_ = e.what();
        spdlog::error("world: {}", reason_);
        return Outcome::Ended;
      }
      if (feed_->at(k)) {
        feed_->forget_before(k);
        return Outcome::Continue;
      }
      if (!told) heartbeat(k, true);  // the source paces itself by our status step
      told = true;
      if (Clock::now() - start >= options_.target_timeout) {
        reason_ = "no target sample for step " + std::to_string(k) + " within " +
                  std::to_string(options_.target_timeout.count()) +
                  " ms (--target-timeout): the target source on ft_target is silent or gone";
        spdlog::error("world: {}", reason_);
        return Outcome::Ended;
      }
      p_.wait_for_data(milliseconds(20));
    }
  }

  FlockMetrics metrics_now() const {
    if (!feed_) return sim_->metrics();
    return measure_flock(sim_->agents(), sim_->neighbours(), sim_->model().obstacles, feed_->at(sim_->step_index())->q);
  }

  bool waits_for_a_paused_agent(const StepState& s) const {
    for (std::size_t i = 0; i < s.agents.size(); ++i) {
      if (!s.waiting_for(static_cast<int>(i))) continue;
      const Slot& slot = slots_[s.agents[i].id];
      if (slot.local && probe(*slot.local) == Liveness::Paused) return true;
    }
    return false;
  }

  // Ends a step in which agents that run (neither dead nor paused) sent no
  // control for --stall-timeout: waiting longer would only hide a stuck run.
  Outcome stalled(const StepState& s, int k, Clock::duration quiet) {
    const Awaited who = awaited(s);
    reason_ = "step " + std::to_string(k) + " made no progress for " +
              std::to_string(std::chrono::duration_cast<std::chrono::seconds>(quiet).count()) +
              " s (--stall-timeout): " + std::to_string(who.count) + " running agent(s) sent no control (ids " +
              who.ids + "); their DDS discovery or data path is stuck";
    spdlog::error("world: {}", reason_);
    return Outcome::Ended;
  }

  // A step that takes long says whom it waits for: slow is allowed, silent is not.
  void report_waiting(const StepState& s, int k, Clock::duration waited) const {
    const Awaited who = awaited(s);
    const double seconds = std::chrono::duration<double>(waited).count();
    spdlog::info("world: step {} waits for {} agent(s) after {:.0f} s: {}", k, who.count, seconds, who.ids);
    print_line("waiting " + std::to_string(k) + " " + std::to_string(who.count) + " " +
               std::to_string(static_cast<long>(seconds)));
  }

  // The agents a step still waits for: how many, and the first 8 ids.
  struct Awaited {
    int count = 0;
    std::string ids;
  };
  static Awaited awaited(const StepState& s) {
    Awaited a;
    for (std::size_t i = 0; i < s.agents.size(); ++i) {
      if (!s.waiting_for(static_cast<int>(i))) continue;
      if (++a.count <= 8) a.ids += (a.ids.empty() ? "" : ", ") + std::to_string(s.agents[i].id);
    }
    if (a.count > 8) a.ids += ", ...";
    return a;
  }

  void judge(StepState& s, const Control& c, const ParticipantKey& sender, int k) {
    if (owners_.check(c.id, sender) == Ownership::Impostor) {
      ++rejected_;
      return impostors_.reject(c, sender);
    }
    if (c.step != static_cast<std::uint32_t>(k)) {
      // 64-bit: a control for step 2^32 - 1 must not wrap to "the last step" (a late repeat).
      if (c.step + 1ull != static_cast<std::uint64_t>(k)) return reject(c, "a control for step " + std::to_string(c.step));
      // Step k − 1: a repeat from an agent still waiting for its body or its
      // neighbours: not an answer, but a sign that it is alive.
      if (const int i = s.index_of(c.id); i >= 0) s.alive_at[i] = Clock::now();
      return;
    }
    const int i = s.index_of(c.id);
    if (i < 0) return reject(c, "a control for an id not in the flock");
    if (!s.waiting_for(i)) return;  // a repeat
    // Single-CoM's mean uses every agent's state, and consensus the
    // neighbours' estimates, which the checksum (the in-range neighbours'
    // states) does not cover: a u that differs is inexact, not forged.
    const bool covered = options_.law != Law::SingleCom && options_.law != Law::Consensus;
    switch (check_control(c, s.truth, i, s.dropped == 0, covered)) {
      case ControlVerdict::Exact: ++exact_; break;
      case ControlVerdict::Inexact: ++inexact_; break;
      case ControlVerdict::Rejected:
        if (!s.rejected_since[i]) s.rejected_since[i] = Clock::now();
        return reject(c, "a control that disagrees with the world's recomputation");
    }
    s.control[i] = c;
    ++s.answered;
    s.repaired = s.repaired || c.repaired;
  }

  void reject(const Control& c, const std::string& what) {
    ++rejected_;
    if (reported_bad_.insert(c.id).second)
      spdlog::warn("world: rejected {} (id {}, step {}, u = [{}, {}, {}]); further ones from this id are counted only",
                   what, c.id, c.step, c.u[0], c.u[1], c.u[2]);
  }


  // Drops agents whose process is gone (or, remote, silent past the deadline,
  // or sending only rejected controls); true when the step's counts changed.
  bool drop_the_dead(StepState& s) {
    bool changed = false;
    for (std::size_t i = 0; i < s.agents.size(); ++i) {
      if (!s.waiting_for(static_cast<int>(i))) continue;
      const int id = s.agents[i].id;
      const Slot& slot = slots_[id];
      std::string why;
      if (slot.local && probe(*slot.local) == Liveness::Dead) why = "its process (pid " + std::to_string(slot.pid) + ") is gone";
      // Step 0 also waits for every agent to discover its neighbours: as long as joining may take.
      // A remote agent is silent when neither its control nor a repeat of
      // its last one came within the deadline: one that waits for a silent
      // neighbour repeats its last control and so is not dropped with it.
      else if (!slot.local && Clock::now() - s.alive_at[i] >
                                  (sim_->step_index() == 0 ? options_.join_timeout : options_.agent_timeout))
        why = "no control within the deadline (remote agent)";
      else if (s.rejected_since[i] && Clock::now() - *s.rejected_since[i] > options_.reject_timeout)
        why = "it sent only rejected controls for " + std::to_string(options_.reject_timeout.count()) + " ms";
      if (why.empty()) continue;
      spdlog::warn("world: agent {} dropped at step {}: {}", id, sim_->step_index(), why);
      s.drop_reason[i] = why;
      ++s.dropped;
      changed = true;
    }
    if (!changed) return false;
    const NeighbourLists& nb = sim_->neighbours();
    for (std::size_t i = 0; i < s.agents.size(); ++i) {
      int count = 0;
      for (int j : nb.of(static_cast<int>(i))) count += s.drop_reason[j].empty();
      s.expected[i] = count;
    }
    return true;
  }

  // ---- all phases ---------------------------------------------------------------

  // Heartbeat, a foreign world on the domain, a stop request.
  Outcome housekeeping(int k) {
    if (stop_.load()) {
      reason_ = "stopped at step " + std::to_string(k);
      return Outcome::Ended;
    }
    heartbeat(k, false);
    if (sim_) take_joins();  // after the joins: later requests are refused and counted, never ignored
    foreign_.clear();
    config_reader_->take(foreign_);
    for (const auto& c : foreign_) {
      if (c.run_id == run_id_) continue;
      reason_ = "another flocktrack world (run id " + std::to_string(c.run_id) +
                ") publishes on this DDS domain; refusing to share it (give each run its own --domain)";
      spdlog::error("world: {}", reason_);
      return Outcome::Ended;
    }
    return Outcome::Continue;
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
    // A launcher that died leaves a closed pipe: the world goes on (main ignores SIGPIPE).
    std::fputs((line + "\n").c_str(), stdout);
    std::fflush(stdout);
  }

  int finish() {
    const bool completed = sim_->step_index() >= scenario_.steps;
    const double stepping_s = seconds_since(stepping_start_);
    end_run(completed ? RunPhase::Done : RunPhase::Aborted, sim_->step_index());
    io::JsonObject& extras = recorder_->summary_extras();
    extras.integer("neighbour_misses", misses_);
    extras.integers("dropped_agents", dropped_);
    extras.integer("agents_final", static_cast<std::int64_t>(sim_->agents().size()));
    if (options_.late_joins > 0) extras.integers("joined_late", joined_late_);
    extras.integer("controls_exact", exact_);
    extras.integer("controls_inexact", inexact_);
    extras.integer("controls_rejected", rejected_);
    extras.integer("controls_from_impostors", impostors_.count());
    extras.integer("body_resends", body_resends_);
    // Steps that a timed repeat completed, and the longest first-repeat
    // interval of any step: under steady loss it must stay near the healthy
    // step time, not climb to the cap (Karn's rule, backoff.hpp).
    extras.integer("repaired_steps", repaired_steps_);
    extras.number("first_repeat_ms_max", std::chrono::duration<double, std::milli>(first_repeat_max_).count());
    extras.integer("join_requests_refused", static_cast<std::int64_t>(refused_.size()));
    extras.number("join_s", std::chrono::duration<double>(stepping_start_ - run_start_).count());
    extras.number("first_step_s", first_step_s_);
    extras.number("stepping_s", stepping_s);
    extras.number("steps_per_s", sim_->step_index() / stepping_s);
    // Steady stepping rate, without step 0's discovery wait.
    extras.number("steps_per_s_after_first",
                  sim_->step_index() > 1 ? (sim_->step_index() - 1) / (stepping_s - first_step_s_) : 0.0);
    load_->write_summary(extras);
    recorder_->finish(sim_->agents(), completed, reason_, seconds_since(run_start_));
    spdlog::info("world: {} {} steps in {:.2f} s ({:.1f} steps/s), neighbour misses {}, dropped {}, controls "
                 "exact {} inexact {} rejected {}",
                 completed ? "completed" : "stopped after", sim_->step_index(), stepping_s,
                 sim_->step_index() / stepping_s, misses_, dropped_.size(), exact_, inexact_, rejected_);
    return completed ? 0 : 1;
  }

  transport::Participant& p_;
  const RunModel scenario_;
  const WorldOptions& options_;
  const std::atomic<bool>& stop_;
  const int n_;
  const std::uint64_t run_id_;

  std::unique_ptr<transport::Reader<transport::RunConfig>> config_reader_;
  std::unique_ptr<transport::Writer<transport::RunConfig>> config_writer_;
  std::unique_ptr<transport::Writer<transport::RunStatus>> status_writer_;
  std::unique_ptr<transport::Writer<transport::Assignment>> assignment_writer_;
  std::unique_ptr<transport::Reader<transport::JoinRequest>> join_reader_;
  std::unique_ptr<transport::Reader<Control>> control_reader_;
  std::unique_ptr<transport::Writer<transport::Roster>> roster_writer_;

  std::vector<Slot> slots_;  // by id
  std::map<std::uint64_t, int> tokens_;
  std::set<std::uint64_t> refused_;
  transport::IdOwners owners_;
  ImpostorControls impostors_;
  std::vector<transport::RunConfig> foreign_;
  std::vector<ParticipantKey> control_senders_;

  std::optional<Simulation> sim_;
  std::optional<io::RunRecorder> recorder_;
  std::optional<LoadAccounting> load_;
  std::optional<TargetFeed> feed_;
  transport::CountersSnapshot world_counters_;

  Clock::time_point run_start_, stepping_start_, next_heartbeat_;
  HealthyStepTime step_time_;
  double first_step_s_ = 0.0;
  std::string reason_;
  std::int64_t misses_ = 0, exact_ = 0, inexact_ = 0, rejected_ = 0, body_resends_ = 0, repaired_steps_ = 0;
  Backoff::Duration first_repeat_max_{0};
  std::vector<int> dropped_, joined_late_;
  std::set<int> reported_bad_;
};

}  // namespace

WorldNode::WorldNode(transport::Participant& participant, const RunModel& scenario, WorldOptions options)
    : participant_(participant), scenario_(scenario), options_(std::move(options)) {}

int WorldNode::run(const std::atomic<bool>& stop) { return WorldSession(participant_, scenario_, options_, stop).run(); }

}  // namespace flocktrack::world
