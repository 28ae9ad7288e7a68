// The filter kernels against the reference filter (spec §3), event by event,
// like a BLAS tester: random and adversarial batches, several batches in a
// row (the device surfaces carry the state), and the surfaces themselves.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "host/filter_stage.hpp"
#include "opencl_support.hpp"
#include "tracker/sae_filter.hpp"

namespace pltrack {
namespace {

using opencl::DeviceBatch;
using opencl::FilterStage;
using opencl::Profiler;

struct FilterCase {
  SensorSize sensor;
  Params params;
};

// Runs `stream` through the kernels in batches of `batch` events (each
// filtered in pieces of `piece` events) and through the reference
// SaeFilter; expects equal verdicts and equal surfaces.
void expect_filter_identity_with(const opencl::Runtime& rt, const FilterCase& fc, const EventBatch& stream,
                                 std::size_t batch, const std::string& what, const opencl::FilterLayout& layout,
                                 std::size_t piece, std::size_t first_piece) {
  const cl::CommandQueue q(rt.context(), rt.device());
  FilterStage stage(rt, q, fc.sensor, FilterParams::from(fc.params), layout);
  SaeFilter ref(fc.sensor, fc.params);
  DeviceBatch db;
  Profiler prof;
  std::size_t mismatches = 0, passed = 0;
  for (std::size_t b = 0; b < stream.size(); b += batch) {
    EventBatch part;
    for (std::size_t i = b; i < std::min(stream.size(), b + batch); ++i) part.push_back(stream[i]);
    stage.enqueue(part, db, prof, piece, first_piece);
    const std::size_t first = first_piece == 0 ? piece : first_piece;
    const std::size_t rest = part.size() <= first ? 0 : part.size() - first;
    if (layout.kernels == opencl::FilterKernels::Serial) {
      // Serial pieces also end before 2^29 us from their first event.
      EXPECT_GE(db.pieces.size(), 1 + (rest + piece - 1) / piece) << what;
    } else {
      EXPECT_EQ(db.pieces.size(), 1 + (rest + piece - 1) / piece) << what;
    }
    db.pass_ready.wait();
    for (std::size_t i = 0; i < part.size(); ++i) {
      const bool expect = ref.process(part[i]);
      passed += expect;
      if ((db.pass_host[i] != 0) != expect && ++mismatches <= 5) {
        ADD_FAILURE() << what << ": event " << b + i << " (t " << part.t[i] << ", x " << part.x[i] << ", y " << part.y[i]
                      << ", p " << int(part.p[i]) << "): kernel " << int(db.pass_host[i]) << ", reference " << expect;
      }
    }
  }
  EXPECT_EQ(mismatches, 0u) << what;
  const std::vector<Micros> sae = stage.read_surfaces();
  const Surface ref_sae = ref.surface();  // a copy, made once
  std::size_t diff = 0;
  for (int p = 0; p < 2; ++p) {
    for (int y = 0; y < fc.sensor.height; ++y) {
      for (int x = 0; x < fc.sensor.width; ++x) {
        const std::size_t k = (static_cast<std::size_t>(p) * fc.sensor.height + y) * fc.sensor.width + x;
        // The serial kernels and SaeFilter's compact surface forget cells
        // more than 2^30 us older than their base (which trails the last
        // event by less than that): "never" then, on either side.
        const Micros a = sae[k], r = ref_sae.at(p, x, y);
        const Micros horizon = stream.empty() ? kNever : stream.t.back() - (Micros{1} << 30);
        const bool forgotten = (a == kNever && r < horizon) || (r == kNever && a < horizon);
        diff += a != r && !forgotten;
      }
    }
  }
  EXPECT_EQ(diff, 0u) << what << ": surfaces differ in " << diff << " cells";
  // A test that passes everything or nothing would prove little.
  EXPECT_GT(passed, 0u) << what;
  EXPECT_LT(passed, stream.size()) << what;
}

// Every filter kernel set (per event, per tile, serial), whole batches and pieces of a
// batch, tiles smaller than the window (an event in up to 9 tile regions),
// one event per block, and the work-group sizes 1 and 64.
void expect_filter_identity(const opencl::Runtime& rt, const FilterCase& fc, const EventBatch& stream, std::size_t batch,
                            const std::string& what) {
  using opencl::FilterKernels;
  const std::size_t whole = static_cast<std::size_t>(-1);
  const std::size_t small = stream.size() <= 60000 ? 7 : 333;
  struct Variant {
    const char* name;
    opencl::FilterLayout layout;
    std::size_t piece;
    std::size_t first_piece = 0;  // 0: as the others
  };
  const Variant variants[] = {
      {"events", {FilterKernels::Events, 32, 512, 64}, whole},
      {"events, small pieces", {FilterKernels::Events, 32, 512, 64}, small},
      {"tiles 64, work-groups of 1, pieces of 4096 (the first 512)", {FilterKernels::Tiles, 64, 512, 1}, 4096, 512},
      {"tiles 4, blocks of 3, small pieces", {FilterKernels::Tiles, 4, 3, 64}, small},
      {"tiles 1, blocks of 1, whole", {FilterKernels::Tiles, 1, 1, 64}, whole},
      {"serial, whole", {FilterKernels::Serial, 64, 512, 64}, whole},
      {"serial, small pieces", {FilterKernels::Serial, 64, 512, 64}, small},
      {"serial, pieces of 4096 (the first 512)", {FilterKernels::Serial, 64, 512, 64}, 4096, 512},
  };
  const bool large = fc.sensor.width * fc.sensor.height > 100000;
  for (Variant v : variants) {
    if (batch <= 7 && v.piece != whole) continue;
    if (large && v.layout.tile_px == 4) v.layout.tile_px = 16;  // 57,600 tiles of 4 px per launch: slow  // pieces of a batch of one or seven: covered by the whole ones
    if (v.layout.tile_px == 1 && fc.sensor.width * fc.sensor.height > 10000) continue;  // 25 regions per event
    expect_filter_identity_with(rt, fc, stream, batch, what + " (" + v.name + ")", v.layout, v.piece, v.first_piece);
  }
}

// Events with time steps drawn from `steps` (0 = equal timestamps), pixels
// from a small window so that neighbourhoods and pixels repeat a lot.
EventBatch dense_stream(std::uint64_t seed, std::size_t n, SensorSize s, const std::vector<Micros>& steps) {
  std::mt19937_64 rng(seed);
  EventBatch out;
  Micros t = 5'000'000;
  for (std::size_t i = 0; i < n; ++i) {
    t += steps[rng() % steps.size()];
    out.push_back(Event{t, static_cast<std::uint16_t>(rng() % s.width), static_cast<std::uint16_t>(rng() % s.height),
                        static_cast<std::uint8_t>(rng() & 1)});
  }
  return out;
}

TEST(OpenClFilter, RandomDenseStreamsAllBatchSizes) {
  PLTRACK_REQUIRE_OPENCL(rt);
  const FilterCase fc{{16, 12}, Params{}};
  // Steps at and around every threshold of §3 (1 ms, 8 ms, 70 ms).
  const std::vector<Micros> steps = {0, 0, 0, 1, 10, 100, 999, 1000, 1001, 7999, 8000, 8001, 69999, 70000, 70001};
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const EventBatch s = dense_stream(seed, 6000, fc.sensor, steps);
    for (const std::size_t batch : {std::size_t{1}, std::size_t{7}, std::size_t{500}, std::size_t{100000}}) {
      if (batch == 1 && seed > 2) continue;  // one launch per event: keep it short
      expect_filter_identity(*rt, fc, s, batch, "seed " + std::to_string(seed) + " batch " + std::to_string(batch));
    }
  }
}

TEST(OpenClFilter, ManyEventsInOneNeighbourhoodWithEqualTimes) {
  PLTRACK_REQUIRE_OPENCL(rt);
  const FilterCase fc{{64, 48}, Params{}};
  // Bursts: every event of a burst has the same time; a 5 x 5 window fills
  // up inside one batch, so the neighbourhood count depends on earlier
  // events of the same batch.
  std::mt19937_64 rng(7);
  EventBatch s;
  Micros t = 1'000'000;
  for (int burst = 0; burst < 300; ++burst) {
    t += (rng() % 3 == 0) ? 0 : static_cast<Micros>(rng() % 20000);
    const int cx = static_cast<int>(rng() % 64), cy = static_cast<int>(rng() % 48);
    const int n = 1 + static_cast<int>(rng() % 30);
    for (int k = 0; k < n; ++k) {
      const int x = std::clamp(cx + static_cast<int>(rng() % 5) - 2, 0, 63);
      const int y = std::clamp(cy + static_cast<int>(rng() % 5) - 2, 0, 47);
      s.push_back(Event{t, static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y), static_cast<std::uint8_t>(rng() & 1)});
    }
  }
  for (const std::size_t batch : {std::size_t{13}, std::size_t{4096}}) {
    expect_filter_identity(*rt, fc, s, batch, "bursts, batch " + std::to_string(batch));
  }
}

