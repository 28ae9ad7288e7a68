// Extension birth_join_distance_px (parameters birth_join_distance_px,
// birth_join_min_dv_px_s): duplicates at birth. After a reversal the old
// line's model overshoots the edge, and the edge's events start a second
// line beside it. A promotion that the merge test (§9) does not join to a
// line still joins an aligned ACTIVE or HIBERNATED line whose band (this
// far from its inferred line, overlapping it) it lies in, when the two
// disagree on the speed across the line by at least birth_join_min_dv_px_s
// (a reversal or a turn; a neighbour moving alike is a separate line).
// Joining gives the old line the edge's events back, so its next fit
// follows the edge and it keeps its ID. 0: off.
#pragma once

#include <vector>

#include "tracker/line_merge.hpp"
#include "tracker/objects.hpp"

namespace pltrack {

struct Params;

// The line the promoted `fresh` (its shape `b` at time t) joins, or null.
Line* birth_join_target(const Line& fresh, const LineShape& b, std::vector<Line>& lines, Micros t, const MergeRule& merge,
                        const Params& p);

}  // namespace pltrack
