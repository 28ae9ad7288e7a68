// The EVT 3.0 word decoder (the state machine described in
// io/evt3_format.hpp), apart from where the words come from: a RAW file
// (io/evt3_format.cpp) or the payloads of ROS event_camera_msgs/EventPacket
// messages (io/rosbag_format.cpp), which continue one word stream from
// packet to packet.
#pragma once

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>

#include "io/validator.hpp"

namespace pltrack::io {

class Evt3Decoder {
 public:
  // `where` turns a word's offset into an error position ("byte 4096").
  // `time_markers`: time words set the batch's time_floor (io/reader.hpp).
  Evt3Decoder(EventValidator& validator, std::function<std::string(std::uint64_t)> where, bool time_markers = false)
      : validator_(validator), where_(std::move(where)), markers_(time_markers) {}

  // A vector word's events not yet handed out (the batch was full).
  bool pending() const { return pending_mask_ != 0; }

  // Emits the set bits of the pending vector, lowest first, while there is room.
  void drain(EventBatch& out, std::size_t max_events) {
    while (pending_mask_ != 0 && out.size() < max_events) {
      const int i = std::countr_zero(pending_mask_);
      pending_mask_ &= pending_mask_ - 1;
      const std::int64_t x = static_cast<std::int64_t>(pending_x_) + i;
      if (validator_.accept(t(), x, y_, [&] { return where_(pending_offset_); })) {
        out.push_back(Event{t(), static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y_), base_p_});
      }
    }
  }

  // Decodes one word at `offset`; a vector word may leave events pending.
  void word(std::uint16_t w, std::uint64_t offset, EventBatch& out, std::size_t max_events) {
    const unsigned type = w >> 12;
    switch (type) {
      case 0x0:  // EVT_ADDR_Y
        y_ = w & 0x7FF;
        have_y_ = true;
        break;
      case 0x2: {  // EVT_ADDR_X: one event
        if (!ready(1, offset)) break;
        const std::int64_t x = w & 0x7FF;
        if (validator_.accept(t(), x, y_, [&] { return where_(offset); })) {
          out.push_back(Event{t(), static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y_),
                              static_cast<std::uint8_t>((w >> 11) & 1)});
        }
        break;
      }
      case 0x3:  // VECT_BASE_X
        base_x_ = w & 0x7FF;
        base_p_ = static_cast<std::uint8_t>((w >> 11) & 1);
        have_base_ = true;
        break;
      case 0x4:  // VECT_12
      case 0x5: {  // VECT_8
        const unsigned width = type == 0x4 ? 12 : 8;
        const unsigned mask = w & ((1u << width) - 1);
        if (!have_base_) {
          validator_.incomplete(static_cast<std::uint64_t>(std::popcount(mask)), [&] { return where_(offset); },
                                "vector event (VECT_12 / VECT_8) without a VECT_BASE_X before it");
          break;
        }
        if (ready(static_cast<std::uint64_t>(std::popcount(mask)), offset)) {
          pending_mask_ = mask;
          pending_x_ = base_x_;
          pending_offset_ = offset;
          drain(out, max_events);
        }
        base_x_ = std::min<std::uint32_t>(base_x_ + width, 1u << 16);  // stays outside any sensor
        break;
      }
      case 0x6:  // EVT_TIME_LOW
        low_ = w & 0xFFF;
        break;
      case 0x8: {  // EVT_TIME_HIGH
        const std::uint32_t high = w & 0xFFF;
        if (have_time_ && high < high_ && high_ - high >= 2048) {
          // 24-bit time wrapped around
          if (epoch_ > kMaxEpoch) validator_.fail(where_(offset), "too many time wrap-arounds (time beyond 2^62 us)");
          epoch_ += Micros{1} << 24;
        }
        high_ = high;
        have_time_ = true;
        // Only time high words say how far the stream has come: recorded
        // streams step their time low words back (Prophesee gen4: 0x32B,
        // then 0x320 before the next events), so a time low is no bound.
        mark(epoch_ + static_cast<Micros>(std::uint64_t{high_} << 12), out);
        break;
      }
      case 0x7:  // CONTINUED_4
      case 0xA:  // EXT_TRIGGER
      case 0xE:  // OTHERS
      case 0xF:  // CONTINUED_12
        break;
      default: {
        char buf[16];
        std::snprintf(buf, sizeof buf, "0x%X", type);
        validator_.fail(where_(offset), std::string("reserved EVT 3.0 word type ") + buf + " (garbage or not EVT 3.0)");
      }
    }
  }

 private:
  static constexpr Micros kMaxEpoch = Micros{1} << 62;

  Micros t() const { return epoch_ + static_cast<Micros>((std::uint64_t{high_} << 12) | low_); }

  // A time word: the stream is at `at` (with time_markers).
  void mark(Micros at, EventBatch& out) {
    if (!markers_ || at <= floor_) return;
    floor_ = at;
    validator_.passed_time(at);
    out.time_floor = at;
  }

  // Time and row known? Otherwise the n events are an error (or dropped).
  bool ready(std::uint64_t n, std::uint64_t offset) {
    if (have_time_ && have_y_) return true;
    validator_.incomplete(n, [&] { return where_(offset); },
                          have_time_ ? "CD event before the first EVT_ADDR_Y word (no row)"
                                     : "CD event before the first EVT_TIME_HIGH word (no time base)");
    return false;
  }

  EventValidator& validator_;
  std::function<std::string(std::uint64_t)> where_;
  const bool markers_;
  Micros floor_ = kNever;
  bool have_time_ = false;
  bool have_y_ = false;
  bool have_base_ = false;
  std::uint32_t high_ = 0;
  std::uint32_t low_ = 0;
  Micros epoch_ = 0;
  std::int64_t y_ = 0;
  std::uint32_t base_x_ = 0;
  std::uint8_t base_p_ = 0;
  unsigned pending_mask_ = 0;
  std::uint32_t pending_x_ = 0;
  std::uint64_t pending_offset_ = 0;
};

}  // namespace pltrack::io
