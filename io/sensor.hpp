#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "core/events.hpp"

namespace pltrack::io {

// "WxH" (e.g. 640x480) or a name: davis346, davis240, dvs128, vga, gen4.
// Returns nullopt for anything else.
std::optional<SensorSize> parse_sensor(std::string_view text);

// The names parse_sensor knows, for --help texts.
std::string sensor_names_help();

}  // namespace pltrack::io
