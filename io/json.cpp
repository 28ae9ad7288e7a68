#include "io/json.hpp"

#include <charconv>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace pltrack::io {
namespace {

std::string number_text(const nlohmann::json& v) {
  if (v.is_number_unsigned()) return std::to_string(v.get<std::uint64_t>());
  if (v.is_number_integer()) return std::to_string(v.get<std::int64_t>());
  // Shortest text that reads back to the same double.
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v.get<double>());
  return std::string(buf, r.ptr);
}

}  // namespace

std::vector<JsonMember> read_flat_json_object(std::string_view text, const std::string& source) {
  nlohmann::ordered_json doc;
  try {
    doc = nlohmann::ordered_json::parse(text.begin(), text.end());
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte is 1-based: the byte where parsing failed.
    const std::size_t at = e.byte > 0 ? e.byte - 1 : 0;
    throw std::invalid_argument(source + ": byte " + std::to_string(at) + ": malformed JSON");
  }
  if (!doc.is_object()) throw std::invalid_argument(source + ": expected a JSON object {\"name\": value, ...}");
  if (const auto it = doc.find("params"); it != doc.end() && it->is_object()) doc = *it;
  std::vector<JsonMember> out;
  for (const auto& [name, value] : doc.items()) {
    if (value.is_boolean()) {
      out.push_back({name, value.get<bool>() ? "true" : "false"});
    } else if (value.is_number()) {
      out.push_back({name, number_text(value)});
    } else {
      throw std::invalid_argument(source + ": member \"" + name + "\": expected a number or true/false");
    }
  }
  return out;
}

bool has_params_member(std::string_view text) {
  const nlohmann::ordered_json doc = nlohmann::ordered_json::parse(text.begin(), text.end(), nullptr, false);
  if (!doc.is_object()) return false;
  const auto it = doc.find("params");
  return it != doc.end() && it->is_object();
}

}  // namespace pltrack::io
