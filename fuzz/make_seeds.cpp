// Writes a small seed corpus per fuzz target: tiny hand-made files in each
// format (valid ones with every feature, plus a few broken ones), built
// with the same builders as the tests. Usage: make_seeds OUT_DIR
#include <filesystem>
#include <fstream>
#include <string>

#include "tests/io/bag_writer.hpp"
#include "tests/io/sample_files.hpp"

namespace fs = std::filesystem;
using namespace pltrack::sample;

namespace {

void put(const fs::path& dir, const std::string& name, const std::string& bytes) {
  fs::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::string binary(int w, int h, std::int64_t t_base, const std::vector<std::uint64_t>& records) {
  std::string s = "PLTRKEV1";
  put_le(s, static_cast<std::uint64_t>(w), 2);
  put_le(s, static_cast<std::uint64_t>(h), 2);
  put_le(s, 0, 4);
  put_le(s, static_cast<std::uint64_t>(t_base), 8);
  for (auto r : records) put_le(s, r, 8);
  return s;
}

std::uint64_t record(std::uint64_t dt, std::uint64_t x, std::uint64_t y, std::uint64_t p) {
  return dt | (x << 40) | (y << 52) | (p << 63);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const fs::path out = argv[1];

  const fs::path text = out / "text";
  put(text, "basic.txt", "1.000000 1 2 1\n1.000001 3 4 0\n1.5 345 259 1\n");
  put(text, "comments.txt", "# t x y p\n\n  \n0.1 0 0 -1\r\n# x\n.25 10 10 1\n2.097134501 5 5 0");
  put(text, "absolute.txt", "1744227144.732712 219 244 0\n1744227144.732713 249 254 1\n");
  put(text, "bad.txt", "1.0 1 1 1\n0.5 1 1 1\n1.0 999 1 1\n1.0 1 1\n");

  const fs::path bin = out / "binary";
  put(bin, "basic.bin", binary(346, 260, 1000, {record(0, 1, 2, 1), record(5, 345, 259, 0), record(5, 0, 0, 1)}));
  put(bin, "vga.bin", binary(640, 480, 1744227144732712, {record(1, 639, 479, 1)}));
  put(bin, "empty.bin", binary(128, 128, 0, {}));

  const fs::path evt2 = out / "evt2";
  put(evt2, "basic.raw", Evt2().time_high(640).cd(641, 10, 20, 1).cd(700, 639, 479, 0).word(0xA0000001).time_high(64000).cd(64001, 0, 0, 1).bytes);
  put(evt2, "format.raw", Evt2("% format EVT2;height=480;width=640\n% end\n").time_high(64).cd(65, 1, 1, 0).bytes);
  put(evt2, "plugin.raw", Evt2("% plugin_name hal_plugin_gen3_fx3\n% evt 2.0\n").time_high((1ull << 34) - 64).cd(5, 3, 3, 1).time_high(0).cd(1, 4, 4, 0).bytes);

  const fs::path evt3 = out / "evt3";
  put(evt3, "basic.raw", Evt3().time(0x123456).addr_y(7).addr_x(100, 1).base_x(200, 0).vect12(0x805).vect8(0x81).time_low(0x457).addr_y(719).addr_x(1279, 0).word(0x7000).word(0xA001).word(0xE000).word(0xF000).bytes);
  put(evt3, "wrap.raw", Evt3("% evt 3.0\n% plugin_name hal_plugin_gen41_evk3\n").time(0xFFFFF0).addr_y(1).addr_x(1, 1).time(0x10).addr_x(2, 0).bytes);
  put(evt3, "format.raw", Evt3("% format EVT3;height=720;width=1280\n% end\n").time(1).addr_y(3).base_x(0, 1).vect12(0xFFF).vect12(0xFFF).vect8(0xFF).bytes);

  const fs::path aedat = out / "aedat4";
  const std::vector<std::vector<AedatEvent>> packets = {{{1000, 0, 0, true}, {1000, 345, 259, false}}, {}, {{1001, 10, 20, true}}};
  const char* names[] = {"none", "lz4", "lz4_high", "zstd", "zstd_high"};
  for (int c = 0; c <= 4; ++c) put(aedat, std::string(names[c]) + ".aedat4", aedat_simple(c, packets));
  put(aedat, "notable.aedat4",
      aedat_file(0, {{0, "EVTS", 346, 260}, {2, "IMUS"}}, {{2, "imu"}, {0, aedat_event_packet({{5, 1, 1, true}})}}, false));

  const fs::path bag = out / "rosbag";
  for (const char* comp : {"none", "lz4", "bz2"}) {
    pltrack::test::BagWriter w(comp, 200);
    w.connection(0, "/imu", "sensor_msgs/Imu");
    w.connection(1, "/dvs/events", "dvs_msgs/EventArray");
    w.message(0, 0, "imu");
    w.message(1, 1000, pltrack::test::event_array_msg(346, 260, {{1, 0, 0, 1}, {2, 345, 259, 0}}));
    w.message(1, 2000, pltrack::test::event_array_msg(346, 260, {{3, 5, 5, 1}}));
    put(bag, std::string("dvs_") + comp + ".bag", w.finish());
  }
  pltrack::test::BagWriter p("none", 4096, false);
  p.connection(0, "/events", "event_camera_msgs/EventPacket");
  p.message(0, 0, pltrack::test::event_packet_msg(1280, 720, Evt3("").time(0x123456).addr_y(7).addr_x(100, 1).base_x(200, 0).bytes));
  p.message(0, 1, pltrack::test::event_packet_msg(1280, 720, Evt3("").vect12(0x805).time_low(0x457).addr_x(1279, 0).bytes));
  put(bag, "evt3_unindexed.bag", p.finish());
  pltrack::test::BagWriter q;
  q.connection(0, "/cd", "prophesee_event_msgs/EventArray");
  q.message(0, 0, pltrack::test::event_array_msg(640, 480, {{1, 639, 479, 1}}, {1500}));
  put(bag, "prophesee.bag", q.finish());

  // The detecting entry point gets every seed.
  for (const auto& dir : {text, bin, evt2, evt3, aedat, bag}) {
    for (const auto& e : fs::directory_iterator(dir)) {
      fs::create_directories(out / "open");
      fs::copy_file(e.path(), out / "open" / (dir.filename().string() + "-" + e.path().filename().string()),
                    fs::copy_options::overwrite_existing);
    }
  }
  return 0;
}
