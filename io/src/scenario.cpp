#include "flocktrack/io/scenario.hpp"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>

#include "flocktrack/io/read_file.hpp"
#include "flocktrack/io/state_csv.hpp"
#include "scenario.pb.h"

namespace flocktrack::io {
namespace {

std::string num(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

// Collects every parse error with its line and column.
class CollectErrors : public google::protobuf::io::ErrorCollector {
 public:
  void AddError(int line, int column, const std::string& message) override {
    errors += "line " + std::to_string(line + 1) + ":" + std::to_string(column + 1) + ": " + message + "\n";
  }
  void AddWarning(int, int, const std::string&) override {}
  std::string errors;
};

[[noreturn]] void fail(const std::string& message) { throw ScenarioError(message); }

template <class Msg>
double required(const Msg& msg, bool has, double value, const std::string& field) {
  (void)msg;
  if (!has) fail(field + " is required");
  if (!std::isfinite(value)) fail(field + " must be a finite number, got " + num(value));
  return value;
}

#define REQ(msg, path, f) required(msg, (msg).has_##f(), (msg).f(), std::string(path) + #f)

void require(bool ok, const std::string& message) {
  if (!ok) fail(message);
}

Vec vector_of(const proto::Vector& v, bool present, int dims, const std::string& field) {
  if (!present) fail(field + " is required");
  Vec out = Vec::Zero();
  out.x() = REQ(v, field + ".", x);
  out.y() = REQ(v, field + ".", y);
  if (dims == 3) {
    out.z() = REQ(v, field + ".", z);
  } else if (v.has_z() && v.z() != 0.0) {
    fail(field + ".z must be absent in a 2-D scenario, got " + num(v.z()));
  }
  return out;
}

// A scenario name names the default output folder (out/sim-<name>-<law>)
// and is written into summary.json: plain ASCII only, so that it can neither
// leave out/ ("/../x") nor hide (".x") nor carry invalid UTF-8.
constexpr std::size_t kMaxNameLength = 64;

bool is_name_character(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '.' ||
         c == '-';
}

// `text` with every byte outside printable ASCII shown as \xNN (for messages).
std::string printable(const std::string& text) {
  std::string out;
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte >= 0x20 && byte < 0x7f && c != '\\') {
      out += c;
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", byte);
      out += hex;
    }
  }
  return out;
}

void check_name(const std::string& name) {
  const bool ok = !name.empty() && name.size() <= kMaxNameLength && name.front() != '.' &&
                  std::all_of(name.begin(), name.end(), is_name_character);
  require(ok, "name must be 1 to " + std::to_string(kMaxNameLength) +
                  " characters of A-Z a-z 0-9 _ . - not starting with '.' (it names the output folder), got \"" +
                  printable(name.substr(0, 2 * kMaxNameLength)) + "\"");
}

// A replay CSV must lie inside the scenario file's folder: a relative path
// with no '..', which after resolving symbolic links is still inside it.
std::filesystem::path replay_path(const std::filesystem::path& base_dir, const std::string& csv) {
  const std::filesystem::path relative(csv);
  const std::string rule = "target.replay.csv must be a path inside the scenario file's folder";
  if (relative.is_absolute() || relative.has_root_name() || relative.has_root_directory())
    fail(rule + " (relative, not absolute), got \"" + printable(csv) + "\"");
  for (const auto& part : relative)
    if (part == "..") fail(rule + " (no '..'), got \"" + printable(csv) + "\"");
  const std::filesystem::path path = base_dir / relative;
  std::error_code ec;
  const auto folder = std::filesystem::weakly_canonical(std::filesystem::absolute(base_dir.empty() ? "." : base_dir), ec);
  const auto resolved = std::filesystem::weakly_canonical(std::filesystem::absolute(path), ec);
  if (!ec) {
    const auto [folder_end, unused] = std::mismatch(folder.begin(), folder.end(), resolved.begin(), resolved.end());
    (void)unused;
    if (folder_end != folder.end())
      fail(rule + " (it resolves outside it through a symbolic link), got \"" + printable(csv) + "\"");
  }
  return path;
}

std::shared_ptr<const target::Motion> build_target(const proto::Scenario& s, int dims,
                                                   const std::filesystem::path& base_dir) {
  if (!s.has_target()) fail("target is required (one of sine, circle, line, waypoints, replay)");
  const proto::Target& t = s.target();
  switch (t.motion_case()) {
    case proto::Target::kSine: {
      const auto& m = t.sine();
      return std::make_shared<target::Sine>(vector_of(m.origin(), m.has_origin(), dims, "target.sine.origin"),
                                            vector_of(m.velocity(), m.has_velocity(), dims, "target.sine.velocity"),
                                            vector_of(m.amplitude(), m.has_amplitude(), dims, "target.sine.amplitude"),
                                            REQ(m, "target.sine.", omega), REQ(m, "target.sine.", phase));
    }
    case proto::Target::kCircle: {
      const auto& m = t.circle();
      const double radius = REQ(m, "target.circle.", radius);
      require(radius > 0, "target.circle.radius must be > 0, got " + num(radius));
      return std::make_shared<target::Circle>(vector_of(m.centre(), m.has_centre(), dims, "target.circle.centre"),
                                              radius, REQ(m, "target.circle.", omega), REQ(m, "target.circle.", phase));
    }
    case proto::Target::kLine: {
      const auto& m = t.line();
      return std::make_shared<target::Line>(vector_of(m.start(), m.has_start(), dims, "target.line.start"),
                                            vector_of(m.velocity(), m.has_velocity(), dims, "target.line.velocity"));
    }
    case proto::Target::kWaypoints: {
      std::vector<target::Waypoint> points;
      const auto& m = t.waypoints();
      for (int i = 0; i < m.points_size(); ++i) {
        const std::string f = "target.waypoints.points[" + std::to_string(i) + "]";
        const auto& w = m.points(i);
        points.push_back({REQ(w, f + ".", t), vector_of(w.q(), w.has_q(), dims, f + ".q")});
      }
      try {
        return std::make_shared<target::Waypoints>(std::move(points));
      } catch (const std::invalid_argument& e) {
        fail(std::string("target.") + e.what());
      }
    }
    case proto::Target::kReplay: {
      const auto& m = t.replay();
      if (!m.has_csv() || m.csv().empty()) fail("target.replay.csv is required");
      const std::filesystem::path path = replay_path(base_dir, m.csv());
      try {
        return std::make_shared<target::Waypoints>(read_target_csv(path, dims));
      } catch (const std::exception& e) {
        fail(std::string("target.replay.csv: ") + e.what());
      }
    }
    case proto::Target::MOTION_NOT_SET:
      break;
  }
  fail("target must set one of sine, circle, line, waypoints, replay");
}

}  // namespace

