// Extension line_merge_evidence_* (tracker/extensions/merge_evidence.hpp):
// two tracked lines whose predictions pass the merge test stay apart when
// their newest events do not agree, brought to the same time at each
// line's speed; lines without an ID, and lines whose events agree, merge
// as the spec says.
#include <gtest/gtest.h>

#include "made_lines.hpp"
#include "tracker/extensions/merge_evidence.hpp"

namespace pltrack {
namespace {

using test::made_line;

MergeEvidenceRule rule() {
  MergeEvidenceRule r;
  r.max_px = 3.25;
  return r;
}

// A horizontal line (normal +y) predicted at y = `y` at 50 ms, moving
// across at `v` px/ms, whose 30 events (x = 100..129) lie at y = `events_y`
// at time `events_t` us.
Line horizontal(double y, double v, int events_y, Micros events_t, std::int64_t id) {
  Line l = made_line(173, y - 50 * v, 0.0, 200, v, LineState::Active, id);
  l.events = EventSet(0);
  for (int x = 100; x < 130; ++x) l.events.push_back({events_t, static_cast<std::int16_t>(x), static_cast<std::int16_t>(events_y)});
  return l;
}

constexpr Micros kNow = 50000;
const MergeRule kSpec{0.99, 3.5, 10.0};

TEST(MergeEvidence, TwoEdgesWhosePredictionsMeetButWhoseEventsDoNotStayApart) {
  // Both predictions ran on past their edges (a turn): 2 px apart, within
  // the merge distance; their events are 5 px apart.
  const Line a = horizontal(100, 0.3, 99, kNow, 0);
  const Line b = horizontal(102, -0.3, 104, kNow, 1);
  const LineShape sa = line_shape(a, kNow), sb = line_shape(b, kNow);
  ASSERT_TRUE(lines_aligned(sa, sb, kSpec)) << "the spec's test would merge them";
  const MergeEvidence ea = merge_evidence(a, kNow, rule()), eb = merge_evidence(b, kNow, rule());
  ASSERT_TRUE(ea.known && eb.known);
  EXPECT_NEAR(ea.at.y, 99.0, 1e-9);
  EXPECT_NEAR(eb.at.y, 104.0, 1e-9);
  EXPECT_TRUE(evidence_apart(sa, ea, eb, rule()));
  EXPECT_TRUE(evidence_apart(sb, eb, ea, rule())) << "either way round";
}

TEST(MergeEvidence, LinesWhoseEventsAgreeMerge) {
  const Line a = horizontal(100, 0.3, 100, kNow, 0);
  const Line b = horizontal(102, 0.3, 102, kNow, 1);
  const LineShape sa = line_shape(a, kNow);
  EXPECT_FALSE(evidence_apart(sa, merge_evidence(a, kNow, rule()), merge_evidence(b, kNow, rule()), rule()));
}

TEST(MergeEvidence, OlderEventsAreBroughtToTheCheckAtTheirLinesSpeed) {
  // B's newest events are 10 ms old, 5 px behind A's; B moves at 0.5 px/ms
  // towards A: now it is where A is.
  const Line a = horizontal(105, 0.5, 105, kNow, 0);
  const Line b = horizontal(105, 0.5, 100, kNow - 10000, 1);
  const MergeEvidence eb = merge_evidence(b, kNow, rule());
  EXPECT_NEAR(eb.at.y, 105.0, 1e-9);
  EXPECT_FALSE(evidence_apart(line_shape(a, kNow), merge_evidence(a, kNow, rule()), eb, rule()));
}

TEST(MergeEvidence, ALineWithoutAnIdOrEventsMergesAsTheSpecSays) {
  const Line a = horizontal(100, 0.3, 99, kNow, 0);
  const Line fresh = horizontal(102, -0.3, 104, kNow, -1);
  Line empty = horizontal(102, -0.3, 104, kNow, 2);
  empty.events = EventSet(0);
  EXPECT_FALSE(merge_evidence(fresh, kNow, rule()).known) << "an INITIALIZING duplicate";
  EXPECT_FALSE(merge_evidence(empty, kNow, rule()).known);
  const LineShape sa = line_shape(a, kNow);
  const MergeEvidence ea = merge_evidence(a, kNow, rule());
  EXPECT_FALSE(evidence_apart(sa, ea, merge_evidence(fresh, kNow, rule()), rule()));
  EXPECT_FALSE(evidence_apart(sa, ea, merge_evidence(empty, kNow, rule()), rule()));
}

TEST(MergeEvidence, OffLeavesEveryPairToTheSpec) {
  const Line a = horizontal(100, 0.3, 99, kNow, 0);
  const Line b = horizontal(102, -0.3, 104, kNow, 1);
  MergeEvidenceRule off;
  ASSERT_FALSE(off.on());
  EXPECT_FALSE(evidence_apart(line_shape(a, kNow), merge_evidence(a, kNow, off), merge_evidence(b, kNow, off), off));
}

}  // namespace
}  // namespace pltrack
