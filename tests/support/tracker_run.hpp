// Runs of the tracker for the backends' identity tests, and their
// comparison: in memory (Tracker::push, no pipeline), every label and track
// row as text; or on a file through run_track, the tracks and labels CSV
// and the summary's members.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <utility>

#include "cli.hpp"
#include "core/events.hpp"
#include "pipeline/recorder.hpp"
#include "pipeline/track_run.hpp"
#include "synth.hpp"
#include "test_data.hpp"
#include "tracker/tracker.hpp"

namespace pltrack::test {

// Every label ("index,label,object" lines) and track row (as the tracks CSV).
class Capture final : public TrackerObserver {
 public:
  void on_label(std::uint64_t index, Label label, std::int64_t object) override {
    labels += std::to_string(index) + ',' + label_name(label) + ',' + std::to_string(object) + '\n';
  }
  void on_track(const TrackRow& r) override { append_track_csv(tracks, r); }
  std::string labels, tracks;
};

// run_stream's `push`: the whole stream in one Tracker::push.
inline constexpr std::size_t kWholeStream = std::numeric_limits<std::size_t>::max();

// Tracks a stream in memory with microbatches of at most `batch` events,
// pushed in input batches of `push` events; `after` (if set) sees the
// tracker after finish(). Returns {labels, tracks} as Capture has them.
inline std::pair<std::string, std::string> run_stream(const EventBatch& s, SensorSize sensor, const Params& p,
                                                      std::unique_ptr<Backend> backend, std::size_t batch,
                                                      std::size_t push = kWholeStream,
                                                      const std::function<void(const Tracker&)>& after = {}) {
  Capture cap;
  Tracker tr(sensor, p, std::move(backend), &cap, batch);
  if (push == kWholeStream) {
    tr.push(s);
  } else {
    for (std::size_t b = 0; b < s.size(); b += push) {
      EventBatch part;
      for (std::size_t i = b; i < std::min(s.size(), b + push); ++i) part.push_back(s[i]);
      tr.push(part);
    }
  }
  tr.finish();
  if (after) after(tr);
  return {cap.labels, cap.tracks};
}

// A whole run through run_track: the output files' bytes and the summary.
struct TrackedFile {
  std::string tracks, labels;
  std::map<std::string, std::string> summary;  // without the members that name the backend or measure time
  std::map<std::string, std::string> all;      // every member, the backend's own included
};

// Tracks `input` with `backend` (files tracks-BACKEND.csv, labels-BACKEND.csv
// and, with `summary_file`, summary-BACKEND.json in tmp).
inline TrackedFile track_file(const std::string& input, const std::string& backend, std::size_t batch,
                              const TempDir& tmp, const Params& params = {},
                              const BackendOptions& backend_options = {}, bool summary_file = false) {
  static const std::set<std::string> ignored = {"backend", "wall_s", "events_per_s"};
  TrackOptions o;
  o.input = input;
  o.backend = backend;
  o.backend_options = backend_options;
  o.batch = batch;
  o.params = params;
  o.tracks_path = tmp.file("tracks-" + backend + ".csv");
  o.labels_path = tmp.file("labels-" + backend + ".csv");
  if (summary_file) o.summary_path = tmp.file("summary-" + backend + ".json");
  const TrackFigures f = run_track(o);
  TrackedFile out;
  out.tracks = read_file(o.tracks_path);
  out.labels = read_file(o.labels_path);
  out.all = json_members(f.summary_json);
  for (const auto& [k, v] : out.all) {
    if (!ignored.count(k)) out.summary[k] = v;
  }
  return out;
}

// Expects `run` (by the backend named `backend`) to have the reference's
// bytes: tracks CSV, labels CSV (reporting the first line that differs) and
// every summary member of the reference's.
inline void expect_same_outputs(const TrackedFile& ref, const TrackedFile& run, const std::string& backend,
                                const std::string& what) {
  EXPECT_EQ(run.all.at("backend"), "\"" + backend + "\"");
  EXPECT_TRUE(ref.tracks == run.tracks) << what << ": tracks CSV differs (" << ref.tracks.size() << " vs "
                                        << run.tracks.size() << " bytes)";
  if (ref.labels != run.labels) {
    std::size_t line = 0, i = 0;
    while (i < ref.labels.size() && i < run.labels.size() && ref.labels[i] == run.labels[i]) line += ref.labels[i++] == '\n';
    ADD_FAILURE() << what << ": labels CSV differs from line " << line + 1;
  }
  for (const auto& [k, v] : ref.summary) {
    const auto it = run.summary.find(k);
    if (it == run.summary.end()) {
      ADD_FAILURE() << what << ": summary member " << k << " missing";
    } else {
      EXPECT_EQ(it->second, v) << what << ": summary member " << k;
    }
  }
}

}  // namespace pltrack::test
