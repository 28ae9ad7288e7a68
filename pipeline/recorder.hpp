// What a tracking run writes: tracks CSV, labels CSV, and the lifetime
// figures of the summary. All files are written atomically at commit().
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "io/file.hpp"
#include "tracker/tracker_core.hpp"

namespace pltrack {

inline constexpr const char* kTrackCsvHeader = "t_us,id,state,x,y,theta_rad,length_px,vx_px_s,vy_px_s,events\n";
inline constexpr const char* kLabelCsvHeader = "index,label,object\n";
// Binary labels (a labels path ending in .bin; docs/formats.md): this magic,
// then 5 bytes per input event in input order: the Label (uint8) and the
// object (int32, little-endian, -1 for none). About 3.4x smaller than the CSV.
inline constexpr char kLabelBinaryMagic[8] = {'P', 'L', 'T', 'L', 'B', 'L', '1', '\n'};

// One track row as CSV (fixed decimals: the same bytes on every run).
void append_track_csv(std::string& out, const TrackRow& r);

struct LifetimeFigures {
  std::uint64_t ids = 0;
  double mean_s = 0;
  double median_s = 0;
  double max_s = 0;
};

// First and last report time of every ID: lifetime = last - first.
class LifetimeStats {
 public:
  void observe(std::int64_t id, Micros t);
  LifetimeFigures figures() const;

 private:
  struct Span {
    Micros first = 0, last = 0;
    bool seen = false;
  };
  std::vector<Span> spans_;  // indexed by ID (IDs are dense from 0)
};

class RunRecorder final : public TrackerObserver {
 public:
  // Empty paths: that output is not written. Tracks path "-": standard
  // output, live: each check tick's rows are written (and flushed) as soon
  // as the tick is done (on_check_done), instead of atomically at the end.
  RunRecorder(const std::string& tracks_path, const std::string& labels_path);
  void on_label(std::uint64_t index, Label label, std::int64_t object) override;
  bool wants_labels() const override { return labels_ != nullptr; }
  void on_track(const TrackRow& row) override;
  void on_check_done(Micros) override { flush_live(); }
  // Live tracks: writes the rows so far to standard output now.
  void flush_live();
  // Tracks get a last column t_rel_s, seconds since `origin` (the first
  // event): recordings with absolute Unix times stay readable. Call before
  // the first track row; without it the tracks bytes are as always.
  void set_relative_time(Micros origin);
  // Moves the finished files into place.
  void commit();

  const LifetimeStats& lifetimes() const { return lifetimes_; }
  std::uint64_t track_rows() const { return track_rows_; }

 private:
  void flush_if_large(std::string& buf, io::AtomicOutputFile& f);

  std::unique_ptr<io::AtomicOutputFile> tracks_;
  bool live_ = false;
  Micros last_row_t_ = 0;
  std::unique_ptr<io::AtomicOutputFile> labels_;
  std::string track_buf_;
  std::string label_buf_;
  LifetimeStats lifetimes_;
  std::uint64_t track_rows_ = 0;
  bool binary_labels_ = false;
  bool relative_time_ = false;
  Micros time_origin_ = 0;
};

}  // namespace pltrack
