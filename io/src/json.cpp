#include "flocktrack/io/json.hpp"

#include <cmath>
#include <cstdio>

namespace flocktrack::io {

std::string JsonObject::quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string JsonObject::format_number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

JsonObject& JsonObject::number(const std::string& key, double value) { return raw(key, format_number(value)); }

JsonObject& JsonObject::integers(const std::string& key, const std::vector<int>& values) {
  std::string json = "[";
  for (std::size_t i = 0; i < values.size(); ++i) json += (i ? ", " : "") + std::to_string(values[i]);
  return raw(key, json + "]");
}
JsonObject& JsonObject::integer(const std::string& key, std::int64_t value) { return raw(key, std::to_string(value)); }
JsonObject& JsonObject::optional_integer(const std::string& key, std::optional<std::int64_t> value) {
  return raw(key, value ? std::to_string(*value) : "null");
}
JsonObject& JsonObject::string(const std::string& key, const std::string& value) { return raw(key, quote(value)); }
JsonObject& JsonObject::boolean(const std::string& key, bool value) { return raw(key, value ? "true" : "false"); }
JsonObject& JsonObject::raw(const std::string& key, std::string json) {
  fields_.emplace_back(key, std::move(json));
  return *this;
}
JsonObject& JsonObject::set_raw(const std::string& key, std::string json) {
  for (auto& [k, v] : fields_)
    if (k == key) {
      v = std::move(json);
      return *this;
    }
  return raw(key, std::move(json));
}

JsonObject& JsonObject::merge(const JsonObject& other) {
  for (const auto& [k, v] : other.fields_) set_raw(k, v);
  return *this;
}

std::string JsonObject::dump(int indent) const {
  const std::string pad(indent, ' ');
  std::string out = "{\n";
  for (std::size_t i = 0; i < fields_.size(); ++i)
    out += pad + quote(fields_[i].first) + ": " + fields_[i].second + (i + 1 < fields_.size() ? ",\n" : "\n");
  return out + "}\n";
}

}  // namespace flocktrack::io

namespace flocktrack::io {

std::string JsonObject::compact() const {
  std::string out = "{";
  for (std::size_t i = 0; i < fields_.size(); ++i)
    out += (i ? ", " : "") + quote(fields_[i].first) + ": " + fields_[i].second;
  return out + "}";
}

}  // namespace flocktrack::io
