// flocktrack-rogue: a misbehaving participant for tests. It joins
// a run's DDS domain from outside the run and reproduces one attack per
// --mode until --seconds have passed:
//   invalid         NeighbourState samples with NaN, inf and absurd values in partition "all"
//   huge-control    on every Body(i, k) it overhears, Control{i, k, u = 1e300}: before agent i can answer
//   nan-control     the same with u = NaN
//   future-step     on every NeighbourState(j, k) it overhears, the same values as step k + 100
//   forged-state    agent j's state of step k, --offset off in the x of q or p (--field):
//                   --ahead 1: from j's Body(k), before j itself can send it; --ahead 0: from
//                   j's own NeighbourState(k), after it (once unseen: the check covered ids only)
//   forged-status   RunStatus{random run id, Aborted}
//   copied-status   RunStatus{the run's own id (read from ft_config), Aborted}
//   forged-joins    --count JoinRequests with random tokens (pid 0, host "rogue": not a local agent)
//   forged-config   a RunConfig of another run id: a second world on the domain
//   replay          every NeighbourState and Control it overhears, sent again unchanged
//                   every 100 ms from its own participant (old steps, true values)
//   flood           on every Body(i, k): --count states of id i for steps k and k + 1
//                   and --count controls for (i, k), each a little off, as fast as it can
// The state modes listen where the agents write (--cells, see
// state_channels()). --agents bounds the ids whose bodies it
// overhears. It prints what it sent on exit.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <set>
#include <thread>
#include <tuple>
#include <utility>

#include "flocktrack/io/cli.hpp"
#include "flocktrack/io/stop_signal.hpp"
#include "flocktrack/transport/backend.hpp"
#include "flocktrack/transport/domain_ports.hpp"

namespace {

using namespace flocktrack;
using Clock = std::chrono::steady_clock;
using transport::NeighbourState;

std::uint64_t random_u64() {
  std::random_device rd;
  return (static_cast<std::uint64_t>(rd()) << 32) ^ rd();
}

struct Attack {
  transport::Participant& p;
  Clock::time_point until;
  const std::atomic<bool>& stop;
  long sent = 0;

