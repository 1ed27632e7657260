// A small command-line parser shared by every flocktrack program:
// --name VALUE / --name=VALUE options and --flags, --help, and errors that
// name the bad option (the caller exits with code 2).
#pragma once

#include <chrono>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace flocktrack::io {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class CommandLine {
 public:
  CommandLine(std::string program, std::string summary);

  // Declares an option taking a value (`value_name` shown in help).
  CommandLine& option(const std::string& name, const std::string& value_name, const std::string& help,
                      std::optional<std::string> default_value = std::nullopt);
  CommandLine& flag(const std::string& name, const std::string& help);

  // Throws UsageError on unknown options or missing values. Returns false
  // if --help was asked (help text already printed to stdout).
  bool parse(int argc, const char* const* argv);

  bool has(const std::string& name) const;
  std::string get(const std::string& name) const;  // value or default; throws if neither
  std::optional<std::string> get_optional(const std::string& name) const;
  // Typed getters: throw UsageError naming the option and the value.
  long long get_int(const std::string& name, long long min, long long max) const;
  std::optional<long long> get_int_optional(const std::string& name, long long min, long long max) const;
  double get_double(const std::string& name) const;
  // A duration given in seconds, > 0 and <= 86400 (a day); throws UsageError naming the option.
  std::chrono::milliseconds get_seconds(const std::string& name) const;
  bool flag_set(const std::string& name) const;

  std::string help() const;

 private:
  struct Spec {
    std::string value_name;
    std::string help;
    std::optional<std::string> default_value;
    bool is_flag = false;
  };
  std::string program_, summary_;
  std::vector<std::string> order_;
  std::map<std::string, Spec> specs_;
  std::map<std::string, std::string> values_;
};

// A duration as a --*-timeout option's default text, in seconds: "120",
// "0.5". The options' defaults live in the option structs (WorldOptions,
// AgentOptions); the command lines print them from there.
std::string seconds_text(std::chrono::milliseconds d);

}  // namespace flocktrack::io
