// Extension centre_correction (tracker/extensions/centre_correction.hpp): a
// line whose flank events lie on one side only (the other edge of a wide
// line) reports the middle of the two edges; with both sides alike, or
// nothing beside it, the shift decays. Tracking itself is untouched: only
// the reported midpoint moves.
#include <gtest/gtest.h>

#include "made_lines.hpp"
#include "tracker/extensions/centre_correction.hpp"
#include "tracker/extensions/flanks.hpp"

namespace pltrack {
namespace {

using test::made_line;

constexpr Micros kNow = 100000;

CentreRule rule_on() {
  Params p;
  p.centre_correction = true;
  return CentreRule::from(p);
}

// A check interval in which `n` flank events lay `offset` px beside a
// horizontal line through (173, 130), on the side of +y.
void one_sided_interval(Line& l, int n, double offset) {
  reset_flanks(l);
  l.ext.flanks.n[1] = n;
  l.ext.flanks.sum[1] = n * offset;
}

TEST(CentreCorrection, TheReportedMidpointConvergesToTheMiddleOfBothEdges) {
  Line l = made_line(173, 130, 0.0, 100, 0.0);
  const Point2 m{173, 130};
  double last = 0;
  for (int check = 0; check < 12; ++check) {
    one_sided_interval(l, 40, 4.0);  // the other edge 4 px away
    update_centre_shift(rule_on(), l, kNow);
    const Point2 r = reported_midpoint(l, m);
    EXPECT_EQ(r.x, m.x);
    EXPECT_GT(r.y, last + 130 - 1e-12) << "moves towards the other edge at every check";
    last = r.y - 130;
  }
  EXPECT_NEAR(reported_midpoint(l, m).y, 132.0, 0.01) << "halfway to the edge 4 px away";
}

TEST(CentreCorrection, TooFewFlankEventsOrBothSidesLeaveItAlone) {
  Line l = made_line(173, 130, 0.0, 100, 0.0);
  one_sided_interval(l, 9, 4.0);  // fewer than 10
  update_centre_shift(rule_on(), l, kNow);
  EXPECT_EQ(l.ext.centre_shift, 0);
  one_sided_interval(l, 40, 4.0);
  l.ext.flanks.n[0] = 20;  // the other side holds more than a quarter: texture, not an edge
  l.ext.flanks.sum[0] = -80;
  update_centre_shift(rule_on(), l, kNow);
  EXPECT_EQ(l.ext.centre_shift, 0);
}

TEST(CentreCorrection, TheShiftDecaysOnceTheOtherEdgeIsGone) {
  Line l = made_line(173, 130, 0.0, 100, 0.0);
  l.ext.centre_shift = 2.0;
  l.events = EventSet(kNow - 5000);
  for (int x = 130; x < 160; ++x) l.events.push_back({kNow - 5000, static_cast<std::int16_t>(x), 130});  // 30 events of its own
  reset_flanks(l);
  update_centre_shift(rule_on(), l, kNow);
  EXPECT_EQ(l.ext.centre_shift, 1.0);
}

TEST(CentreCorrection, OffItReportsTheSpecsMidpoint) {
  Line l = made_line(173, 130, 0.0, 100, 0.0);
  one_sided_interval(l, 40, 4.0);
  update_centre_shift(CentreRule::from(Params{}), l, kNow);
  const Point2 r = reported_midpoint(l, {173, 130});
  EXPECT_EQ(r.x, 173);
  EXPECT_EQ(r.y, 130);
}

}  // namespace
}  // namespace pltrack
