#include "flocktrack/io/run_recorder.hpp"

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include "flocktrack/io/state_csv.hpp"
#include "record.pb.h"

namespace flocktrack::io {
namespace {

// `dir`, created first (the members' initialisers open files in it).
const std::filesystem::path& created_in(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create output folder '" + dir.string() + "': " + ec.message());
  return dir;
}

// printf into the end of `out`.
template <class... Args>
void append_format(std::string& out, const char* format, Args... args) {
  char buf[128];
  const int n = std::snprintf(buf, sizeof buf, format, args...);
  if (n > 0 && static_cast<std::size_t>(n) < sizeof buf) {
    out.append(buf, static_cast<std::size_t>(n));
  } else if (n > 0) {
    std::string big(static_cast<std::size_t>(n) + 1, '\0');
    std::snprintf(big.data(), big.size(), format, args...);
    out.append(big.data(), static_cast<std::size_t>(n));
  }
}

void add_vector(google::protobuf::RepeatedField<double>* out, const Vec& v, int dims) {
  for (int d = 0; d < dims; ++d) out->Add(v[d]);
}

std::string obstacles_json(const RunModel& s) {
  std::string out = "[";
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    const Obstacle& o = s.obstacles[i];
    out += i ? ", " : "";
    out += "{\"centre\": [";
    for (int d = 0; d < s.dimensions; ++d)
      out += (d ? ", " : "") + JsonObject::format_number(o.centre[d]);
    out += "], \"radius\": " + JsonObject::format_number(o.radius) + "}";
  }
  return out + "]";
}

}  // namespace

JsonObject run_description(const RunModel& scenario, const std::string& law, const std::string& source,
                           const std::string& dds) {
  JsonObject j;
  j.string("scenario", scenario.name).string("law", law).string("source", source);
  if (!dds.empty()) j.string("dds", dds);
  j.integer("agents", scenario.agents)
      .integer("seed", static_cast<std::int64_t>(scenario.seed))
      .integer("dimensions", scenario.dimensions)
      .number("dt", scenario.dt)
      .number("interaction_range", scenario.params.r)
      .raw("obstacles", obstacles_json(scenario))
      .raw("gap_time", scenario.gap_time ? JsonObject::format_number(*scenario.gap_time) : "null");
  return j;
}

RunRecorder::RunRecorder(const std::filesystem::path& dir, const RunModel& scenario, Law law, RecorderOptions options)
    : dir_(dir),
      scenario_(scenario),
      law_(law),
      options_(std::move(options)),
      metrics_(created_in(dir) / "metrics.csv"),
      snapshots_(dir / "snapshots.csv"),
      record_(dir / "record.pb"),
      gap_(scenario.obstacles, scenario.dimensions, scenario.gap_time, scenario.agents) {
  const bool three = scenario_.dimensions == 3;
  metrics_.append(three ? "t,com_x,com_y,com_z,target_x,target_y,target_z,err,min_pair_dist,components,"
                          "min_obstacle_clearance\n"
                        : "t,com_x,com_y,target_x,target_y,err,min_pair_dist,components,min_obstacle_clearance\n");
  snapshots_.append(three ? "step,t,id,qx,qy,qz,px,py,pz\n" : "step,t,id,qx,qy,px,py\n");

  proto::Frame frame;
  proto::RecordHeader* h = frame.mutable_header();
  h->set_source(options_.source);
  h->set_scenario_name(scenario_.name);
  h->set_scenario_text(scenario_.text);
  h->set_law(std::string(law_name(law_)));
  h->set_agents(static_cast<unsigned>(scenario_.agents));
  h->set_dimensions(static_cast<unsigned>(scenario_.dimensions));
  h->set_seed(scenario_.seed);
  h->set_dt(scenario_.dt);
  h->set_steps(static_cast<unsigned>(scenario_.steps));
  h->set_dds(options_.dds);
  write_frame(frame.SerializeAsString());
}

RunRecorder::~RunRecorder() = default;

void RunRecorder::write_frame(const std::string& bytes) {
  std::string framed;
  {
    google::protobuf::io::StringOutputStream raw(&framed);
    google::protobuf::io::CodedOutputStream coded(&raw);
    coded.WriteVarint32(static_cast<std::uint32_t>(bytes.size()));
  }
  framed += bytes;
  record_.append(framed);  // whole: a crash loses at most the frame being written
}

bool RunRecorder::is_snapshot_step(int step) const {
  return step == 0 || step == scenario_.steps || (options_.snapshot_every > 0 && step % options_.snapshot_every == 0);
}

void RunRecorder::write_snapshot(int step, double t, std::span<const AgentState> agents) {
  std::string rows;
  for (const AgentState& a : agents) {
    append_format(rows, "%d,%.17g,%d", step, t, a.id);
    for (int d = 0; d < scenario_.dimensions; ++d) append_format(rows, ",%.17g", a.q[d]);
    for (int d = 0; d < scenario_.dimensions; ++d) append_format(rows, ",%.17g", a.p[d]);
    rows += '\n';
  }
  snapshots_.append(rows);
  last_snapshot_step_ = step;
}

void RunRecorder::record_initial(std::span<const AgentState> agents, const FlockMetrics& metrics) {
  previous_.assign(agents.begin(), agents.end());
  min_pair_.push_back(metrics.min_pair_dist);
  t_.push_back(0.0);
  err_.push_back(std::numeric_limits<double>::quiet_NaN());  // no step yet: not part of the error series
  write_snapshot(0, 0.0, agents);
}