RunModel parse_scenario(const std::string& text, const std::filesystem::path& base_dir,
                        TargetLoading target_loading) {
  proto::Scenario s;
  google::protobuf::TextFormat::Parser parser;
  CollectErrors errors;
  parser.RecordErrorsTo(&errors);
  if (!parser.ParseFromString(text, &s)) fail("parse error: " + errors.errors);

  RunModel out;
  out.text = text;
  if (!s.has_name() || s.name().empty()) fail("name is required");
  check_name(s.name());
  out.name = s.name();

  if (!s.has_dimensions()) fail("dimensions is required (2 or 3)");
  require(s.dimensions() == 2 || s.dimensions() == 3,
          "dimensions must be 2 or 3, got " + std::to_string(s.dimensions()));
  out.dimensions = static_cast<int>(s.dimensions());

  if (!s.has_agents()) fail("agents is required");
  require(s.agents() >= 1, "agents must be >= 1, got " + std::to_string(s.agents()));
  out.agents = static_cast<int>(s.agents());

  if (!s.has_seed()) fail("seed is required");
  out.seed = s.seed();

  if (!s.has_initial_box()) fail("initial_box is required");
  out.box_lo = REQ(s.initial_box(), "initial_box.", lo);
  out.box_hi = REQ(s.initial_box(), "initial_box.", hi);
  require(out.box_lo < out.box_hi, "initial_box.lo must be < initial_box.hi, got lo=" + num(out.box_lo) +
                                       " hi=" + num(out.box_hi));

  out.dt = REQ(s, "", dt);
  require(out.dt > 0, "dt must be > 0, got " + num(out.dt));
  out.duration = REQ(s, "", duration);
  require(out.duration > 0, "duration must be > 0, got " + num(out.duration));
  const double steps = std::round(out.duration / out.dt);
  require(steps <= kMaxSteps, "duration / dt must be at most " + std::to_string(kMaxSteps) + " steps, got " +
                                 num(steps) + " (duration=" + num(out.duration) + " dt=" + num(out.dt) + ")");
  require(std::abs(steps * out.dt - out.duration) <= 1e-9 * out.duration,
          "duration must be a whole number of dt steps, got duration=" + num(out.duration) + " dt=" + num(out.dt));
  out.steps = static_cast<int>(steps);

  const double epsilon = REQ(s, "", epsilon);
  require(epsilon > 0, "epsilon must be > 0, got " + num(epsilon));

  if (!s.has_lattice()) fail("lattice is required");
  const auto& L = s.lattice();
  const double a = REQ(L, "lattice.", a), b = REQ(L, "lattice.", b);
  require(a > 0 && a <= b, "lattice.a must be > 0 and <= lattice.b, got a=" + num(a) + " b=" + num(b));
  const double d = REQ(L, "lattice.", d), r = REQ(L, "lattice.", r);
  require(d > 0 && d < r, "lattice.d must be > 0 and < lattice.r, got d=" + num(d) + " r=" + num(r));

  if (!s.has_bump()) fail("bump is required");
  const double h_alpha = REQ(s.bump(), "bump.", h_alpha), h_beta = REQ(s.bump(), "bump.", h_beta);
  require(h_alpha > 0 && h_alpha < 1, "bump.h_alpha must be in (0, 1), got " + num(h_alpha));
  require(h_beta > 0 && h_beta < 1, "bump.h_beta must be in (0, 1), got " + num(h_beta));

  const double r_prime = REQ(s, "", r_prime);
  require(r_prime > 0, "r_prime must be > 0, got " + num(r_prime));
  out.params = FlockParams::make(epsilon, a, b, d, r, h_alpha, h_beta, r_prime);
  if (s.has_repulsion()) {
    const auto& R = s.repulsion();
    const double distance = REQ(R, "repulsion.", distance), gain = REQ(R, "repulsion.", gain);
    // D <= d < r: it acts on α-neighbours only, and never fights the lattice.
    require(distance > 0 && distance <= d, "repulsion.distance must be > 0 and <= lattice.d (" + num(d) +
                                               "), got " + num(distance));
    require(gain > 0, "repulsion.gain must be > 0 (omit repulsion to turn it off), got " + num(gain));
    out.params.repulsion = Repulsion{distance, gain};
  }

  if (!s.has_gains()) fail("gains is required");
  const auto& G = s.gains();
  Gains& g = out.gains;
  const std::pair<double*, double> gains[] = {
      {&g.c1_alpha, REQ(G, "gains.", c1_alpha)}, {&g.c2_alpha, REQ(G, "gains.", c2_alpha)},
      {&g.c1_beta, REQ(G, "gains.", c1_beta)},   {&g.c2_beta, REQ(G, "gains.", c2_beta)},
      {&g.c1_mt, REQ(G, "gains.", c1_mt)},       {&g.c2_mt, REQ(G, "gains.", c2_mt)},
      {&g.c1_sc, REQ(G, "gains.", c1_sc)},       {&g.c2_sc, REQ(G, "gains.", c2_sc)},
      {&g.c1_mc, REQ(G, "gains.", c1_mc)},       {&g.c2_mc, REQ(G, "gains.", c2_mc)},
  };
  for (const auto& [field, value] : gains) *field = value;
  const char* names[] = {"c1_alpha", "c2_alpha", "c1_beta", "c2_beta", "c1_mt",
                         "c2_mt",    "c1_sc",    "c2_sc",   "c1_mc",   "c2_mc"};
  for (int i = 0; i < 10; ++i)
    require(gains[i].second >= 0, std::string("gains.") + names[i] + " must be >= 0, got " + num(gains[i].second));

  for (int i = 0; i < s.obstacles_size(); ++i) {
    const std::string f = "obstacles[" + std::to_string(i) + "]";
    const auto& o = s.obstacles(i);
    Obstacle ob;
    ob.centre = vector_of(o.centre(), o.has_centre(), out.dimensions, f + ".centre");
    ob.radius = REQ(o, f + ".", radius);
    require(ob.radius > 0, f + ".radius must be > 0, got " + num(ob.radius));
    out.obstacles.push_back(ob);
  }

  if (s.has_gap_time()) {
    const double gt = REQ(s, "", gap_time);
    require(gt >= 0 && gt <= out.duration,
            "gap_time must be in [0, duration], got " + num(gt) + " (duration " + num(out.duration) + ")");
    require(out.dimensions == 2 && out.obstacles.size() == 2,
            "gap_time needs a 2-D scenario with exactly two obstacles, got dimensions=" +
                std::to_string(out.dimensions) + " obstacles=" + std::to_string(out.obstacles.size()));
    out.gap_time = gt;
  }

  if (s.has_join_placement()) {
    const std::string& p = s.join_placement();
    require(p == "rear" || p == "front", "join_placement must be \"rear\" or \"front\", got \"" + p + "\"");
    out.join_placement = p == "front" ? JoinPlacement::Front : JoinPlacement::Rear;
  }

  check_run_size(static_cast<std::int64_t>(s.agents()), out.steps);
  check_initial_density(out);

  if (target_loading == TargetLoading::Load) out.target = build_target(s, out.dimensions, base_dir);
  return out;
}

