#include "flocktrack/agent/agent_node.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>

#include "flocktrack/agent/state_exchange.hpp"
#include "flocktrack/common/control_law.hpp"
#include "flocktrack/common/flocking.hpp"
#include "flocktrack/io/scenario.hpp"
#include "flocktrack/transport/messages.hpp"

namespace flocktrack::agent {
namespace {

using Clock = std::chrono::steady_clock;
using transport::Body;
using transport::Control;
using transport::NeighborState;
using transport::RunPhase;
using transport::RunStatus;

Vec to_vec(const transport::Vec3& v) { return Vec(v[0], v[1], v[2]); }
transport::Vec3 to_vec3(const Vec& v) { return {v.x(), v.y(), v.z()}; }

// Anything a sane flock cannot produce: far beyond any scenario's extent or speed.
constexpr double kAbsurd = 1e9;

bool plausible(const transport::Vec3& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x) && std::abs(x) < kAbsurd; });
}

class RunFailed : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
class RunEnded {};  // the world said Done/Aborted, or we were asked to stop

std::uint64_t random_token() {
  std::random_device rd;
  return (static_cast<std::uint64_t>(rd()) << 32) ^ rd() ^ static_cast<std::uint64_t>(getpid());
}

std::string host_name() {
  char buf[256] = {0};
  gethostname(buf, sizeof buf - 1);
  return buf;
}

}  // namespace

AgentNode::AgentNode(transport::Participant& participant, AgentOptions options)
    : participant_(participant), options_(options) {}

