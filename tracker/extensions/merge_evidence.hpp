// Extension beyond the spec (docs/algorithm.md, "Presets"): two tracked
// lines merge only where their newest events agree (parameters
// line_merge_evidence_px, line_merge_evidence_events).
//
// The merge test of spec §8.3 reads the lines' predicted midpoints. A wide
// cable's two edges are two lines 4-10 px apart; at a turn of the camera's
// motion both predictions run on past their edges for a few ms (until the
// stall rule or the re-anchoring catches them) and can come within
// line_merge_distance_px of each other while their events are still on
// their own edges, 5 px apart: the merge then gives one edge's line the
// other edge's events, and the edge left over starts again with a new ID
// (docs/quality.md, "Hover"). So two lines that both carry an ID stay apart
// when the newest events of B, brought to the check's time at B's speed,
// lie line_merge_evidence_px or more across A from A's, brought there the
// same way. Lines without an ID (INITIALIZING duplicates, pieces of one
// edge) merge as the spec says, and so do lines whose events agree.
#pragma once

#include "core/events.hpp"
#include "tracker/line_merge.hpp"
#include "tracker/objects.hpp"

namespace pltrack {

struct Params;

struct MergeEvidenceRule {
  double max_px = 0;  // 0: off
  int newest = 20;    // the mean of this many newest events says where a line is
  bool on() const { return max_px > 0; }
  static MergeEvidenceRule from(const Params& p);
};

// Where a line's newest events put it at `now`: their mean position, moved
// on by the line's midpoint velocity over the time since their mean time.
struct MergeEvidence {
  bool known = false;  // the line has an ID and events
  Point2 at;
};

MergeEvidence merge_evidence(const Line& l, Micros now, const MergeEvidenceRule& rule);

// Whether the evidence of two lines keeps them apart: both known, and B's
// point lies the rule's distance or more across A (`a`: A's shape).
bool evidence_apart(const LineShape& a, const MergeEvidence& ea, const MergeEvidence& eb,
                    const MergeEvidenceRule& rule);

}  // namespace pltrack
