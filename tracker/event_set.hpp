// The events a line or cluster holds, in time order, with their exact
// moment sums: up to date on every change, except for events appended by
// push_back_unsummed, which the sums take when they are next read.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "core/events.hpp"
#include "tracker/moments.hpp"

namespace pltrack {

struct PointEvent {
  Micros t = 0;
  std::int16_t x = 0;
  std::int16_t y = 0;
};

class EventSet {
 public:
  explicit EventSet(Micros origin = 0) : origin_(origin) {}

  // Moments are relative to this time, so that t stays small in the fits.
  Micros origin() const { return origin_; }
  const Moments& moments() const {
    settle();
    return moments_;
  }
  std::size_t size() const { return ev_.size() - head_; }
  bool empty() const { return size() == 0; }
  const PointEvent* begin() const { return ev_.data() + head_; }
  const PointEvent* end() const { return ev_.data() + ev_.size(); }
  Micros newest_t() const { return ev_.back().t; }  // requires !empty()

  // Appends an event no older than the newest one (the per-event path).
  void push_back(PointEvent e) {
    settle();
    ev_.push_back(e);
    moments_.add(e.x, e.y, e.t - origin_);
    summed_ = ev_.size();
  }

  // The same without adding the event to the sums yet: they take it when
  // they are next read (moments(), or any change but another append), all
  // pending events in one pass with the run's sums in registers. Integer
  // sums are exact in any grouping, so the sums are those of push_back.
  // The commit's joins to lines use it: their sums are read at the next
  // refit (on the tbb backend in the ticks' per-line loop, on any thread),
  // not by the thread that commits every event.
  void push_back_unsummed(PointEvent e) { ev_.push_back(e); }

  // Inserts events in any order (a chain's cells); keeps time order.
  void insert_unsorted(PointEvent e) {
    settle();
    auto it = std::upper_bound(ev_.begin() + static_cast<long>(head_), ev_.end(), e.t,
                               [](Micros t, const PointEvent& p) { return t < p.t; });
    ev_.insert(it, e);
    moments_.add(e.x, e.y, e.t - origin_);
    summed_ = ev_.size();
  }

  // Takes all events of `other` (a merge); ties keep this set's events first.
  void merge_from(const EventSet& other) {
    settle();  // other's sums are not read: its events are summed below
    std::vector<PointEvent> out;
    out.reserve(size() + other.size());
    std::merge(begin(), end(), other.begin(), other.end(), std::back_inserter(out),
               [](const PointEvent& a, const PointEvent& b) { return a.t < b.t; });
    RunMoments added;
    for (const PointEvent& e : other) {
      added.add(e.x, e.y, e.t - origin_);
      if (added.full()) flush_add(added);
    }
    moments_.add(added.sums());
    ev_ = std::move(out);
    head_ = 0;
    summed_ = ev_.size();
  }

  // Drops events with t < cutoff; returns how many.
  std::size_t drop_before(Micros cutoff) {
    settle();
    std::size_t dropped = 0;
    RunMoments gone;
    while (head_ < ev_.size() && ev_[head_].t < cutoff) {
      const PointEvent& e = ev_[head_];
      gone.add(e.x, e.y, e.t - origin_);
      if (gone.full()) flush_remove(gone);
      ++head_;
      ++dropped;
    }
    moments_.remove(gone.sums());
    if (head_ > 64 && head_ * 2 > ev_.size()) compact();
    return dropped;
  }

  // Number of events with t > cutoff.
  std::size_t count_after(Micros cutoff) const {
    const auto it = std::upper_bound(begin(), end(), cutoff, [](Micros t, const PointEvent& p) { return t < p.t; });
    return static_cast<std::size_t>(end() - it);
  }

  // Keeps the events for which keep(i, event) is true (i counts from 0 in
  // time order); returns how many were removed.
  template <class Keep>
  std::size_t keep_if(Keep&& keep) {
    settle();
    std::size_t w = 0, removed = 0;
    const std::size_t n = size();
    for (std::size_t i = 0; i < n; ++i) {
      const PointEvent e = ev_[head_ + i];
      if (keep(i, e)) {
        ev_[w++] = e;
      } else {
        moments_.remove(e.x, e.y, e.t - origin_);
        ++removed;
      }
    }
    ev_.resize(w);
    head_ = 0;
    summed_ = ev_.size();
    return removed;
  }

 private:
  // A run's sums before they could overflow (2^32 events: never in practice).
  void flush_add(RunMoments& r) {
    moments_.add(r.sums());
    r = RunMoments();
  }
  void flush_remove(RunMoments& r) {
    moments_.remove(r.sums());
    r = RunMoments();
  }

  void compact() {
    ev_.erase(ev_.begin(), ev_.begin() + static_cast<long>(head_));
    head_ = 0;
    summed_ = ev_.size();
  }

  // Adds the events appended by push_back_unsummed to the sums. Const and
  // mutating: a set is only ever used by one thread at a time (the commit,
  // or the per-line loop's body for its line).
  void settle() const {
    if (summed_ == ev_.size()) return;
    RunMoments r;
    for (std::size_t i = summed_; i < ev_.size(); ++i) {
      r.add(ev_[i].x, ev_[i].y, ev_[i].t - origin_);
      if (r.full()) {
        moments_.add(r.sums());
        r = RunMoments();
      }
    }
    moments_.add(r.sums());
    summed_ = ev_.size();
  }

  std::vector<PointEvent> ev_;
  std::size_t head_ = 0;
  mutable std::size_t summed_ = 0;  // ev_[summed_, size) are not in moments_ yet
  mutable Moments moments_;
  Micros origin_ = 0;
};

}  // namespace pltrack
