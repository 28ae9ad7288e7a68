// Options shared by the commands that read events.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>

#include "apps/args.hpp"
#include "io/reader.hpp"
#include "io/sensor.hpp"

namespace pltrack::cli {

inline io::ReaderOptions take_reader_options(Args& args) {
  io::ReaderOptions o;
  if (auto s = args.value("--sensor")) {
    o.sensor = io::parse_sensor(*s);
    if (!o.sensor) throw UsageError("bad --sensor \"" + *s + "\": " + io::sensor_names_help());
  }
  o.drop_invalid = args.flag("--drop-invalid");
  o.topic = args.value("--topic").value_or("");
  return o;
}

inline double parse_number(const char* name, const std::string& v) {
  try {
    std::size_t used = 0;
    const double d = std::stod(v, &used);
    if (used != v.size()) throw std::invalid_argument("trailing text");
    return d;
  } catch (const std::logic_error&) {
    throw UsageError(std::string("bad ") + name + " \"" + v + "\"");
  }
}

// A number option, if given.
inline std::optional<double> take_number(Args& args, const char* name) {
  const auto v = args.value(name);
  if (!v) return std::nullopt;
  return parse_number(name, *v);
}

}  // namespace pltrack::cli
