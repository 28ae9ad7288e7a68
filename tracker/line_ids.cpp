// Periodic checks, steps 3 and 4 (spec §8.3, §8.4): line merging with the
// geometry frozen for the whole step, then the IDs of the lines that became
// ACTIVE.
#include <algorithm>

#include "tracker/line_merge.hpp"
#include "tracker/tracker_core.hpp"

namespace pltrack {

void TrackerCore::merge_lines(Micros now) {
  // Geometry is frozen for the whole step: shapes (with the extents of the
  // events) are computed once. Because
  // a survivor keeps A's shape and a pair's test reads only shapes, a pair
  // that did not merge never merges later in the step, so one ordered pass
  // over the pairs equals "apply the first merging pair, search again from
  // the start".
  // The extents check_lines just found (lines unchanged since: no refit in
  // between) are taken as they are; only the other lines are projected.
  // The extension merge_evidence reads each line's newest events, also
  // once, so that a survivor keeps A's evidence as it keeps A's shape.
  std::vector<LineShape> shapes(lines_.size());
  const bool evidence = ext_.checks_merge_evidence();
  std::vector<MergeEvidence> seen(evidence ? lines_.size() : 0);
  const bool have_extents = extents_.size() == lines_.size();
  std::uint64_t work = 0;
  for (std::size_t i = 0; i < lines_.size(); ++i) {
    if (!have_extents || !extents_[i].known) work += lines_[i].events.size();
  }
  each_line(work, [&](LineScratch&, std::size_t i) {
    shapes[i] = line_shape(lines_[i], now);
    if (have_extents && extents_[i].known) {
      shapes[i].lo = extents_[i].lo;
      shapes[i].hi = extents_[i].hi;
    } else {
      measure_extent(shapes[i], lines_[i].events);
    }
    if (evidence) seen[i] = ext_.merge_evidence(lines_[i], now);
  });
  extents_.clear();
  std::vector<bool> gone(lines_.size(), false);
  bool any = false;
  for (std::size_t a = 0; a < lines_.size(); ++a) {
    if (gone[a]) continue;
    for (std::size_t b = a + 1; b < lines_.size(); ++b) {
      if (gone[b] || !lines_should_merge(shapes[a], shapes[b], merge_rule_)) continue;
      if (evidence && ext_.keeps_apart(shapes[a], seen[a], seen[b])) continue;
      Line& A = lines_[a];
      Line& B = lines_[b];
      A.events.merge_from(B.events);
      A.dirty = true;
      if (B.id >= 0 && (A.id < 0 || B.id < A.id)) A.id = B.id;  // no ID counts as higher than any ID
      const LineState merged = std::max(A.state, B.state);
      if (merged == LineState::Initializing) A.promotion_t = std::min(A.promotion_t, B.promotion_t);
      if (merged == LineState::Hibernated) {
        if (A.state == LineState::Hibernated && B.state == LineState::Hibernated) {
          A.hibernation_start = std::min(A.hibernation_start, B.hibernation_start);
        } else if (B.state == LineState::Hibernated) {
          A.hibernation_start = B.hibernation_start;
        }
      }
      A.state = merged;
      A.last_event_t = std::max(A.last_event_t, B.last_event_t);
      gone[b] = true;
      any = true;
    }
  }
  if (any) remove_lines(gone);
}

void TrackerCore::remove_lines(const std::vector<bool>& remove) {
  std::size_t w = 0;
  for (std::size_t i = 0; i < lines_.size(); ++i) {
    if (remove[i]) continue;
    if (w != i) lines_[w] = std::move(lines_[i]);
    ++w;
  }
  lines_.resize(w);
}

void TrackerCore::assign_ids(Micros now) {
  // Extension id_handover: a line may continue the ID of a lost one; a live
  // donor whose ID moves on is deleted (after the loop, so that indices stay).
  const bool handover = ext_.hands_over_ids();
  if (handover) ext_.begin_ids(now);
  std::vector<bool> taken(handover ? lines_.size() : 0, false);
  bool any_taken = false;
  for (Line& l : lines_) {
    if (l.state != LineState::Active || l.id >= 0) continue;
    if (handover) {
      l.id = ext_.inherited_id(l, lines_, now, taken);
      if (l.id >= 0) {
        any_taken = true;
        continue;
      }
    }
    l.id = next_id_++;
    ++counts_.ids_given;
  }
  if (any_taken) remove_lines(taken);
}

}  // namespace pltrack
