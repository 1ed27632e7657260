#include "flocktrack/agent/agent_node.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <optional>
#include <random>
#include <set>

#include "flocktrack/agent/neighbour_inbox.hpp"
#include "flocktrack/agent/renewal.hpp"
#include "flocktrack/agent/state_exchange.hpp"
#include "flocktrack/common/backoff.hpp"
#include "flocktrack/common/com_consensus.hpp"
#include "flocktrack/common/control_law.hpp"
#include "flocktrack/common/flocking.hpp"
#include "flocktrack/io/scenario.hpp"
#include "flocktrack/transport/messages.hpp"
#include "node_support.hpp"

namespace flocktrack::agent {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;
using transport::Body;
using transport::Control;
using transport::NeighbourState;
using transport::Ownership;
using transport::ParticipantKey;
using transport::RunPhase;
using transport::RunStatus;

// How a wait ended. Ended: the world completed the run or we were asked to
// stop (exit 0). Failed: `Session::failure_` says why, e.g. the world
// aborted the run (exit 1).
enum class Wait { Ready, Ended, Failed };

class Session {
 public:
  Session(transport::Participant& p, const AgentOptions& options, const std::atomic<bool>& stop)
      : p_(p), options_(options), stop_(stop), repeat_(options.repeat_first, options.repeat_cap) {}

  int run() {
    Wait w = receive_config();
    if (w == Wait::Ready) w = join();
    // k_ after await_body: a late joiner's first body is of the step it joins at.
    for (std::uint32_t k = 0; w == Wait::Ready; k = k_ + 1) {
      w = await_body(k);
      if (w != Wait::Ready) break;
      publish_state();
      w = gather();
      if (w == Wait::Ready) send_control();
    }
    if (w == Wait::Failed) {
      spdlog::error("agent {}{}: {}", getpid(), id_ >= 0 ? " (id " + std::to_string(id_) + ")" : "", failure_);
      return 1;
    }
    if (stop_.load()) spdlog::info("agent {}: stopping on request", getpid());
    return 0;
  }

 private:
  // ---- phases -----------------------------------------------------------------

  Wait receive_config() {
    config_reader_ = p_.create_reader<transport::RunConfig>();
    status_reader_ = p_.create_reader<RunStatus>();
    assignment_reader_ = p_.create_reader<transport::Assignment>();
    join_writer_ = p_.create_writer<transport::JoinRequest>();
    control_writer_ = p_.create_writer<Control>();
    std::vector<transport::RunConfig> configs;
    std::vector<ParticipantKey> senders;
    const Wait w = wait_until([&] { return config_reader_->take(configs, &senders) > 0 || !configs.empty(); },
                              Clock::now() + options_.join_timeout, "the world's run configuration");
    if (w != Wait::Ready) return w;
    for (const auto& c : configs)
      if (c.run_id != configs.front().run_id)
        return fail("two worlds on this domain (run ids " + std::to_string(configs.front().run_id) + " and " +
                    std::to_string(c.run_id) + "): use a domain of your own");
    config_ = configs.front();
    world_ = senders.front();  // the world: our id and the roster count only from it
    try {
      scenario_ = io::parse_scenario(config_.scenario_text, ".", io::TargetLoading::Skip);
    } catch (const std::exception& e) {
      return fail(std::string("the world sent a scenario that does not parse: ") + e.what());
    }
    const auto law = parse_law(config_.law);
    if (!law) return fail("the world sent an unknown law '" + config_.law + "'");
    law_ = *law;
    model_ = scenario_.model(law_);
    return Wait::Ready;
  }

