// TileFilter against the sequential SaeFilter: the same verdict for every
// event, whatever the tile size, window, batch cuts and thread count.
#include <gtest/gtest.h>

#include <oneapi/tbb/task_arena.h>

#include <array>
#include <random>

#include "tbb/tile_filter.hpp"
#include "tests/support/synth.hpp"
#include "tracker/sae_filter.hpp"

namespace pltrack {
namespace {

std::vector<std::uint8_t> sequential(const EventBatch& s, SensorSize sensor, const Params& p) {
  SaeFilter f(sensor, p);
  std::vector<std::uint8_t> out;
  for (std::size_t i = 0; i < s.size(); ++i) out.push_back(f.process(s[i]) ? 1 : 0);
  return out;
}

std::vector<std::uint8_t> tiled(const EventBatch& s, SensorSize sensor, const Params& p, int tile_px, std::size_t cut,
                                int threads) {
  TileFilter f(sensor, p, tile_px);
  oneapi::tbb::task_arena arena(threads);
  std::vector<std::uint8_t> out, pass;
  for (std::size_t b = 0; b < s.size(); b += cut) {
    EventBatch part;
    for (std::size_t i = b; i < std::min(s.size(), b + cut); ++i) part.push_back(s[i]);
    arena.execute([&] { f.run(part, pass); });
    out.insert(out.end(), pass.begin(), pass.end());
  }
  return out;
}

// Dense bursts on tile borders and sensor edges, where halos matter.
EventBatch border_stream(std::uint64_t seed, SensorSize sensor, int tile_px) {
  std::mt19937_64 rng(seed);
  EventBatch s;
  Micros t = 0;
  for (int k = 0; k < 60000; ++k) {
    t += static_cast<Micros>(rng() % 40);
    auto near = [&](int extent) {
      const int line = static_cast<int>(rng() % (extent / tile_px + 1)) * tile_px;
      const int v = line + static_cast<int>(rng() % 7) - 3;
      return std::clamp(v, 0, extent - 1);
    };
    const int x = rng() % 3 == 0 ? static_cast<int>(rng() % sensor.width) : near(sensor.width);
    const int y = rng() % 3 == 0 ? static_cast<int>(rng() % sensor.height) : near(sensor.height);
    s.push_back(Event{t, static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y), static_cast<std::uint8_t>(rng() % 2)});
  }
  return s;
}

TEST(TileFilter, SyntheticStreamsEqualTheSequentialFilter) {
  std::size_t passed = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    test::SynthOptions so;
    so.noise_rate = 4;
    const EventBatch s = test::synth_stream(seed, so);
    Params p;
    if (seed % 3 == 0) p.neighbourhood_size = 3;
    if (seed % 3 == 1) p.neighbourhood_size = 7, p.neighbourhood_min_count = 2;
    const auto want = sequential(s, so.sensor, p);
    const int tile_px = std::array{1, 3, 8, 32, 200}[seed % 5];
    const std::size_t cut = std::array<std::size_t, 3>{97, 999, 65536}[seed % 3];
    const int threads = std::array{1, 2, 3, 8}[seed % 4];
    SCOPED_TRACE("seed " + std::to_string(seed) + " tile " + std::to_string(tile_px));
    EXPECT_TRUE(tiled(s, so.sensor, p, tile_px, cut, threads) == want);
    passed += static_cast<std::size_t>(std::count(want.begin(), want.end(), 1));
  }
  EXPECT_GT(passed, 10000u) << "the streams must pass events, or the test proves little";
}

TEST(TileFilter, TileBordersAndSensorEdges) {
  const SensorSize sensor{100, 70};
  for (const int tile_px : {4, 5, 16, 33}) {
    for (const int window : {3, 5, 9}) {
      Params p;
      p.neighbourhood_size = window;
      p.neighbourhood_min_count = 2;
      const EventBatch s = border_stream(static_cast<std::uint64_t>(tile_px * 100 + window), sensor, tile_px);
      const auto want = sequential(s, sensor, p);
      SCOPED_TRACE("tile " + std::to_string(tile_px) + " window " + std::to_string(window));
      ASSERT_GT(std::count(want.begin(), want.end(), 1), 1000);
      ASSERT_GT(std::count(want.begin(), want.end(), 0), 1000);
      EXPECT_TRUE(tiled(s, sensor, p, tile_px, 7777, 2) == want);
    }
  }
}

}  // namespace
}  // namespace pltrack
