// pltrack render end to end on a simulated flight: the frame shows the
// tracked lines where the true lines are and nowhere else; mp4, GIF and
// PNG outputs have the expected frames and sizes.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>

#include "io/reader.hpp"
#include "sim/evaluate.hpp"
#include "tests/render/png_decode.hpp"
#include "tests/support/cli.hpp"
#include "tests/support/test_data.hpp"

namespace pltrack::render {
namespace {

using pltrack::test::CliResult;
using pltrack::test::read_file;
using pltrack::test::run_cli;
using pltrack::test::shell_quote;
using pltrack::test::TempDir;
using test::Decoded;
using test::decode_png;

// A 2 s simulated power-line flight and its tracks, made once for all tests.
// Its 3 lines are ACTIVE from about 0.1 s to 1.4 s (then the camera pauses).
class RenderCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::filesystem::path(std::filesystem::temp_directory_path() /
                                     ("pltrack-test-render-" + std::to_string(::getpid())));
    std::filesystem::create_directories(*dir_);
    const std::string cmd = std::string(PLTRACK_BINARY) + " simulate powerline-flight --seed 1 --duration 2 --out " +
                            shell_quote(events()) + " --truth " + shell_quote(truth()) + " 2>/dev/null && " +
                            PLTRACK_BINARY + " track " + shell_quote(events()) + " --tracks " + shell_quote(tracks()) +
                            " 2>/dev/null";
    ASSERT_EQ(std::system(cmd.c_str()), 0);
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    std::filesystem::remove_all(*dir_, ec);
    delete dir_;
  }
  static std::string events() { return (*dir_ / "f.bin").string(); }
  static std::string truth() { return (*dir_ / "g.csv").string(); }
  static std::string tracks() { return (*dir_ / "t.csv").string(); }
  static std::string inputs() { return shell_quote(events()) + " --tracks " + shell_quote(tracks()); }

  static Micros first_event_time() {
    auto r = io::open_events(events());
    EventBatch b;
    r->next_batch(b, 1);
    return b.t[0];
  }

  static std::filesystem::path* dir_;
};

std::filesystem::path* RenderCli::dir_ = nullptr;

// Sensor-pixel distance of image pixel (u, v) to a true line (infinite).
double distance_px(const sim::TruthRow& l, int scale, int u, int v) {
  const double px = (u + 0.5) / scale - 0.5, py = (v + 0.5) / scale - 0.5;
  return std::abs(-(px - l.x) * std::sin(l.theta) + (py - l.y) * std::cos(l.theta));
}

bool colour_near(const Decoded& d, int u, int v, int r, Colour c) {
  for (int y = std::max(0, v - r); y <= std::min(d.height - 1, v + r); ++y) {
    for (int x = std::max(0, u - r); x <= std::min(d.width - 1, u + r); ++x) {
      if (d.is(x, y, c)) return true;
    }
  }
  return false;
}

int count(const Decoded& d, Colour c) {
  int n = 0;
  for (int v = 0; v < d.height; ++v) {
    for (int u = 0; u < d.width; ++u) n += d.is(u, v, c);
  }
  return n;
}

std::string ffprobe_frames(const std::string& path) {
  const std::string cmd = "ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames,width,height "
                          "-of csv=p=0 " + shell_quote(path) + " 2>&1";
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return out;
  char buf[256];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  pclose(p);
  return out;
}

bool have_ffmpeg() { return std::system("ffprobe -version >/dev/null 2>&1") == 0; }

