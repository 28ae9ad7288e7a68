// Extension: flank counts (parameter flank_px), the evidence that four rules
// read: centre_correction, clutter_max_flank, init_retry_us and
// hibernated_max_flank. A filtered event that matched no line is counted
// beside every line whose band (line_add_distance_px) it misses by at most
// flank_px, within the line's reach along it, on its side of the line's
// canonical normal (the normal's sign follows the motion, the canonical one
// does not). A wire against the sky has nothing beside it, a wide line its
// other edge on one side, texture events on both sides.
#pragma once

#include <algorithm>
#include <vector>

#include "core/events.hpp"
#include "tracker/objects.hpp"

namespace pltrack {

struct Params;

struct FlankRule {
  bool on = false;         // some rule reads the counts
  bool all_lines = false;  // INITIALIZING lines too (clutter_max_flank, init_retry_us); else lines with an ID
  double band = 0;         // line_add_distance_px
  double outer = 0;        // band + flank_px
  static FlankRule from(const Params& p);
};

// Counts `e` (an event that matched no line) for the lines it lies beside.
void note_flank(const FlankRule& rule, const Event& e, std::vector<Line>& lines);

// note_flank for a stream of events, with the same counts: it visits only
// the lines that can count (an ID or all_lines, and matchable), and tests
// each first by its normal distance computed from a compact copy of its
// geometry (a linear function of the event's x, y and t, no division);
// only a line that this pre-test cannot rule out, with a margin far above
// its rounding, gets note_flank's exact test. (The exact scan over every
// line per unmatched event was a third of a robust run on the AprilTag
// recording.) Geometry, IDs and the set of lines change only at ticks,
// which change the core's snapshot epoch; between ticks lines are only
// appended. So the copy is rebuilt when `epoch` changes and extended by
// the lines appended since.
class FlankCounter {
 public:
  void note(const FlankRule& rule, const Event& e, std::vector<Line>& lines, std::uint64_t epoch);

 private:
  void sync(const FlankRule& rule, const std::vector<Line>& lines, std::uint64_t epoch, Micros t);

  // Per candidate: the signed normal distance of (x, y) at base_ + dt_ms
  // is about nx x + ny y - k0 - k1 dt_ms.
  std::vector<double> nx_, ny_, k0_, k1_;
  std::vector<std::size_t> index_;
  Micros base_ = 0;
  std::uint64_t epoch_ = 0;
  bool built_ = false;
  std::size_t synced_ = 0;  // lines [0, synced_) are candidates or cannot count
};

// The count starts again (at every check, for a line with an ID).
inline void reset_flanks(Line& l) { l.ext.flanks = FlankCounts{}; }

// The sparser of the line's two sides, and whether it exceeds `per_own`
// events per event of the line's own (at least one): the flank rules'
// common test.
inline double sparser_flank(const Line& l) { return std::min(l.ext.flanks.n[0], l.ext.flanks.n[1]); }
inline bool sparser_flank_above(const Line& l, double per_own) {
  return sparser_flank(l) > per_own * std::max(l.ext.flanks.own, 1.0);
}

}  // namespace pltrack
