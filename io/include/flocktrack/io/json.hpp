// A minimal ordered JSON object writer for summary files. Non-finite
// numbers become null (JSON has no NaN).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace flocktrack::io {

class JsonObject {
 public:
  JsonObject& number(const std::string& key, double value);
  JsonObject& integer(const std::string& key, std::int64_t value);
  JsonObject& optional_integer(const std::string& key, std::optional<std::int64_t> value);
  JsonObject& integers(const std::string& key, const std::vector<int>& values);  // [1, 2, 3]
  JsonObject& string(const std::string& key, const std::string& value);
  JsonObject& boolean(const std::string& key, bool value);
  JsonObject& raw(const std::string& key, std::string json);  // value already JSON
  // Replaces an existing key's value, or appends.
  JsonObject& set_raw(const std::string& key, std::string json);
  // set_raw of every field of other, in its order.
  JsonObject& merge(const JsonObject& other);
  std::string dump(int indent = 2) const;
  std::string compact() const;  // one line, for nesting with raw()

  static std::string quote(const std::string& s);
  static std::string format_number(double v);

 private:
  std::vector<std::pair<std::string, std::string>> fields_;
};

}  // namespace flocktrack::io