  Wait join() {
    token_ = random_token();
    join_writer_->write({token_, static_cast<std::int32_t>(getpid()), host_name()});
    const Wait w = wait_until([&] { return id_ >= 0; }, Clock::now() + options_.join_timeout, "an id from the world");
    if (w == Wait::Ended && !stop_.load())
      return fail("the run ended before this agent got an id (the world's " + std::to_string(config_.agents) +
                  " slots were taken)");
    if (w != Wait::Ready) return w;
    // Done with the assignments: a reader left matched to the world's
    // reliable assignment writer drew a heartbeat and acknowledgement storm
    // through the whole join (~25,000 heartbeats a second at 120 agents,
    // two thirds of the join's CPU). A drop is told by the world's step instead
    // (take_all).
    assignment_reader_.reset();
    spdlog::info("agent {}: joined as id {} ({} law, {} agents)", getpid(), id_, config_.law, config_.agents);
    // My body alone: a subtopic per agent, so discovery never shows me the others' body writers.
    body_reader_ = p_.create_reader<Body>({}, transport::body_subtopic(id_));
    CellScheme cells = options_.cells;
    cells.dimensions = scenario_.dimensions;
    everyone_ = law_ == Law::SingleCom;  // Single-CoM hears all agents, on purpose
    exchange_.emplace(p_, scenario_.params.r, cells, everyone_, world_, config_.run_id, config_.agents);
    inbox_.emplace(id_, static_cast<std::int32_t>(config_.agents));
    last_load_ = p_.counters().snapshot();
    return Wait::Ready;
  }

  Wait await_body(std::uint32_t k) {
    k_ = k;
    have_body_ = false;
    inbox_->set_step(k);
    // A body can be missing only once the world is on step k: before that
    // the wait is the world's (it waits for another agent's control), and a
    // renewal would only add discovery load to a machine already slow
    // enough to make that wait (docs/lockstep-ladder.md, row 24). So the
    // renewal's clock starts when the world's status says step k.
    std::optional<Renewal> renewal;
    const Wait w = wait_until(
        [&] {
          if (have_body_) return true;
          if (k == 0 || world_step_ < k) return false;
          if (!renewal) renewal.emplace(Clock::now());
          if (renewal->due(Clock::now())) {  // as in gather(): a match that never completed
            spdlog::warn("agent {}: step {}: renewing the body reader (no body yet)", id_, k);
            body_reader_ = p_.create_reader<Body>({}, transport::body_subtopic(id_));
          }
          return false;
        },
        Clock::time_point::max(), "the body of step " + std::to_string(k));
    if (w != Wait::Ready) return w;
    inbox_->set_step(k_);  // k, or a late joiner's first step
    return Wait::Ready;
  }

  void publish_state() {
    self_ = {id_, to_vec(body_.q), to_vec(body_.p)};
    // Cells in the flock's own frame (origin at its centre of mass, which
    // the world sends every agent of step k alike): distances are
    // translation-invariant, and agents move little relative to the flock,
    // so they change cells (and so DDS endpoints) far less often than in
    // absolute coordinates or in the target's frame (docs/lockstep-ladder.md).
    exchange_->follow(self_.q - to_vec(body_.cell_origin));
    state_ = {id_, k_, body_.q, body_.p};
    if (law_ == Law::Consensus) share_consensus();
    state_.repeat = false;
    exchange_->publish(state_);
    published_ = true;
    state_burst_ = {};  // the burst re-sent the last step's state; this one was just sent to every match
    restart_repeats();
  }

  Wait gather() {
    auto next_report = Clock::now() + std::chrono::seconds(5);
    Renewal renewal = Renewal::for_states(k_, Clock::now());  // step 0: every 5 minutes (renewal.hpp)
    const Wait w = wait_until(
        [&] {
          if (complete()) return true;
          const auto now = Clock::now();
          if (now >= next_report) {
            spdlog::warn("agent {}: step {}: {} of {} neighbour states so far (alive {}, heard {})", id_, k_,
                         neighbours_.size(), body_.expected_neighbours, body_.alive, everyone_states_.size());
            next_report = now + std::chrono::seconds(5);
          }
          if (renewal.due(now)) {
            // Repeats cannot cross a match that never completed (seen once
            // in 270,000 agent-steps through the discovery server): fresh
            // readers are announced afresh, and writers re-send on the match.
            spdlog::warn("agent {}: step {}: renewing the state readers ({} of {} neighbour states)", id_, k_,
                         neighbours_.size(), body_.expected_neighbours);
            exchange_->renew();
          }
          return false;
        },
        Clock::time_point::max(), "neighbour states");
    if (w == Wait::Ready) collect(neighbours_, everyone_states_);
    return w;
  }

