// AEDAT 4.0: hand-made files with every compression decode to their events;
// corrupt ones give errors naming the byte offset.
#include <gtest/gtest.h>

#include "io/aedat4_format.hpp"
#include "tests/io/io_test_util.hpp"
#include "tests/io/sample_files.hpp"
#include "tests/support/test_data.hpp"

namespace pltrack::test {
namespace {

using sample::AedatEvent;
using sample::AedatPacket;
using sample::AedatStream;

const std::vector<AedatStream> kStreams = {{0, "EVTS", 346, 260}, {1, "FRME", 346, 260}, {2, "IMUS"}};

std::string at(std::size_t offset) { return "byte " + std::to_string(offset); }

// Offset of the first packet in a file made by sample::aedat_file.
std::size_t first_packet(int compression, const std::vector<AedatStream>& streams) {
  return 18 + sample::aedat_io_header(compression, -1, sample::aedat_info_xml(streams)).size();
}

std::string events_packet(int c, const std::vector<AedatEvent>& ev) {
  return sample::aedat_compress(c, sample::aedat_event_packet(ev));
}

class Aedat4Compression : public ::testing::TestWithParam<int> {};

TEST_P(Aedat4Compression, DecodesEventsAndSkipsOtherStreams) {
  const int c = GetParam();
  TempDir d;
  const std::vector<AedatEvent> p1 = {{1000, 0, 0, true}, {1000, 345, 259, false}, {1001, 10, 20, true}};
  const std::vector<AedatEvent> p2 = {{2000, 5, 6, false}};
  const std::string file = sample::aedat_file(
      c, kStreams,
      {{1, sample::aedat_compress(c, "frame bytes, never decoded")}, {0, events_packet(c, p1)},
       {2, sample::aedat_compress(c, "imu")}, {0, events_packet(c, {})}, {0, events_packet(c, p2)}});
  write_bytes(d.file("a.aedat4"), file);
  for (std::size_t batch : {std::size_t{1}, std::size_t{2}, std::size_t{100}}) {
    const ReadResult r = read_all(d.file("a.aedat4"), {}, batch);
    EXPECT_EQ(r.format, io::Format::Aedat4);
    EXPECT_EQ(r.sensor, (SensorSize{346, 260}));
    const std::vector<Event> want = {{1000, 0, 0, 1}, {1000, 345, 259, 0}, {1001, 10, 20, 1}, {2000, 5, 6, 0}};
    EXPECT_TRUE(r.events == want) << "batch " << batch;
  }
}

std::string codec_name(const ::testing::TestParamInfo<int>& info) {
  static const char* const kNames[] = {"none", "lz4", "lz4_high", "zstd", "zstd_high"};
  return kNames[info.param];
}

INSTANTIATE_TEST_SUITE_P(AllCodecs, Aedat4Compression, ::testing::Values(0, 1, 2, 3, 4), codec_name);

TEST(Aedat4, WithoutDataTableReadsToTheEnd) {
  TempDir d;
  write_bytes(d.file("a.aedat4"),
              sample::aedat_file(1, kStreams, {{0, events_packet(1, {{5, 1, 1, true}, {6, 2, 2, false}})}}, false));
  EXPECT_EQ(read_all(d.file("a.aedat4")).events.size(), 2u);
}

TEST(Aedat4, OnlyTheFirstEventStreamIsRead) {
  TempDir d;
  const std::vector<AedatStream> two = {{0, "FRME", 346, 260}, {3, "EVTS", 640, 480}, {5, "EVTS", 128, 128}};
  write_bytes(d.file("a.aedat4"), sample::aedat_file(0, two, {{5, events_packet(0, {{1, 1, 1, true}})},
                                                              {3, events_packet(0, {{7, 600, 400, true}})}}));
  const ReadResult r = read_all(d.file("a.aedat4"));
  EXPECT_EQ(r.sensor, (SensorSize{640, 480}));
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_EQ(r.events[0], (Event{7, 600, 400, 1}));
}

TEST(Aedat4, MissingSizeNeedsTheOption) {
  TempDir d;
  write_bytes(d.file("a.aedat4"), sample::aedat_file(0, {{0, "EVTS"}}, {{0, events_packet(0, {{1, 100, 100, true}})}}));
  expect_read_error(d.file("a.aedat4"), {"no valid sizeX / sizeY", "--sensor"});
  io::ReaderOptions o;
  o.sensor = SensorSize{240, 180};
  EXPECT_EQ(read_all(d.file("a.aedat4"), o).events.size(), 1u);
}

TEST(Aedat4, CorruptHeaders) {
  TempDir d;
  auto file = [&](const std::string& name, const std::string& bytes) {
    write_bytes(d.file(name), bytes);
    return d.file(name);
  };
  const std::string magic = "#!AER-DAT4.0\r\n";
  auto with_size = [&](std::int64_t n, const std::string& rest) {
    std::string s = magic;
    sample::put_le(s, static_cast<std::uint64_t>(n), 4);
    return s + rest;
  };
  const std::string info = sample::aedat_info_xml(kStreams);
  expect_read_error(file("short.aedat4", magic + "ab"), {at(14), "truncated IO header size"});
  expect_read_error(file("neg.aedat4", with_size(-5, std::string(64, 'x'))), {at(14), "bad IO header size -5"});
  expect_read_error(file("huge.aedat4", with_size(0x7FFFFFFF, std::string(64, 'x'))), {at(14), "bad IO header size"});
  expect_read_error(file("cut.aedat4", with_size(4000, std::string(64, 'x'))), {at(14), "truncated IO header"});
  expect_read_error(file("root.aedat4", with_size(16, std::string("\xff\xff\x00\x00IOHE12345678", 16))),
                    {at(18), "bad FlatBuffer root offset"});
  expect_read_error(file("vtable.aedat4", with_size(16, std::string("\x08\x00\x00\x00IOHE\x00\x00\x01\x00\x00\x00\x00\x00", 16))),
                    {at(18), "corrupt FlatBuffer table"});
  const std::string h7 = sample::aedat_io_header(7, -1, info);
  expect_read_error(file("comp.aedat4", with_size(static_cast<std::int64_t>(h7.size()), h7)),
                    {at(18), "unknown compression type 7"});
  const std::string bad_xml = sample::aedat_io_header(0, -1, "<dv><node name=\"outInfo\"><attr key=\"x\">1");
  expect_read_error(file("xml.aedat4", with_size(static_cast<std::int64_t>(bad_xml.size()), bad_xml)),
                    {at(18), "info node", "unterminated <attr>"});
  const std::string no_events = sample::aedat_io_header(0, -1, sample::aedat_info_xml({{1, "FRME", 346, 260}}));
  expect_read_error(file("noevts.aedat4", with_size(static_cast<std::int64_t>(no_events.size()), no_events)),
                    {"no event stream"});
  const std::string far_table = sample::aedat_io_header(0, 1 << 20, info);
  expect_read_error(file("table.aedat4", with_size(static_cast<std::int64_t>(far_table.size()), far_table)),
                    {"data table position 1048576"});
}

TEST(Aedat4, CorruptPackets) {
  TempDir d;
  const std::size_t p0 = first_packet(1, kStreams);
  auto file = [&](const std::string& name, const std::string& bytes) {
    write_bytes(d.file(name), bytes);
    return d.file(name);
  };
  const std::string good = events_packet(1, {{10, 1, 1, true}, {11, 2, 2, false}});
  const std::string whole = sample::aedat_file(1, kStreams, {{0, good}}, false);
  // Truncated packet: the file ends inside the payload.
  expect_read_error(file("trunc.aedat4", whole.substr(0, whole.size() - 3)), {at(p0), "truncated packet", "announced"});
  // Truncated packet header: 5 stray bytes after the last packet.
  expect_read_error(file("trunchdr.aedat4", whole + "\x01\x02\x03\x04\x05"),
                    {at(p0 + 8 + good.size()), "truncated packet header"});
  // Negative and huge sizes.
  auto raw_packet = [](std::int32_t stream, std::int64_t size) {
    std::string s;
    sample::put_le(s, static_cast<std::uint32_t>(stream), 4);
    sample::put_le(s, static_cast<std::uint64_t>(size), 4);
    return s + std::string(32, 'z');
  };
  const std::string head = whole.substr(0, p0);
  expect_read_error(file("negpk.aedat4", head + raw_packet(0, -1)), {at(p0), "bad packet size -1"});
  expect_read_error(file("hugepk.aedat4", head + raw_packet(0, 0x7FFFFFFF)), {at(p0), "bad packet size 2147483647"});
  expect_read_error(file("stream.aedat4", head + raw_packet(9, 4)), {at(p0), "packet for stream 9"});
  // Wrong compression flag: the header says LZ4, the packet is not compressed.
  expect_read_error(file("flag.aedat4", sample::aedat_file(1, kStreams, {{0, sample::aedat_event_packet({{1, 1, 1, true}})}})),
                    {at(p0), "corrupt LZ4 data"});
  // ... says Zstandard, the packet is LZ4.
  const std::size_t p0z = first_packet(3, kStreams);
  expect_read_error(file("flagz.aedat4", sample::aedat_file(3, kStreams, {{0, good}})), {at(p0z), "corrupt Zstandard data"});
  // A packet cut inside its LZ4 frame (the packet size says so).
  expect_read_error(file("frame.aedat4", sample::aedat_file(1, kStreams, {{0, good.substr(0, good.size() - 4)}})),
                    {at(p0), "truncated LZ4 frame"});
  // Bytes after the frame inside the packet.
  expect_read_error(file("trail.aedat4", sample::aedat_file(1, kStreams, {{0, good + "xy"}})), {at(p0), "trailing"});
  // A FlatBuffer that is not an EventPacket.
  std::string frme = sample::aedat_event_packet({{1, 1, 1, true}});
  frme.replace(8, 4, "FRME");
  expect_read_error(file("ident.aedat4", sample::aedat_file(0, kStreams, {{0, frme}})), {"identifier is not EVTS"});
  // An event vector claiming more elements than the packet holds.
  std::string big = sample::aedat_event_packet({{1, 1, 1, true}});
  big[4 + 24] = '\x7f';  // element count 127
  expect_read_error(file("count.aedat4", sample::aedat_file(0, kStreams, {{0, big}})), {"event vector outside the packet"});
  // Size prefix larger than the packet.
  std::string prefix = sample::aedat_event_packet({{1, 1, 1, true}});
  prefix[0] = '\x7f';
  prefix[1] = '\x7f';
  expect_read_error(file("prefix.aedat4", sample::aedat_file(0, kStreams, {{0, prefix}})), {"size prefix"});
}

TEST(Aedat4, DecompressionBombIsCapped) {
  TempDir d;
  const std::string zeros(static_cast<std::size_t>(io::kAedat4MaxPacketBytes) + 1, '\0');
  const std::string bomb = sample::aedat_compress(3, zeros);
  ASSERT_LT(bomb.size(), 1u << 20);
  write_bytes(d.file("bomb.aedat4"), sample::aedat_file(3, kStreams, {{0, bomb}}));
  expect_read_error(d.file("bomb.aedat4"), {at(first_packet(3, kStreams)), "decompresses to more than"});
}

TEST(Aedat4, InvalidEvents) {
  TempDir d;
  const std::size_t p0 = first_packet(0, kStreams);
  auto file = [&](const std::string& name, const std::vector<std::vector<AedatEvent>>& packets) {
    std::vector<AedatPacket> ps;
    for (const auto& p : packets) ps.push_back({0, events_packet(0, p)});
    write_bytes(d.file(name), sample::aedat_file(0, kStreams, ps));
    return d.file(name);
  };
  expect_read_error(file("x.aedat4", {{{1, 346, 0, true}}}), {at(p0), "event 0", "(346, 0) is outside the 346x260 sensor"});
  expect_read_error(file("neg.aedat4", {{{1, 2, 2, true}, {2, -1, 0, true}}}), {at(p0), "event 1", "(-1, 0) is outside"});
  expect_read_error(file("t.aedat4", {{{-5, 1, 1, true}}}), {at(p0), "timestamp -5 us out of range"});
  const std::size_t p1 = p0 + 8 + events_packet(0, {{10, 1, 1, true}}).size();
  expect_read_error(file("back.aedat4", {{{10, 1, 1, true}}, {{9, 1, 1, true}}}), {at(p1), "goes backwards"});
  io::ReaderOptions o;
  o.drop_invalid = true;
  const ReadResult r = read_all(file("drop.aedat4", {{{10, 1, 1, true}, {11, 400, 1, true}}, {{9, 1, 1, true}, {12, 3, 3, false}}}), o);
  ASSERT_EQ(r.events.size(), 2u);
  EXPECT_EQ(r.events[1], (Event{12, 3, 3, 0}));
  EXPECT_EQ(r.counts.dropped_outside, 1u);
  EXPECT_EQ(r.counts.dropped_backwards, 1u);
}

}  // namespace
}  // namespace pltrack::test
