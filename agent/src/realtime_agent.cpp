#include "flocktrack/agent/realtime_agent.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>
#include <random>
#include <set>

#include "flocktrack/agent/fresh_states.hpp"
#include "flocktrack/agent/neighbour_inbox.hpp"
#include "flocktrack/agent/state_exchange.hpp"
#include "flocktrack/common/age_histogram.hpp"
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

enum class Wait { Ready, Ended, Failed };

class RealtimeSession {
 public:
  RealtimeSession(transport::Participant& p, const AgentOptions& options, const RealtimeAgentOptions& rt,
                  const std::atomic<bool>& stop)
      : p_(p), options_(options), rt_(rt), stop_(stop),
        half_period_(std::chrono::duration_cast<Clock::duration>(
            std::chrono::duration<double>(0.5 / (rt.control_hz * rt.time_scale)))) {}

  int run() {
    Wait w = receive_config();
    if (w == Wait::Ready) w = join();
    if (w == Wait::Ready) w = loop();
    write_stats();
    if (w == Wait::Failed) {
      spdlog::error("agent {}{}: {}", getpid(), id_ >= 0 ? " (id " + std::to_string(id_) + ")" : "", failure_);
      return 1;
    }
    return 0;
  }

 private:
  // ---- joining (as in lock-step) ---------------------------------------------------

  Wait receive_config() {
    config_reader_ = p_.create_reader<transport::RunConfig>();
    status_reader_ = p_.create_reader<RunStatus>();
    assignment_reader_ = p_.create_reader<transport::Assignment>();
    join_writer_ = p_.create_writer<transport::JoinRequest>();
    control_writer_ = p_.create_writer<Control>();
    std::vector<transport::RunConfig> configs;
    std::vector<ParticipantKey> senders;
    const auto deadline = Clock::now() + options_.join_timeout;
    while (config_reader_->take(configs, &senders) == 0 && configs.empty()) {
      if (stop_.load()) return Wait::Ended;
      if (Clock::now() >= deadline) return fail("timed out waiting for the world's run configuration");
      p_.wait_for_data(milliseconds(100));
    }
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
    const auto deadline = Clock::now() + options_.join_timeout;
    while (id_ < 0) {
      if (const Wait w = take_all(); w != Wait::Ready) {
        if (w == Wait::Ended && !stop_.load()) return fail("the run ended before this agent got an id");
        return w;
      }
      if (Clock::now() >= deadline) return fail("timed out waiting for an id from the world");
      p_.wait_for_data(milliseconds(100));
    }
    spdlog::info("agent {}: joined as id {} (real-time, {} law, {} agents, {} Hz, time scale {})", getpid(), id_,
                 config_.law, config_.agents, rt_.control_hz, rt_.time_scale);
    // Only our own Assignment was of use, and 120 open readers drew the
    // world's writer into a repair exchange that crowded out the controls: a
    // drop is told by the roster from now on (take_all).
    assignment_reader_.reset();
    body_reader_ = p_.create_reader<Body>({}, transport::body_subtopic(id_));
    CellScheme cells = options_.cells;
    cells.dimensions = scenario_.dimensions;
    everyone_ = law_ == Law::SingleCom;
    // Late joiners take ids past the flock's size: the bound is the scenario's.
    exchange_.emplace(p_, scenario_.params.r, cells, everyone_, world_, config_.run_id,
                      static_cast<int>(io::kMaxAgents));
    fresh_.emplace(id_);
    body_at_ = Clock::now();  // the 2 s without a body (loop) count from here
    last_load_ = p_.counters().snapshot();
    return Wait::Ready;
  }

  // ---- the real-time loop ------------------------------------------------------------

