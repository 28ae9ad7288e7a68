// Decoding ahead (tracker/read_ahead.hpp): the caller gets every batch of
// the source in stream order, the source's error at its place in the
// stream, and the reading stops when the caller stops. Also run under
// ThreadSanitizer (scripts/tsan.sh).
#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <string>
#include <vector>

#include "tracker/read_ahead.hpp"

namespace pltrack {
namespace {

// Batch k holds (k % 5) events with times 1000k + i, or (every 7th) only a
// time floor; it throws at batch `fail_at`; ends after `batches`.
class CountingSource final : public BatchSource {
 public:
  CountingSource(std::size_t batches, std::size_t fail_at) : batches_(batches), fail_at_(fail_at) {}
  bool next_batch(EventBatch& out, std::size_t max_events) override {
    out.clear();
    const std::size_t k = calls_++;
    if (k == fail_at_) throw std::runtime_error("bad record in batch " + std::to_string(k));
    if (k >= batches_) return false;
    if (k % 7 == 3) {
      out.time_floor = static_cast<Micros>(1000 * k);
      return true;
    }
    for (std::size_t i = 0; i < std::max<std::size_t>(1, k % 5) && i < max_events; ++i) {
      out.push_back(Event{static_cast<Micros>(1000 * k + i), static_cast<std::uint16_t>(k % 300), 1, 1});
    }
    return true;
  }
  std::size_t calls() const { return calls_; }

 private:
  const std::size_t batches_, fail_at_;
  std::atomic<std::size_t> calls_{0};
};

std::vector<Micros> firsts(BatchSource& s, std::size_t depth) {
  std::vector<Micros> out;
  ReadAhead ahead(s, 8, depth);
  while (const EventBatch* b = ahead.next()) out.push_back(b->empty() ? -b->time_floor : b->t.front());
  return out;
}

TEST(ReadAhead, EveryBatchInStreamOrderAtEveryDepth) {
  CountingSource direct(200, static_cast<std::size_t>(-1));
  std::vector<Micros> want;
  EventBatch b;
  while (direct.next_batch(b, 8)) want.push_back(b.empty() ? -b.time_floor : b.t.front());
  ASSERT_EQ(want.size(), 200u);
  for (const std::size_t depth : {1, 2, 4, 300}) {
    CountingSource s(200, static_cast<std::size_t>(-1));
    EXPECT_EQ(firsts(s, depth), want) << "depth " << depth;
  }
}

TEST(ReadAhead, TheSourcesErrorComesAfterTheBatchesBeforeIt) {
  for (const std::size_t depth : {1, 2, 4}) {
    CountingSource s(200, 57);
    std::size_t got = 0;
    try {
      ReadAhead ahead(s, 8, depth);
      while (ahead.next()) ++got;
      ADD_FAILURE() << "no error";
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()), "bad record in batch 57");
    }
    EXPECT_EQ(got, 57u) << "depth " << depth;
    EXPECT_EQ(s.calls(), 58u) << "nothing is read after the error";
  }
}

TEST(ReadAhead, StopsReadingWhenTheTrackingStops) {
  // An endless source: the caller takes 10 batches and leaves (the tracking
  // failed); the destructor ends the reading thread, at most `depth` ahead.
  for (const std::size_t depth : {1, 3}) {
    CountingSource s(static_cast<std::size_t>(-1) / 2, static_cast<std::size_t>(-1));
    {
      ReadAhead ahead(s, 8, depth);
      for (int i = 0; i < 10; ++i) ASSERT_NE(ahead.next(), nullptr);
    }
    EXPECT_LE(s.calls(), 10 + depth) << "depth " << depth;
    EXPECT_GE(s.calls(), 10u);
  }
}

}  // namespace
}  // namespace pltrack
