// Pinned output digests (FNV-1a 64) of tracks CSV, labels CSV and the
// deterministic summary members, for every shared recording and a few
// simulated streams, for each backend built in. A speed or structure change
// must leave every digest as it is; a deliberate behaviour change updates
// tests/regression/digests.txt in its own commit (the failure message prints
// the new line to paste).
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <map>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "pipeline/backends.hpp"
#include "pipeline/track_run.hpp"
#include "sim/sim_run.hpp"
#include "tests/support/cli.hpp"
#include "tests/support/test_data.hpp"

namespace pltrack {
namespace {

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const unsigned char c : s) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

std::string hex(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

// The summary without what differs between runs or machines: the input path,
// the backend's name and own figures, and the timing members. The reference
// backend's summary is the common part; its members are kept in order.
std::string deterministic_summary(const std::string& json, const std::vector<BackendFigure>& figures) {
  std::string s = json;
  auto erase_member = [&](const std::string& key) {
    const auto at = s.find("\"" + key + "\": ");
    if (at == std::string::npos) return;
    auto end = s.find(", \"", at);
    if (end == std::string::npos) end = s.rfind('}');
    else end += 2;
    s.erase(at, end - at);
  };
  for (const char* key : {"input", "backend", "wall_s", "events_per_s"}) erase_member(key);
  for (const BackendFigure& f : figures) erase_member(f.name);
  return s;
}

struct Case {
  std::string name;
  std::string data_file;  // under the shared data folder; empty: simulated
  std::string scenario;
  double duration_s = 0;
  std::optional<SensorSize> sensor;
  bool hibernation = true;
  // "paper": the spec's behaviour, whose lines were pinned before presets
  // existed and must never change; other presets have their own lines.
  std::string preset = "paper";
};

// gtest prints the case by name, not as bytes.
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

std::vector<Case> cases() {
  const SensorSize davis240{240, 180};
  return {
      {"apriltag", "davis346_apriltag.txt", "", 0, {}, true},
      {"apriltag-nohib", "davis346_apriltag.txt", "", 0, {}, false},
      {"shapes", "ecd/shapes_rotation.txt", "", 0, davis240, true},
      {"slider", "ecd/slider_depth.txt", "", 0, davis240, true},
      {"dynamic", "ecd/dynamic_rotation.txt", "", 0, davis240, true},
      {"boxes", "ecd/boxes_rotation.txt", "", 0, davis240, true},
      {"gen4-evt3", "gen4_street_evt3.raw", "", 0, {}, true},
      {"vga-evt2", "vga_evt2.raw", "", 0, {}, true},
      {"road-aedat4", "davis346_road.aedat4", "", 0, {}, true},
      {"sim-powerline-flight", "", "powerline-flight", 10, {}, true},
      {"sim-powerline-flight-nohib", "", "powerline-flight", 10, {}, false},
      {"sim-rope-yaw", "", "rope-yaw", 4, {}, true},
      {"sim-parallel-pass", "", "parallel-pass", 4, {}, true},
      {"sim-texture-clutter", "", "texture-clutter", 3, {}, true},
      {"sim-dense-64", "", "dense-64", 2, {}, true},
      {"sim-reversal", "", "reversal", 4, {}, true},
      {"sim-fast-turn", "", "fast-turn", 3, {}, true},
      {"sim-hover", "", "hover", 3, {}, true},
      {"robust-apriltag", "davis346_apriltag.txt", "", 0, {}, true, "robust"},
      {"robust-sim-powerline-flight", "", "powerline-flight", 10, {}, true, "robust"},
      {"robust-sim-rope-yaw", "", "rope-yaw", 4, {}, true, "robust"},
      {"robust-sim-parallel-pass", "", "parallel-pass", 4, {}, true, "robust"},
      {"robust-sim-texture-clutter", "", "texture-clutter", 3, {}, true, "robust"},
      {"robust-sim-dense-64", "", "dense-64", 2, {}, true, "robust"},
      {"robust-sim-reversal", "", "reversal", 4, {}, true, "robust"},
      {"robust-sim-fast-turn", "", "fast-turn", 3, {}, true, "robust"},
      {"robust-sim-hover", "", "hover", 3, {}, true, "robust"},
  };
}

// Every backend this build has: a new backend is held to the same digests.
std::vector<std::string> backends() { return BackendFactory::available(); }

// name -> "tracks=... labels=... summary=..."
std::map<std::string, std::string> pinned() {
  std::map<std::string, std::string> out;
  std::ifstream in(PLTRACK_DIGESTS_FILE);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto sp = line.find(' ');
    out[line.substr(0, sp)] = line.substr(sp + 1);
  }
  return out;
}

class Digests : public ::testing::TestWithParam<Case> {};

TEST_P(Digests, OutputsMatchThePinnedDigests) {
  const Case& c = GetParam();
  test::TempDir tmp;
  TrackOptions o;
  if (c.data_file.empty()) {
    sim::SimRunOptions so;
    so.scenario = c.scenario;
    so.seed = 1;
    so.duration_s = c.duration_s;
    so.events_path = tmp.file("events.bin");
    sim::simulate_files(so);
    o.input = so.events_path;
  } else {
    PLTRACK_REQUIRE_DATA(c.data_file);
    o.input = test::data_file(c.data_file);
  }
  o.reader.sensor = c.sensor;
  o.params = preset_params(c.preset);
  o.params.hibernation = c.hibernation;
  o.backend_options.opencl_async_start = false;  // opencl: the kernels from the first event, not the host start
  const auto expected = pinned();
  for (const std::string& backend : backends()) {
    o.backend = backend;
    o.tracks_path = tmp.file("tracks.csv");
    o.labels_path = tmp.file("labels.csv");
    const TrackFigures f = run_track(o);
    const std::string line = "tracks=" + hex(fnv1a(test::read_file(o.tracks_path))) +
                             " labels=" + hex(fnv1a(test::read_file(o.labels_path))) +
                             " summary=" + hex(fnv1a(deterministic_summary(f.summary_json, f.backend_figures)));
    const auto it = expected.find(c.name);
    ASSERT_NE(it, expected.end()) << "no pinned digest for " << c.name << "; add this line to tests/regression/digests.txt:\n"
                                  << c.name << " " << line;
    EXPECT_EQ(line, it->second) << c.name << " (" << backend
                                << " backend): outputs changed. If the change is deliberate, pin it in its own commit:\n"
                                << c.name << " " << line;
  }
}

INSTANTIATE_TEST_SUITE_P(Pinned, Digests, ::testing::ValuesIn(cases()),
                         [](const auto& info) {
                           std::string n = info.param.name;
                           for (char& ch : n) {
                             if (ch == '-') ch = '_';
                           }
                           return n;
                         });

}  // namespace
}  // namespace pltrack
