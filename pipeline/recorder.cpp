#include "pipeline/recorder.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace pltrack {

void append_track_csv(std::string& out, const TrackRow& r) {
  char buf[256];
  const int n = std::snprintf(buf, sizeof buf, "%lld,%lld,%s,%.3f,%.3f,%.6f,%.3f,%.3f,%.3f,%llu\n",
                              static_cast<long long>(r.t), static_cast<long long>(r.id), state_name(r.state), r.x, r.y,
                              r.theta, r.length, r.vx, r.vy, static_cast<unsigned long long>(r.events));
  out.append(buf, static_cast<std::size_t>(n));
}

void LifetimeStats::observe(std::int64_t id, Micros t) {
  if (id < 0) return;
  const auto i = static_cast<std::size_t>(id);
  if (i >= spans_.size()) spans_.resize(i + 1);
  Span& s = spans_[i];
  if (!s.seen) {
    s.first = t;
    s.seen = true;
  }
  s.last = t;
}

LifetimeFigures LifetimeStats::figures() const {
  std::vector<double> life;
  for (const Span& s : spans_) {
    if (s.seen) life.push_back(static_cast<double>(s.last - s.first) / 1e6);
  }
  LifetimeFigures f;
  f.ids = life.size();
  if (life.empty()) return f;
  std::sort(life.begin(), life.end());
  double sum = 0;
  for (const double v : life) sum += v;
  f.mean_s = sum / static_cast<double>(life.size());
  const std::size_t h = life.size() / 2;
  f.median_s = life.size() % 2 ? life[h] : (life[h - 1] + life[h]) / 2.0;
  f.max_s = life.back();
  return f;
}

RunRecorder::RunRecorder(const std::string& tracks_path, const std::string& labels_path) {
  if (tracks_path == io::kStdinPath) {
    live_ = true;
    track_buf_ = kTrackCsvHeader;
    flush_live();  // the reader behind the pipe sees the columns at once
  } else if (!tracks_path.empty()) {
    tracks_ = std::make_unique<io::AtomicOutputFile>(tracks_path);
    track_buf_ = kTrackCsvHeader;
  }
  if (!labels_path.empty()) {
    labels_ = std::make_unique<io::AtomicOutputFile>(labels_path);
    label_buf_ = kLabelCsvHeader;
  }
}

void RunRecorder::flush_if_large(std::string& buf, io::AtomicOutputFile& f) {
  if (buf.size() >= (1 << 20)) {
    f.write(buf);
    buf.clear();
  }
}

void RunRecorder::on_label(std::uint64_t index, Label label, std::int64_t object) {
  if (!labels_) return;
  char buf[64];
  const int n = std::snprintf(buf, sizeof buf, "%llu,%s,%lld\n", static_cast<unsigned long long>(index),
                              label_name(label), static_cast<long long>(object));
  label_buf_.append(buf, static_cast<std::size_t>(n));
  flush_if_large(label_buf_, *labels_);
}

void RunRecorder::on_track(const TrackRow& row) {
  lifetimes_.observe(row.id, row.t);
  ++track_rows_;
  if (live_) {
    if (row.t != last_row_t_) flush_live();  // a row of a new tick: the previous tick is done
    last_row_t_ = row.t;
    append_track_csv(track_buf_, row);
    return;
  }
  if (!tracks_) return;
  append_track_csv(track_buf_, row);
  flush_if_large(track_buf_, *tracks_);
}

void RunRecorder::flush_live() {
  if (!live_ || track_buf_.empty()) return;
  if (std::fwrite(track_buf_.data(), 1, track_buf_.size(), stdout) != track_buf_.size() || std::fflush(stdout) != 0) {
    throw std::runtime_error(std::string("standard output: write failed: ") + std::strerror(errno));
  }
  track_buf_.clear();
}

void RunRecorder::commit() {
  flush_live();
  if (tracks_) {
    tracks_->write(track_buf_);
    track_buf_.clear();
    tracks_->commit();
  }
  if (labels_) {
    labels_->write(label_buf_);
    label_buf_.clear();
    labels_->commit();
  }
}

}  // namespace pltrack