void check_run_size(std::int64_t agents, std::int64_t steps) {
  require(agents >= 1 && agents <= kMaxAgents,
          "agents must be >= 1 and <= " + std::to_string(kMaxAgents) + ", got " + std::to_string(agents));
  require(steps >= 1 && steps <= kMaxSteps,
          "steps must be >= 1 and <= " + std::to_string(kMaxSteps) + ", got " + std::to_string(steps));
  require(static_cast<double>(agents) * static_cast<double>(steps) <= kMaxAgentSteps,
          "agents x steps must be at most " + num(kMaxAgentSteps) + " (about 10 minutes of the engine), got " +
              std::to_string(agents) + " x " + std::to_string(steps) + " = " +
              num(static_cast<double>(agents) * static_cast<double>(steps)));
}

double initial_neighbours_per_agent(const RunModel& s) {
  const double side = s.box_hi - s.box_lo, r = s.params.r;
  const double ball = s.dimensions == 3 ? 4.0 / 3.0 * std::numbers::pi * r * r * r : std::numbers::pi * r * r;
  const double box = s.dimensions == 3 ? side * side * side : side * side;
  return (s.agents - 1) * std::min(1.0, ball / box);
}

void check_initial_density(const RunModel& s) {
  const double k = initial_neighbours_per_agent(s);
  require(k <= kMaxInitialNeighbours,
          "agents=" + std::to_string(s.agents) + " in initial_box [" + num(s.box_lo) + ", " + num(s.box_hi) + "]^" +
              std::to_string(s.dimensions) + " would start with about " + num(std::round(k)) +
              " neighbours within r=" + num(s.params.r) + " per agent (at most " + num(kMaxInitialNeighbours) +
              "; the reference scenarios have 3.7): widen initial_box or lower agents");
}

RunModel load_scenario_file(const std::filesystem::path& path) {
  std::string text;
  try {
    text = read_file_capped(path, kMaxScenarioBytes, "scenario file");
  } catch (const InputFileError& e) {
    throw ScenarioError(e.what());
  }
  try {
    return parse_scenario(text, path.parent_path());
  } catch (const ScenarioError& e) {
    throw ScenarioError("scenario '" + path.string() + "': " + e.what());
  }
}

}  // namespace flocktrack::io
