#include "io/sensor.hpp"

#include <array>
#include <charconv>

namespace pltrack::io {
namespace {

struct NamedSensor {
  std::string_view name;
  SensorSize size;
};

constexpr std::array<NamedSensor, 7> kSensors{{
    {"davis346", {346, 260}},
    {"davis240", {240, 180}},
    {"davis240c", {240, 180}},
    {"dvs128", {128, 128}},
    {"vga", {640, 480}},
    {"gen3", {640, 480}},
    {"gen4", {1280, 720}},
}};

bool parse_dimension(std::string_view s, int& out) {
  if (s.empty()) return false;
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && ptr == s.data() + s.size() && out > 0 && out <= 65535;
}

}  // namespace

std::optional<SensorSize> parse_sensor(std::string_view text) {
  for (const auto& s : kSensors) {
    if (s.name == text) return s.size;
  }
  const auto sep = text.find('x');
  if (sep == std::string_view::npos) return std::nullopt;
  SensorSize size;
  if (!parse_dimension(text.substr(0, sep), size.width) ||
      !parse_dimension(text.substr(sep + 1), size.height)) {
    return std::nullopt;
  }
  return size;
}

std::string sensor_names_help() {
  std::string out = "WxH or one of:";
  for (const auto& s : kSensors) {
    out += ' ';
    out += s.name;
    out += " (" + std::to_string(s.size.width) + "x" + std::to_string(s.size.height) + ")";
  }
  return out;
}

}  // namespace pltrack::io
