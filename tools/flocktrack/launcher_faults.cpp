#include "launcher_faults.hpp"

#include <signal.h>

#include <algorithm>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "flocktrack/io/cli.hpp"
#include "launch.hpp"

namespace flocktrack::cli {

Fault parse_fault(const std::string& option, const std::string& text, bool with_duration, int max_count,
                  const std::string& count_why, double end_s) {
  const std::string form = with_duration ? "K@T,D" : "K@T";
  const auto at = text.find('@');
  const auto comma = text.find(',');
  Fault f;
  try {
    if (at == std::string::npos || (with_duration != (comma != std::string::npos))) throw std::invalid_argument(form);
    std::size_t used = 0;
    f.count = std::stoi(text.substr(0, at), &used);
    if (used != at) throw std::invalid_argument(form);
    const std::string t = text.substr(at + 1, with_duration ? comma - at - 1 : std::string::npos);
    f.at_s = std::stod(t, &used);
    if (used != t.size()) throw std::invalid_argument(form);
    if (with_duration) {
      const std::string d = text.substr(comma + 1);
      f.duration_s = std::stod(d, &used);
      if (used != d.size()) throw std::invalid_argument(form);
    }
  } catch (const std::exception&) {
    throw io::UsageError("--" + option + " takes " + form + " (agents @ simulated seconds" +
                         (with_duration ? ", wall seconds stopped" : "") + "), got '" + text + "'");
  }
  if (f.count < 1 || f.count > max_count)
    throw io::UsageError("--" + option + " " + text + ": K must be 1.." + std::to_string(max_count) + count_why);
  if (!(f.at_s >= 0.0 && f.at_s < end_s))
    throw io::UsageError("--" + option + " " + text + ": T must be within the run, 0 <= T < " +
                         (std::ostringstream() << end_s).str() + " s");
  if (with_duration && !(f.duration_s > 0.0 && f.duration_s <= 3600.0))
    throw io::UsageError("--" + option + " " + text + ": D must be > 0 and <= 3600 s");
  return f;
}

FaultInjector::FaultInjector(std::optional<Fault> kill, std::optional<Fault> pause, std::optional<Fault> join,
                             double dt)
    : kill_(kill), pause_(pause), join_(join), dt_(dt) {}

void FaultInjector::apply(int step, Launch& launch) {
  const double t = step * dt_;
  if (due(join_, t)) start_joiners(step, launch);
  if (due(kill_, t)) kill_victims(step, launch);
  if (due(pause_, t)) pause_victims(step, launch);
}

// True once, when the fault's time has come.
bool FaultInjector::due(std::optional<Fault>& fault, double t) {
  if (!fault || fault->done || t < fault->at_s) return false;
  fault->done = true;
  return true;
}

void FaultInjector::start_joiners(int step, Launch& launch) {
  std::cerr << "\nflocktrack run: starting " << join_->count << " joining agents at step " << step << "\n";
  for (int j = 0; j < join_->count; ++j) joiner_pids_.push_back(launch.spawn_agent(launch.agents() + j));
  launch.write_pids();
}

void FaultInjector::kill_victims(int step, const Launch& launch) {
  for (const auto& [id, pid] : victims(kill_->count, launch)) {
    kill(pid, SIGKILL);
    killed_.push_back(id);
    std::cerr << "\nflocktrack run: killed agent id " << id << " (pid " << pid << ") at step " << step << "\n";
  }
}

void FaultInjector::pause_victims(int step, const Launch& launch) {
  const auto until =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(pause_->duration_s));
  for (const auto& [id, pid] : victims(pause_->count, launch)) {
    kill(pid, SIGSTOP);
    paused_.push_back(id);
    to_resume_.emplace_back(pid, until);
    std::cerr << "\nflocktrack run: paused agent id " << id << " (pid " << pid << ") at step " << step << " for "
              << pause_->duration_s << " s\n";
  }
}

std::vector<std::pair<int, pid_t>> FaultInjector::victims(int count, const Launch& launch) const {
  auto faulted = [&](int id) {
    return std::find(killed_.begin(), killed_.end(), id) != killed_.end() ||
           std::find(paused_.begin(), paused_.end(), id) != paused_.end();
  };
  std::vector<std::pair<int, pid_t>> by_id;
  for (const Child& c : launch.children()) {
    const auto id = launch.world_output().id_of(c.pid);
    if (c.exit_code >= 0 || !id || faulted(*id)) continue;
    by_id.emplace_back(*id, c.pid);
  }
  std::sort(by_id.rbegin(), by_id.rend());
  by_id.resize(std::min<std::size_t>(by_id.size(), static_cast<std::size_t>(count)));
  return by_id;
}

void FaultInjector::resume_due() {
  for (auto it = to_resume_.begin(); it != to_resume_.end();) {
    if (Clock::now() < it->second) {
      ++it;
      continue;
    }
    kill(it->first, SIGCONT);
    it = to_resume_.erase(it);
  }
}

void FaultInjector::resume_all() {
  for (const auto& [pid, when] : to_resume_) kill(pid, SIGCONT);
  to_resume_.clear();
}

}  // namespace flocktrack::cli
