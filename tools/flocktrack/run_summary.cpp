#include "run_summary.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "flocktrack/common/age_histogram.hpp"
#include "flocktrack/io/json.hpp"

namespace flocktrack::cli {
namespace {

namespace fs = std::filesystem;
using Fields = std::vector<std::pair<std::string, std::string>>;

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The number after "key": in a flat JSON object such as summary.json.
std::optional<double> json_number(const std::string& json, const std::string& key) {
  const auto at = json.find("\"" + key + "\":");
  if (at == std::string::npos) return std::nullopt;
  try {
    return std::stod(json.substr(at + key.size() + 3));
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// "key value" lines (the delay queue's stats) as JSON fields "<prefix>key": value.
Fields stats_fields(const fs::path& path, const std::string& prefix) {
  Fields fields;
  std::ifstream in(path);
  std::string key;
  double value = 0;
  while (in >> key >> value) fields.emplace_back(prefix + key, io::JsonObject::format_number(value));
  return fields;
}

// Appends fields to the world's summary.json (a JSON object), skipping keys
// it already has. False if the file is not there.
bool add_summary_fields(const fs::path& path, const Fields& fields) {
  std::string text = read_text(path);
  const auto end = text.rfind('}');
  if (end == std::string::npos) return false;
  std::string added;
  for (const auto& [key, value] : fields)
    if (text.find("\"" + key + "\":") == std::string::npos) added += ",\n  \"" + key + "\": " + value;
  std::size_t at = end;
  while (at > 0 && std::isspace(static_cast<unsigned char>(text[at - 1]))) --at;
  text.insert(at, added);
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp);
    out << text;
    if (!out) return false;
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  return !ec;
}

std::string json_ids(const std::vector<int>& ids) {
  std::string s = "[";
  for (std::size_t i = 0; i < ids.size(); ++i) s += (i ? ", " : "") + std::to_string(ids[i]);
  return s + "]";
}

// The agents' state ages (realtime --stats files) merged; p95 or null.
std::string merged_state_age_p95(const fs::path& logs, int agents) {
  AgeHistogram ages;
  for (int i = 0; i < agents; ++i) {
    std::ifstream in(logs / ("agent-" + std::to_string(i) + ".stats"));
    std::string word;
    double ms = 0;
    std::uint64_t count = 0;
    for (std::string line; std::getline(in, line);) {
      std::istringstream fields(line);
      if (fields >> word >> ms >> count && word == "state_age_ms") ages.add(ms, count);
    }
  }
  const auto p95 = ages.percentile(0.95);
  return p95 ? io::JsonObject::format_number(*p95) : "null";
}

// The joiners' ids, as the world gave them ("joined ... <id> <pid>" lines).
std::vector<int> joined_ids(const FaultInjector& faults, const Launch& launch) {
  std::vector<int> ids;
  for (const pid_t pid : faults.joiner_pids())
    if (const auto id = launch.world_output().id_of(pid)) ids.push_back(*id);
  std::sort(ids.begin(), ids.end());
  return ids;
}

double seconds(const timeval& t) { return t.tv_sec + t.tv_usec * 1e-6; }

}  // namespace

void write_process_costs(const fs::path& logs, const std::vector<Child>& children) {
  std::ofstream costs(logs / "processes.csv");
  // max_rss counts shared library pages in full; max_pss shares them out
  // (peaks sampled every 2 s while stepping), max_private is the process's own.
  costs << "name,pid,exit_code,cpu_user_s,cpu_sys_s,max_rss_kib,max_pss_kib,max_private_kib\n";
  for (const Child& c : children)
    costs << c.name << "," << c.pid << "," << c.exit_code << "," << seconds(c.usage.ru_utime) << ","
          << seconds(c.usage.ru_stime) << "," << c.usage.ru_maxrss << "," << c.max_pss_kib << "," << c.max_private_kib
          << "\n";
}

void add_launcher_fields(const RunPlan& plan, const FaultInjector& faults, const Launch& launch, const fs::path& logs) {
  const std::vector<int> joined = joined_ids(faults, launch);
  if (plan.join_fault && joined.size() != static_cast<std::size_t>(plan.late))
    std::cerr << "flocktrack run: only " << joined.size() << " of " << plan.late << " joining agents got an id\n";
  launch.write_pids();
  Fields fields = {{"mode", "\"" + plan.mode + "\""},
                   {"state_age_ms_p95", plan.realtime() ? merged_state_age_p95(logs, plan.agents + plan.late) : "null"},
                   {"loss", io::JsonObject::format_number(plan.loss)},
                   {"delay_ms", io::JsonObject::format_number(plan.delay ? plan.delay->delay_ms : 0.0)},
                   {"jitter_ms", io::JsonObject::format_number(plan.delay ? plan.delay->jitter_ms : 0.0)},
                   {"killed", json_ids(faults.killed())},
                   {"paused", json_ids(faults.paused())},
                   {"joined", json_ids(joined)}};
  if (plan.delay)  // what the holding process did (logs/delay.txt), e.g. delay_wall_ms, delay_queued_protocol
    for (auto& f : stats_fields(logs / "delay.txt", "delay_")) fields.push_back(std::move(f));
  add_summary_fields(fs::path(plan.out_dir) / "summary.json", fields);
}

int report_end(const RunPlan& plan, const Launch& launch, const FollowResult& result, double wall_s) {
  const auto& children = launch.children();
  int failed_agents = 0;
  for (std::size_t i = 1; i < children.size(); ++i) failed_agents += children[i].exit_code != 0;
  if (result.interrupted) return 130;
  if (launch.world().exit_code != 0) {
    std::cerr << "flocktrack run: the world failed (exit " << launch.world().exit_code << "); see "
              << (fs::path(plan.out_dir) / "logs" / "world.log").string() << "\n";
    return 1;
  }
  // The world's own timing (summary.json), not the launcher's: it excludes
  // process start-up and shutdown.
  const std::string summary = read_text(fs::path(plan.out_dir) / "summary.json");
  std::ostringstream line;
  line.precision(1);
  line << std::fixed << "flocktrack run: completed " << result.last_step << " steps in " << wall_s << " s";
  if (const auto join = json_number(summary, "join_s"), first = json_number(summary, "first_step_s"),
      rate = json_number(summary, "steps_per_s_after_first");
      join && first && rate)
    line << " (all joined in " << *join << " s, step 0 in " << *first << " s, then " << *rate << " steps/s)";
  std::cout << line.str() << " -> " << plan.out_dir << " (" << failed_agents << " agent processes exited non-zero)\n";
  return 0;
}

}  // namespace flocktrack::cli
