// JSON, in one place: a small object writer (keys in insertion order, fixed
// number formatting so that the same figures give the same bytes on every
// run, strings escaped) and a reader of flat name/value objects (parameter
// files) built on nlohmann::json, which only io/json.cpp includes.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace pltrack::io {

inline std::string json_quote(std::string_view s) {
  std::string out = "\"";
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += ch;
        }
    }
  }
  return out + "\"";
}

// Values as JSON text. Doubles get a fixed number of decimals (the same
// bytes for the same value on every run); non-finite ones become null.
inline std::string json_value(std::string_view v) { return json_quote(v); }
inline std::string json_value(const char* v) { return json_quote(v); }
inline std::string json_value(const std::string& v) { return json_quote(v); }
inline std::string json_value(bool v) { return v ? "true" : "false"; }
inline std::string json_value(std::int64_t v) { return std::to_string(v); }
inline std::string json_value(std::uint64_t v) { return std::to_string(v); }
inline std::string json_value(int v) { return std::to_string(v); }
inline std::string json_value(double v, int decimals = 6) {
  if (!std::isfinite(v)) return "null";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

class JsonObject {
 public:
  template <class T>
  JsonObject& add(std::string_view key, const T& value) {
    return raw(key, json_value(value));
  }
  JsonObject& add(std::string_view key, double value, int decimals) { return raw(key, json_value(value, decimals)); }
  // A value that is already JSON (a nested object or array).
  JsonObject& raw(std::string_view key, std::string_view json) {
    if (!body_.empty()) body_ += ", ";
    body_ += json_quote(key);
    body_ += ": ";
    body_ += json;
    return *this;
  }
  std::string str() const { return "{" + body_ + "}"; }
  bool empty() const { return body_.empty(); }

 private:
  std::string body_;
};

// One member of a flat JSON object: its name and its value as text that
// reads back to the same value ("true" / "false", integers as written,
// other numbers as the shortest text that reads back to the same double).
struct JsonMember {
  std::string name;
  std::string value;
};

// The members of a JSON object whose values are numbers or booleans, in the
// order written. If the object has a member "params" that is an object (a
// `pltrack track` summary), its members are returned instead, so a summary
// can be fed back as a parameter file. Throws std::invalid_argument naming
// `source` and the byte offset for malformed JSON, and the member for a
// value of another type.
std::vector<JsonMember> read_flat_json_object(std::string_view text, const std::string& source);
// Whether `text` is a JSON object with an object member "params" (a
// `pltrack track` summary); false for malformed JSON too.
bool has_params_member(std::string_view text);

}  // namespace pltrack::io
