#include "fuzz_inputs.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <vector>

#include "flocktrack/agent/neighbour_inbox.hpp"
#include "flocktrack/common/control_law.hpp"
#include "flocktrack/common/flocking.hpp"
#include "flocktrack/common/neighbour_grid.hpp"
#include "flocktrack/common/run_model.hpp"
#include "flocktrack/io/record_file.hpp"
#include "flocktrack/io/state_csv.hpp"
#include "flocktrack/world/control_check.hpp"
#include "flocktrack/world/simulation.hpp"

namespace flocktrack::fuzz {
namespace {

void write_bytes(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("fuzz: cannot write " + path.string());
}

void require(bool ok, const std::string& what) {
  if (!ok) throw Broken(what);
}

// Reads a script's values from fuzz bytes; past the end every value is 0.
class ByteSource {
 public:
  explicit ByteSource(std::span<const std::uint8_t> bytes) : bytes_(bytes) {}
  bool empty() const { return at_ >= bytes_.size(); }
  std::uint8_t byte() { return empty() ? 0 : bytes_[at_++]; }
  template <class T>
  T raw() {
    unsigned char b[sizeof(T)];
    for (auto& x : b) x = byte();
    T v;
    std::memcpy(&v, b, sizeof v);
    return v;
  }
  // The values that reach the edges, or (1 in 8) any 8 bytes.
  double number() {
    static const double kEdges[] = {0.0,
                                    -0.0,
                                    1.0,
                                    -2.5,
                                    4.0,
                                    8.5,
                                    1e-320,
                                    1e8,
                                    -1e8,
                                    1e9,
                                    999999999.9,
                                    -1e9,
                                    1e308,
                                    -1e308,
                                    std::numeric_limits<double>::max(),
                                    std::numeric_limits<double>::infinity(),
                                    -std::numeric_limits<double>::infinity(),
                                    std::numeric_limits<double>::quiet_NaN(),
                                    -std::numeric_limits<double>::quiet_NaN(),
                                    std::numeric_limits<double>::signaling_NaN()};
    const std::uint8_t b = byte();
    if (b % 8 == 7) return raw<double>();
    return kEdges[b % std::size(kEdges)];
  }
  transport::Vec3 vec() { return {number(), number(), byte() % 2 ? 0.0 : number()}; }
  std::int32_t id(std::int32_t self) {
    switch (byte() % 8) {
      case 0: return self;
      case 1: return -1;
      case 2: return std::numeric_limits<std::int32_t>::min();
      case 3: return std::numeric_limits<std::int32_t>::max();
      case 4: return raw<std::int32_t>();
      default: return byte() % 12;  // a real flock's ids
    }
  }
  std::uint32_t step(std::uint32_t k) {
    switch (byte() % 8) {
      case 0: return k - 1;  // also 2^32 − 1 at step 0
      case 1: return k + 2;
      case 2: return 0;
      case 3: return std::numeric_limits<std::uint32_t>::max();
      case 4: return raw<std::uint32_t>();
      case 5: return k + 1;
      default: return k;
    }
  }