  Wait loop() {
    for (;;) {
      if (const Wait w = take_all(); w != Wait::Ready) return w;
      const auto now = Clock::now();
      if (new_body_) {
        new_body_ = false;
        if (control_due_) ++controls_skipped_;  // a body came before we acted on the last: one control answers both
        publish_state(now);
      }
      if (control_due_ && now >= *control_due_) {
        control_due_.reset();
        send_control(Clock::now());
      }
      // Silence counts only while we run (see agent_node.cpp).
      if (now - last_awake_ > options_.world_timeout / 4) world_seen_ = now;
      last_awake_ = now;
      if (have_body_ && now - world_seen_ > options_.world_timeout)
        return fail("no sign of the world for " + std::to_string(options_.world_timeout.count()) + " ms: it is gone");
      // No body for long while the world heartbeats: a match that never
      // completed (seen with Fast DDS under --delay, where some agents never
      // got a first body). Counted from the roster, which the world sends
      // when the flock is complete and its clock starts: before that no body
      // is missing, and renewals while 120 agents join were discovery load
      // when the machine had least to spare. Without a roster for 30 s the
      // roster's own reader may be the match that failed: renew then too.
      const auto quiet_since = flock_complete_at_ ? std::max(body_at_, *flock_complete_at_) : body_at_;
      const auto quiet_limit = flock_complete_at_ ? std::chrono::seconds(2) : std::chrono::seconds(30);
      if (now - quiet_since > quiet_limit && now >= next_renewal_) {
        spdlog::warn("agent {}: no body for {} s, renewing the body reader", id_, quiet_limit.count());
        ++body_reader_renewals_;
        body_reader_ = p_.create_reader<Body>({}, transport::body_subtopic(id_));
        next_renewal_ = now + std::chrono::seconds(4);
      }
      auto wake = now + milliseconds(100);
      if (control_due_) wake = std::min(wake, *control_due_);
      p_.wait_for_data(std::max(milliseconds(1), std::chrono::ceil<milliseconds>(wake - Clock::now())));
    }
  }

  void publish_state(Clock::time_point now) {
    body_at_ = now;
    self_ = {id_, to_vec(body_.q), to_vec(body_.p)};
    exchange_->follow(self_.q - to_vec(body_.cell_origin));  // cells in the flock's frame, as in lock-step
    NeighbourState state{id_, body_.step, body_.q, body_.p};
    if (law_ == Law::Consensus) {
      // z_i and d_i as in lock-step, but d_i is the count of states we used
      // last time: in real time no one tells an agent its true |N_i|.
      share_.z = have_estimate_ ? consensus_prediction(self_, estimated_at_, estimate_) : consensus_start(self_);
      share_.degree = static_cast<std::int32_t>(neighbours_.size());
      state.estimate_q = to_vec3(share_.z.q);
      state.estimate_p = to_vec3(share_.z.p);
      state.degree = share_.degree;
    }
    exchange_->publish(state);
    // A control already due keeps its time and answers this newer body: were
    // each body to push it back, an agent that wakes less often than bodies
    // come (a starved CPU, a world catching up) would never send one, and the
    // world would drop it (seen under --delay on a loaded machine).
    if (!control_due_) control_due_ = now + half_period_;
  }

  void send_control(Clock::time_point now) {
    select_fresh_states(now);
    const Vec u = compute_u();
    control_writer_->write(control_message(u));
    ++controls_sent_;
  }

  // The newest state of each sender no older than --max-state-age (in our
  // estimate of the world's simulated time now): neighbours_ within r and,
  // for Single-CoM, everyone_states_.
  void select_fresh_states(Clock::time_point now) {
    const double now_t = body_.t + std::chrono::duration<double>(now - body_at_).count() * rt_.time_scale;
    const double dt = scenario_.dt;
    const double max_age_s = rt_.max_state_age_ms / 1000.0;
    const double oldest = std::floor((now_t - max_age_s) / dt);
    if (oldest > 0) fresh_->forget_before(static_cast<std::uint32_t>(oldest));
    neighbours_.clear();
    everyone_states_.clear();
    for (const auto& [sender, s] : fresh_->newest()) {
      const double age_s = now_t - s.step * dt;
      if (age_s > max_age_s) continue;
      const AgentState a{sender, to_vec(s.q), to_vec(s.p)};
      const bool in_range = within_range(self_.q, a.q, model_.params.r);
      if (in_range) neighbours_.push_back(a);
      if (everyone_) everyone_states_.push_back(a);
      if (in_range || everyone_) state_age_.add(age_s * 1000.0);
    }
  }

