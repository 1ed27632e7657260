#include "flocktrack/io/cli.hpp"

#include <cmath>
#include <iostream>

namespace flocktrack::io {

CommandLine::CommandLine(std::string program, std::string summary)
    : program_(std::move(program)), summary_(std::move(summary)) {}

CommandLine& CommandLine::option(const std::string& name, const std::string& value_name, const std::string& help,
                                 std::optional<std::string> default_value) {
  order_.push_back(name);
  specs_[name] = {value_name, help, std::move(default_value), false};
  return *this;
}

CommandLine& CommandLine::flag(const std::string& name, const std::string& help) {
  order_.push_back(name);
  specs_[name] = {"", help, std::nullopt, true};
  return *this;
}

bool CommandLine::parse(int argc, const char* const* argv) {
  for (int i = 0; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      std::cout << help();
      return false;
    }
    if (arg.rfind("--", 0) != 0) throw UsageError("unexpected argument '" + arg + "' (see --help)");
    std::string name = arg.substr(2), value;
    bool inline_value = false;
    if (const auto eq = name.find('='); eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
      inline_value = true;
    }
    const auto spec = specs_.find(name);
    if (spec == specs_.end()) throw UsageError("unknown option --" + name + " (see --help)");
    if (spec->second.is_flag) {
      if (inline_value) throw UsageError("--" + name + " takes no value");
      values_[name] = std::string(1, '1');  // not = "1": GCC 12 warns falsely (-Wrestrict) on that assignment
      continue;
    }
    if (!inline_value) {
      if (i + 1 >= argc) throw UsageError("--" + name + " needs a value " + spec->second.value_name);
      value = argv[++i];
    }
    values_[name] = value;
  }
  return true;
}

bool CommandLine::has(const std::string& name) const { return values_.count(name) > 0; }

std::optional<std::string> CommandLine::get_optional(const std::string& name) const {
  if (auto it = values_.find(name); it != values_.end()) return it->second;
  if (auto it = specs_.find(name); it != specs_.end() && it->second.default_value) return it->second.default_value;
  return std::nullopt;
}

std::string CommandLine::get(const std::string& name) const {
  auto v = get_optional(name);
  if (!v) throw UsageError("--" + name + " is required (see --help)");
  return *v;
}

std::optional<long long> CommandLine::get_int_optional(const std::string& name, long long min, long long max) const {
  const auto v = get_optional(name);
  if (!v) return std::nullopt;
  std::size_t used = 0;
  long long x = 0;
  try {
    x = std::stoll(*v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != v->size()) throw UsageError("--" + name + " must be an integer, got '" + *v + "'");
  if (x < min || x > max)
    throw UsageError("--" + name + " must be in [" + std::to_string(min) + ", " + std::to_string(max) + "], got " +
                     *v);
  return x;
}

long long CommandLine::get_int(const std::string& name, long long min, long long max) const {
  auto v = get_int_optional(name, min, max);
  if (!v) throw UsageError("--" + name + " is required (see --help)");
  return *v;
}

double CommandLine::get_double(const std::string& name) const {
  const std::string v = get(name);
  std::size_t used = 0;
  double x = 0;
  try {
    x = std::stod(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != v.size() || !std::isfinite(x))
    throw UsageError("--" + name + " must be a finite number, got '" + v + "'");
  return x;
}

std::chrono::milliseconds CommandLine::get_seconds(const std::string& name) const {
  const double seconds = get_double(name);
  if (!(seconds > 0.0 && seconds <= 86400.0))
    throw UsageError("--" + name + " must be > 0 and <= 86400 seconds, got " + get(name));
  return std::chrono::milliseconds(static_cast<long long>(seconds * 1000));
}

bool CommandLine::flag_set(const std::string& name) const { return values_.count(name) > 0; }

std::string CommandLine::help() const {
  std::string out = "usage: " + program_ + " [options]\n\n" + summary_ + "\n\noptions:\n";
  for (const auto& name : order_) {
    const Spec& s = specs_.at(name);
    std::string left = "  --" + name + (s.is_flag ? "" : " " + s.value_name);
    if (left.size() < 28) left.resize(28, ' ');
    else left += "\n" + std::string(28, ' ');
    out += left + s.help;
    if (s.default_value) out += " (default: " + *s.default_value + ")";
    out += "\n";
  }
  out += "  --help                    show this help\n";
  return out;
}

std::string seconds_text(std::chrono::milliseconds d) {
  std::ostringstream out;
  out << static_cast<double>(d.count()) / 1000.0;
  return out.str();
}

}  // namespace flocktrack::io
