// The sliding event window: exactly the events of (t - window, t], and
// memory bounded by one window whatever the stream's length.
#include <gtest/gtest.h>

#include "render/event_window.hpp"

namespace pltrack::render {
namespace {

// One event every `step` microseconds from t = 1000, `n` events, in chunks.
class SteadyReader final : public io::EventReader {
 public:
  SteadyReader(std::uint64_t n, Micros step) : n_(n), step_(step) {}
  bool next_batch(EventBatch& out, std::size_t max_events) override {
    out.clear();
    for (std::size_t k = 0; k < max_events && i_ < n_; ++k, ++i_) {
      out.push_back({1000 + static_cast<Micros>(i_) * step_, static_cast<std::uint16_t>(i_ % 300),
                     static_cast<std::uint16_t>(i_ % 200), static_cast<std::uint8_t>(i_ & 1)});
    }
    return !out.empty();
  }
  SensorSize sensor() const override { return {}; }
  io::Format format() const override { return io::Format::Binary; }
  const io::ReadCounts& counts() const override { return counts_; }

 private:
  std::uint64_t n_, i_ = 0;
  Micros step_;
  io::ReadCounts counts_;
};

TEST(EventWindow, HoldsExactlyTheWindowAndNoMore) {
  SteadyReader reader(2'000'000, 10);  // 20 s of events, one every 10 us
  EventWindow w(reader, 20000, 4096);
  ASSERT_EQ(w.first_time(), 1000);
  std::size_t largest = 0;
  for (Micros t = 1000; t <= 1000 + 20'000'000; t += 33333) {
    w.advance(t);
    largest = std::max(largest, w.events().size());
    ASSERT_FALSE(w.events().empty());
    EXPECT_GT(w.events().front().t, t - 20000);
    EXPECT_LE(w.events().back().t, t);
    EXPECT_LE(w.events().size(), 2000u);
  }
  EXPECT_EQ(largest, 2000u);  // a full window: 20 ms / 10 us
  EXPECT_EQ(w.read_count(), 600u * 33333u / 10u + 1u);  // events up to the last frame, 600 frames in
  EXPECT_FALSE(w.finished());
  w.advance(1000 + 30'000'000);
  EXPECT_TRUE(w.finished());
  EXPECT_TRUE(w.events().empty());
  EXPECT_EQ(w.last_time(), 1000 + 19'999'990);
}

TEST(EventWindow, JumpingAheadStoresNothingOlderThanTheWindow) {
  SteadyReader reader(1'000'000, 10);
  EventWindow w(reader, 5000, 4096);
  w.advance(1000 + 9'000'000);  // 9 s in: 900k events read, only the last 5 ms kept
  EXPECT_EQ(w.events().size(), 500u);
  EXPECT_THROW(EventWindow(reader, 0), std::invalid_argument);
}

}  // namespace
}  // namespace pltrack::render
