// Flank counts (tracker/extensions/flanks.hpp) and the activation rule that
// reads them first, clutter_max_flank (clutter_flank.hpp): events that
// match no line are counted beside the lines they miss by a little, by
// side; texture fires on both sides of a line, a wire against the sky on
// neither.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "../core_fixture.hpp"
#include "made_lines.hpp"
#include "tracker/extensions/clutter_flank.hpp"
#include "tracker/extensions/flanks.hpp"

namespace pltrack {
namespace {

using test::CoreTest;
using test::made_line;
using test::still_segment;

Event at(int x, int y, Micros t = 0) {
  return {t, static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y), 1};
}

Params flanks_on() {
  Params p;
  p.centre_correction = true;  // any reader of the counts turns them on
  return p;
}

TEST(Flanks, CountedBySideBetweenTheBandAndFlankPxBeyondIt) {
  const Params p = flanks_on();
  const FlankRule rule = FlankRule::from(p);
  ASSERT_TRUE(rule.on);
  // A horizontal line through (173, 130), 100 px long: band 1.8 px, flanks up to 6.8 px.
  std::vector<Line> lines{made_line(173, 130, 0.0, 100, 0.0)};
  for (const int y : {134, 135, 136}) note_flank(rule, at(173, y), lines);  // one side, inside the flank
  note_flank(rule, at(180, 126), lines);                                    // the other side
  note_flank(rule, at(173, 131), lines);                                    // inside the band: the line's business
  note_flank(rule, at(173, 140), lines);                                    // too far out
  note_flank(rule, at(173 + 70, 134), lines);                               // beyond the line's reach along it
  const FlankCounts& f = lines[0].ext.flanks;
  EXPECT_EQ(f.n[0] + f.n[1], 4);
  EXPECT_EQ(std::max(f.n[0], f.n[1]), 3);
  EXPECT_EQ(sparser_flank(lines[0]), 1);
  // The sums are signed offsets: three events 4-6 px on one side, one 4 px on the other.
  const int busy = f.n[1] > f.n[0] ? 1 : 0;
  EXPECT_NEAR(std::fabs(f.sum[busy]), 4 + 5 + 6, 1e-9);
  EXPECT_NEAR(std::fabs(f.sum[1 - busy]), 4, 1e-9);
  EXPECT_LT(f.sum[0] * f.sum[1], 0) << "the two sides have opposite signs";
}

TEST(Flanks, OnlyLinesWithAnIdUnlessAnInitializationRuleReadsThem) {
  std::vector<Line> lines{made_line(173, 130, 0.0, 100, 0.0, LineState::Initializing, -1)};
  note_flank(FlankRule::from(flanks_on()), at(173, 134), lines);
  EXPECT_EQ(lines[0].ext.flanks.n[0] + lines[0].ext.flanks.n[1], 0);
  Params p;
  p.clutter_max_flank = 0.4;
  note_flank(FlankRule::from(p), at(173, 134), lines);
  EXPECT_EQ(lines[0].ext.flanks.n[0] + lines[0].ext.flanks.n[1], 1);
}

TEST(Flanks, TheCounterCountsWhatNoteFlankCounts) {
  // FlankCounter (the core's path: a pre-test on a compact copy, rebuilt
  // per epoch) against note_flank's plain scan: random moving lines at
  // every angle, some without an ID, some degenerate, lines appended
  // between events, new epochs; events near and on the band's edges.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  for (const bool all_lines : {false, true}) {
    Params p = flanks_on();
    if (all_lines) p.clutter_max_flank = 0.4;
    const FlankRule rule = FlankRule::from(p);
    std::vector<Line> plain, counted;
    FlankCounter counter;
    std::uint64_t epoch = 1;
    Micros t = 1'000'000;
    int counted_events = 0;
    for (int step = 0; step < 20000; ++step) {
      if (step % 97 == 0 && !plain.empty()) {  // a tick: new geometry, IDs given, a line removed
        ++epoch;
        const std::size_t k = rng() % plain.size();
        plain[k].geom.gx += 3;
        plain[k].id = plain[k].id < 0 ? step : -1;
        counted[k].geom = plain[k].geom;
        counted[k].id = plain[k].id;
        if (step % 3 == 0) {
          counted_events += static_cast<int>(plain.front().ext.flanks.n[0] + plain.front().ext.flanks.n[1]);
          plain.erase(plain.begin()), counted.erase(counted.begin());
        }
      }
      if (plain.size() < 60 && step % 13 == 0) {
        // One draw per statement: argument order is the compiler's, and the
        // stream must be the same on every platform.
        const LineState st = u(rng) < 0.3 ? LineState::Initializing : LineState::Active;
        const double x = 20 + 300 * u(rng);
        const double y = 20 + 220 * u(rng);
        const double theta = 6.3 * u(rng);
        const double length = 10 + 150 * u(rng);
        const double v = u(rng) - 0.5;
        Line l = made_line(x, y, theta, length, v, st, st == LineState::Initializing ? -1 : static_cast<std::int64_t>(step));
        if (step % 5 == 0) l.geom.matchable = false;
        if (step % 7 == 0) l.geom.uy = 0, l.geom.ux = -1;  // the canonical side's tie
        plain.push_back(l);
        counted.push_back(l);
      }
      t += static_cast<Micros>(200 * u(rng));
      Event e;
      if (!plain.empty() && u(rng) < 0.7) {  // near a line, some on its band's edges
        const LineGeom& g = plain[rng() % plain.size()].geom;
        const Point2 m = line_midpoint(g, t);
        const double off = u(rng) < 0.3 ? (rng() % 2 ? rule.band : rule.outer) : 10 * u(rng) - 5;
        const double along = 80 * u(rng) - 40;
        e = at(static_cast<int>(std::lround(m.x + off * g.ux - along * g.uy)),
               static_cast<int>(std::lround(m.y + off * g.uy + along * g.ux)), t);
      } else {
        const int x = static_cast<int>(346 * u(rng));
        const int y = static_cast<int>(260 * u(rng));
        e = at(x, y, t);
      }
      note_flank(rule, e, plain);
      counter.note(rule, e, counted, epoch);
    }
    for (std::size_t i = 0; i < plain.size(); ++i) {
      const FlankCounts& a = plain[i].ext.flanks;
      const FlankCounts& b = counted[i].ext.flanks;
      EXPECT_EQ(a.n[0], b.n[0]) << "line " << i;
      EXPECT_EQ(a.n[1], b.n[1]) << "line " << i;
      EXPECT_EQ(a.sum[0], b.sum[0]) << "line " << i;  // the same arithmetic: equal, not near
      EXPECT_EQ(a.sum[1], b.sum[1]) << "line " << i;
      counted_events += static_cast<int>(a.n[0] + a.n[1]);
    }
    EXPECT_GT(counted_events, 400) << "the events must land beside lines, or the test proves little";
  }
}

