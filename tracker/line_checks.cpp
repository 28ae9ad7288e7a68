// Periodic checks, step 2 (spec §8.2): each line on its own (cleanup,
// connected length of an INITIALIZING line, trimming of an ACTIVE one, the
// removal rules), through the backend's ParallelLoop where one is set, then,
// in index order, the removals.
#include <algorithm>
#include <cmath>
#include <limits>

#include "tracker/runs.hpp"
#include "tracker/tracker_core.hpp"

namespace pltrack {
namespace {

std::uint64_t events_of(const std::vector<Line>& lines) {
  std::uint64_t n = 0;
  for (const Line& l : lines) n += l.events.size();
  return n;
}

}  // namespace

// Projects the line's events on its direction through m(now), into their
// bins (s.bins), and returns the longest run of bins.
BinRun TrackerCore::connected_run(const Line& l, Micros now, int max_empty, LineScratch& s, bool bridge) const {
  const Point2 m = line_midpoint(l.geom, now);
  const std::size_t n = l.events.size();
  s.bins.resize(n);
  s.along.resize(n);
  std::int64_t* out = s.bins.data();
  double* along = s.along.data();
  const double bin = params_.bin_px, dx = l.fit.dx, dy = l.fit.dy;
  // The smallest and largest bin on the way (longest_run_of_bins needs them).
  std::int64_t lo = std::numeric_limits<std::int64_t>::max(), hi = std::numeric_limits<std::int64_t>::min();
  const auto put = [&](double p, std::int64_t b) {
    *along++ = p;
    *out++ = b;
    lo = std::min(lo, b);
    hi = std::max(hi, b);
  };
  int exponent = 0;
  if (std::frexp(bin, &exponent) == 0.5) {
    // A power of two (the default 2 px): s / bin == s * (1 / bin) exactly
    // (1 / bin is exact, and both round the same real number once), and the
    // multiplication saves the division per event of every check.
    const double inv = 1.0 / bin;
    for (const PointEvent& e : l.events) {
      const double p = dx * (e.x - m.x) + dy * (e.y - m.y);
      put(p, floor_to_int(p * inv));
    }
  } else {
    for (const PointEvent& e : l.events) {
      const double p = dx * (e.x - m.x) + dy * (e.y - m.y);
      put(p, bin_of(p, bin));
    }
  }
  s.own_bins = n;
  if (!bridge) return n == 0 ? BinRun{} : longest_run_of_bins(s.bins, lo, hi, max_empty, s.runs);
  return ext_.bridged_run(l, m, now, max_empty, s, lines_);
}

// Keeps only the events inside `run`, reading the bins of the
// connected_run call that found it (so the events are projected once), and
// notes the extent of the events kept from the same projections: the merge
// step's measure_extent, with the same comparisons in the same order.
void TrackerCore::keep_run(Line& l, const BinRun& run, const LineScratch& s, KnownExtent& extent) {
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  const auto extend = [&](double p) {
    if (p < lo) lo = p;
    if (p > hi) hi = p;
  };
  if (run.bins() <= 0) {  // keeps every event
    for (std::size_t i = 0; i < l.events.size(); ++i) extend(s.along[i]);
  } else {
    const std::size_t removed = l.events.keep_if([&](std::size_t i, const PointEvent&) {
      const std::int64_t b = s.bins[i];
      const bool keep = b >= run.first && b <= run.last;
      if (keep) extend(s.along[i]);
      return keep;
    });
    if (removed > 0) l.dirty = true;
  }
  extent = {true, lo, hi};
}

// One line's part of the check: its cleanup, connected length or trimming
// and the removal rules, reading and writing only this line.
TrackerCore::LineCheck TrackerCore::check_line(Line& l, Micros now, LineScratch& s, KnownExtent& extent) const {
  extent = KnownExtent{};
  if (l.fit.degenerate) return LineCheck::RemoveDegenerate;  // degenerate lines go first, nothing else is asked of them
  if (l.state != LineState::Hibernated) {
    if (l.events.drop_before(now - params_.line_cleanup_age_us) > 0) l.dirty = true;
  }
  bool remove = false;
  bool became_active = false;
  if (l.state == LineState::Initializing && now - l.promotion_t >= params_.init_period_us) {
    const BinRun run = connected_run(l, now, params_.init_max_empty_bins, s);
    if (static_cast<double>(run.bins()) * params_.bin_px >= params_.init_min_length_px &&
        !ext_.vetoes_activation(l, run, s)) {
      keep_run(l, run, s, extent);
      l.state = LineState::Active;
      became_active = true;
    } else if (!ext_.retries_initialization(l, now)) {
      remove = true;
    }
  }
  if (!remove && l.state == LineState::Active && !became_active) {
    keep_run(l, connected_run(l, now, trim_max_empty_, s, ext_.bridges_crossings()), s, extent);
    remove = now - l.last_event_t > params_.line_deletion_age_us || l.fit.length < params_.line_min_length_px;
  }
  if (!remove && l.state == LineState::Hibernated) {
    remove = now - l.hibernation_start > params_.max_hibernation_us || ext_.ends_hibernation(l, now);
  }
  if (!remove) {
    const Point2 m = line_midpoint(l.geom, now);
    remove = !(m.x >= 0 && m.y >= 0 && m.x < sensor_.width && m.y < sensor_.height);
  }
  return remove ? LineCheck::Remove : LineCheck::Keep;
}

void TrackerCore::check_lines(Micros now) {
  // Each line's part on its own (through the loop: in parallel), then, in
  // index order, what reaches beyond one line.
  std::vector<LineCheck> verdicts(lines_.size(), LineCheck::Keep);
  extents_.assign(lines_.size(), KnownExtent{});
  each_line(events_of(lines_),
            [&](LineScratch& s, std::size_t i) { verdicts[i] = check_line(lines_[i], now, s, extents_[i]); });
  std::vector<bool> removed(lines_.size(), false);
  std::size_t w = 0;
  for (std::size_t i = 0; i < lines_.size(); ++i) {
    removed[i] = verdicts[i] != LineCheck::Keep;
    if (verdicts[i] == LineCheck::Remove && lines_[i].id >= 0) ext_.on_line_deleted(lines_[i], now);
    if (!removed[i]) extents_[w++] = extents_[i];  // the extents follow their lines
  }
  extents_.resize(w);
  remove_lines(removed);
}

}  // namespace pltrack