int AgentNode::run(const std::atomic<bool>& stop) {
  auto& p = participant_;
  auto config_reader = p.create_reader<transport::RunConfig>();
  auto status_reader = p.create_reader<RunStatus>();
  auto assignment_reader = p.create_reader<transport::Assignment>();
  auto join_writer = p.create_writer<transport::JoinRequest>();
  auto control_writer = p.create_writer<Control>();

  std::vector<RunStatus> statuses;
  bool ended = false;
  auto check_status = [&] {
    statuses.clear();
    status_reader->take(statuses);
    for (const RunStatus& s : statuses)
      if (s.phase != RunPhase::Running) ended = true;
    if (ended || stop.load()) throw RunEnded{};
  };
  // Waits until `ready()` holds, taking data as it comes; throws RunFailed
  // naming `what` after `timeout`.
  auto wait_until = [&](auto ready, std::chrono::milliseconds timeout, const std::string& what) {
    const auto deadline = Clock::now() + timeout;
    while (!ready()) {
      check_status();
      const auto now = Clock::now();
      if (now >= deadline) throw RunFailed("timed out after " + std::to_string(timeout.count()) + " ms waiting for " + what);
      p.wait_for_data(std::min<std::chrono::milliseconds>(
          std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now), std::chrono::milliseconds(100)));
    }
  };

  try {
    // 1. The run's configuration, then an id.
    std::vector<transport::RunConfig> configs;
    wait_until([&] { return config_reader->take(configs) > 0 || !configs.empty(); }, options_.join_timeout,
               "the world's run configuration");
    const transport::RunConfig config = configs.back();
    const io::Scenario scenario = io::parse_scenario(config.scenario_text, ".", io::TargetLoading::Skip);
    const auto law = parse_law(config.law);
    if (!law) throw RunFailed("world sent an unknown law '" + config.law + "'");
    const FlockModel model = scenario.model(*law);

    const std::uint64_t token = random_token();
    join_writer->write({token, static_cast<std::int32_t>(getpid()), host_name()});
    std::vector<transport::Assignment> assignments;
    int id = -1;
    wait_until(
        [&] {
          assignments.clear();
          assignment_reader->take(assignments);
          for (const auto& a : assignments)
            if (a.token == token) id = a.id;
          return id >= 0;
        },
        options_.join_timeout, "an id from the world");
    spdlog::info("agent {}: joined as id {} ({} law, {} agents)", getpid(), id, config.law, config.agents);

    // My body alone: a subtopic per agent, so discovery never shows me the others' body writers.
    auto body_reader = p.create_reader<Body>({}, "a" + std::to_string(id));
    CellScheme cells = options_.cells;
    cells.dimensions = scenario.dimensions;
    const bool everyone = *law == Law::SingleCom;  // Single-CoM hears all agents, on purpose
    StateExchange exchange(p, scenario.params.r, cells, everyone);

    std::map<int, NeighborState> latest;  // newest plausible state per sender id
    std::set<int> reported_bad;
    std::uint32_t rejected = 0;
    std::vector<NeighborState> incoming;
    std::uint32_t rx_states = 0;
    auto take_states = [&] {
      incoming.clear();
      exchange.take(incoming);
      for (const NeighborState& s : incoming) {
        if (s.id == id) continue;  // our own sample, delivered inside this process: no traffic
        ++rx_states;
        if (s.id < 0 || !plausible(s.q) || !plausible(s.p)) {
          ++rejected;
          if (reported_bad.insert(s.id).second)
            spdlog::warn("agent {}: rejected a state from sender id {} (NaN, inf or absurd values)", id, s.id);
          continue;
        }
        auto& slot = latest[s.id];
        if (slot.id < 0 || s.step >= slot.step) slot = s;
      }
    };

    std::vector<Body> bodies;
    Body body;
    auto last_load = p.counters().snapshot();
    std::vector<AgentState> neighbours, everyone_states;

    for (std::uint32_t k = 0;; ++k) {
      // 2. My own state for step k, from the world.
      wait_until(
          [&] {
            bodies.clear();
            body_reader->take(bodies);
            for (const Body& b : bodies)
              if (b.step == k) body = b;
            take_states();
            return body.step == k && body.id == id;
          },
          options_.body_timeout, "the body of step " + std::to_string(k));
      if (!plausible(body.q) || !plausible(body.p)) throw RunFailed("world sent an implausible body");
      const AgentState self{id, to_vec(body.q), to_vec(body.p)};

      // 3. Publish my state where my neighbours listen.
      exchange.follow(self.q);
      exchange.publish({id, k, body.q, body.p});

      // 4. Wait for every in-range neighbour's step-k state (Single-CoM: everyone's).
      auto gather = [&] {
        neighbours.clear();
        everyone_states.clear();
        for (const auto& [sender, s] : latest) {
          if (s.step != k) continue;
          const AgentState a{sender, to_vec(s.q), to_vec(s.p)};
          everyone_states.push_back(a);
          if (within_range(self.q, a.q, model.params.r)) neighbours.push_back(a);
        }
      };
      auto complete = [&] {
        take_states();
        gather();
        if (static_cast<int>(neighbours.size()) < body.expected_neighbours) return false;
        return !everyone || static_cast<int>(everyone_states.size()) >= body.alive - 1;
      };
      try {
        // Step 0 also waits for discovery of every neighbour: as long as joining may take.
        if (k == 0) {
          wait_until(complete, options_.join_timeout, "neighbour states");
        } else {
          // A match that is this late has lost an announcement somewhere:
          // renewed readers are announced afresh and get every writer's
          // current state again (transient-local).
          const auto renew_after = options_.neighbour_timeout / 2;
          try {
            wait_until(complete, renew_after, "neighbour states");
          } catch (const RunFailed&) {
            spdlog::info("agent {}: step {}: {} of {} neighbour states after {} ms; renewing the state readers", id,
                         k, neighbours.size(), body.expected_neighbours, renew_after.count());
            exchange.renew();
            wait_until(complete, options_.neighbour_timeout - renew_after, "neighbour states");
          }
        }
      } catch (const RunFailed&) {
        spdlog::warn("agent {}: step {}: {} of {} neighbour states arrived in time; computing with those", id, k,
                     neighbours.size(), body.expected_neighbours);
        gather();
      }

      // 5. u_i with the core library, neighbours in ascending id order (std::map order).
      const TargetState target{to_vec(body.target_q), to_vec(body.target_p)};
      CentreOfMass com;
      if (everyone) {
        everyone_states.push_back(self);
        std::sort(everyone_states.begin(), everyone_states.end(),
                  [](const AgentState& a, const AgentState& b) { return a.id < b.id; });
        com = flock_centre_of_mass(everyone_states);
      }
      const ControlInput in{self, neighbours, model.obstacles, target, everyone ? &com : nullptr};
      const Vec u = control(*law, in, model.params, model.gains);

      const auto now_load = p.counters().snapshot();
      const auto delta = now_load - last_load;
      last_load = now_load;
      Control c;
      c.id = id;
      c.step = k;
      c.u = to_vec3(u);
      c.neighbour_count = static_cast<std::int32_t>(neighbours.size());
      c.neighbour_checksum = neighbour_checksum(neighbours);
      c.load.state_rx_samples = rx_states;
      c.load.state_rx_in_range = static_cast<std::uint32_t>(neighbours.size());
      c.load.rx_bytes = delta.total().bytes_received;
      c.load.tx_samples = static_cast<std::uint32_t>(delta.total().samples_sent);
      c.load.tx_bytes = delta.total().bytes_sent;
      c.load.discovery_events = static_cast<std::uint32_t>(delta.discovery_events + delta.partition_changes);
      c.load.rejected_samples = rejected;
      rx_states = 0;
      rejected = 0;
      control_writer->write(c);
    }
  } catch (const RunEnded&) {
    if (stop.load()) spdlog::info("agent {}: stopping on request", getpid());
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("agent {}: {}", getpid(), e.what());
    return 1;
  }
}

}  // namespace flocktrack::agent
