// pltrack's public C++ API: a line tracker for event cameras, to embed in a
// perception node or a flight stack (examples/embed/ shows one in a few
// lines). It runs the same code as `pltrack track`, so the rows are the
// CLI's, byte for byte when written with track_csv().
//
//   pltrack::api::Options o;                       // backend, preset, parameters
//   pltrack::api::Tracker t({346, 260}, o);
//   t.on_track([](const pltrack::api::TrackRow& r) { ... });  // each check tick's rows
//   t.push(events.data(), events.size());          // events in time order, any batch size
//   pltrack::api::Summary s = t.finish();
//
// or, for a recording of any format pltrack reads:
//
//   pltrack::api::track_file("rec.raw", o, [](const pltrack::api::TrackRow& r) { ... });
//
// Errors are exceptions: pltrack::api::Error, whose message names the file
// (or "events") and the position (line, byte, event index).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#define PLTRACK_API __attribute__((visibility("default")))

namespace pltrack::api {

// "0.1.0": the library's version (also in pltrackConfigVersion.cmake and pltrack.pc).
PLTRACK_API std::string version();

// One event: time in microseconds (non-decreasing in a stream), pixel
// coordinates inside the sensor, polarity 0 or 1.
struct Event {
  std::int64_t t = 0;
  std::uint16_t x = 0;
  std::uint16_t y = 0;
  std::uint8_t p = 0;
};

struct Sensor {
  int width = 346;  // DAVIS346
  int height = 260;
};

enum class LineState : std::uint8_t { Initializing = 0, Hibernated = 1, Active = 2 };

// One tracked line at one check tick (every 20 ms of event time).
struct TrackRow {
  std::int64_t t_us = 0;     // the check tick
  std::int64_t id = -1;      // stable track ID
  LineState state = LineState::Active;
  double x = 0, y = 0;       // midpoint, px
  double theta_rad = 0;      // direction, (-pi/2, pi/2]
  double length_px = 0;
  double vx_px_s = 0, vy_px_s = 0;  // 0 while HIBERNATED
  std::uint64_t events = 0;  // the line's events
};

// What happened to an input event.
enum class Label : std::uint8_t { Filtered = 0, Dropped = 1, Line = 2, Cluster = 3, Unassigned = 4 };

struct Options {
  std::string backend = "auto";  // auto, reference, tbb, opencl (the outputs are the same)
  std::string preset;  // paper (the spec) or robust; empty: the default, robust (as the CLI)
  std::string params_file;       // a JSON parameter file, on top of the preset (as --params)
  // name=value pairs after the file (as --set); `pltrack params` lists the names.
  std::vector<std::pair<std::string, std::string>> params;
  std::size_t batch = 0;  // most events per microbatch (0: the default)
  int threads = 0;        // tbb backend: threads (0: every hardware thread)
  bool labels = false;    // keep one label per event (Tracker::labels)
};

struct Summary {
  std::string backend;             // the backend that ran
  std::uint64_t events = 0;
  std::uint64_t passed_filter = 0;
  std::uint64_t lines_with_id = 0;
  double mean_lifetime_s = 0;
  double median_lifetime_s = 0;
  std::uint64_t track_rows = 0;
  std::string json;                // what `pltrack track --summary` writes
};

class PLTRACK_API Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The tracks CSV as `pltrack track --tracks` writes it: its header line and
// one row (each with its newline).
PLTRACK_API std::string track_csv_header();
PLTRACK_API std::string track_csv(const TrackRow& row);

using RowCallback = std::function<void(const TrackRow&)>;

// A tracker fed by the caller.
class PLTRACK_API Tracker {
 public:
  // Throws Error for a bad option or parameter.
  explicit Tracker(Sensor sensor, const Options& options = {});
  ~Tracker();
  Tracker(Tracker&&) noexcept;
  Tracker& operator=(Tracker&&) noexcept;

  // Called with every track row, in order, as its check tick is decided.
  void on_track(RowCallback callback);
  // Called after each check tick's rows (also for a tick without any): a
  // node publishes one message per tick from here.
  void on_tick(std::function<void(std::int64_t t_us)> callback);
  // Events in time order, also across calls. A bad event (outside the
  // sensor, back in time, polarity not 0 or 1) throws Error naming its
  // index in the stream, and nothing of that call is tracked: the tracker
  // stays as it was before it.
  void push(const Event* events, std::size_t n);
  void push(const std::vector<Event>& events) { push(events.data(), events.size()); }
  // The same from separate arrays.
  void push(const std::int64_t* t, const std::uint16_t* x, const std::uint16_t* y, const std::uint8_t* p, std::size_t n);
  // Ends the stream. The tracker takes no events afterwards.
  Summary finish();
  // One label per event pushed (Options::labels), in order.
  const std::vector<Label>& labels() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The names of every tracker parameter (`pltrack params`), for
// Options::params: a ROS node reads each from its parameter server.
PLTRACK_API std::vector<std::string> parameter_names();

// The events of a recording of any format pltrack reads, in batches.
class PLTRACK_API Recording {
 public:
  // `topic`: a ROS bag's event topic (empty: the first). Throws Error.
  explicit Recording(const std::string& path, const std::string& topic = "");
  ~Recording();
  Recording(Recording&&) noexcept;
  Recording& operator=(Recording&&) noexcept;
  // Replaces `out` with the next events, at most max_events; false at the end.
  bool next(std::vector<Event>& out, std::size_t max_events = 65536);
  Sensor sensor() const;
  std::string format() const;  // "text", "evt3", "rosbag", ...

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Events of serialized ROS 1 event messages (the wire format), decoded as
// `pltrack track rec.bag` decodes a bag's messages of these types, so that
// a ROS node's tracks equal the CLI's on the bag: dvs_msgs/EventArray,
// prophesee_event_msgs/EventArray, event_camera_msgs/EventPacket (evt3;
// its payloads continue one word stream from message to message).
class PLTRACK_API RosEventDecoder {
 public:
  // `name` (the topic) names the stream in errors. Throws Error for a type
  // other than those three (supports()).
  RosEventDecoder(const std::string& type, const std::string& name);
  ~RosEventDecoder();
  RosEventDecoder(RosEventDecoder&&) noexcept;
  RosEventDecoder& operator=(RosEventDecoder&&) noexcept;
  static bool supports(const std::string& type);
  // Appends the events of the next message. Throws Error naming the message
  // (its index in the stream) and the byte for a malformed message or a bad
  // event (outside the sensor, back in time).
  void decode(const std::uint8_t* data, std::size_t n, std::vector<Event>& out);
  // The sensor size, from the first message.
  bool has_sensor() const;
  Sensor sensor() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Tracks a recording of any format pltrack reads (text, .bin, EVT 2.0 / 3.0,
// AEDAT 4, HDF5, ROS bag; "-" is standard input). `labels`, if given, gets
// one label per event. Throws Error naming the file and the position.
PLTRACK_API Summary track_file(const std::string& path, const Options& options, const RowCallback& on_row,
                               std::vector<Label>* labels = nullptr);

}  // namespace pltrack::api