  void send_control() {
    const TargetState target{to_vec(body_.target_q), to_vec(body_.target_p)};
    CentreOfMass com;
    if (everyone_) {
      everyone_states_.push_back(self_);
      std::sort(everyone_states_.begin(), everyone_states_.end(),
                [](const AgentState& a, const AgentState& b) { return a.id < b.id; });
      com = flock_centre_of_mass(everyone_states_);
    }
    ControlInput in{self_, neighbours_, model_.obstacles, target, everyone_ ? &com : nullptr};
    if (law_ == Law::Consensus) in.com_estimate = &refine_consensus();
    const Vec u = control(law_, in, model_.params, model_.gains);

    const auto now_load = p_.counters().snapshot();
    const auto delta = now_load - last_load_;
    last_load_ = now_load;
    control_ = {};
    control_.id = id_;
    control_.step = k_;
    control_.u = to_vec3(u);
    control_.neighbour_count = static_cast<std::int32_t>(neighbours_.size());
    control_.neighbour_checksum = neighbour_checksum(neighbours_);
    control_.load.state_rx_samples = rx_states_;
    control_.load.state_rx_in_range = static_cast<std::uint32_t>(neighbours_.size());
    control_.load.rx_bytes = delta.total().bytes_received;
    control_.load.tx_samples = static_cast<std::uint32_t>(delta.total().samples_sent);
    control_.load.tx_bytes = delta.total().bytes_sent;
    control_.load.discovery_events = static_cast<std::uint32_t>(delta.discovery_events + delta.partition_changes);
    control_.load.rejected_samples = rejected_;
    control_.repaired = inputs_repaired();
    rx_states_ = 0;
    rejected_ = 0;
    control_writer_->write(control_);
    any_control_ = true;
    restart_repeats();
  }

  // ---- the barrier ------------------------------------------------------------

  // Step-k neighbours within r (ascending id) and, for Single-CoM, everyone.
  // Law consensus (com_consensus.hpp): z_i(k) and d_i(k) ride in the state;
  // d_i(k) is the world's true |N_i(k)|, the count the barrier waits for.
  void share_consensus() {
    share_.z = have_estimate_ ? consensus_prediction(self_, estimated_at_, estimate_) : consensus_start(self_);
    share_.degree = body_.expected_neighbours;
    state_.estimate_q = to_vec3(share_.z.q);
    state_.estimate_p = to_vec3(share_.z.p);
    state_.degree = share_.degree;
  }

  // x_i(k) from the α-neighbours' shares, in ascending id order as neighbours_.
  // A share not finite or with an impossible degree (a neighbour is within r
  // of it) is left out: the control is then not the world's, and inexact.
  const CentreOfMass& refine_consensus() {
    heard_.clear();
    for (const AgentState& nb : neighbours_) {
      const NeighbourState& s = inbox_->current().at(nb.id);
      const ConsensusShare share{{to_vec(s.estimate_q), to_vec(s.estimate_p)}, s.degree};
      if (!share.z.q.allFinite() || !share.z.p.allFinite() || share.degree < 1) continue;
      heard_.push_back(share);
    }
    estimate_ = consensus_refine(share_, heard_);
    estimated_at_ = self_;
    have_estimate_ = true;
    return estimate_;
  }

  // Whether this step's exchange waited for a timed repeat: our body, or a
  // neighbour state we use, first came as one (the world then leaves the
  // step out of its healthy step time).
  bool inputs_repaired() const {
    if (body_first_repeat_) return true;
    const auto& held = inbox_->current();
    if (everyone_) return std::any_of(held.begin(), held.end(), [](const auto& kv) { return kv.second.repeat; });
    return std::any_of(neighbours_.begin(), neighbours_.end(),
                       [&](const AgentState& nb) { return held.at(nb.id).repeat; });
  }

  void collect(std::vector<AgentState>& in_range, std::vector<AgentState>& all) const {
    in_range.clear();
    all.clear();
    for (const auto& [sender, s] : inbox_->current()) {
      const AgentState a{sender, to_vec(s.q), to_vec(s.p)};
      all.push_back(a);
      if (within_range(self_.q, a.q, model_.params.r)) in_range.push_back(a);
    }
  }

