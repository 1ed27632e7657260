// `flocktrack record FILE|DIR`: checks a run record (record.pb) and prints a
// summary: frames, first/last step, whether the end frame is there or where
// the record stops, agents. Exit 0 whole, 1 truncated (a crashed run), 2 not
// a record (or bad usage). --json prints the summary as JSON instead, with the
// fields of summary.json that the record holds (for `flocktrack report` on a
// crashed run's folder).
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>

#include "commands.hpp"
#include "flocktrack/common/run_model.hpp"
#include "flocktrack/io/json.hpp"
#include "flocktrack/io/record_file.hpp"
#include "flocktrack/io/run_recorder.hpp"
#include "flocktrack/io/scenario.hpp"

namespace flocktrack::cli {
namespace {

const char* kHelp =
    "usage: flocktrack record [--json] FILE|DIR\n\n"
    "Checks a run record (record.pb, or DIR/record.pb) and prints a summary: frames,\n"
    "first and last step, whether the end frame is there or where the record stops, agents.\n\n"
    "  --json   print the summary as JSON, with the summary.json fields the record holds\n\n"
    "Exit codes: 0 a whole record, 1 a truncated one (a crashed run: valid up to where it\n"
    "stops), 2 not a record or bad usage.\n";

const char* status_name(io::RecordCheck::Status s) {
  switch (s) {
    case io::RecordCheck::Status::Whole:
      return "whole";
    case io::RecordCheck::Status::Truncated:
      return "truncated";
    case io::RecordCheck::Status::NotARecord:
      break;
  }
  return "not a record";
}

int exit_code(io::RecordCheck::Status s) {
  switch (s) {
    case io::RecordCheck::Status::Whole:
      return 0;
    case io::RecordCheck::Status::Truncated:
      return 1;
    case io::RecordCheck::Status::NotARecord:
      break;
  }
  return 2;
}

std::string ids_text(const std::vector<int>& ids) {
  std::string out;
  for (int id : ids) out += (out.empty() ? "" : ", ") + std::to_string(id);
  return out;
}

void print_text(const std::filesystem::path& path, const io::RecordCheck& r) {
  std::cout << path.string() << ": " << status_name(r.status);
  if (!r.problem.empty()) std::cout << " (" << r.problem << ")";
  std::cout << "\n";
  if (!r.has_header) return;
  std::cout << "  run:    " << r.source << ", scenario '" << r.scenario_name << "', law " << r.law
            << (r.dds.empty() ? "" : ", dds " + r.dds) << ", seed " << r.seed << ", " << r.dimensions << "-D, dt "
            << r.dt << ", " << r.planned_steps << " steps planned\n";
  std::cout << "  frames: " << r.frames << " whole (" << r.step_frames << " steps, " << r.dropped_ids.size()
            << " dropped" << (r.has_end ? ", end" : "") << "), " << r.valid_bytes << " of " << r.file_bytes
            << " bytes valid\n";
  if (r.step_frames > 0) std::cout << "  steps:  " << r.first_step << " .. " << r.last_step << "\n";
  else std::cout << "  steps:  none\n";
  std::cout << "  end:    "
            << (r.has_end ? (r.completed ? std::string("completed")
                                         : "not completed" + (r.end_reason.empty() ? "" : ": " + r.end_reason))
                          : "none: the record stops after step " + std::to_string(r.last_step))
            << "\n";
  std::cout << "  agents: " << r.agents << " at the start";
  if (r.step_frames > 0) std::cout << ", " << r.alive_at_last_step << " alive at step " << r.last_step;
  if (!r.dropped_ids.empty()) std::cout << "; dropped: " << ids_text(r.dropped_ids);
  std::cout << "\n";
}

void print_json(const io::RecordCheck& r) {
  io::JsonObject j;
  if (r.has_header) {
    try {
      RunModel s = io::parse_scenario(r.scenario_text, {}, io::TargetLoading::Skip);
      s.agents = r.agents;  // as run (--agents may have overridden the file)
      s.seed = r.seed;
      j = io::run_description(s, r.law, r.source, r.dds);
    } catch (const std::exception&) {
      // a scenario text this version does not accept: the header's own fields only
      j.string("scenario", r.scenario_name).string("law", r.law).string("source", r.source);
      j.integer("agents", r.agents).integer("dimensions", r.dimensions).number("dt", r.dt);
    }
  }
  j.boolean("completed", r.has_end && r.completed);
  const std::string reason = r.has_end ? r.end_reason : r.problem;
  if (!reason.empty()) j.string("reason", reason);
  j.integer("steps", r.last_step)
      .string("record_status", status_name(r.status))
      .string("record_problem", r.problem)
      .integer("record_frames", r.frames)
      .boolean("record_end", r.has_end);
  std::cout << j.dump() << "\n";
}

}  // namespace

int record_command(int argc, const char* const* argv) {
  bool json = false;
  std::string target;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::cout << kHelp;
      return 0;
    }
    if (a == "--json") {
      json = true;
    } else if (a.rfind('-', 0) == 0 || !target.empty()) {
      std::cerr << "flocktrack record: unexpected argument '" << a << "'\n\n" << kHelp;
      return 2;
    } else {
      target = a;
    }
  }
  if (target.empty()) {
    std::cerr << "flocktrack record: give a record.pb file or a run folder\n\n" << kHelp;
    return 2;
  }
  std::filesystem::path path = target;
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) path /= "record.pb";
  const io::RecordCheck r = io::check_record(path);
  if (json) print_json(r);
  else print_text(path, r);
  if (r.status == io::RecordCheck::Status::NotARecord)
    std::cerr << "flocktrack record: " << path.string() << " is not a run record: " << r.problem << "\n";
  return exit_code(r.status);
}

}  // namespace flocktrack::cli
