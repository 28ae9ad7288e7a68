// Spec §7 (refresh, hibernation switch) and §8 (periodic checks): runs,
// initialization, trimming, merging, IDs, and every deletion rule.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core_fixture.hpp"
#include "tracker/event_set.hpp"
#include "tracker/runs.hpp"

namespace pltrack {
namespace {

using test::CoreTest;
using test::still_segment;

// A still horizontal segment at y = 150 without the pixels in [gap_from, gap_to].
std::vector<PointEvent> with_gap(int x0, int x1, int gap_from, int gap_to, Micros t0) {
  std::vector<PointEvent> out;
  for (const PointEvent& e : still_segment(x0, 150, x1, 150, t0)) {
    if (e.x < gap_from || e.x > gap_to) out.push_back(e);
  }
  return out;
}

TEST(Runs, OneEmptyBinIsBridgedTwoAreNot) {
  std::vector<std::int64_t> scratch;
  // Bins 0, 1, 3: one empty bin (2).
  BinRun r = longest_run({0.5, 2.5, 6.5}, 2.0, 1, scratch);
  EXPECT_EQ(r.first, 0);
  EXPECT_EQ(r.last, 3);
  EXPECT_EQ(r.bins(), 4);
  // Bins 0, 1, 4: two empty bins split the run; the longer piece wins.
  r = longest_run({0.5, 2.5, 8.5}, 2.0, 1, scratch);
  EXPECT_EQ(r.first, 0);
  EXPECT_EQ(r.bins(), 2);
  // Negative projections bin by floor.
  r = longest_run({-0.5, -2.5, 8.5, 10.5, 12.5}, 2.0, 1, scratch);
  EXPECT_EQ(r.first, 4);
  EXPECT_EQ(r.last, 6);
  // Ties go to the lowest bins; empty input is a run of zero bins.
  r = longest_run({0.5, 10.5}, 2.0, 1, scratch);
  EXPECT_EQ(r.first, 0);
  EXPECT_EQ(r.bins(), 1);
  EXPECT_EQ(longest_run({}, 2.0, 1, scratch).bins(), 0);
}

// The checks bin a power-of-two bin_px (the default 2 px) by multiplying
// with its inverse: for every projection that must be floor(s / bin).
TEST(Runs, PowerOfTwoBinsByMultiplicationAreFloorOfTheQuotient) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> wide(-1e6, 1e6);
  for (const double bin : {0.125, 0.5, 1.0, 2.0, 4.0, 1024.0}) {
    const double inv = 1.0 / bin;
    std::uint64_t mismatches = 0;
    for (int i = 0; i < 200000; ++i) {
      double s = wide(rng);
      if (i % 4 == 1) s = std::round(s) * bin;                  // quotient an integer
      if (i % 4 == 2) s = std::nextafter(std::round(s) * bin, 0.0);  // just below one
      if (i % 4 == 3) s = s * 1e-9;                              // tiny, both signs
      mismatches += floor_to_int(s * inv) != static_cast<std::int64_t>(std::floor(s / bin));
      mismatches += bin_of(s, bin) != static_cast<std::int64_t>(std::floor(s / bin));
    }
    EXPECT_EQ(mismatches, 0u) << "bin " << bin;
  }
}

// Moments of events dropped or merged as a run (RunMoments) are the sums of
// the events one by one: every fit sees the same integers.
TEST(EventSetMoments, RunsDroppedOrMergedAtOnceGiveTheSumsOfOneByOne) {
  std::mt19937_64 rng(11);
  auto random_events = [&](int n, Micros t0) {
    std::vector<PointEvent> v;
    Micros t = t0;
    for (int i = 0; i < n; ++i) {
      t += static_cast<Micros>(rng() % 50);
      v.push_back({t, static_cast<std::int16_t>(static_cast<int>(rng() % 65536) - 32768),
                   static_cast<std::int16_t>(static_cast<int>(rng() % 65536) - 32768)});
    }
    return v;
  };
  auto one_by_one = [](const EventSet& s) {
    Moments m;
    for (const PointEvent& e : s) m.add(e.x, e.y, e.t - s.origin());
    return m;
  };
  auto same = [](const Moments& a, const Moments& b) {
    return a.n == b.n && a.sx == b.sx && a.sy == b.sy && a.st == b.st && a.sxx == b.sxx && a.sxy == b.sxy &&
           a.sxt == b.sxt && a.syy == b.syy && a.syt == b.syt && a.stt == b.stt;
  };
  EventSet a(-123456789);
  for (const PointEvent& e : random_events(5000, 1'000'000)) a.push_back(e);
  EventSet b(42);
  for (const PointEvent& e : random_events(3000, 1'020'000)) b.push_back(e);
  a.drop_before(1'030'000);
  EXPECT_TRUE(same(a.moments(), one_by_one(a)));
  a.merge_from(b);
  EXPECT_TRUE(same(a.moments(), one_by_one(a)));
  a.drop_before(a.begin()[a.size() / 2].t);
  EXPECT_TRUE(same(a.moments(), one_by_one(a)));
  a.drop_before(a.newest_t() + 1);
  EXPECT_EQ(a.moments().n, 0);
  EXPECT_TRUE(same(a.moments(), Moments{}));
}

// push_back_unsummed (the joins to lines) leaves the sums to the next
// read or change; whatever comes next, the sums are those of push_back.
TEST(EventSetMoments, EventsAppendedUnsummedGiveTheSumsOfPushBack) {
  std::mt19937_64 rng(12);
  Micros t = 2'000'000;
  auto next = [&] {
    t += static_cast<Micros>(rng() % 40);
    return PointEvent{t, static_cast<std::int16_t>(static_cast<int>(rng() % 65536) - 32768),
                      static_cast<std::int16_t>(static_cast<int>(rng() % 65536) - 32768)};
  };
  auto same = [](const Moments& a, const Moments& b) {
    return a.n == b.n && a.sx == b.sx && a.sy == b.sy && a.st == b.st && a.sxx == b.sxx && a.sxy == b.sxy &&
           a.sxt == b.sxt && a.syy == b.syy && a.syt == b.syt && a.stt == b.stt;
  };
  EventSet summed(-7), unsummed(-7);
  for (int round = 0; round < 40; ++round) {
    for (int i = 0; i < 1 + static_cast<int>(rng() % 300); ++i) {
      const PointEvent e = next();
      summed.push_back(e);
      if (rng() % 4 == 0) {
        unsummed.push_back(e);  // mixed with summed appends
      } else {
        unsummed.push_back_unsummed(e);
      }
    }
    switch (round % 5) {  // then one of the changes that reads or rewrites the sums
      case 0: {
        const Micros cut = summed.begin()[summed.size() / 3].t;
        EXPECT_EQ(summed.drop_before(cut), unsummed.drop_before(cut));
        break;
      }
      case 1: {
        EventSet other(-7);
        for (int i = 0; i < 50; ++i) other.push_back({t - static_cast<Micros>(rng() % 1000), 3, 4});
        EventSet copy = other;
        summed.merge_from(other);
        unsummed.merge_from(copy);
        break;
      }
      case 2: {
        auto odd = [](std::size_t i, const PointEvent&) { return i % 7 != 3; };
        EXPECT_EQ(summed.keep_if(odd), unsummed.keep_if(odd));
        break;
      }
      case 3: {
        const PointEvent e{t - 500, 11, -12};
        summed.insert_unsorted(e);
        unsummed.insert_unsorted(e);
        break;
      }
      default:
        break;  // only a read
    }
    ASSERT_EQ(summed.size(), unsummed.size());
    EXPECT_TRUE(same(summed.moments(), unsummed.moments())) << "round " << round;
  }
  // The sums are also right with nothing pending, and after appends alone.
  for (int i = 0; i < 100; ++i) unsummed.push_back_unsummed(next());
  EXPECT_EQ(unsummed.moments().n, static_cast<std::int64_t>(unsummed.size()));
}

using Initialization = CoreTest;

TEST_F(Initialization, BecomesActiveWithSeventyConnectedPixels) {
  // 81 px with a single missing pixel: at most one empty bin.
  add_line(with_gap(100, 180, 140, 140, 80000), LineState::Initializing, 0);
  core->advance_to(80000);
  EXPECT_EQ(lines()[0].state, LineState::Initializing) << "before the end of the 90 ms period";
  core->advance_to(100000);
  ASSERT_EQ(lines().size(), 1u);
  EXPECT_EQ(lines()[0].state, LineState::Active);
  EXPECT_EQ(lines()[0].id, 0) << "and gets the first ID";
}

TEST_F(Initialization, IsDeletedWhenTwoEmptyBinsCutItBelowSeventyPixels) {
  // A 5 px hole leaves two consecutive empty bins: runs of about 37 and 39 px.
  add_line(with_gap(100, 180, 137, 141, 80000), LineState::Initializing, 0);
  core->advance_to(100000);
  EXPECT_TRUE(lines().empty());
  EXPECT_EQ(core->counts().ids_given, 0u);
}

TEST_F(Initialization, KeepsOnlyTheEventsOfTheConnectedRun) {
  // 81 connected px plus a far collinear piece of 15 px.
  auto pts = still_segment(20, 150, 100, 150, 80000);
  const auto far = still_segment(130, 150, 144, 150, 80000);
  pts.insert(pts.end(), far.begin(), far.end());
  add_line(pts, LineState::Initializing, 0);
  core->advance_to(100000);
  ASSERT_EQ(lines().size(), 1u);
  EXPECT_EQ(lines()[0].state, LineState::Active);
  EXPECT_EQ(lines()[0].events.size(), 81u);
  for (const PointEvent& e : lines()[0].events) EXPECT_LE(e.x, 100);
}

using Trimming = CoreTest;

TEST_F(Trimming, CutsAnActiveLineAtAGapOverTenPixels) {
  // 13 missing pixels: the events beside the hole are 14 px apart, 6 empty bins.
  add_line(with_gap(100, 190, 161, 173, 10000), LineState::Active, 0, 0);
  core->advance_to(20000);
  ASSERT_EQ(lines().size(), 1u);
  EXPECT_EQ(lines()[0].events.size(), 61u) << "the shorter piece beyond the gap is cut off";
  for (const PointEvent& e : lines()[0].events) EXPECT_LE(e.x, 160);
}

TEST_F(Trimming, KeepsAGapOfNinePixels) {
  // 9 missing pixels: 10 px between events, at most 5 empty bins.
  const auto pts = with_gap(100, 190, 161, 169, 10000);
  add_line(pts, LineState::Active, 0, 0);
  core->advance_to(20000);
  ASSERT_EQ(lines().size(), 1u);
  EXPECT_EQ(lines()[0].events.size(), pts.size());
}

using Hibernation = CoreTest;

TEST_F(Hibernation, AnActiveLineWithoutRecentEventsHibernatesAndWakesUpWhenEventsJoin) {
  add_line(still_segment(100, 150, 160, 150, 0, 10000), LineState::Active, 0, 0);
  core->advance_to(30000);
  EXPECT_EQ(lines()[0].state, LineState::Active) << "at 30 ms some events are younger than 25 ms";
  core->advance_to(35000);
  EXPECT_EQ(lines()[0].state, LineState::Hibernated) << "the newest event is exactly 25 ms old: density 0";
  EXPECT_EQ(lines()[0].hibernation_start, 35000);
  EXPECT_EQ(lines()[0].events.size(), 61u) << "a hibernated line keeps its events";
  // Five events over 61 px: density 0.082 >= 0.08.
  for (int x = 110; x < 115; ++x) EXPECT_EQ(probe(x, 150, 41000), Label::Line);
  core->advance_to(45000);
  EXPECT_EQ(lines()[0].state, LineState::Active);
}

TEST_F(Hibernation, FourEventsOnSixtyOnePixelsAreNotEnoughToWakeUp) {
  add_line(still_segment(100, 150, 160, 150, 0, 10000), LineState::Hibernated, 0, 0);
  for (int x = 110; x < 114; ++x) probe(x, 150, 41000);
  core->advance_to(45000);
  EXPECT_EQ(lines()[0].state, LineState::Hibernated);
}

TEST_F(Hibernation, SwitchedOffLinesStayActive) {
  params.hibernation = false;
  reset();
  add_line(still_segment(100, 150, 160, 150, 0, 10000), LineState::Active, 0, 0);
  core->advance_to(60000);
  EXPECT_EQ(lines()[0].state, LineState::Active);
}

using Merging = CoreTest;

TEST_F(Merging, KeepsTheLowerIdAndTheMoreAdvancedState) {
  add_line(still_segment(100, 150, 170, 150, 10000), LineState::Initializing, 10000);  // A: no ID
  add_line(still_segment(140, 151, 210, 151, 10000), LineState::Active, 0, 7);          // B: ID 7
  core->advance_to(20000);
  ASSERT_EQ(lines().size(), 1u);
  EXPECT_EQ(lines()[0].key, 0) << "A survives";
  EXPECT_EQ(lines()[0].id, 7) << "no ID counts as higher than any ID";
  EXPECT_EQ(lines()[0].state, LineState::Active);
  EXPECT_EQ(lines()[0].events.size(), 71u + 71u);
}

TEST_F(Merging, LowerIdWinsBetweenTwoIds) {
  add_line(still_segment(100, 150, 170, 150, 10000), LineState::Hibernated, 0, 5);
  add_line(still_segment(140, 151, 210, 151, 10000), LineState::Active, 0, 2);
  core->advance_to(20000);
  ASSERT_EQ(lines().size(), 1u);
  EXPECT_EQ(lines()[0].id, 2);
  EXPECT_EQ(lines()[0].state, LineState::Active) << "ACTIVE over HIBERNATED";
}

TEST_F(Merging, HibernatedOverInitializingKeepsTheHibernationStart) {
  // Old events, so that the refresh after the merge does not wake the line up.
  add_line(still_segment(100, 150, 170, 150, -40000, 10000), LineState::Initializing, 15000);
  Line& b = add_line(still_segment(140, 151, 210, 151, -40000, 10000), LineState::Hibernated, 0, 3);
  b.hibernation_start = 12000;
  core->advance_to(20000);
  ASSERT_EQ(lines().size(), 1u);
  EXPECT_EQ(lines()[0].state, LineState::Hibernated);
  EXPECT_EQ(lines()[0].hibernation_start, 12000);
  EXPECT_EQ(lines()[0].id, 3);
}

TEST_F(Merging, DoesNotMergeAtNineDegreesOrFivePixelsApart) {
  add_line(still_segment(100, 150, 170, 150, 10000), LineState::Active, 0, 0);
  add_line(still_segment(100, 155, 170, 155, 10000), LineState::Active, 0, 1);  // 5 px apart
  add_line(still_segment(100, 100, 170, 100 + 70 * 0.1584, 10000), LineState::Active, 0, 2);  // 9 degrees
  add_line(still_segment(120, 100, 190, 100, 10000), LineState::Active, 0, 3);
  core->advance_to(20000);
  EXPECT_EQ(lines().size(), 4u);
}

TEST_F(Merging, MergesCollinearPiecesAcrossASmallGap) {
  // Two pieces of one edge, 8 px apart end to end (the project's merge gap, 10 px).
  add_line(still_segment(100, 150, 160, 150, 10000), LineState::Active, 0, 0);
  add_line(still_segment(169, 150, 229, 150, 10000), LineState::Active, 0, 1);
  core->advance_to(20000);
  EXPECT_EQ(lines().size(), 1u);
  params.line_merge_gap_px = 0;  // the spec's test, without a gap term
  reset();
  add_line(still_segment(100, 150, 160, 150, 10000), LineState::Active, 0, 0);
  add_line(still_segment(169, 150, 229, 150, 10000), LineState::Active, 0, 1);
  core->advance_to(20000);
  EXPECT_EQ(lines().size(), 2u);
}

TEST_F(Merging, DoesNotMergePiecesWhoseEventsAreTwelvePixelsApart) {
  add_line(still_segment(100, 150, 160, 150, 10000), LineState::Active, 0, 0);
  add_line(still_segment(172, 150, 232, 150, 10000), LineState::Active, 0, 1);
  core->advance_to(20000);
  EXPECT_EQ(lines().size(), 2u);
}

TEST_F(Merging, APromotionEndToEndWithALineGivesItItsEvents) {
  add_line(still_segment(100, 150, 160, 150, 0), LineState::Active, 0, 0);
  // A 35-event cluster whose first pixel is 8 px after the line's last one
  // (the line's events end at x = 160; its reach ends at 170.75).
  add_cluster(still_segment(168, 150, 202, 150, 0));
  EXPECT_EQ(probe(203, 150, 21000), Label::Cluster);
  EXPECT_EQ(lines().size(), 1u) << "the promoted cluster went into the line";
  EXPECT_EQ(core->counts().promotions_merged, 1u);
  EXPECT_EQ(lines()[0].events.size(), 61u + 36u);
  EXPECT_EQ(lines()[0].last_event_t, 21000);
}

TEST_F(Merging, IdsAreGivenAfterMergingSoNoneIsLost) {
  // Two overlapping initializing lines that both become ACTIVE at the same check.
  add_line(still_segment(100, 150, 180, 150, 80000), LineState::Initializing, 0);
  add_line(still_segment(110, 151, 190, 151, 80000), LineState::Initializing, 0);
  add_line(still_segment(100, 50, 180, 50, 80000), LineState::Initializing, 0);
  core->advance_to(100000);
  ASSERT_EQ(lines().size(), 2u);
  EXPECT_EQ(core->counts().ids_given, 2u);
  EXPECT_EQ(lines()[0].id, 0);
  EXPECT_EQ(lines()[1].id, 1) << "the next line gets the next ID: none was handed out and lost";
  EXPECT_EQ(rec.ids(), (std::set<std::int64_t>{0, 1}));
}

using Deletion = CoreTest;

TEST_F(Deletion, ClusterWhoseNewestEventIsOlderThanFortyMilliseconds) {
  add_cluster(still_segment(100, 150, 110, 150, 15000, 4000));  // newest at 19 ms
  core->advance_to(40000);
  EXPECT_EQ(clusters().size(), 1u) << "21 ms old";
  core->advance_to(60000);
  EXPECT_TRUE(clusters().empty()) << "41 ms old";
}

TEST_F(Deletion, ClusterWithFewerThanSevenEvents) {
  add_cluster(still_segment(100, 150, 106, 150, 15000, 4000));  // 7 events
  add_cluster(still_segment(100, 100, 105, 100, 15000, 4000));  // 6 events
  core->advance_to(20000);
  ASSERT_EQ(clusters().size(), 1u);
  EXPECT_EQ(clusters()[0].events.size(), 7u);
}

TEST_F(Deletion, ClusterEventsOlderThanFiftyMillisecondsAreDropped) {
  auto pts = still_segment(100, 150, 110, 150, 0, 1000);
  const auto fresh = still_segment(111, 150, 120, 150, 30000, 1000);
  pts.insert(pts.end(), fresh.begin(), fresh.end());
  add_cluster(pts);
  core->advance_to(60000);
  ASSERT_EQ(clusters().size(), 1u);
  EXPECT_EQ(clusters()[0].events.size(), 10u);
}

TEST_F(Deletion, DegenerateLine) {
  // All events at one instant spread over an area: the plane is t = const.
  std::vector<PointEvent> blob;
  for (int y = 0; y < 6; ++y) {
    for (int x = 0; x < 6; ++x) blob.push_back({10000, static_cast<std::int16_t>(100 + x), static_cast<std::int16_t>(100 + y)});
  }
  const Line& l = add_line(blob, LineState::Active, 0, 0);
  EXPECT_TRUE(l.fit.degenerate);
  EXPECT_EQ(probe(102, 102, 11000), Label::Unassigned) << "a degenerate line matches nothing";
  core->advance_to(20000);
  EXPECT_TRUE(lines().empty());
}

TEST_F(Deletion, ActiveLineWithoutEventsForTwoHundredMilliseconds) {
  params.hibernation = false;
  reset();
  add_line(still_segment(100, 150, 160, 150, 0, 10000), LineState::Active, 0, 0);
  core->advance_to(200000);
  EXPECT_EQ(lines().size(), 1u) << "190 ms after the last event";
  core->advance_to(220000);
  EXPECT_TRUE(lines().empty()) << "210 ms after the last event";
}

TEST_F(Deletion, ActiveLineShorterThanThirtyPixels) {
  add_line(still_segment(100, 150, 130, 150, 10000), LineState::Active, 0, 0);  // 31 px: length 31.5
  add_line(still_segment(100, 100, 127, 100, 10000), LineState::Active, 0, 1);  // 28 px: length 28.5
  core->advance_to(20000);
  ASSERT_EQ(lines().size(), 1u);
  EXPECT_EQ(lines()[0].id, 0);
}

TEST_F(Deletion, HibernatedLongerThanOneSecond) {
  Line& l = add_line(still_segment(100, 150, 160, 150, 0, 10000), LineState::Hibernated, 0, 0);
  l.hibernation_start = 20000;
  core->advance_to(1020000);
  EXPECT_EQ(lines().size(), 1u) << "exactly 1 s";
  core->advance_to(1040000);
  EXPECT_TRUE(lines().empty());
}

TEST_F(Deletion, LineWhoseMidpointLeavesTheImage) {
  // A vertical line at x = 330 + t_ms moving right at 1 px/ms.
  std::vector<PointEvent> pts;
  for (int i = 0; i <= 10; ++i) {
    for (int y = 100; y <= 160; y += 2) pts.push_back({i * 1000, static_cast<std::int16_t>(330 + i), static_cast<std::int16_t>(y)});
  }
  add_line(pts, LineState::Active, 0, 0);
  core->advance_to(15000);
  EXPECT_EQ(lines().size(), 1u);
  core->advance_to(20000);  // m.x = 350 > 346
  EXPECT_TRUE(lines().empty());
}

TEST_F(Deletion, IdsAreNeverReused) {
  add_line(still_segment(100, 150, 127, 150, 10000), LineState::Active, 0, 0);  // too short: deleted
  core->advance_to(20000);
  ASSERT_TRUE(lines().empty());
  add_line(still_segment(100, 150, 180, 150, 80000), LineState::Initializing, 0);
  core->advance_to(100000);
  ASSERT_EQ(lines().size(), 1u);
  EXPECT_EQ(lines()[0].id, 1);
}

}  // namespace
}  // namespace pltrack