  // Whether every state of the step is here; if not, `missing_` says how
  // many more samples must arrive at the least.
  bool complete() {
    collect(neighbours_, everyone_states_);
    int missing = body_.expected_neighbours - static_cast<int>(neighbours_.size());
    if (everyone_) missing = std::max(missing, body_.alive - 1 - static_cast<int>(everyone_states_.size()));
    missing_ = std::max(missing, 0);
    return missing_ == 0;
  }

  // ---- receiving ----------------------------------------------------------------

  // Takes whatever arrived on every topic; returns Ended/Failed when the run
  // is over for us.
  Wait take_all() {
    if (const Wait w = take_statuses(); w != Wait::Ready) return w;
    if (ended_ || stop_.load()) return Wait::Ended;
    take_assignments();
    if (const Wait w = take_bodies(); w != Wait::Ready) return w;
    // No state before the roster: until it comes they wait in the readers.
    if (exchange_ && exchange_->update_roster()) take_states();
    return Wait::Ready;
  }

  Wait take_statuses() {
    statuses_.clear();
    status_senders_.clear();
    status_reader_->take(statuses_, &status_senders_);
    for (std::size_t i = 0; i < statuses_.size(); ++i) {
      const RunStatus& s = statuses_[i];
      if (config_.run_id == 0) continue;  // not joined to a run yet (the world heartbeats anyway)
      if (s.run_id != config_.run_id) {
        if (foreign_runs_.insert(s.run_id).second)
          spdlog::warn("agent {}: ignored a run status of another run (id {})", getpid(), s.run_id);
        continue;
      }
      if (status_senders_[i] != world_) {  // the run's id is public (ft_config): the sender is what counts
        if (!warned_forged_status_)
          spdlog::warn("agent {}: ignored a run status of this run from participant {}, which is not the world",
                       getpid(), transport::key_text(status_senders_[i]));
        warned_forged_status_ = true;
        continue;
      }
      world_seen_ = Clock::now();
      if (s.phase == RunPhase::Running) world_step_ = std::max(world_step_, s.step);
      if (s.phase == RunPhase::Aborted && !stop_.load())  // a run that did not complete is no success
        return fail("the world aborted the run" + (s.reason.empty() ? std::string() : ": " + s.reason));
      // In lock-step the world cannot pass step k_ + 1 (or end) without this
      // agent's control of step k_ unless it dropped this agent.
      // (Before its first body an agent that joins late is behind the world's step.)
      if (id_ >= 0 && any_body_ && (s.step > k_ + 1 || (s.phase == RunPhase::Done && s.step > k_)))
        return fail("the world dropped this agent at step " + std::to_string(k_) + " (it went on to step " +
                    std::to_string(s.step) + " without it); exiting");
      if (s.phase != RunPhase::Running) ended_ = true;
    }
    return Wait::Ready;
  }

  void take_assignments() {
    if (!assignment_reader_) return;
    take_from(*assignment_reader_, world_, assignments_, senders_);
    for (const transport::Assignment& a : assignments_)
      if (a.token == token_) id_ = a.id;
  }

  Wait take_bodies() {
    if (!body_reader_) return Wait::Ready;
    take_from(*body_reader_, world_, bodies_, senders_);  // only the world moves us
    for (const Body& b : bodies_) {
      // Repeats of older steps; the first body may be of any step (a late joiner's).
      if (b.id != id_ || (any_body_ && b.step != k_)) continue;
      // A body the world cannot have sent: a huge expected_neighbours would wait forever.
      if (!plausible(b.q) || !plausible(b.p) || !plausible(b.target_q) || !plausible(b.target_p) ||
          !plausible(b.cell_origin) || b.expected_neighbours < 0 ||
          b.expected_neighbours >= static_cast<std::int32_t>(config_.agents) || b.alive < 1 ||
          b.alive > static_cast<std::int32_t>(config_.agents))
        return fail("the world sent an implausible body (step " + std::to_string(b.step) + ")");
      world_seen_ = Clock::now();
      // A second Body(k) is a repeat, or a revision after a neighbour was dropped.
      if (!have_body_) body_first_repeat_ = b.repeat;
      body_ = b;
      have_body_ = true;
      if (!any_body_ && b.step != k_) spdlog::info("agent {}: joins the running flock at step {}", id_, b.step);
      k_ = b.step;
      any_body_ = true;
    }
    return Wait::Ready;
  }

