#include "run_outputs.hpp"

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>

#include <fstream>
#include <sstream>

#include "flocktrack/common/initial_state.hpp"
#include "flocktrack/io/run_recorder.hpp"
#include "flocktrack/target/motion.hpp"
#include "flocktrack/world/simulation.hpp"
#include "record.pb.h"

namespace flocktrack::runtime_test {
namespace {

std::string read_all(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

void write_sim_reference(const RunModel& scenario, Law law, const std::filesystem::path& out,
                         std::optional<Removal> removal) {
  io::RecorderOptions options;
  options.source = "sim";
  io::RunRecorder recorder(out, scenario, law, options);
  world::Simulation sim(scenario, law,
                        random_initial_state(scenario.agents, scenario.dimensions, scenario.seed, scenario.box_lo,
                                             scenario.box_hi));
  recorder.record_initial(sim.agents(), sim.metrics());
  for (int k = 1; k <= scenario.steps; ++k) {
    if (removal && sim.step_index() == removal->step) sim.remove_agent(removal->id);
    sim.step();
    recorder.record_step(k, sim.time(), sim.metrics(), scenario.target->position(sim.time()), sim.agents());
  }
  recorder.finish(sim.agents(), true, "", 0.0);
}

::testing::AssertionResult same_file(const std::filesystem::path& a, const std::filesystem::path& b) {
  for (const auto& p : {a, b})
    if (!std::filesystem::exists(p)) return ::testing::AssertionFailure() << p << " does not exist";
  const std::string x = read_all(a), y = read_all(b);
  if (x == y) return ::testing::AssertionSuccess();
  std::istringstream xs(x), ys(y);
  std::string xl, yl;
  for (int line = 1;; ++line) {
    const bool more_x = static_cast<bool>(std::getline(xs, xl)), more_y = static_cast<bool>(std::getline(ys, yl));
    if (more_x != more_y || xl != yl)
      return ::testing::AssertionFailure() << a << " and " << b << " differ at line " << line << ":\n  "
                                           << (more_x ? xl : "<end>") << "\n  " << (more_y ? yl : "<end>");
  }
}

std::vector<Removal> dropped_in_record(const std::filesystem::path& record) {
  const std::string bytes = read_all(record);
  google::protobuf::io::ArrayInputStream raw(bytes.data(), static_cast<int>(bytes.size()));
  google::protobuf::io::CodedInputStream in(&raw);
  std::vector<Removal> drops;
  std::uint32_t size = 0;
  while (in.ReadVarint32(&size)) {
    std::string frame_bytes;
    if (!in.ReadString(&frame_bytes, static_cast<int>(size))) break;
    proto::Frame frame;
    if (!frame.ParseFromString(frame_bytes)) break;
    if (frame.has_dropped())
      drops.push_back({frame.dropped().id(), static_cast<int>(frame.dropped().step())});
  }
  return drops;
}

std::string summary_field(const std::filesystem::path& summary, const std::string& key) {
  // summary.json is written by io::JsonObject::dump: one top-level field per line.
  std::istringstream lines(read_all(summary));
  const std::string prefix = "\"" + key + "\": ";
  for (std::string line; std::getline(lines, line);) {
    const auto at = line.find(prefix);
    if (at == std::string::npos || line.find_first_not_of(' ') != at) continue;
    std::string value = line.substr(at + prefix.size());
    if (!value.empty() && value.back() == ',') value.pop_back();
    return value;
  }
  return "";
}

}  // namespace flocktrack::runtime_test
