#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <utility>

#include "io/input_error.hpp"
#include "io/reader.hpp"

namespace pltrack::io {

// "byte 4096": the position of an error in a binary file.
inline std::string byte_at(std::uint64_t offset) { return "byte " + std::to_string(offset); }

// The checks every reader applies to every decoded event, in one place:
// coordinates inside the sensor, time never going backwards. `position` is
// a callable giving "line 12" or "byte 4096", only evaluated on failure.
class EventValidator {
 public:
  EventValidator(std::string file, SensorSize sensor, bool drop_invalid)
      : file_(std::move(file)), sensor_(sensor), drop_(drop_invalid) {}

  void set_sensor(SensorSize s) { sensor_ = s; }
  const SensorSize& sensor() const { return sensor_; }
  const ReadCounts& counts() const { return counts_; }
  const std::string& file() const { return file_; }

  // Returns true if the event is to be kept (then it is safe to narrow x, y).
  template <class Position>
  bool accept(Micros t, std::int64_t x, std::int64_t y, Position&& position) {
    if (x < 0 || y < 0 || x >= sensor_.width || y >= sensor_.height || (have_last_ && t < last_t_)) [[unlikely]] {
      return reject(t, x, y, position);
    }
    last_t_ = t;
    have_last_ = true;
    return true;
  }

  // An event accept() does not keep as it is: dropped and counted, or an
  // error. Out of line, so that accept's common path stays small.
  template <class Position>
  [[gnu::noinline, gnu::cold]] bool reject(Micros t, std::int64_t x, std::int64_t y, Position&& position) {
    if (x < 0 || y < 0 || x >= sensor_.width || y >= sensor_.height) {
      if (drop_) {
        ++counts_.dropped_outside;
        return false;
      }
      fail(position(), "event at (" + std::to_string(x) + ", " + std::to_string(y) +
                           ") is outside the " + std::to_string(sensor_.width) + "x" +
                           std::to_string(sensor_.height) + " sensor");
    }
    if (have_last_ && t < last_t_) {
      if (drop_) {
        ++counts_.dropped_backwards;
        return false;
      }
      fail(position(), "timestamp " + std::to_string(t) + " us goes backwards (previous " +
                           std::to_string(last_t_) + " us)");
    }
    last_t_ = t;
    have_last_ = true;
    return true;
  }

  // For a decoder's fast loop over many events: an event with x, y inside
  // the sensor and t >= last_t() is one accept() keeps, and its only trace
  // in the validator is the last time, which passed(t) records. The loop
  // keeps those events itself, calls passed(last kept t) before it asks
  // accept() about any other event, and once more at its end; the result
  // is that of accept() on every event.
  Micros last_t() const { return have_last_ ? last_t_ : std::numeric_limits<Micros>::min(); }
  // A time word (ReaderOptions::time_markers): the stream is at t;
  // a later event before t goes backwards.
  void passed_time(Micros t) {
    if (!have_last_ || t > last_t_) passed(t);
  }
  void passed(Micros t) {
    last_t_ = t;
    have_last_ = true;
  }

  // An event the decoder cannot complete (no time base, no row, no vector
  // base): an error, or dropped and counted with drop_invalid.
  template <class Position>
  void incomplete(std::uint64_t n, Position&& position, const char* what) {
    if (drop_) {
      counts_.dropped_incomplete += n;
      return;
    }
    fail(position(), what);
  }

  [[noreturn]] void fail(const std::string& position, const std::string& what) const {
    throw InputError(file_ + ": " + position + ": " + what);
  }

 private:
  std::string file_;
  SensorSize sensor_;
  bool drop_;
  bool have_last_ = false;
  Micros last_t_ = 0;
  ReadCounts counts_;
};

}  // namespace pltrack::io