  void take_states() {
    incoming_.clear();
    refused_.clear();
    exchange_->take(incoming_, refused_);
    for (const RefusedState& r : refused_) refuse(r);
    for (const NeighbourState& s : incoming_) {
      if (s.id == id_) continue;  // our own sample, delivered inside this process: no traffic
      // The load counts distinct states (what range-limited discovery
      // delivers); repeats show in the bytes received and in the senders'
      // samples sent.
      const Offer verdict = inbox_->offer(s);
      if (verdict == Offer::Kept) ++rx_states_;
      if (verdict == Offer::Kept || verdict == Offer::Duplicate || verdict == Offer::Repeat) continue;
      ++rx_states_;
      ++rejected_;
      if (reported_bad_.insert(s.id).second)
        spdlog::warn("agent {}: rejected a state from sender id {} for step {} at step {} ({})", id_, s.id, s.step, k_,
                     verdict == Offer::Implausible ? "NaN, inf or absurd values"
                     : verdict == Offer::OutOfStep ? "not the current or next step"
                                                   : "conflicts with the state already received");
    }
  }

  // A state not from its id's holder: counted, logged once per sender.
  void refuse(const RefusedState& r) {
    ++rx_states_;
    ++rejected_;
    if (refused_senders_.insert(r.sender).second)
      spdlog::warn("agent {}: rejected a state for id {} (step {}) from participant {}: {}; further ones from it are "
                   "counted only",
                   id_, r.state.id, r.state.step, transport::key_text(r.sender),
                   r.why == Ownership::Impostor ? "the world gave that id to another participant"
                                                : "the world gave that id to no one");
  }

  // ---- repeats ------------------------------------------------------------------

  // After as long as the world waits before its own first repeat (within
  // our bounds): it measures the healthy step time where every step is seen
  // whole, and leaves out the steps a repeat completed (backoff.hpp).
  void restart_repeats() {
    const Backoff::Duration first =
        std::clamp<Backoff::Duration>(Backoff::Duration(body_.first_repeat_us), options_.repeat_first,
                                      std::max(options_.repeat_first, options_.repeat_cap));
    repeat_ = Backoff(first, options_.repeat_cap);
    repeat_.restart(Clock::now());
  }

  // Until the next body arrives, step k is open: our neighbours may still
  // need our state, and the world our control. A reader that matched after
  // we wrote gets it in a short burst; a lost sample at the next repeat.
  void repeat_if_due() {
    if (!published_) return;
    const auto now = Clock::now();
    if (const std::uint64_t m = exchange_->reader_matches(); m != state_matches_seen_) {
      state_matches_seen_ = m;
      state_burst_.start(now);
    }
    if (const std::uint64_t m = control_writer_->reader_matches(); m != control_matches_seen_) {
      control_matches_seen_ = m;
      control_burst_.start(now);
    }
    const bool repeat = repeat_.due(now);
    if (repeat) repeat_.sent(now);
    if (repeat || state_burst_.due(now)) {
      state_.repeat = repeat;
      exchange_->publish(state_);
      if (state_burst_.due(now)) state_burst_.sent(now);
    }
    // The last control, also while step k's is not computed yet (it is then
    // step k - 1's): the world takes its repeat as a sign that we are alive
    // and waiting, not gone, and so does not drop us with a silent neighbour.
    if (any_control_ && (repeat || control_burst_.due(now))) {
      control_.repaired = control_.repaired || repeat;
      control_writer_->write(control_);
      if (control_burst_.due(now)) control_burst_.sent(now);
    }
  }

  Clock::time_point next_repeat() const {
    return std::min({repeat_.next_due(), state_burst_.next_due(), any_control_ ? control_burst_.next_due() : Clock::time_point::max()});
  }

  // ---- waiting ------------------------------------------------------------------