TEST(OpenClFilter, LongBurstAtOnePixel) {
  PLTRACK_REQUIRE_OPENCL(rt);
  const FilterCase fc{{8, 8}, Params{}};
  // Thousands of events at one pixel (heap-sorted segment) around a ring of
  // neighbours, both polarities, with equal and 1 ms / 8 ms steps.
  std::mt19937_64 rng(11);
  EventBatch s;
  Micros t = 0;
  for (int i = 0; i < 5000; ++i) {
    const Micros steps[] = {0, 0, 1000, 8000, 8001, 70001};
    t += steps[rng() % 6];
    const bool centre = rng() % 4 != 0;
    const int x = centre ? 4 : static_cast<int>(2 + rng() % 5), y = centre ? 4 : static_cast<int>(2 + rng() % 5);
    s.push_back(Event{t, static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y), static_cast<std::uint8_t>(rng() & 1)});
  }
  expect_filter_identity(*rt, fc, s, 100000, "burst, one batch");
  expect_filter_identity(*rt, fc, s, 333, "burst, batch 333");
}

TEST(OpenClFilter, WindowAndCountParameters) {
  PLTRACK_REQUIRE_OPENCL(rt);
  // Mostly short steps (the window fills up), rarely a jump past the age limit.
  std::vector<Micros> steps;
  for (int k = 0; k < 200; ++k) steps.push_back(k % 4 == 0 ? 0 : (k * 37) % 400);
  steps.push_back(25001);
  const std::pair<int, int> variants[] = {{3, 1}, {3, 8}, {7, 2}, {7, 12}, {5, 0}, {9, 5}};
  for (const auto& [size, count] : variants) {
    FilterCase fc{{10, 8}, Params{}};
    fc.params.neighbourhood_size = size;
    fc.params.neighbourhood_min_count = count;
    fc.params.refractory_same_us = 3000;
    fc.params.refractory_opposite_us = 500;
    fc.params.neighbourhood_max_age_us = 25000;
    const EventBatch s = dense_stream(100 + size * 10 + count, 8000, fc.sensor, steps);
    expect_filter_identity(*rt, fc, s, 1000,
                           "window " + std::to_string(size) + ", count " + std::to_string(count));
  }
  // Ages of 2^30 us and more do not fit the serial kernels' 32-bit times:
  // that layout takes the tile kernels then.
  FilterCase big{{10, 8}, Params{}};
  big.params.neighbourhood_max_age_us = Micros{1} << 31;
  big.params.refractory_same_us = Micros{1} << 30;
  big.params.refractory_opposite_us = 100;
  const EventBatch s = dense_stream(7, 8000, big.sensor, steps);
  expect_filter_identity(*rt, big, s, 1000, "ages of 2^30 us and more");
}

