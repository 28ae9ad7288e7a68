// The hooks of tracker/extensions/extensions.hpp with the spec's parameters
// (preset paper): every hook leaves the spec's behaviour as it is, so the
// spec's tracker is TrackerCore alone.
#include <gtest/gtest.h>

#include "made_lines.hpp"
#include "tracker/extensions/extensions.hpp"

namespace pltrack {
namespace {

using test::made_line;

TEST(ExtensionsOff, EveryHookIsTheSpecsBehaviourWithThePaperPreset) {
  const Params p = preset_params("paper");
  const MergeRule merge{0.99, 3.5, 10.0};
  Extensions ext({346, 260}, p, merge);
  std::vector<Line> lines{made_line(173, 130, 0.0, 100, 0.1, LineState::Active, 0),
                          made_line(173, 140, 1.0, 100, 0.0, LineState::Hibernated, 1)};
  lines[1].ext.flanks = {{50, 50}, {-200, 200}, 1};
  const Line before = lines[0];

  ext.begin_check(20000, lines);
  ext.on_unmatched_event({20000, 173, 134, 1}, lines, 1);
  ext.on_line_event(lines[0]);
  EXPECT_EQ(lines[0].ext.flanks.n[0] + lines[0].ext.flanks.n[1] + lines[0].ext.flanks.own, 0) << "no flank counts";

  Line fit = lines[0];
  ext.adjust_fit(fit, 20000);
  EXPECT_EQ(fit.fit.gx, before.fit.gx);
  EXPECT_EQ(fit.fit.vx, before.fit.vx);
  EXPECT_EQ(fit.fit.dx, before.fit.dx);
  Line idle = lines[0];
  ext.adjust_idle(idle, 80000);
  EXPECT_EQ(idle.fit.gx, before.fit.gx);
  EXPECT_EQ(idle.fit.vx, before.fit.vx);
  Line hib = lines[1];
  ext.adjust_fit(hib, 20000);
  EXPECT_EQ(hib.fit.gx, lines[1].fit.gx) << "a hibernated line stands at its centroid";
  EXPECT_EQ(ext.hibernation_density(lines[0], 20000), p.hibernation_density);

  LineScratch s;
  s.bins = {0, 5, 10};
  s.own_bins = 3;
  EXPECT_FALSE(ext.vetoes_activation(lines[1], BinRun{0, 10}, s)) << "neither texture nor occupancy";
  EXPECT_FALSE(ext.retries_initialization(lines[1], 100000));
  EXPECT_FALSE(ext.bridges_crossings());
  EXPECT_FALSE(ext.ends_hibernation(lines[1], 20000)) << "whatever lies beside it";
  EXPECT_FALSE(ext.hands_over_ids());
  EXPECT_FALSE(ext.checks_merge_evidence()) << "the spec's merge test alone";
  const Line fresh = made_line(173, 133, 0.0, 80, -0.2, LineState::Initializing, -1);
  EXPECT_EQ(ext.birth_join(fresh, line_shape(fresh, 0), lines, 0), nullptr);

  ext.end_check(20000, lines);
  const Point2 m = line_midpoint(lines[1].geom, 20000);
  const Point2 r = ext.reported_midpoint(lines[1], m);
  EXPECT_EQ(r.x, m.x);
  EXPECT_EQ(r.y, m.y);
}

}  // namespace
}  // namespace pltrack
