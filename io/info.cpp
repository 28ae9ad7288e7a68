#include "io/info.hpp"

#include <algorithm>
#include <vector>

#include "core/batching.hpp"
#include "io/json.hpp"
#include "io/rosbag_format.hpp"

namespace pltrack::io {

namespace {

// A bag's topics (all: info has read the whole file) and the one read;
// connections of one topic (several publishers) count as one.
void add_topics(JsonObject& j, const std::vector<BagTopic>& connections) {
  std::vector<BagTopic> topics;
  for (const BagTopic& c : connections) {
    auto same = std::find_if(topics.begin(), topics.end(), [&](const BagTopic& t) { return t.topic == c.topic; });
    if (same == topics.end()) {
      topics.push_back(c);
    } else {
      same->messages += c.messages;
    }
  }
  std::string list = "[";
  for (const BagTopic& t : topics) {
    JsonObject o;
    o.add("topic", t.topic).add("type", t.type).add("messages", t.messages).add("events", t.events);
    if (list.size() > 1) list += ",";
    list += o.str();
    if (t.selected) j.add("topic", t.topic);
  }
  j.raw("topics", list + "]");
}

}  // namespace

std::string info_json(const std::string& path, const ReaderOptions& options) {
  auto reader = open_events(path, options);
  std::uint64_t n = 0, on = 0, sum_x = 0, sum_y = 0;
  Micros t_first = 0, t_last = 0;
  EventBatch batch;
  while (reader->next_batch(batch, kDefaultReadChunk)) {
    if (n == 0) t_first = batch.t.front();
    t_last = batch.t.back();
    n += batch.size();
    for (std::size_t i = 0; i < batch.size(); ++i) {
      on += batch.p[i];
      sum_x += batch.x[i];
      sum_y += batch.y[i];
    }
  }
  const SensorSize s = reader->sensor();
  const ReadCounts& c = reader->counts();
  JsonObject j;
  j.add("file", path)
      .add("format", format_name(reader->format()))
      .add("width", s.width)
      .add("height", s.height)
      .add("events", n)
      .add("on", on)
      .add("sum_x", sum_x)
      .add("sum_y", sum_y)
      .add("t_first_us", t_first)
      .add("t_last_us", t_last)
      .add("dropped_outside", c.dropped_outside)
      .add("dropped_backwards", c.dropped_backwards)
      .add("dropped_incomplete", c.dropped_incomplete);
  if (auto topics = bag_topics(*reader)) add_topics(j, *topics);
  return j.str();
}

}  // namespace pltrack::io