// Every threshold of §3 hit exactly: refractory same / opposite polarity at
// -1, 0, +1 us of the limit, a third neighbour at age limit -1, 0, +1 us,
// and the neighbours in the same batch as the event or in an earlier one.
TEST(OpenClFilter, ExactThresholds) {
  PLTRACK_REQUIRE_OPENCL(rt);
  const Params params;
  const FilterCase fc{{64, 64}, params};
  struct Target {
    Micros t;
    int x, y;
    bool expect;
  };
  std::vector<Event> evs;
  std::vector<Target> targets;
  int tile = 0;
  auto next_tile = [&](int& cx, int& cy, Micros& base) {
    cx = 4 + 8 * (tile % 7);
    cy = 4 + 8 * ((tile / 7) % 7);
    base = 10'000'000 + Micros{tile} * 2'000'000;
    ++tile;
  };
  const Micros max_age = params.neighbourhood_max_age_us;
  for (const Micros d : {-1, 0, 1}) {
    for (const std::uint8_t p : {0, 1}) {
      int cx, cy;
      Micros base;
      // Neighbourhood: two fresh neighbours and a third one at age limit + d.
      next_tile(cx, cy, base);
      const Micros te = base + 100000;
      evs.push_back(Event{te - (max_age + d), static_cast<std::uint16_t>(cx), static_cast<std::uint16_t>(cy - 1), p});
      evs.push_back(Event{te - 10, static_cast<std::uint16_t>(cx - 1), static_cast<std::uint16_t>(cy), p});
      evs.push_back(Event{te - 10, static_cast<std::uint16_t>(cx + 1), static_cast<std::uint16_t>(cy), p});
      // An opposite-polarity neighbour does not count.
      evs.push_back(Event{te, static_cast<std::uint16_t>(cx + 1), static_cast<std::uint16_t>(cy + 1),
                          static_cast<std::uint8_t>(1 - p)});
      evs.push_back(Event{te, static_cast<std::uint16_t>(cx), static_cast<std::uint16_t>(cy), p});
      targets.push_back({te, cx, cy, d <= 0});
      // Refractory, same and opposite polarity: three fresh neighbours, an
      // earlier event at the pixel itself at the limit + d.
      for (const bool same : {true, false}) {
        next_tile(cx, cy, base);
        const Micros limit = same ? params.refractory_same_us : params.refractory_opposite_us;
        const Micros t = base + 100000;
        evs.push_back(Event{t - (limit + d), static_cast<std::uint16_t>(cx), static_cast<std::uint16_t>(cy),
                            static_cast<std::uint8_t>(same ? p : 1 - p)});
        for (int k = 0; k < 3; ++k) {
          evs.push_back(Event{t, static_cast<std::uint16_t>(cx - 1 + k), static_cast<std::uint16_t>(cy + 1), p});
        }
        evs.push_back(Event{t, static_cast<std::uint16_t>(cx), static_cast<std::uint16_t>(cy), p});
        targets.push_back({t, cx, cy, d >= 0});
      }
    }
  }
  std::stable_sort(evs.begin(), evs.end(), [](const Event& a, const Event& b) { return a.t < b.t; });
  EventBatch stream;
  for (const Event& e : evs) stream.push_back(e);
  // The reference agrees with the spec at every boundary (else this test
  // would not test them).
  SaeFilter ref(fc.sensor, params);
  std::size_t checked = 0;
  for (std::size_t i = 0; i < stream.size(); ++i) {
    const bool pass = ref.process(stream[i]);
    for (const Target& tg : targets) {
      if (tg.t == stream.t[i] && tg.x == stream.x[i] && tg.y == stream.y[i] && stream.p[i] == stream.p[i]) {
        if (i + 1 < stream.size() && stream.t[i + 1] == tg.t && stream.x[i + 1] == tg.x && stream.y[i + 1] == tg.y) continue;
        EXPECT_EQ(pass, tg.expect) << "target at " << tg.x << "," << tg.y;
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, targets.size());
  for (const std::size_t batch : {std::size_t{1}, std::size_t{2}, std::size_t{3}, std::size_t{5}, std::size_t{1000}}) {
    expect_filter_identity(*rt, fc, stream, batch, "thresholds, batch " + std::to_string(batch));
  }
}

// Long streams and long gaps: the serial kernels keep 32-bit times relative
// to a base that moves with the stream (every 2^30 us, 17.9 min), forgetting
// cells older than that. Events around every such move, neighbours and
// refractory partners just inside the parameter ages across a move, gaps of
// 2^29 - 1, 2^29, 2^30 +- 1 and 2^40 us, times near +-2^59.
TEST(OpenClFilter, SerialBaseMovesExactly) {
  PLTRACK_REQUIRE_OPENCL(rt);
  const Params params;
  const FilterCase fc{{32, 32}, params};
  std::mt19937_64 rng(5);
  std::vector<Event> evs;
  const Micros gaps[] = {1, 1000, (Micros{1} << 29) - 1, Micros{1} << 29, (Micros{1} << 30) - 1, Micros{1} << 30,
                         (Micros{1} << 30) + 1, params.neighbourhood_max_age_us, params.refractory_same_us,
                         Micros{1} << 40};
  for (const Micros start : {Micros{0}, -(Micros{1} << 59), (Micros{1} << 59) - (Micros{1} << 45)}) {
    Micros t = start;
    for (int round = 0; round < 40; ++round) {
      // A dense little burst around (16, 16): verdicts of both kinds.
      for (int k = 0; k < 60; ++k) {
        t += static_cast<Micros>(rng() % 3000);
        evs.push_back(Event{t, static_cast<std::uint16_t>(13 + rng() % 7), static_cast<std::uint16_t>(13 + rng() % 7),
                            static_cast<std::uint8_t>(rng() % 2)});
      }
      t += gaps[rng() % 10];
    }
  }
  std::vector<Event> sorted;
  // Three streams one after the other would go back in time: keep each apart.
  for (std::size_t part = 0; part < 3; ++part) {
    sorted.assign(evs.begin() + static_cast<std::ptrdiff_t>(part * 2400),
                  evs.begin() + static_cast<std::ptrdiff_t>((part + 1) * 2400));
    EventBatch stream;
    for (const Event& e : sorted) stream.push_back(e);
    ASSERT_TRUE(std::is_sorted(stream.t.begin(), stream.t.end()));
    for (const std::size_t batch : {std::size_t{1}, std::size_t{7}, std::size_t{500}, stream.size()}) {
      expect_filter_identity(*rt, fc, stream, batch, "base moves, part " + std::to_string(part) + ", batch " +
                                                         std::to_string(batch));
    }
  }
}

// The neighbour at the age limit (-1, 0, +1 us) in every cell of the 5 x 5
// window, both polarities, windows inside the sensor and cut by its edges:
// the serial kernel counts an inside window without a loop over its cells,
// so every one of them must be checked at the boundary.
TEST(OpenClFilter, AgeLimitAtEveryWindowCell) {
  PLTRACK_REQUIRE_OPENCL(rt);
  const Params params;
  const FilterCase fc{{40, 40}, params};
  const Micros max_age = params.neighbourhood_max_age_us;
  const int need = params.neighbourhood_min_count;
  ASSERT_EQ(params.neighbourhood_size, 5);
  ASSERT_GE(need, 1);
  std::vector<Event> evs;
  Micros base = 10'000'000;
  const int centres[][2] = {{20, 20}, {2, 2}, {37, 37}, {0, 20}, {20, 39}, {1, 1}};
  std::size_t targets = 0;
  for (const auto& c : centres) {
    const int cx = c[0], cy = c[1];
    for (int dy = -2; dy <= 2; ++dy) {
      for (int dx = -2; dx <= 2; ++dx) {
        const int ax = cx + dx, ay = cy + dy;
        if ((dx == 0 && dy == 0) || ax < 0 || ay < 0 || ax >= 40 || ay >= 40) continue;
        for (const Micros d : {-1, 0, 1}) {
          for (const std::uint8_t p : {0, 1}) {
            base += 2'000'000;  // every earlier cell is long stale
            const Micros te = base + 100000;
            // need - 1 fresh neighbours elsewhere in the window, then the aged one decides.
            int fresh = 0;
            for (int fy = -2; fy <= 2 && fresh < need - 1; ++fy) {
              for (int fx = -2; fx <= 2 && fresh < need - 1; ++fx) {
                const int nx = cx + fx, ny = cy + fy;
                if ((fx == 0 && fy == 0) || (fx == dx && fy == dy) || nx < 0 || ny < 0 || nx >= 40 || ny >= 40) continue;
                evs.push_back(Event{te - 10, static_cast<std::uint16_t>(nx), static_cast<std::uint16_t>(ny), p});
                ++fresh;
              }
            }
            evs.push_back(Event{te - (max_age + d), static_cast<std::uint16_t>(ax), static_cast<std::uint16_t>(ay), p});
            evs.push_back(Event{te, static_cast<std::uint16_t>(cx), static_cast<std::uint16_t>(cy), p});
            ++targets;
          }
        }
      }
    }
  }
  std::stable_sort(evs.begin(), evs.end(), [](const Event& a, const Event& b) { return a.t < b.t; });
  EventBatch stream;
  for (const Event& e : evs) stream.push_back(e);
  ASSERT_GT(targets, 400u);
  for (const std::size_t batch : {std::size_t{1}, std::size_t{7}, std::size_t{1000}, stream.size()}) {
    expect_filter_identity(*rt, fc, stream, batch, "age limit in every window cell, batch " + std::to_string(batch));
  }
}

// pl_sort_segments alone: segments of every length (1 to thousands) filled
// in a scrambled order, as atomics may leave them on a GPU, come out sorted.
TEST(OpenClFilter, SegmentSortKernel) {
  PLTRACK_REQUIRE_OPENCL(rt);
  const cl::CommandQueue q(rt->context(), rt->device());
  std::mt19937_64 rng(3);
  const std::uint32_t width = 16, plane = 16 * 4;  // 128 keys
  std::vector<std::uint16_t> x, y;
  std::vector<std::uint8_t> p;
  std::vector<std::uint32_t> cnt(2 * plane, 0);
  std::vector<std::uint32_t> key_of;
  const std::size_t lengths[] = {1, 2, 3, 17, 32, 33, 34, 100, 1000, 4097};
  for (std::uint32_t k = 0; k < 2 * plane; ++k) {
    const std::size_t len = lengths[rng() % 10] * (rng() % 3 == 0 ? 0 : 1);
    for (std::size_t q2 = 0; q2 < len; ++q2) key_of.push_back(k);
  }
  std::shuffle(key_of.begin(), key_of.end(), rng);  // events of a key spread over the batch
  const std::size_t n = key_of.size();
  std::vector<std::uint32_t> pos(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t k = key_of[i];
    x.push_back(static_cast<std::uint16_t>((k % plane) % width));
    y.push_back(static_cast<std::uint16_t>((k % plane) / width));
    p.push_back(static_cast<std::uint8_t>(k / plane));
    pos[i] = cnt[k]++;
  }
  std::vector<std::uint32_t> off(2 * plane, 0);
  for (std::uint32_t k = 1; k < 2 * plane; ++k) off[k] = off[k - 1] + cnt[k - 1];
  // Scramble each segment, keeping "position 0" for the event that sorts it.
  std::vector<std::uint32_t> slot(n);
  std::vector<std::vector<std::uint32_t>> members(2 * plane);
  for (std::size_t i = 0; i < n; ++i) members[key_of[i]].push_back(static_cast<std::uint32_t>(i));
  for (std::uint32_t k = 0; k < 2 * plane; ++k) {
    std::shuffle(members[k].begin(), members[k].end(), rng);
    for (std::size_t q2 = 0; q2 < members[k].size(); ++q2) slot[off[k] + q2] = members[k][q2];
  }
  auto buf = [&](auto& v) {
    return cl::Buffer(rt->context(), CL_MEM_READ_WRITE | CL_MEM_COPY_HOST_PTR, v.size() * sizeof(v[0]), v.data());
  };
  cl::Buffer bx = buf(x), by = buf(y), bp = buf(p), boff = buf(off), bcnt = buf(cnt), bpos = buf(pos), bslot = buf(slot);
  opencl::KernelFn sort(rt->program(), "pl_sort_segments", rt->device());
  sort.set_args(bx, by, bp, static_cast<cl_uint>(n), cl_uint{0}, width, plane, boff, bcnt, bpos, bslot);
  opencl::Profiler prof;
  opencl::launch(q, sort, n, opencl::Stage::Filter, prof);
  q.enqueueReadBuffer(bslot, CL_TRUE, 0, n * sizeof(std::uint32_t), slot.data());
  for (std::uint32_t k = 0; k < 2 * plane; ++k) {
    std::vector<std::uint32_t> want = members[k];
    std::sort(want.begin(), want.end());
    const std::vector<std::uint32_t> got(slot.begin() + off[k], slot.begin() + off[k] + cnt[k]);
    EXPECT_EQ(got, want) << "segment " << k << " of " << cnt[k];
  }
}

TEST(OpenClFilter, RealSensorSizeSparseStream) {
  PLTRACK_REQUIRE_OPENCL(rt);
  // A DAVIS346-sized surface (exercises every level of the scan) with the
  // synthetic line stream.
  test::SynthOptions so;
  so.sensor = SensorSize{346, 260};
  so.lines = 10;
  so.duration_us = 300000;
  const EventBatch s = test::synth_stream(5, so);
  ASSERT_GT(s.size(), 10000u);
  expect_filter_identity(*rt, FilterCase{so.sensor, Params{}}, s, 65536, "synthetic 346x260");
  // A large sensor: 1280 x 720 keys.
  so.sensor = SensorSize{1280, 720};
  const EventBatch g = test::synth_stream(6, so);
  expect_filter_identity(*rt, FilterCase{so.sensor, Params{}}, g, 20000, "synthetic 1280x720");
}

}  // namespace
}  // namespace pltrack