 private:
  std::span<const std::uint8_t> bytes_;
  std::size_t at_ = 0;
};

bool finite(const Vec& v) { return v.allFinite(); }

const RunModel& sine() {
  static const RunModel s = io::load_scenario_file(FLOCKTRACK_SOURCE_DIR "/scenarios/sine.pbtxt");
  return s;
}

std::string describe(const transport::NeighbourState& s) {
  return "state id " + std::to_string(s.id) + " step " + std::to_string(s.step) + " q [" + std::to_string(s.q[0]) +
         ", " + std::to_string(s.q[1]) + ", " + std::to_string(s.q[2]) + "] p [" + std::to_string(s.p[0]) + ", " +
         std::to_string(s.p[1]) + ", " + std::to_string(s.p[2]) + "]";
}

}  // namespace

void expect_clear_error(const std::string& what, const std::string& kind) {
  require(!what.empty(), kind + " with an empty message");
  require(what.size() <= 1000, kind + " of " + std::to_string(what.size()) + " characters: " + what.substr(0, 200));
}

Outcome scenario_text(const std::string& text, const std::filesystem::path& dir) {
  try {
    const RunModel s = io::parse_scenario(text, dir);
    require(s.agents >= 1 && s.agents <= io::kMaxAgents, "accepted agents " + std::to_string(s.agents));
    require(s.steps >= 1 && s.steps <= io::kMaxSteps, "accepted steps " + std::to_string(s.steps));
    require(std::isfinite(s.dt) && s.dt > 0, "accepted dt " + std::to_string(s.dt));
    require(s.dimensions == 2 || s.dimensions == 3, "accepted dimensions " + std::to_string(s.dimensions));
    require(s.target != nullptr, "accepted without a target");
    return Outcome::Accepted;
  } catch (const io::ScenarioError& e) {
    expect_clear_error(e.what(), "ScenarioError");
    return Outcome::Rejected;
  } catch (const std::exception& e) {
    throw Broken(std::string("not a ScenarioError: ") + e.what());
  }
}

Outcome scenario_from_the_wire(const std::string& text) {
  try {
    // As agent_node.cpp reads RunConfig::scenario_text: no file may be opened.
    const RunModel s = io::parse_scenario(text, ".", io::TargetLoading::Skip);
    require(s.target == nullptr, "a scenario from the wire loaded its target");
    require(s.agents >= 1 && s.agents <= io::kMaxAgents, "accepted agents " + std::to_string(s.agents));
    return Outcome::Accepted;
  } catch (const io::ScenarioError& e) {
    expect_clear_error(e.what(), "ScenarioError");
    return Outcome::Rejected;
  } catch (const std::exception& e) {
    throw Broken(std::string("not a ScenarioError: ") + e.what());
  }
}

Outcome initial_csv(const std::string& text, const std::filesystem::path& dir, const RunModel& scenario,
                    int dimensions) {
  const auto path = dir / "initial.csv";
  write_bytes(path, text);
  std::vector<AgentState> agents;
  try {
    agents = io::read_state_csv(path, dimensions);
  } catch (const io::CsvError& e) {
    expect_clear_error(e.what(), "CsvError");
    return Outcome::Rejected;
  } catch (const std::exception& e) {
    throw Broken(std::string("not a CsvError: ") + e.what());
  }
  require(!agents.empty(), "an initial state with no agents");
  for (std::size_t i = 0; i < agents.size(); ++i) {
    require(agents[i].id == static_cast<int>(i), "agent " + std::to_string(i) + " has id " + std::to_string(agents[i].id));
    require(finite(agents[i].q) && finite(agents[i].p), "agent " + std::to_string(i) + " is not finite");
    if (dimensions == 2) require(agents[i].q.z() == 0 && agents[i].p.z() == 0, "a 2-D agent with a z");
  }
  if (scenario.dimensions != dimensions) return Outcome::Accepted;
  try {
    world::Simulation sim(scenario, Law::MultiCom, agents);
    for (int k = 0; k < 3; ++k) sim.step();
    for (const AgentState& a : sim.agents()) require(finite(a.q) && finite(a.p), "the engine made a state not finite");
    return Outcome::Accepted;
  } catch (const world::StateDiverged& e) {
    expect_clear_error(e.what(), "StateDiverged");
    return Outcome::Diverged;
  } catch (const std::exception& e) {
    throw Broken(std::string("the engine threw ") + e.what());
  }
}

Outcome record_bytes(const std::string& bytes, const std::filesystem::path& dir) {
  using Status = io::RecordCheck::Status;
  const auto path = dir / "record.pb";
  write_bytes(path, bytes);
  io::RecordCheck r;
  try {
    r = io::check_record(path);
  } catch (const std::exception& e) {
    throw Broken(std::string("check_record threw (it must not): ") + e.what());
  }
  require(r.file_bytes == bytes.size(), "file_bytes " + std::to_string(r.file_bytes) + " of a " +
                                            std::to_string(bytes.size()) + "-byte file");
  require(r.valid_bytes <= r.file_bytes, "valid_bytes past the end of the file");
  require(r.frames >= r.step_frames + (r.has_header ? 1 : 0), "fewer frames than steps and header");
  if (r.step_frames > 0)
    require(r.first_step == 1 && r.last_step == r.step_frames, "steps " + std::to_string(r.first_step) + ".." +
                                                                   std::to_string(r.last_step) + " in " +
                                                                   std::to_string(r.step_frames) + " frames");
  if (r.status == Status::Whole) {
    require(r.has_header && r.has_end && r.valid_bytes == r.file_bytes && r.problem.empty(),
            "Whole without header, end frame or every byte: " + r.problem);
    return Outcome::Accepted;
  }
  expect_clear_error(r.problem, r.status == Status::Truncated ? "Truncated" : "NotARecord");
  if (r.status == Status::Truncated) require(r.has_header, "Truncated without a header");
  return Outcome::Rejected;
}

Outcome inbox_script(std::span<const std::uint8_t> bytes) {
  ByteSource in(bytes);
  const std::int32_t self = in.byte() % 12;
  const std::int32_t flock = 12;
  agent::NeighbourInbox inbox(self, flock);
  inbox.set_step(in.byte() % 4);
  // What we offered that was kept, per step: a kept state is never replaced.
  std::vector<transport::NeighbourState> kept;
  int offers = 0, rejected = 0;
  while (!in.empty() && offers < 4096) {
    if (in.byte() % 16 == 0) {  // the agent moves on (by one, or a jump)
      const std::uint32_t k = in.byte() % 4 == 0 ? inbox.step() + 2 + in.byte() % 8 : inbox.step() + 1;
      inbox.set_step(k);
      std::erase_if(kept, [&](const transport::NeighbourState& s) { return s.step < k; });
    }
    transport::NeighbourState s;
    s.id = in.id(self);
    s.step = in.step(inbox.step());
    s.q = in.vec();
    s.p = in.vec();
    ++offers;
    const agent::Offer verdict = inbox.offer(s);
    const bool sane = s.id >= 0 && s.id < flock && s.id != self && agent::plausible(s.q) && agent::plausible(s.p);
    if (!sane) {
      require(verdict == agent::Offer::Implausible, "kept or judged an implausible " + describe(s));
      ++rejected;
      continue;
    }
    require(verdict != agent::Offer::Implausible, "rejected a sane " + describe(s));
    if (s.step < inbox.step()) require(verdict == agent::Offer::Repeat, "an older step not a repeat: " + describe(s));
    if (s.step > inbox.step() + 1) require(verdict == agent::Offer::OutOfStep, "a future step taken: " + describe(s));
    if (verdict == agent::Offer::Kept) kept.push_back(s);
    if (verdict != agent::Offer::Kept && verdict != agent::Offer::Duplicate && verdict != agent::Offer::Repeat) ++rejected;

    // Step k's states: exactly the first sane state of each sender for step k.
    std::size_t of_this_step = 0;
    for (const auto& first : kept) {
      if (first.step != inbox.step()) continue;
      ++of_this_step;
      const auto it = inbox.current().find(first.id);
      require(it != inbox.current().end() && it->second.q == first.q && it->second.p == first.p,
              "a kept state was lost or replaced: " + describe(first));
    }
    require(inbox.current().size() == of_this_step, "current() holds " + std::to_string(inbox.current().size()) +
                                                        " states, " + std::to_string(of_this_step) + " were kept");
  }

  // What the inbox keeps reaches the control laws: u must stay finite
  // whatever plausible values the neighbours claim.
  const RunModel& scenario = sine();
  const AgentState me{self, Vec(0, 0, 0), Vec(0.5, 0, 0)};
  std::vector<AgentState> all, in_range;
  for (const auto& [id, s] : inbox.current()) {
    const AgentState a{id, Vec(s.q[0], s.q[1], s.q[2]), Vec(s.p[0], s.p[1], s.p[2])};
    all.push_back(a);
    if (within_range(me.q, a.q, scenario.params.r)) in_range.push_back(a);
  }
  all.push_back(me);
  std::sort(all.begin(), all.end(), [](const AgentState& a, const AgentState& b) { return a.id < b.id; });
  const CentreOfMass com = flock_centre_of_mass(all);
  const TargetState target{Vec(50, 295, 0), Vec(35, 0, 0)};
  for (Law law : {Law::NoCom, Law::SingleCom, Law::MultiCom}) {
    const FlockModel model = scenario.model(law);
    const ControlInput input{me, in_range, model.obstacles, target, law == Law::SingleCom ? &com : nullptr};
    const Vec u = control(law, input, model.params, model.gains);
    require(finite(u), "u not finite from " + std::to_string(in_range.size()) + " plausible neighbours");
  }
  return rejected > 0 ? Outcome::Rejected : Outcome::Accepted;
}

Outcome control_script(std::span<const std::uint8_t> bytes) {
  // The world's truth for a small flock: three agents in a line, 5 m apart.
  static const struct Truth {
    FlockModel model = sine().model(Law::MultiCom);
    std::vector<AgentState> agents{{0, Vec(0, 0, 0), Vec(1, 0, 0)},
                                   {1, Vec(5, 0, 0), Vec(0, 1, 0)},
                                   {2, Vec(10, 0, 0), Vec(0, 0, 0)}};
    NeighbourLists nb;
    world::StepTruth truth;
    Truth() {
      NeighbourGrid grid;
      grid.find(agents, model.params.r, 2, nb);
      truth = world::step_truth(model, agents, nb, TargetState{Vec(30, 30, 0), Vec(1, 1, 0)});
    }
  } t;
  ByteSource in(bytes);
  int rejected = 0;
  while (!in.empty()) {
    const int i = in.byte() % 3;
    transport::Control c;
    c.id = t.agents[i].id;
    c.u = {t.truth.u[i].x(), t.truth.u[i].y(), t.truth.u[i].z()};
    c.neighbour_count = t.truth.neighbour_count[i];
    c.neighbour_checksum = t.truth.neighbour_checksum[i];
    const std::uint8_t edits = in.byte();
    if (edits & 1) c.u[in.byte() % 3] = in.number();
    if (edits & 2) c.u = in.vec();
    if (edits & 4) c.neighbour_count = in.byte() % 2 ? in.raw<std::int32_t>() : c.neighbour_count + 1;
    if (edits & 8) c.neighbour_checksum ^= 1ull << (in.byte() % 64);
    if (edits & 16) c.step = in.step(7);
    const bool exact_possible = edits & 32, covers = !(edits & 64);
    const auto verdict = world::check_control(c, t.truth, i, exact_possible, covers);
    const Vec u(c.u[0], c.u[1], c.u[2]);
    const bool honest_u = u == t.truth.u[i];
    const bool true_set = c.neighbour_count == t.truth.neighbour_count[i] &&
                          c.neighbour_checksum == t.truth.neighbour_checksum[i];
    if (!finite(u) || !(u.norm() <= t.truth.u_bound))
      require(verdict == world::ControlVerdict::Rejected, "accepted a u not finite or beyond the bound");
    if (verdict == world::ControlVerdict::Exact)
      require(honest_u && true_set && exact_possible, "Exact without the true set and the true u");
    if (honest_u && true_set && exact_possible)
      require(verdict == world::ControlVerdict::Exact, "the honest control not Exact");
    const bool possible_count =
        c.neighbour_count >= 0 && c.neighbour_count < static_cast<std::int32_t>(t.truth.neighbour_count.size());
    if (!possible_count) require(verdict == world::ControlVerdict::Rejected, "accepted an impossible neighbour count");
    if (honest_u && possible_count) require(verdict != world::ControlVerdict::Rejected, "the honest u rejected");
    rejected += verdict == world::ControlVerdict::Rejected;
  }
  return rejected > 0 ? Outcome::Rejected : Outcome::Accepted;
}

}  // namespace flocktrack::fuzz
