// Many recordings at once: `pltrack batch` (and the Python module's
// batch_row for pltrack.dask). Each recording is one `run_track` with its
// outputs under the output folder; whole recordings run in parallel.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "pipeline/track_run.hpp"

namespace pltrack {

// One recording of a batch: where it is, and its outputs' name under the
// output folder without extension ("day1/flight3.raw" -> OUT/day1/flight3.raw.*).
struct BatchItem {
  std::string input;
  std::string name;
};

// The recordings named by `args`: files (named as their file name), folders
// (every file in them, recursively, whose first bytes are a format pltrack
// reads; named by their path inside the folder), and @list.txt (one path per
// line, blank lines and # comments skipped; named as files). In the order
// given, folders sorted. Throws std::invalid_argument for an input that does
// not exist or two recordings that would share a name.
std::vector<BatchItem> batch_inputs(const std::vector<std::string>& args);

// The summary.csv columns of one recording.
struct BatchRow {
  std::string file;  // BatchItem::input
  std::string format;
  std::uint64_t events = 0;
  double duration_s = 0;  // last - first event
  std::uint64_t lines_with_id = 0;
  double mean_lifetime_s = 0;
  double events_per_s = 0;
  std::string status;  // "ok" (tracked now), "kept" (complete from an earlier run), "error"
  std::string error;   // the error message, for "error"
};

inline constexpr const char* kBatchCsvHeader =
    "file,format,events,duration_s,lines_with_id,mean_lifetime_s,events_per_s,status,error\n";
std::string batch_csv_row(const BatchRow& row);
// Parses summary.csv rows (the header skipped); rows it cannot read are left out.
std::vector<BatchRow> parse_batch_csv(const std::string& text);

// The output paths of a recording in `out_dir`.
struct BatchOutputs {
  std::string tracks, labels, summary;
};
BatchOutputs batch_outputs(const std::string& out_dir, const BatchItem& item, bool labels);

// Tracks one recording into its outputs (tracks, labels if asked, summary:
// all atomic, the summary last, so that a summary there means the recording
// is complete). Never throws for the recording's own errors: they become
// an "error" row (and no output of it is left).
BatchRow track_to_outputs(const BatchItem& item, const BatchOutputs& out, const TrackOptions& options);

struct BatchOptions {
  std::string out_dir;
  unsigned jobs = 0;      // recordings at once (0: every hardware thread)
  bool labels = false;    // also OUT/<name>.labels.csv
  bool force = false;     // redo recordings whose outputs are complete
  TrackOptions track;     // parameters, backend, ... (input and outputs set per recording)
  // After each recording (from any thread, one call at a time): done so far, total, its row.
  std::function<void(std::size_t done, std::size_t total, const BatchRow& row)> progress;
};

struct BatchResult {
  std::vector<BatchRow> rows;  // in the order of the items
  std::size_t failed = 0;
  std::size_t kept = 0;
};

// Runs every item (resuming: a recording whose summary is there and whose
// row the previous OUT/summary.csv holds is kept, unless force) and writes
// OUT/summary.csv (atomically, rows in the order of the items).
BatchResult run_batch(const std::vector<BatchItem>& items, const BatchOptions& options);

}  // namespace pltrack