  // u_i from the selected states (common/'s control law).
  Vec compute_u() {
    const TargetState target{to_vec(body_.target_q), to_vec(body_.target_p)};
    CentreOfMass com;
    if (everyone_) {
      everyone_states_.push_back(self_);
      std::sort(everyone_states_.begin(), everyone_states_.end(),
                [](const AgentState& a, const AgentState& b) { return a.id < b.id; });
      com = flock_centre_of_mass(everyone_states_);
    }
    ControlInput in{self_, neighbours_, model_.obstacles, target, everyone_ ? &com : nullptr};
    if (law_ == Law::Consensus) {
      heard_.clear();
      for (const AgentState& nb : neighbours_) {
        const NeighbourState& s = fresh_->newest().at(nb.id);
        heard_.push_back({{to_vec(s.estimate_q), to_vec(s.estimate_p)}, s.degree});
      }
      estimate_ = consensus_refine(share_, heard_);
      estimated_at_ = self_;
      have_estimate_ = true;
      in.com_estimate = &estimate_;
    }
    return control(law_, in, model_.params, model_.gains);
  }

  // The Control sample: u, the states it used, and the load since the last one.
  Control control_message(const Vec& u) {
    const auto now_load = p_.counters().snapshot();
    const auto delta = now_load - last_load_;
    last_load_ = now_load;
    Control c;
    c.id = id_;
    c.step = body_.step;  // the body it answers: the world measures the control's age from it
    c.u = to_vec3(u);
    c.neighbour_count = static_cast<std::int32_t>(neighbours_.size());
    c.neighbour_checksum = neighbour_checksum(neighbours_);
    c.load.state_rx_samples = rx_states_;
    c.load.state_rx_in_range = static_cast<std::uint32_t>(neighbours_.size());
    c.load.rx_bytes = delta.total().bytes_received;
    c.load.tx_samples = static_cast<std::uint32_t>(delta.total().samples_sent);
    c.load.tx_bytes = delta.total().bytes_sent;
    c.load.discovery_events = static_cast<std::uint32_t>(delta.discovery_events + delta.partition_changes);
    c.load.rejected_samples = rejected_;
    rx_states_ = 0;
    rejected_ = 0;
    return c;
  }

  // ---- receiving -----------------------------------------------------------------------

  Wait take_all() {
    take_from(*status_reader_, world_, statuses_, senders_);
    for (const RunStatus& s : statuses_) {
      if (config_.run_id == 0 || s.run_id != config_.run_id) continue;
      world_seen_ = Clock::now();
      if (s.phase != RunPhase::Running) ended_ = true;
    }
    if (ended_ || stop_.load()) return Wait::Ended;

    if (assignment_reader_) {
      take_from(*assignment_reader_, world_, assignments_, senders_);
      for (const transport::Assignment& a : assignments_)
        if (a.token == token_) id_ = a.id;
    }
    if (body_reader_) {
      take_from(*body_reader_, world_, bodies_, senders_);  // only the world moves us
      for (const Body& b : bodies_) {
        if (b.id != id_ || (have_body_ && b.step <= body_.step)) continue;  // late or repeated
        if (!plausible(b.q) || !plausible(b.p) || !plausible(b.cell_origin))
          return fail("the world sent an implausible body");
        world_seen_ = Clock::now();
        body_ = b;
        have_body_ = new_body_ = true;
      }
    }
    if (exchange_) {
      if (exchange_->update_roster() && !flock_complete_at_) flock_complete_at_ = Clock::now();
      if (exchange_->revoked(id_, p_.key()))
        return fail("the world dropped this agent at its step " + std::to_string(body_.step) + "; exiting");
      incoming_.clear();
      refused_.clear();
      exchange_->take(incoming_, refused_);
      for (const RefusedState& r : refused_) refuse(r);
      for (const NeighbourState& s : incoming_) {
        if (s.id == id_) continue;
        ++rx_states_;
        const Fresh verdict = fresh_->offer(s);
        if (verdict != Fresh::Implausible) continue;
        ++rejected_;
        if (reported_bad_.insert(s.id).second)
          spdlog::warn("agent {}: rejected a state from sender id {} (NaN, inf or absurd values)", id_, s.id);
      }
    }
    return Wait::Ready;
  }

