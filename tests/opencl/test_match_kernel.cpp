// The match kernel against the reference distance tests (spec §4, §5):
// random and adversarial geometry (events at the thresholds +- 1e-6 px, 64+
// lines, 300+ clusters, fast and hibernated lines, dead and invalid
// clusters). Two levels, like a BLAS tester:
//  - raw classes: a sure-yes / sure-no of the kernel never contradicts
//    line_matches / cluster_matches (and equals the host mirror);
//  - final verdicts: kernel results resolved on the host (VerdictBuilder)
//    equal the reference match loop, with and without the grid, split into
//    main and delta ranges, and with overflowing lists.
#include <gtest/gtest.h>

#include <cstdio>
#include <numbers>
#include <random>

#include "host/match_stage.hpp"
#include "host/records.hpp"
#include "host/verdict.hpp"
#include "opencl_support.hpp"

namespace pltrack {
namespace {

using namespace opencl;
using test::RefVerdict;
using test::reference_verdict;

constexpr double kLineDistance = 1.8;
constexpr double kClusterDistance = 1.3;
constexpr Micros kAnchor = 1'650'000'000'000'000;  // absolute Unix microseconds, as real files have
constexpr Micros kSpan = 5000;
const SensorSize kSensor{346, 260};

struct Scene {
  std::vector<Line> lines;
  std::vector<Cluster> clusters;
  std::vector<Event> events;
};

struct Rng {
  std::mt19937_64 g;
  explicit Rng(std::uint64_t s) : g(s) {}
  double u(double a, double b) { return std::uniform_real_distribution<double>(a, b)(g); }
  int i(int a, int b) { return std::uniform_int_distribution<int>(a, b)(g); }
  bool chance(double p) { return u(0, 1) < p; }
};

LineGeom random_line(Rng& r) {
  LineGeom g;
  g.origin = kAnchor - static_cast<Micros>(r.u(0, 3e6));
  g.gt_ms = static_cast<double>(kAnchor - g.origin) / 1000.0 + r.u(-60, 5);
  g.gx = r.u(-30, kSensor.width + 30);
  g.gy = r.u(-30, kSensor.height + 30);
  const double a = r.u(0, std::numbers::pi);
  g.ux = std::cos(a);
  g.uy = std::sin(a);
  const double kind = r.u(0, 1);
  const double speed = kind < 0.25 ? 0.0 : (kind < 0.9 ? r.u(-1, 1) : r.u(-60, 60));  // px/ms
  // Mostly along the normal (as fits give), sometimes anything.
  if (r.chance(0.8)) {
    g.mvx = speed * g.ux;
    g.mvy = speed * g.uy;
  } else {
    g.mvx = speed * r.u(-1, 1);
    g.mvy = speed * r.u(-1, 1);
  }
  g.reach = r.u(0, 300) / 2 + 10;
  g.matchable = !r.chance(0.05);
  return g;
}

ClusterGeom random_cluster(Rng& r) {
  ClusterGeom g;
  g.cx = r.u(0, kSensor.width);
  g.cy = r.u(0, kSensor.height);
  const double a = r.u(0, std::numbers::pi);
  g.kx = std::cos(a);
  g.ky = std::sin(a);
  g.dx = g.ky;
  g.dy = -g.kx;
  g.max_center_distance = r.u(3, 60);
  g.valid = !r.chance(0.05);
  return g;
}

// An event at integer pixel e, time t; moves the line so that its distance
// to the inferred line is thr + d_a (b well inside) or its midpoint distance
// is reach + d_b (a well inside).
void place_line_at(LineGeom& g, const Event& e, double d, bool on_a, Rng& r) {
  const double px = -g.uy, py = g.ux;  // along the line
  double mx, my;
  if (on_a) {
    const double along = r.u(-0.8, 0.8) * (g.reach - 2);
    const double a = kLineDistance + d;
    const double side = r.chance(0.5) ? 1 : -1;
    mx = e.x - side * a * g.ux - along * px;
    my = e.y - side * a * g.uy - along * py;
  } else {
    const double b = g.reach + d;
    const double off = r.u(-1.0, 1.0);  // a = |off| < 1.8
    const double along = std::sqrt(b * b - off * off) * (r.chance(0.5) ? 1 : -1);
    mx = e.x - off * g.ux - along * px;
    my = e.y - off * g.uy - along * py;
  }
  const double dt = ms_since(e.t, g.origin) - g.gt_ms;
  g.gx = mx - dt * g.mvx;
  g.gy = my - dt * g.mvy;
}

void place_cluster_at(ClusterGeom& g, const Event& e, double d, bool on_a, Rng& r) {
  if (on_a) {
    const double along = r.u(-0.8, 0.8) * (g.max_center_distance - 2);
    const double a = kClusterDistance + d;
    g.cx = e.x - a * g.kx - along * g.dx;
    g.cy = e.y - a * g.ky - along * g.dy;
  } else {
    const double b = g.max_center_distance + d;
    const double off = r.u(-1.0, 1.0) * 1.2;
    const double along = std::sqrt(b * b - off * off) * (r.chance(0.5) ? 1 : -1);
    g.cx = e.x - off * g.kx - along * g.dx;
    g.cy = e.y - off * g.ky - along * g.dy;
  }
}

Event random_event(Rng& r) {
  return Event{kAnchor + static_cast<Micros>(r.u(0, kSpan + 1)), static_cast<std::uint16_t>(r.i(0, kSensor.width - 1)),
               static_cast<std::uint16_t>(r.i(0, kSensor.height - 1)), static_cast<std::uint8_t>(r.i(0, 1))};
}

Scene make_scene(std::uint64_t seed, int n_lines, int n_clusters, int n_random_events) {
  Rng r(seed);
  Scene s;
  const double deltas[] = {1e-6, -1e-6, 1e-5, -1e-5, 1e-4, -1e-4, 0.0, 1e-3};
  for (int j = 0; j < n_lines; ++j) {
    Line l;
    l.geom = random_line(r);
    // Most objects get adversarial events exactly at one of their thresholds.
    if (r.chance(0.85)) {
      for (int q = 0; q < 3; ++q) {
        Event e = random_event(r);
        e.x = static_cast<std::uint16_t>(r.i(40, kSensor.width - 41));
        e.y = static_cast<std::uint16_t>(r.i(40, kSensor.height - 41));
        if (q == 0) place_line_at(l.geom, e, deltas[r.i(0, 7)], r.chance(0.5), r);
        s.events.push_back(e);
      }
    }
    s.lines.push_back(l);
  }
  for (int j = 0; j < n_clusters; ++j) {
    Cluster c;
    c.geom = random_cluster(r);
    if (r.chance(0.85)) {
      Event e = random_event(r);
      place_cluster_at(c.geom, e, deltas[r.i(0, 7)], r.chance(0.5), r);
      s.events.push_back(e);
    }
    s.clusters.push_back(c);
  }
  for (int k = 0; k < n_random_events; ++k) s.events.push_back(random_event(r));
  std::sort(s.events.begin(), s.events.end(), [](const Event& a, const Event& b) { return a.t < b.t; });
  return s;
}

// Device copy of the events, every one "passed the filter" except every
// 50th (those must come back untouched).
DeviceBatch upload_events(const Runtime& rt, const cl::CommandQueue& q, const std::vector<Event>& evs) {
  DeviceBatch b;
  const std::size_t n = evs.size();
  b.n = n;
  std::vector<Micros> t(n);
  std::vector<std::uint16_t> x(n), y(n);
  std::vector<std::uint8_t> p(n), pass(n);
  for (std::size_t i = 0; i < n; ++i) {
    t[i] = evs[i].t;
    x[i] = evs[i].x;
    y[i] = evs[i].y;
    p[i] = evs[i].p;
    pass[i] = i % 50 != 49;
  }
  b.t.ensure(rt.context(), n * 8);
  b.x.ensure(rt.context(), n * 2);
  b.y.ensure(rt.context(), n * 2);
  b.p.ensure(rt.context(), n);
  b.pass.ensure(rt.context(), n);
  q.enqueueWriteBuffer(b.t.get(), CL_TRUE, 0, n * 8, t.data());
  q.enqueueWriteBuffer(b.x.get(), CL_TRUE, 0, n * 2, x.data());
  q.enqueueWriteBuffer(b.y.get(), CL_TRUE, 0, n * 2, y.data());
  q.enqueueWriteBuffer(b.p.get(), CL_TRUE, 0, n, p.data());
  q.enqueueWriteBuffer(b.pass.get(), CL_TRUE, 0, n, pass.data());
  b.pass_host = pass;
  return b;
}

struct Records {
  std::vector<PlObjGeom> lines, clusters;
  std::vector<CellRange> line_cells, cluster_cells;
};

Records make_records(const Scene& s) {
  Records r;
  const RecordWindow w{kAnchor, kSpan, kSensor};
  for (const Line& l : s.lines) {
    r.lines.push_back(line_record(l.geom, w, kLineDistance));
    r.line_cells.push_back(box_cells(line_box(l.geom, kAnchor, kAnchor + kSpan), kSensor));
  }
  for (const Cluster& c : s.clusters) {
    r.clusters.push_back(cluster_record(c.geom, c.alive, w, kClusterDistance));
    r.cluster_cells.push_back(box_cells(cluster_box(c.geom, c.alive), kSensor));
  }
  return r;
}

TEST(OpenClMatch, RawClassesNeverContradictTheReference) {
  PLTRACK_REQUIRE_OPENCL(rt);
  const cl::CommandQueue q(rt->context(), rt->device());
  std::size_t border = 0, pairs = 0;
  for (std::uint64_t seed = 1; seed <= 2; ++seed) {
    Scene s = make_scene(seed, 80, 320, 4000);
    Records rec = make_records(s);
    const DeviceBatch db = upload_events(*rt, q, s.events);
    MatchStage ms(*rt, q);
    Profiler prof;
    ms.upload(rec.lines, 0, rec.clusters, 0, prof);
    std::vector<PlMatchOut> out;
    std::size_t contradictions = 0, mirror = 0;
    auto check = [&](int cls, bool truth, int host_cls, const std::string& what, std::size_t i) {
      ++pairs;
      if (cls == PL_BORDER) ++border;
      if ((cls == PL_YES && !truth) || (cls == PL_NO && truth)) {
        if (++contradictions <= 5) {
          ADD_FAILURE() << what << " event " << i << " (" << s.events[i].x << "," << s.events[i].y << ") kernel class "
                        << cls << " but reference " << truth;
        }
      }
      if (cls != host_cls && ++mirror <= 5) ADD_FAILURE() << what << " event " << i << ": kernel " << cls << " mirror " << host_cls;
    };
    for (int j = 0; j < static_cast<int>(s.lines.size()); ++j) {
      ms.run(db, 0, s.events.size(), nullptr, kAnchor, MatchRange{j, j + 1, 0, 0, false}, out, prof);
      for (std::size_t i = 0; i < s.events.size(); ++i) {
        const Event& e = s.events[i];
        if (!db.pass_host[i]) {
          EXPECT_EQ(out[i].nl, 0);
          EXPECT_EQ(out[i].nc, -1);
          continue;
        }
        const int cls = out[i].nl == 1 ? PL_YES : (out[i].nbl == 1 ? PL_BORDER : PL_NO);
        const bool truth = line_matches(s.lines[static_cast<std::size_t>(j)].geom, e.x, e.y, e.t, kLineDistance);
        check(cls, truth, classify_host(rec.lines[static_cast<std::size_t>(j)], e.x, e.y, e.t - kAnchor), "line " + std::to_string(j), i);
      }
    }
    for (int j = 0; j < static_cast<int>(s.clusters.size()); ++j) {
      ms.run(db, 0, s.events.size(), nullptr, kAnchor, MatchRange{0, 0, j, j + 1, false}, out, prof);
      for (std::size_t i = 0; i < s.events.size(); ++i) {
        if (!db.pass_host[i]) continue;
        const Event& e = s.events[i];
        ASSERT_GE(out[i].nc, 0);
        const int cls = out[i].nc == 0 ? PL_NO : ((out[i].cborder & 1u) ? PL_BORDER : PL_YES);
        const bool truth = cluster_matches(s.clusters[static_cast<std::size_t>(j)].geom, e.x, e.y, kClusterDistance);
        check(cls, truth, classify_host(rec.clusters[static_cast<std::size_t>(j)], e.x, e.y, e.t - kAnchor),
              "cluster " + std::to_string(j), i);
      }
    }
    EXPECT_EQ(contradictions, 0u);
    EXPECT_EQ(mirror, 0u) << "the kernel and classify_host must compute the same floats";
  }
  // Events 1e-6 px from a threshold must be borderline (the margins are
  // above 1e-6 px), and borderline tests must stay rare overall.
  EXPECT_GT(border, 20u);
  EXPECT_LT(border, pairs / 1000) << border << " borderline of " << pairs;
}

// Kernel results for `range` resolved as the backend resolves them.
RefVerdict resolve(const Scene& s, const Event& e, const std::vector<const PlMatchOut*>& results,
                   const std::vector<MatchRange>& ranges, std::vector<int>& storage, bool* confirmed) {
  VerdictBuilder vb(s.lines, s.clusters, e, kLineDistance, kClusterDistance, storage);
  for (std::size_t q = 0; q < results.size(); ++q) vb.kernel_lines(*results[q], ranges[q].l_lo, ranges[q].l_hi);
  if (!vb.lines_decided()) {
    for (std::size_t q = 0; q < results.size(); ++q) vb.kernel_clusters(*results[q], ranges[q].c_lo, ranges[q].c_hi);
  }
  if (confirmed) *confirmed = vb.confirmed();
  const MatchVerdict v = vb.verdict();
  RefVerdict r;
  r.line_matches = v.line_matches;
  r.line = v.line_matches == 1 ? v.line : -1;
  r.clusters.assign(v.clusters, v.clusters + v.n_clusters);
  return r;
}

void expect_same(const RefVerdict& got, const RefVerdict& want, const std::string& what, std::size_t& mismatches) {
  const bool same = got.line_matches == want.line_matches && (want.line_matches != 1 || got.line == want.line) &&
                    (want.line_matches != 0 || got.clusters == want.clusters);
  if (!same && ++mismatches <= 5) {
    ADD_FAILURE() << what << ": lines " << got.line_matches << "/" << want.line_matches << ", line " << got.line << "/"
                  << want.line << ", clusters " << got.clusters.size() << "/" << want.clusters.size();
  }
}

TEST(OpenClMatch, FinalVerdictsEqualTheReferenceLoop) {
  PLTRACK_REQUIRE_OPENCL(rt);
  const cl::CommandQueue q(rt->context(), rt->device());
  for (std::uint64_t seed = 10; seed <= 13; ++seed) {
    Scene s = make_scene(seed, 70, 330, 20000);
    Rng r(seed * 7);
    // Clusters dead at snapshot time (record matches nothing) ...
    for (Cluster& c : s.clusters) c.alive = !r.chance(0.05);
    Records rec = make_records(s);
    // ... and clusters that die later in the microbatch (record live, host drops them).
    for (Cluster& c : s.clusters) {
      if (r.chance(0.05)) c.alive = false;
    }
    const DeviceBatch db = upload_events(*rt, q, s.events);
    MatchStage ms(*rt, q);
    Profiler prof;
    ms.upload(rec.lines, 0, rec.clusters, 0, prof);
    ObjectGrid grid;
    build_grid(rec.line_cells, rec.cluster_cells, kSensor, grid);
    ms.upload_grid(grid, prof);
    const int L = static_cast<int>(s.lines.size()), C = static_cast<int>(s.clusters.size());
    const int L1 = L / 2, C1 = C / 3;
    std::vector<PlMatchOut> full, full_grid, main_part, delta_part;
    ms.run(db, 0, s.events.size(), nullptr, kAnchor, MatchRange{0, L, 0, C, false}, full, prof);
    ms.run(db, 0, s.events.size(), nullptr, kAnchor, MatchRange{0, L, 0, C, true}, full_grid, prof);
    ms.run(db, 0, s.events.size(), nullptr, kAnchor, MatchRange{0, L1, 0, C1, true}, main_part, prof);
    // The delta part on a list of events (every third one).
    std::vector<std::uint32_t> list;
    for (std::uint32_t i = 0; i < s.events.size(); i += 3) list.push_back(i);
    ms.run(db, 0, 0, &list, kAnchor, MatchRange{L1, L, C1, C, false}, delta_part, prof, Stage::Delta);
    ASSERT_EQ(delta_part.size(), list.size());
    std::size_t mismatches = 0, confirmations = 0, with_lines = 0, with_clusters = 0;
    std::vector<int> storage;
    for (std::size_t i = 0; i < s.events.size(); ++i) {
      if (!db.pass_host[i]) continue;
      const Event& e = s.events[i];
      const RefVerdict want = reference_verdict(s.lines, s.clusters, e, kLineDistance, kClusterDistance);
      with_lines += want.line_matches > 0;
      with_clusters += !want.clusters.empty();
      bool confirmed = false;
      expect_same(resolve(s, e, {&full[i]}, {MatchRange{0, L, 0, C, false}}, storage, &confirmed), want, "full", mismatches);
      confirmations += confirmed;
      expect_same(resolve(s, e, {&full_grid[i]}, {MatchRange{0, L, 0, C, true}}, storage, nullptr), want, "grid",
                  mismatches);
      if (i % 3 == 0) {
        expect_same(resolve(s, e, {&main_part[i], &delta_part[i / 3]},
                            {MatchRange{0, L1, 0, C1, true}, MatchRange{L1, L, C1, C, false}}, storage, nullptr),
                    want, "main + delta", mismatches);
      }
    }
    EXPECT_EQ(mismatches, 0u) << "seed " << seed;
    EXPECT_GT(with_lines, 100u);
    EXPECT_GT(with_clusters, 100u);
    EXPECT_LT(confirmations, s.events.size() / 20);
  }
}

TEST(OpenClMatch, OverflowingListsAndHostOnlyObjects) {
  PLTRACK_REQUIRE_OPENCL(rt);
  const cl::CommandQueue q(rt->context(), rt->device());
  Rng r(99);
  Scene s;
  // 20 clusters through one point and 6 lines near it: cluster lists and
  // borderline line lists overflow; one line so fast it leaves the float
  // frame (host-only record).
  const Event centre{kAnchor + 1234, 100, 80, 1};
  for (int j = 0; j < 20; ++j) {
    Cluster c;
    c.geom = random_cluster(r);
    place_cluster_at(c.geom, centre, -0.5, true, r);
    s.clusters.push_back(c);
  }
  for (int j = 0; j < 6; ++j) {
    Line l;
    l.geom = random_line(r);
    l.geom.matchable = true;
    place_line_at(l.geom, centre, j < 5 ? 1e-6 : -0.5, true, r);
    s.lines.push_back(l);
  }
  Line fast;
  fast.geom = random_line(r);
  fast.geom.matchable = true;
  fast.geom.mvx = 5e6;  // px/ms: 2.5e7 px over the window
  place_line_at(fast.geom, centre, -0.5, true, r);
  s.lines.push_back(fast);
  for (int k = 0; k < 2000; ++k) {
    Event e = random_event(r);
    e.x = static_cast<std::uint16_t>(centre.x + r.i(-12, 12));
    e.y = static_cast<std::uint16_t>(centre.y + r.i(-12, 12));
    s.events.push_back(e);
  }
  s.events.push_back(centre);
  std::sort(s.events.begin(), s.events.end(), [](const Event& a, const Event& b) { return a.t < b.t; });
  Records rec = make_records(s);
  EXPECT_EQ(rec.lines.back().flags, PL_OBJ_TESTABLE | PL_OBJ_HOST);
  const DeviceBatch db = upload_events(*rt, q, s.events);
  MatchStage ms(*rt, q);
  Profiler prof;
  ms.upload(rec.lines, 0, rec.clusters, 0, prof);
  const int L = static_cast<int>(s.lines.size()), C = static_cast<int>(s.clusters.size());
  std::vector<PlMatchOut> out;
  ms.run(db, 0, s.events.size(), nullptr, kAnchor, MatchRange{0, L, 0, C, false}, out, prof);
  std::size_t overflow_lines = 0, overflow_clusters = 0, mismatches = 0;
  std::vector<int> storage;
  for (std::size_t i = 0; i < s.events.size(); ++i) {
    if (!db.pass_host[i]) continue;
    overflow_lines += out[i].nbl > PL_MAX_BORDER_LINES;
    overflow_clusters += out[i].nc > PL_MAX_CLUSTERS;
    const RefVerdict want = reference_verdict(s.lines, s.clusters, s.events[i], kLineDistance, kClusterDistance);
    expect_same(resolve(s, s.events[i], {&out[i]}, {MatchRange{0, L, 0, C, false}}, storage, nullptr), want, "overflow",
                mismatches);
  }
  EXPECT_EQ(mismatches, 0u);
  EXPECT_GT(overflow_lines, 0u);
  // Without the lines, the cluster lists overflow at the centre.
  ms.run(db, 0, s.events.size(), nullptr, kAnchor, MatchRange{0, 0, 0, C, false}, out, prof);
  for (std::size_t i = 0; i < s.events.size(); ++i) {
    if (db.pass_host[i]) overflow_clusters += out[i].nc > PL_MAX_CLUSTERS;
  }
  EXPECT_GT(overflow_clusters, 0u);
}

// The derivation of docs/opencl.md, checked numerically: the float error of
// a and b2 (against the exact value, in long double, of the reference's
// formula on its double geometry) stays below half the margin (the margins
// carry a safety factor of 2), over millions of random and adversarial tests.
TEST(OpenClMatch, FloatErrorStaysWithinTheDerivedBound) {
  Rng r(2024);
  const RecordWindow w{kAnchor, kSpan, kSensor};
  double worst_a = 0, worst_b = 0;
  std::size_t tests = 0;
  for (int k = 0; k < 20000; ++k) {
    LineGeom g = random_line(r);
    g.matchable = true;
    if (k % 3 == 0) g.reach = r.u(10, 2000);
    Event e0 = random_event(r);
    place_line_at(g, e0, r.u(-1e-3, 1e-3), r.chance(0.5), r);
    const PlObjGeom rec = line_record(g, w, kLineDistance);
    if (rec.flags != PL_OBJ_TESTABLE) continue;
    for (int q = 0; q < 100; ++q) {
      const Event e = q == 0 ? e0 : random_event(r);
      using LD = long double;
      const LD dt = static_cast<LD>(e.t - g.origin) / 1000 - static_cast<LD>(g.gt_ms);
      const LD rx = static_cast<LD>(e.x) - (static_cast<LD>(g.gx) + dt * static_cast<LD>(g.mvx));
      const LD ry = static_cast<LD>(e.y) - (static_cast<LD>(g.gy) + dt * static_cast<LD>(g.mvy));
      const LD a = std::fabs(static_cast<LD>(g.ux) * rx + static_cast<LD>(g.uy) * ry);
      const LD b2 = rx * rx + ry * ry;
      const FloatTerms f = float_terms(rec, e.x, e.y, e.t - kAnchor);
      const double ea = static_cast<double>(std::fabs(static_cast<LD>(f.a) - a)) / (f.ma / 2);
      const double eb = static_cast<double>(std::fabs(static_cast<LD>(f.b2) - b2)) / (f.mb / 2);
      worst_a = std::max(worst_a, ea);
      worst_b = std::max(worst_b, eb);
      ++tests;
    }
  }
  EXPECT_GT(tests, 1000000u);
  EXPECT_LT(worst_a, 1.0) << "float error of a exceeds the derived bound";
  EXPECT_LT(worst_b, 1.0) << "float error of b2 exceeds the derived bound";
  std::printf("[ margins  ] %zu tests: worst float error / derived bound: a %.3f, b2 %.3f\n", tests, worst_a, worst_b);
}

TEST(OpenClMatch, MarginsAreSmall) {
  // The proven margins stay far below a pixel for realistic geometry (so
  // borderline verdicts are rare), and records outside the float frame go
  // to the host.
  Rng r(5);
  const RecordWindow w{kAnchor, kSpan, kSensor};
  for (int k = 0; k < 1000; ++k) {
    LineGeom g = random_line(r);
    g.matchable = true;
    if (std::hypot(g.mvx, g.mvy) > 2) continue;
    const PlObjGeom rec = line_record(g, w, kLineDistance);
    ASSERT_EQ(rec.flags, PL_OBJ_TESTABLE);
    EXPECT_LT(rec.ka, 1e-4f);
    EXPECT_LT(rec.kb1, 1e-4f);
    EXPECT_LT(rec.kb0, 1e-6f * rec.thr_b2 + 1e-4f);  // px^2: relative to reach^2
    EXPECT_GT(rec.ka, 0.0f);
  }
  LineGeom far;
  far.matchable = true;
  far.gx = 5e6;
  EXPECT_EQ(line_record(far, w, kLineDistance).flags, PL_OBJ_TESTABLE | PL_OBJ_HOST);
  LineGeom nan_line;
  nan_line.matchable = true;
  nan_line.mvx = std::nan("");
  EXPECT_EQ(line_record(nan_line, w, kLineDistance).flags, PL_OBJ_TESTABLE | PL_OBJ_HOST);
  LineGeom off;
  off.matchable = false;
  EXPECT_EQ(line_record(off, w, kLineDistance).flags, 0u);
  ClusterGeom invalid;
  EXPECT_EQ(cluster_record(invalid, true, w, kClusterDistance).flags, 0u);
}

}  // namespace
}  // namespace pltrack