void RunRecorder::record_step(int step, double t, const FlockMetrics& m, const Vec& target_q,
                              std::span<const AgentState> agents, const StepExtras& extras) {
  const int dims = scenario_.dimensions;
  std::string row;
  append_format(row, "%.17g", t);
  for (int d = 0; d < dims; ++d) append_format(row, ",%.17g", m.com[d]);
  for (int d = 0; d < dims; ++d) append_format(row, ",%.17g", target_q[d]);
  append_format(row, ",%.17g,%.17g,%d,%.17g\n", m.err, m.min_pair_dist, m.components, m.min_obstacle_clearance);
  metrics_.append(row);

  if (gap_.enabled()) {
    // The gap counter compares positions by id; dropped agents leave the span shorter.
    if (agents.size() == previous_.size()) {
      gap_.observe(previous_, agents, t);
    } else {
      std::vector<AgentState> before;
      for (const AgentState& a : agents) {
        auto it = std::find_if(previous_.begin(), previous_.end(), [&](const AgentState& p) { return p.id == a.id; });
        before.push_back(it != previous_.end() ? *it : a);
      }
      gap_.observe(before, agents, t);
    }
    previous_.assign(agents.begin(), agents.end());
  }

  t_.push_back(t);
  err_.push_back(m.err);
  min_pair_.push_back(m.min_pair_dist);
  components_final_ = m.components;
  largest_final_ = m.largest_component;
  steps_recorded_ = step;

  proto::Frame frame;
  proto::StepFrame* s = frame.mutable_step();
  s->set_step(static_cast<unsigned>(step));
  s->set_t(t);
  add_vector(s->mutable_com(), m.com, dims);
  add_vector(s->mutable_target(), target_q, dims);
  s->set_err(m.err);
  s->set_min_pair_dist(m.min_pair_dist);
  s->set_components(static_cast<unsigned>(m.components));
  s->set_min_obstacle_clearance(m.min_obstacle_clearance);
  s->set_alive(static_cast<unsigned>(extras.alive >= 0 ? extras.alive : static_cast<int>(agents.size())));
  s->set_neighbour_misses(static_cast<unsigned>(extras.neighbour_misses));
  s->set_step_wall_s(extras.step_wall_s);
  if (is_snapshot_step(step)) {
    for (const AgentState& a : agents) {
      proto::AgentSample* sample = s->add_agents();
      sample->set_id(a.id);
      add_vector(sample->mutable_q(), a.q, dims);
      add_vector(sample->mutable_p(), a.p, dims);
    }
    write_snapshot(step, t, agents);
  }
  write_frame(frame.SerializeAsString());
}

void RunRecorder::record_dropped(int id, int step, const std::string& reason) {
  proto::Frame frame;
  proto::AgentDropped* d = frame.mutable_dropped();
  d->set_id(id);
  d->set_step(static_cast<unsigned>(step));
  d->set_reason(reason);
  write_frame(frame.SerializeAsString());
}

JsonObject RunRecorder::finish(std::span<const AgentState> final_agents, bool completed, const std::string& reason,
                               double wall_s) {
  if (last_snapshot_step_ != steps_recorded_ && steps_recorded_ > 0)
    write_snapshot(steps_recorded_, steps_recorded_ * scenario_.dt, final_agents);
  write_state_csv(dir_ / "final_state.csv", final_agents, scenario_.dimensions);

  // Error statistics over the last 30% of the steps taken (row 0, the
  // initial state, is not a step).
  const int steps = steps_recorded_;
  const int tail = std::max(1, static_cast<int>(std::ceil(0.3 * steps)));
  double err_sum = 0, err_max = -std::numeric_limits<double>::infinity();
  for (int k = steps - tail + 1; k <= steps && k >= 1; ++k) {
    err_sum += err_[k];
    err_max = std::max(err_max, err_[k]);
  }
  double min_pair = std::numeric_limits<double>::infinity(), min_pair_after_1s = min_pair;
  for (std::size_t k = 0; k < min_pair_.size(); ++k) {
    min_pair = std::min(min_pair, min_pair_[k]);
    if (t_[k] >= 1.0) min_pair_after_1s = std::min(min_pair_after_1s, min_pair_[k]);
  }

  JsonObject j = run_description(scenario_, std::string(law_name(law_)), options_.source, options_.dds);
  j.boolean("completed", completed);
  if (!reason.empty()) j.string("reason", reason);
  j.number("err_mean_last30", steps > 0 ? err_sum / tail : std::numeric_limits<double>::quiet_NaN())
      .number("err_max_last30", steps > 0 ? err_max : std::numeric_limits<double>::quiet_NaN())
      .number("err_final", steps > 0 ? err_[steps] : std::numeric_limits<double>::quiet_NaN())
      .number("min_pair_dist", min_pair)
      .number("min_pair_dist_after_1s", min_pair_after_1s)
      .integer("components_final", components_final_)
      .integer("largest_component_final", largest_final_)
      .optional_integer("gap_count", gap_.count())
      .integer("steps", steps)
      .number("wall_s", wall_s);
  j.merge(extras_);
  {
    // Written aside, then renamed: a summary.json is always whole.
    const auto path = dir_ / "summary.json", aside = dir_ / "summary.json.partial";
    {
      AppendFile f(aside);
      f.append(j.dump());
    }
    std::error_code ec;
    std::filesystem::rename(aside, path, ec);
    if (ec) throw std::runtime_error("cannot write '" + path.string() + "': " + ec.message());
  }

  proto::Frame frame;
  proto::RunEnd* e = frame.mutable_end();
  e->set_completed(completed);
  e->set_reason(reason);
  e->set_steps(static_cast<unsigned>(steps));
  write_frame(frame.SerializeAsString());
  return j;
}

}  // namespace flocktrack::io