  // A state for another participant's id: counted, logged once per sender. An
  // id the roster does not give yet is a late joiner we have not heard of:
  // left out until the world's next roster names it.
  void refuse(const RefusedState& r) {
    if (r.why != Ownership::Impostor) return;
    ++rx_states_;
    ++rejected_;
    if (refused_senders_.insert(r.sender).second)
      spdlog::warn("agent {}: rejected a state for id {} from participant {}: the world gave that id to another "
                   "participant; further ones from it are counted only",
                   id_, r.state.id, transport::key_text(r.sender));
  }

  void write_stats() const {
    if (!rt_.stats) return;
    const auto tmp = rt_.stats->string() + ".tmp";
    {
      std::ofstream out(tmp);
      out << "id " << id_ << "\ncontrols_sent " << controls_sent_ << "\ncontrols_skipped " << controls_skipped_
          << "\nbody_reader_renewals " << body_reader_renewals_ << "\n";
      for (const auto& [ms, count] : state_age_.bins()) out << "state_age_ms " << ms << " " << count << "\n";
    }
    std::error_code ec;
    std::filesystem::rename(tmp, *rt_.stats, ec);
    if (ec) spdlog::warn("agent {}: cannot write {}: {}", id_, rt_.stats->string(), ec.message());
  }

  Wait fail(std::string why) {
    failure_ = std::move(why);
    return Wait::Failed;
  }

  transport::Participant& p_;
  const AgentOptions& options_;
  const RealtimeAgentOptions& rt_;
  const std::atomic<bool>& stop_;
  const Clock::duration half_period_;

  std::unique_ptr<transport::Reader<transport::RunConfig>> config_reader_;
  std::unique_ptr<transport::Reader<RunStatus>> status_reader_;
  std::unique_ptr<transport::Reader<transport::Assignment>> assignment_reader_;
  std::unique_ptr<transport::Writer<transport::JoinRequest>> join_writer_;
  std::unique_ptr<transport::Writer<Control>> control_writer_;
  std::unique_ptr<transport::Reader<Body>> body_reader_;
  std::optional<StateExchange> exchange_;
  std::optional<FreshStates> fresh_;

  transport::RunConfig config_;
  RunModel scenario_;
  Law law_ = Law::MultiCom;
  FlockModel model_;
  bool everyone_ = false;
  std::uint64_t token_ = 0;
  std::int32_t id_ = -1;
  ParticipantKey world_{};

  Body body_;
  bool have_body_ = false, new_body_ = false;
  Clock::time_point body_at_ = Clock::now();
  std::optional<Clock::time_point> control_due_;
  Clock::time_point next_renewal_ = Clock::now();
  std::optional<Clock::time_point> flock_complete_at_;  // when the first roster came
  AgentState self_;
  std::vector<AgentState> neighbours_, everyone_states_;

  bool ended_ = false;
  Clock::time_point world_seen_ = Clock::now();
  Clock::time_point last_awake_ = Clock::now();
  std::string failure_;

  std::vector<RunStatus> statuses_;
  std::vector<transport::Assignment> assignments_;
  std::vector<ParticipantKey> senders_;  // scratch of take_from
  std::vector<RefusedState> refused_;
  std::set<ParticipantKey> refused_senders_;
  std::vector<Body> bodies_;
  std::vector<NeighbourState> incoming_;
  std::set<int> reported_bad_;
  std::uint32_t rx_states_ = 0, rejected_ = 0;
  std::uint64_t controls_sent_ = 0, controls_skipped_ = 0, body_reader_renewals_ = 0;
  AgeHistogram state_age_;
  // law consensus (com_consensus.hpp)
  ConsensusShare share_;
  std::vector<ConsensusShare> heard_;
  CentreOfMass estimate_;
  AgentState estimated_at_;
  bool have_estimate_ = false;
  transport::CountersSnapshot last_load_;
};

}  // namespace

int run_realtime_agent(transport::Participant& participant, const AgentOptions& options,
                       const RealtimeAgentOptions& realtime, const std::atomic<bool>& stop) {
  try {
    return RealtimeSession(participant, options, realtime, stop).run();
  } catch (const std::exception& e) {
    spdlog::error("agent {}: {}", getpid(), e.what());
    return 1;
  }
}

}  // namespace flocktrack::agent