TEST(Flanks, TheSpecCountsNothing) {
  EXPECT_FALSE(FlankRule::from(Params{}).on);
  EXPECT_FALSE(FlankRule::from(preset_params("paper")).on);
  EXPECT_TRUE(FlankRule::from(preset_params("robust")).on);
}

TEST(ClutterFlank, BothSidesAsDenseAsTheLineIsTexture) {
  Line l = made_line(173, 130, 0.0, 100, 0.0, LineState::Initializing, -1);
  l.ext.flanks.own = 20;
  l.ext.flanks.n[0] = 10;
  l.ext.flanks.n[1] = 12;
  EXPECT_TRUE(lies_in_texture(l, 0.4)) << "10 > 0.4 x 20 on the sparser side";
  EXPECT_FALSE(lies_in_texture(l, 0.0)) << "0: off";
  l.ext.flanks.n[0] = 0;  // a wide line: its other edge on one side only
  EXPECT_FALSE(lies_in_texture(l, 0.4));
}

// An INITIALIZING line 80 px long, with texture events 3-5 px off it on
// both sides during its initialization.
class ClutterAtActivation : public CoreTest {
 protected:
  std::size_t active_lines_after_initialization(double clutter_max_flank) {
    params.clutter_max_flank = clutter_max_flank;
    reset();
    add_line(still_segment(100, 150, 180, 150, 60000), LineState::Initializing, 0);
    for (int i = 0; i < 40; ++i) {
      const int x = 102 + 2 * i;
      probe(x, i % 2 ? 146 : 154, 60000 + 100 * i);
      probe(x, i % 2 ? 155 : 145, 60050 + 100 * i);
    }
    core->advance_to(100000);  // the check at 100 ms ends the 90 ms period
    std::size_t n = 0;
    for (const Line& l : lines()) n += l.state == LineState::Active;
    return n;
  }
};

TEST_F(ClutterAtActivation, TheSpecActivatesALineInTexture) { EXPECT_EQ(active_lines_after_initialization(0.0), 1u); }

TEST_F(ClutterAtActivation, TheFlankRuleDeletesIt) { EXPECT_EQ(active_lines_after_initialization(0.4), 0u); }

}  // namespace
}  // namespace pltrack