  template <class Ready>
  Wait wait_until(Ready ready, Clock::time_point deadline, const std::string& what) {
    for (;;) {
      if (const Wait w = take_all(); w != Wait::Ready) return w;
      if (ready()) return Wait::Ready;
      repeat_if_due();
      const auto now = Clock::now();
      if (now >= deadline)
        return fail("timed out after " + std::to_string(options_.join_timeout.count()) + " ms waiting for " + what);
      // Silence counts only while we run: after a pause (SIGSTOP, a starved
      // CPU) the world's heartbeats may still be on their way to us.
      if (now - last_awake_ > options_.world_timeout / 4) world_seen_ = now;
      last_awake_ = now;
      // From the first body on: before it, joining and discovery may keep
      // the world's heartbeat from us for long (join_timeout governs then).
      if (k_ > 0 && now - world_seen_ > options_.world_timeout)
        return fail("no sign of the world for " + std::to_string(options_.world_timeout.count()) +
                    " ms while waiting for " + what + ": it is gone");
      auto wake = std::min(deadline, now + milliseconds(100));
      if (published_) wake = std::min(wake, next_repeat());
      p_.wait_for_data(std::max(milliseconds(1), std::chrono::ceil<milliseconds>(wake - now)),
                       static_cast<std::uint64_t>(std::max(missing_, 1)));
      missing_ = 1;
    }
  }

  Wait fail(std::string why) {
    failure_ = std::move(why);
    return Wait::Failed;
  }

  transport::Participant& p_;
  const AgentOptions& options_;
  const std::atomic<bool>& stop_;

  std::unique_ptr<transport::Reader<transport::RunConfig>> config_reader_;
  std::unique_ptr<transport::Reader<RunStatus>> status_reader_;
  std::unique_ptr<transport::Reader<transport::Assignment>> assignment_reader_;
  std::unique_ptr<transport::Writer<transport::JoinRequest>> join_writer_;
  std::unique_ptr<transport::Writer<Control>> control_writer_;
  std::unique_ptr<transport::Reader<Body>> body_reader_;
  std::optional<StateExchange> exchange_;
  std::optional<NeighbourInbox> inbox_;

  transport::RunConfig config_;
  RunModel scenario_;
  Law law_ = Law::MultiCom;
  FlockModel model_;
  bool everyone_ = false;
  std::uint64_t token_ = 0;
  std::int32_t id_ = -1;
  std::uint32_t k_ = 0;
  ParticipantKey world_{};

  Body body_;
  bool have_body_ = false;
  bool any_body_ = false;  // a body came this run: from then on k_ is the world's step
  AgentState self_;
  NeighbourState state_;
  Control control_;
  bool any_control_ = false;  // control_ holds a control we sent (step k's or, while gathering, k - 1's)
  bool published_ = false;  // a state was published: repeats may be due
  std::uint64_t state_matches_seen_ = 0, control_matches_seen_ = 0;
  std::vector<AgentState> neighbours_, everyone_states_;
  int missing_ = 1;  // samples the current wait needs at the least (a wake hint only)
  // law consensus: this agent's share, estimate x_i and the state it was made at
  ConsensusShare share_;
  std::vector<ConsensusShare> heard_;
  CentreOfMass estimate_;
  AgentState estimated_at_;
  bool have_estimate_ = false;

  bool ended_ = false;
  Clock::time_point world_seen_ = Clock::now();
  Clock::time_point last_awake_ = Clock::now();
  bool body_first_repeat_ = false;  // this step's body first came as a timed re-send
  Backoff repeat_;
  LateMatchResend state_burst_, control_burst_;
  std::string failure_;

  std::vector<RunStatus> statuses_;
  std::vector<transport::Assignment> assignments_;
  std::vector<ParticipantKey> status_senders_, senders_;
  bool warned_forged_status_ = false;
  std::uint32_t world_step_ = 0;  // the highest step the world's status has named
  std::vector<RefusedState> refused_;
  std::set<ParticipantKey> refused_senders_;
  std::vector<Body> bodies_;
  std::vector<NeighbourState> incoming_;
  std::set<std::uint64_t> foreign_runs_;
  std::set<int> reported_bad_;
  std::uint32_t rx_states_ = 0, rejected_ = 0;
  transport::CountersSnapshot last_load_;
};

}  // namespace

AgentNode::AgentNode(transport::Participant& participant, AgentOptions options)
    : participant_(participant), options_(options) {}

int AgentNode::run(const std::atomic<bool>& stop) {
  try {
    return Session(participant_, options_, stop).run();
  } catch (const std::exception& e) {
    spdlog::error("agent {}: {}", getpid(), e.what());
    return 1;
  }
}

}  // namespace flocktrack::agent
