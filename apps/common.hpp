// Options shared by the commands that read events.
#pragma once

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

}  // namespace pltrack::cli