TEST_F(RenderCli, ActiveColourAlongTheTrueLinesAndNoneElsewhere) {
  TempDir tmp;
  const double at_s = 1.0;
  const std::string png = tmp.file("frame.png");
  const CliResult r = run_cli("render " + inputs() + " --at 1.0 --scale 2 --out " + shell_quote(png), tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  const Decoded d = decode_png(read_file(png));
  ASSERT_TRUE(d.ok) << d.error;
  ASSERT_EQ(d.width, 346 * 2);
  ASSERT_EQ(d.height, 260 * 2);

  // The true lines at the frame's time.
  const Micros t = first_event_time() + static_cast<Micros>(at_s * 1e6);
  std::map<Micros, std::vector<sim::TruthRow>> by_time;
  for (const sim::TruthRow& row : sim::read_truth_csv(truth())) {
    if (row.t <= t && row.visible) by_time[row.t].push_back(row);
  }
  ASSERT_FALSE(by_time.empty());
  const std::vector<sim::TruthRow>& lines = by_time.rbegin()->second;
  ASSERT_EQ(lines.size(), 3u);

  // Along each true line (its visible segment, 15 px in from the ends): red within 2 sensor px.
  for (const sim::TruthRow& l : lines) {
    int samples = 0, red = 0;
    for (double s = -l.length / 2 + 15; s <= l.length / 2 - 15; s += 5) {
      const int u = static_cast<int>((l.x + s * std::cos(l.theta) + 0.5) * 2);
      const int v = static_cast<int>((l.y + s * std::sin(l.theta) + 0.5) * 2);
      ++samples;
      red += colour_near(d, u, v, 4, Colour::Active);
    }
    EXPECT_GT(samples, 20);
    EXPECT_GE(red, samples * 9 / 10) << "true line " << l.line << ": " << red << " of " << samples;
  }
  // Farther than 20 px from every true line (beyond the ID labels; the lines are 55 px apart): no red at all.
  int stray = 0;
  for (int v = 0; v < d.height; ++v) {
    for (int u = 0; u < d.width; ++u) {
      if (!d.is(u, v, Colour::Active)) continue;
      bool near = false;
      for (const sim::TruthRow& l : lines) near = near || distance_px(l, 2, u, v) <= 20;
      stray += !near;
    }
  }
  EXPECT_EQ(stray, 0);
  EXPECT_GT(count(d, Colour::EventOn) + count(d, Colour::EventOff), 1000);
}

TEST_F(RenderCli, WithoutTracksNoLineColourAndTruthIsDrawn) {
  TempDir tmp;
  const std::string a = tmp.file("a.png"), b = tmp.file("b.png");
  ASSERT_EQ(run_cli("render " + shell_quote(events()) + " --at 1.0 --out " + shell_quote(a), tmp).code, 0);
  const Decoded da = decode_png(read_file(a));
  ASSERT_TRUE(da.ok) << da.error;
  EXPECT_EQ(count(da, Colour::Active), 0);
  EXPECT_EQ(count(da, Colour::Hibernated), 0);
  EXPECT_EQ(count(da, Colour::Initializing), 0);
  EXPECT_EQ(count(da, Colour::Truth), 0);
  EXPECT_GT(count(da, Colour::EventOn), 100);
  EXPECT_GT(count(da, Colour::EventOff), 100);
  EXPECT_GT(count(da, Colour::Text), 50);  // the time label

  // In the pause the tracked lines hibernate: yellow, and the truth in its own colour.
  ASSERT_EQ(run_cli("render " + inputs() + " --truth " + shell_quote(truth()) + " --at 1.7 --out " + shell_quote(b), tmp)
                .code,
            0);
  const Decoded db = decode_png(read_file(b));
  ASSERT_TRUE(db.ok) << db.error;
  EXPECT_GT(count(db, Colour::Hibernated), 300);
  EXPECT_GT(count(db, Colour::Truth), 100);
}

TEST_F(RenderCli, Mp4HasTheExpectedFrames) {
  if (!have_ffmpeg()) GTEST_SKIP() << "ffprobe not found (scripts/install-deps.sh installs ffmpeg)";
  TempDir tmp;
  const std::string mp4 = tmp.file("sub/dir/v.mp4");  // parent folders are created
  const CliResult r = run_cli("render " + inputs() + " --from 0.5 --to 1.0 --fps 20 --out " + shell_quote(mp4), tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("11 frames of 692x520"), std::string::npos) << r.err;  // 0.5, 0.55, ..., 1.0
  EXPECT_EQ(ffprobe_frames(mp4), "692,520,11\n");
}

TEST_F(RenderCli, GifHasTheExpectedFrames) {
  if (!have_ffmpeg()) GTEST_SKIP() << "ffprobe not found (scripts/install-deps.sh installs ffmpeg)";
  TempDir tmp;
  const std::string gif = tmp.file("v.gif");
  const CliResult r = run_cli("render " + inputs() + " --from 0.5 --to 0.7 --fps 25 --scale 1 --out " + shell_quote(gif), tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(read_file(gif).substr(0, 6), "GIF89a");
  EXPECT_EQ(ffprobe_frames(gif), "346,260,6\n");  // 0.5, 0.54, ..., 0.7
}

TEST_F(RenderCli, FolderOfPngsDecodesWithTheExpectedSize) {
  TempDir tmp;
  const std::string dir = tmp.file("frames");
  const CliResult r = run_cli("render " + inputs() + " --from 0.2 --to 0.3 --fps 50 --scale 3 --out " + shell_quote(dir), tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    ++files;
    const Decoded d = decode_png(read_file(e.path().string()));
    ASSERT_TRUE(d.ok) << e.path() << ": " << d.error;
    EXPECT_EQ(d.width, 346 * 3);
    EXPECT_EQ(d.height, 260 * 3);
  }
  EXPECT_EQ(files, 6);  // 0.20, 0.22, ..., 0.30
  EXPECT_TRUE(std::filesystem::exists(dir + "/frame_000005.png"));
}

TEST_F(RenderCli, BadArgumentsAndInputsFailClearly) {
  TempDir tmp;
  const std::string out = " --out " + shell_quote(tmp.file("x.png"));
  EXPECT_EQ(run_cli("render " + inputs(), tmp).code, 2);  // no --out
  EXPECT_EQ(run_cli("render " + inputs() + " --scale 0" + out, tmp).code, 2);
  EXPECT_EQ(run_cli("render " + inputs() + " --fps x" + out, tmp).code, 2);
  EXPECT_EQ(run_cli("render " + inputs() + " --out -", tmp).code, 2);
  EXPECT_EQ(run_cli("render " + inputs() + " --from 1 --to 0.5" + out, tmp).code, 1);
  const CliResult missing = run_cli("render " + shell_quote(tmp.file("none.bin")) + out, tmp);
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.err.find("none.bin"), std::string::npos) << missing.err;
  const CliResult late = run_cli("render " + inputs() + " --at 50" + out, tmp);  // after the stream's end
  EXPECT_EQ(late.code, 1);
  EXPECT_NE(late.err.find("no frame"), std::string::npos) << late.err;
  EXPECT_FALSE(std::filesystem::exists(tmp.file("x.png")));
}

}  // namespace
}  // namespace pltrack::render
