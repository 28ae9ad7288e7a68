#include "pipeline/recorder.hpp"

#include <algorithm>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace pltrack {

void append_track_csv(std::string& out, const TrackRow& r) {
  char buf[256];
  const int n = std::snprintf(buf, sizeof buf, "%lld,%lld,%s,%.3f,%.3f,%.6f,%.3f,%.3f,%.3f,%llu\n",
                              static_cast<long long>(r.t), static_cast<long long>(r.id), state_name(r.state), r.x, r.y,
                              r.theta, r.length, r.vx, r.vy, static_cast<unsigned long long>(r.events));
  out.append(buf, static_cast<std::size_t>(n));
}

namespace {

// Exact decimal seconds from integer microseconds: ",12.345678\n".
void append_relative_seconds(std::string& out, Micros us) {
  char buf[48];
  const unsigned long long a = static_cast<unsigned long long>(us < 0 ? -us : us);
  const int n = std::snprintf(buf, sizeof buf, ",%s%llu.%06llu\n", us < 0 ? "-" : "", a / 1000000, a % 1000000);
  out.append(buf, static_cast<std::size_t>(n));
}

void append_binary_label(std::string& out, Label label, std::int64_t object) {
  if (object < -1 || object > std::numeric_limits<std::int32_t>::max()) {
    throw std::runtime_error("object " + std::to_string(object) + " does not fit the binary labels format (int32)");
  }
  const auto o = static_cast<std::uint32_t>(static_cast<std::int32_t>(object));
  const char rec[5] = {static_cast<char>(label), static_cast<char>(o & 0xFF), static_cast<char>((o >> 8) & 0xFF),
                       static_cast<char>((o >> 16) & 0xFF), static_cast<char>((o >> 24) & 0xFF)};
  out.append(rec, sizeof rec);
}

}  // namespace

void RunRecorder::set_relative_time(Micros origin) {
  if (track_rows_ > 0) throw std::logic_error("set_relative_time after the first track row");
  relative_time_ = true;
  time_origin_ = origin;
  if (tracks_) {
    track_buf_ = kTrackCsvHeader;
    track_buf_.pop_back();
    track_buf_ += ",t_rel_s\n";
  }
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
  if (!tracks_path.empty()) {
    tracks_ = std::make_unique<io::AtomicOutputFile>(tracks_path);
    track_buf_ = kTrackCsvHeader;
  }
  if (!labels_path.empty()) {
    labels_ = std::make_unique<io::AtomicOutputFile>(labels_path);
    binary_labels_ = labels_path.size() >= 4 && labels_path.compare(labels_path.size() - 4, 4, ".bin") == 0;
    if (binary_labels_) {
      label_buf_.assign(kLabelBinaryMagic, sizeof kLabelBinaryMagic);
    } else {
      label_buf_ = kLabelCsvHeader;
    }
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
  if (binary_labels_) {
    append_binary_label(label_buf_, label, object);
    flush_if_large(label_buf_, *labels_);
    return;
  }
  char buf[64];
  const int n = std::snprintf(buf, sizeof buf, "%llu,%s,%lld\n", static_cast<unsigned long long>(index),
                              label_name(label), static_cast<long long>(object));
  label_buf_.append(buf, static_cast<std::size_t>(n));
  flush_if_large(label_buf_, *labels_);
}

void RunRecorder::on_track(const TrackRow& row) {
  lifetimes_.observe(row.id, row.t);
  ++track_rows_;
  if (!tracks_) return;
  append_track_csv(track_buf_, row);
  if (relative_time_) {
    track_buf_.pop_back();  // the row's newline: the column goes before it
    append_relative_seconds(track_buf_, row.t - time_origin_);
  }
  flush_if_large(track_buf_, *tracks_);
}

void RunRecorder::commit() {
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