  bool going() const { return !stop.load() && Clock::now() < until; }
  void idle() { p.wait_for_data(std::chrono::milliseconds(50)); }
};

void invalid_states(Attack& a) {
  auto writer = a.p.create_writer<NeighbourState>({"all"});
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  while (a.going()) {
    for (std::uint32_t k = 0; k < 300; ++k) {
      writer->write({1000, k, {nan, 0, 0}, {0, 0, 0}});
      writer->write({1001, k, {1, 2, 0}, {inf, 0, 0}});
      writer->write({1002, k, {1e300, 2, 0}, {0, 0, 0}});
      a.sent += 3;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
}

// Readers of each agent's Body, on its own subtopic as the agent reads it.
std::vector<std::unique_ptr<transport::Reader<transport::Body>>> body_readers(transport::Participant& p, int agents) {
  std::vector<std::unique_ptr<transport::Reader<transport::Body>>> out;
  for (int i = 0; i < agents; ++i) {
    std::string subtopic = "a";  // (not "a" + to_string: GCC 12 warns falsely, -Wrestrict)
    subtopic += std::to_string(i);
    out.push_back(p.create_reader<transport::Body>({}, subtopic));
  }
  return out;
}

// Calls `on_body` once per (id, step) of the bodies the world sends.
template <class OnBody>
void overhear_bodies(Attack& a, int agents, OnBody on_body) {
  auto bodies = body_readers(a.p, agents);
  std::set<std::pair<int, std::uint32_t>> seen;
  std::vector<transport::Body> got;
  while (a.going()) {
    got.clear();
    for (auto& r : bodies) r->take(got);
    for (const auto& b : got)
      if (seen.insert({b.id, b.step}).second) on_body(b);  // else a re-sent body
    if (got.empty()) a.idle();
  }
}

// Answers for agent i as soon as its body arrives, before it has gathered its neighbours.
void forged_controls(Attack& a, int agents, double u) {
  auto writer = a.p.create_writer<transport::Control>();
  overhear_bodies(a, agents, [&](const transport::Body& b) {
    transport::Control c;
    c.id = b.id;
    c.step = b.step;
    c.u = {u, u, 0.0};
    writer->write(c);
    ++a.sent;
  });
}

// Where the state modes listen and write: partition "all" of ft_state
// (Single-CoM), or the four cells around the origin of a run with
// `--cells S,0,1,1` and S beyond the flock's extent (every agent then sits in
// one of cells c0_0, c-1_0, c0_-1, c-1_-1, each its own region topic).
struct StateChannel {
  std::unique_ptr<transport::Reader<NeighbourState>> reader;
  std::unique_ptr<transport::Writer<NeighbourState>> writer;
};

std::vector<StateChannel> state_channels(transport::Participant& p, const std::string& cells) {
  std::vector<StateChannel> out;
  if (cells == "all") {
    out.push_back({p.create_reader<NeighbourState>({"all"}), p.create_writer<NeighbourState>({"all"})});
    return out;
  }
  for (const char* x : {"0", "-1"})
    for (const char* y : {"0", "-1"}) {
      const std::string cell = std::string("c") + x + "_" + y;
      std::string region = std::string("r") + x + "_" + y;
      std::replace(region.begin(), region.end(), '-', 'm');
      out.push_back({p.create_reader<NeighbourState>({cell}, region), p.create_writer<NeighbourState>({cell}, region)});
    }
  return out;
}

// Overhears every agent's state and writes one forged state (`forge` changes
// a copy) per true state seen, where the true one travels.
template <class Forge>
void forged_states(Attack& a, const std::string& cells, Forge forge) {
  auto channels = state_channels(a.p, cells);
  std::set<std::pair<int, std::uint32_t>> seen;           // true states answered
  std::set<std::tuple<int, std::uint32_t, double, double>> forged;  // our own, which our readers get too
  std::vector<NeighbourState> got;
  while (a.going()) {
    bool any = false;
    for (auto& ch : channels) {
      got.clear();
      ch.reader->take(got);
      any = any || !got.empty();
      for (const auto& s : got) {
        if (forged.count({s.id, s.step, s.q[0], s.p[0]}) || !seen.insert({s.id, s.step}).second) continue;
        NeighbourState f = s;
        forge(f);
        forged.insert({f.id, f.step, f.q[0], f.p[0]});
        ch.writer->write(f);
        ++a.sent;
      }
    }
    if (!any) a.idle();
  }
}

// Agent j's state of step k, known from its Body(k) before j itself can
// send it, written with `forge` applied into every channel.
template <class Forge>
void forged_states_ahead(Attack& a, const std::string& cells, int agents, Forge forge) {
  auto channels = state_channels(a.p, cells);
  overhear_bodies(a, agents, [&](const transport::Body& b) {
    NeighbourState f{b.id, b.step, b.q, b.p};
    forge(f);
    for (auto& ch : channels) ch.writer->write(f);
    ++a.sent;
  });
}

// Samples an honest agent wrote, written again by us: the values are true,
// the steps old, the sender wrong.
void replay(Attack& a, const std::string& cells) {
  auto channels = state_channels(a.p, cells);
  auto control_reader = a.p.create_reader<transport::Control>();
  auto control_writer = a.p.create_writer<transport::Control>();
  std::vector<NeighbourState> states;
  std::vector<transport::Control> controls, got;
  std::set<std::tuple<int, std::uint32_t>> replayed_controls;
  while (a.going()) {
    for (auto& ch : channels) {
      states.clear();
      ch.reader->take(states);  // our own replays come back too: sent again, still old
      for (const auto& s : states) {
        ch.writer->write(s);
        ++a.sent;
      }
    }
    got.clear();
    control_reader->take(got);
    for (const auto& c : got)
      if (replayed_controls.insert({c.id, c.step}).second) controls.push_back(c);
    if (controls.size() > 200) controls.erase(controls.begin(), controls.end() - 200);
    for (const auto& c : controls) {
      control_writer->write(c);
      ++a.sent;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
}

// Many plausible forgeries per step, for the ids and steps the world is on.
void flood(Attack& a, const std::string& cells, int agents, int count) {
  auto channels = state_channels(a.p, cells);
  auto control_writer = a.p.create_writer<transport::Control>();
  overhear_bodies(a, agents, [&](const transport::Body& b) {
    for (int i = 0; i < count; ++i) {
      const double off = 0.01 * (i + 1);
      for (std::uint32_t step : {b.step, b.step + 1}) {
        NeighbourState f{b.id, step, b.q, b.p};
        f.q[0] += off;
        for (auto& ch : channels) ch.writer->write(f);
        ++a.sent;
      }
      transport::Control c;
      c.id = b.id;
      c.step = b.step;
      c.u = {off, -off, 0.0};
      control_writer->write(c);
      ++a.sent;
    }
  });
}

void statuses(Attack& a, bool copy_run_id) {
  std::uint64_t run_id = random_u64();
  if (copy_run_id) {
    auto configs = a.p.create_reader<transport::RunConfig>();
    std::vector<transport::RunConfig> got;
    while (a.going() && got.empty()) {
      configs->take(got);
      a.idle();
    }
    if (got.empty()) return;
    run_id = got.front().run_id;
    std::cout << "flocktrack-rogue: the run's id is " << run_id << "\n";
  }
  auto writer = a.p.create_writer<transport::RunStatus>();
  while (a.going()) {
    writer->write({run_id, transport::RunPhase::Aborted, 0, "forged by flocktrack-rogue"});
    ++a.sent;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
}

void joins(Attack& a, int count) {
  auto writer = a.p.create_writer<transport::JoinRequest>();
  for (int i = 0; i < count; ++i) {
    writer->write({random_u64(), 0, "rogue"});
    ++a.sent;
  }
  // Transient-local: a world that starts later still gets them while we live.
  while (a.going()) a.idle();
}

void config(Attack& a) {
  auto writer = a.p.create_writer<transport::RunConfig>();
  writer->write({random_u64(), "", "single", 1});
  ++a.sent;
  while (a.going()) a.idle();
}

}  // namespace

int main(int argc, char** argv) {
  io::CommandLine cl("flocktrack-rogue", "Attacks a flocktrack run from outside (a test tool; modes above main()).");
  cl.option("dds", "VENDOR", "DDS backend", transport::default_backend())
      .option("domain", "D", "DDS domain id, 0..82", "0")
      .option("seconds", "S", "stop after this many seconds", "60")
      .option("mode", "MODE",
              "invalid, huge-control, nan-control, future-step, forged-state, forged-status, copied-status, "
              "forged-joins, forged-config, replay or flood",
              "invalid")
      .option("agents", "N", "ids 0..N-1 whose bodies the control modes overhear", "10")
      .option("count", "K", "forged-joins: how many join requests; flood: forgeries per body", "10")
      .option("offset", "X", "forged-state: added to the x component of --field", "0.5")
      .option("field", "q|p", "forged-state: forge the position (m) or the velocity (m/s)", "q")
      .option("ahead", "0|1", "forged-state: forge from the body, before the sender (1), or from its state, after it (0)", "1")
      .option("cells", "all|quadrants",
              "state modes: partition \"all\" (Single-CoM) or the four cells around the origin of a run with "
              "--cells S,0,1,1 (S beyond the flock's extent)",
              "all");
  std::unique_ptr<transport::Participant> participant;
  long long seconds = 0;
  int agents = 0, count = 0, ahead = 0;
  double offset = 0.0;
  std::string mode, cells, field;
  try {
    if (!cl.parse(argc - 1, argv + 1)) return 0;
    seconds = cl.get_int("seconds", 1, 3600);
    mode = cl.get("mode");
    const std::set<std::string> modes{"invalid",       "huge-control",  "nan-control",  "future-step",  "forged-state",
                                      "forged-status", "copied-status", "forged-joins", "forged-config",
                                      "replay",        "flood"};
    if (!modes.count(mode)) throw std::invalid_argument("unknown --mode '" + mode + "' (see --help)");
    agents = static_cast<int>(cl.get_int("agents", 1, 10000));
    count = static_cast<int>(cl.get_int("count", 1, 10000));
    ahead = static_cast<int>(cl.get_int("ahead", 0, 1));
    offset = cl.get_double("offset");
    field = cl.get("field");
    if (field != "q" && field != "p") throw std::invalid_argument("--field must be q or p, got '" + field + "'");
    cells = cl.get("cells");
    if (cells != "all" && cells != "quadrants")
      throw std::invalid_argument("--cells must be all or quadrants, got '" + cells + "'");
    const auto domains = transport::domain_ports::valid_domain_range();
    participant = transport::create_participant(
        cl.get("dds"), transport::ParticipantConfig::from_environment(
                           static_cast<int>(cl.get_int("domain", domains.first, domains.last)), "rogue", 140));
  } catch (const std::exception& e) {
    std::cerr << "flocktrack-rogue: " << e.what() << "\n";
    return 2;
  }
  Attack a{*participant, Clock::now() + std::chrono::seconds(seconds), io::install_stop_handler()};
  if (mode == "invalid") invalid_states(a);
  else if (mode == "huge-control") forged_controls(a, agents, 1e300);
  else if (mode == "nan-control") forged_controls(a, agents, std::numeric_limits<double>::quiet_NaN());
  else if (mode == "future-step")
    forged_states(a, cells, [](NeighbourState& s) {
      s.step += 100;
    });
  else if (mode == "forged-state") {
    auto forge = [&](NeighbourState& s) { (field == "q" ? s.q : s.p)[0] += offset; };
    if (ahead) forged_states_ahead(a, cells, agents, forge);
    else forged_states(a, cells, forge);
  }
  else if (mode == "forged-status") statuses(a, false);
  else if (mode == "copied-status") statuses(a, true);
  else if (mode == "forged-joins") joins(a, count);
  else if (mode == "replay") replay(a, cells);
  else if (mode == "flood") flood(a, cells, agents, count);
  else config(a);
  std::cout << "flocktrack-rogue: " << mode << ": sent " << a.sent << " samples\n";
  return 0;
}
