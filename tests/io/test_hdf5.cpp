// HDF5 in the DSEC layout: the shared recordings keep their figures through
// .h5, text -> h5 -> text is byte-identical, files written the way DSEC
// writes them (libhdf5 directly, no sensor attributes, gzip) are read, and
// broken files get an InputError naming the file and what is wrong.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <sys/stat.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <optional>
#include <vector>

#include "io/convert.hpp"
#include "io/hdf5_columns.hpp"
#include "io/hdf5_format.hpp"
#include "io/writer.hpp"
#include "tests/io/io_test_util.hpp"
#include "tests/support/test_data.hpp"

namespace pltrack::test {
namespace {

const char* kText =
    "1744227144.732712 219 244 0\n"
    "1744227144.732712 0 0 1\n"
    "1744227144.733713 345 259 1\n"
    "1744227144.735000 10 20 0\n"
    "1744227145.000000 10 20 1\n";

// A DSEC-style file built with libhdf5 itself, column by column; each
// column's type and values can be changed to build a broken file.
struct DsecFile {
  std::vector<std::int64_t> t = {0, 5, 1000, 2500}, x = {1, 639, 0, 7}, y = {2, 479, 0, 8}, p = {1, 0, 1, 1};
  hid_t t_type = H5T_STD_U32LE, xy_type = H5T_STD_U16LE, p_type = H5T_STD_U8LE;
  std::int64_t t_offset = 1'000'000;
  bool gzip = true;
  H5Z_filter_t extra_filter = -1;  // a filter id put into every column's pipeline
  const char* skip = nullptr;      // a column left out
  hsize_t userblock = 0;
  hsize_t chunk = 2;               // events per HDF5 chunk

  void column(hid_t group, const char* name, hid_t type, const std::vector<std::int64_t>& v) const {
    if (skip && std::string(skip) == name) return;
    const hsize_t n = v.size();
    const hid_t space = H5Screate_simple(1, &n, nullptr);
    const hid_t plist = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(plist, 1, &chunk);
    if (gzip) H5Pset_deflate(plist, 4);
    if (extra_filter >= 0) H5Pset_filter(plist, extra_filter, H5Z_FLAG_MANDATORY, 0, nullptr);
    const hid_t d = H5Dcreate2(group, name, type, space, H5P_DEFAULT, plist, H5P_DEFAULT);
    ASSERT_GE(d, 0) << name;
    EXPECT_GE(H5Dwrite(d, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), 0) << name;
    H5Dclose(d);
    H5Pclose(plist);
    H5Sclose(space);
  }

  void write(const std::string& path) const {
    const hid_t fcpl = H5Pcreate(H5P_FILE_CREATE);
    if (userblock) H5Pset_userblock(fcpl, userblock);
    const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    const hid_t g = H5Gcreate2(f, "events", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    column(g, "t", t_type, t);
    column(g, "x", xy_type, x);
    column(g, "y", xy_type, y);
    column(g, "p", p_type, p);
    H5Gclose(g);
    const hid_t scalar = H5Screate(H5S_SCALAR);
    const hid_t d = H5Dcreate2(f, "t_offset", H5T_STD_I64LE, scalar, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(d, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, &t_offset);
    H5Dclose(d);
    H5Sclose(scalar);
    H5Fclose(f);
    H5Pclose(fcpl);
  }
};

std::vector<std::uint64_t> read_u64(const std::string& path, const char* name) {
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
  const hid_t s = H5Dget_space(d);
  std::vector<std::uint64_t> v(static_cast<std::size_t>(H5Sget_simple_extent_npoints(s)));
  H5Dread(d, H5T_NATIVE_UINT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Sclose(s);
  H5Dclose(d);
  H5Fclose(f);
  return v;
}

TEST(Hdf5, TextToH5ToTextIsByteIdentical) {
  TempDir d;
  write_bytes(d.file("a.txt"), kText);
  io::convert_events(d.file("a.txt"), d.file("a.h5"), {}, 2);  // batches of 2: appends
  EXPECT_EQ(io::detect_format(d.file("a.h5")), io::Format::Hdf5);
  io::convert_events(d.file("a.h5"), d.file("b.txt"), {}, 3);
  EXPECT_EQ(read_bytes(d.file("b.txt")), kText);
  io::convert_events(d.file("a.h5"), d.file("b.hdf5"));
  EXPECT_TRUE(read_all(d.file("b.hdf5")).events == read_all(d.file("a.h5")).events);
}

TEST(Hdf5, WriterStoresTheDsecLayout) {
  TempDir d;
  write_bytes(d.file("a.txt"), kText);
  io::convert_events(d.file("a.txt"), d.file("a.h5"), {}, 2);
  // t_offset is the first event's time, events/t counts from it.
  EXPECT_EQ(read_u64(d.file("a.h5"), "t_offset"), (std::vector<std::uint64_t>{1744227144732712}));
  EXPECT_EQ(read_u64(d.file("a.h5"), "events/t"), (std::vector<std::uint64_t>{0, 0, 1001, 2288, 267288}));
  // ms_to_idx[m]: the first event at or after m ms; up to the last event's millisecond.
  const std::vector<std::uint64_t> ms = read_u64(d.file("a.h5"), "ms_to_idx");
  ASSERT_EQ(ms.size(), 268u);
  EXPECT_EQ(ms[0], 0u);
  EXPECT_EQ(ms[1], 2u);
  EXPECT_EQ(ms[2], 3u);
  EXPECT_EQ(ms[3], 4u);
  EXPECT_EQ(ms[267], 4u);
  EXPECT_EQ(read_all(d.file("a.h5")).sensor, (SensorSize{346, 260}));  // the text reader's default, kept
}

TEST(Hdf5, SharedRecordingsKeepTheirFigures) {
  struct Case {
    const char* name;
    SensorSize sensor;
    Figures want;
  };
  const Case cases[] = {
      {"davis346_apriltag.txt", {346, 260}, {571266, 211043, 118469679, 78763572}},
      {"gen4_street_evt3.raw", {1280, 720}, {219596, 115532, 159113225, 85638051}},
      {"vga_evt2.raw", {640, 480}, {521252, 185861, 128979953, 216346680}},
      {"davis346_road.aedat4", {346, 260}, {6676, 3563, 721626, 1424056}},
  };
  TempDir d;
  for (const Case& c : cases) {
    if (!have_data(c.name)) continue;
    SCOPED_TRACE(c.name);
    io::convert_events(data_file(c.name), d.file("x.h5"));
    const ReadResult r = read_all(d.file("x.h5"));
    EXPECT_EQ(r.format, io::Format::Hdf5);
    EXPECT_EQ(r.sensor, c.sensor);
    EXPECT_EQ(figures(r.events), c.want);
    EXPECT_TRUE(read_all(d.file("x.h5"), {}, 7).events == r.events) << "small batches differ";
  }
  PLTRACK_REQUIRE_DATA("davis346_apriltag.txt");
  // The shared text file is in the writer's canonical form.
  io::convert_events(data_file("davis346_apriltag.txt"), d.file("a.h5"));
  io::convert_events(d.file("a.h5"), d.file("back.txt"));
  EXPECT_TRUE(read_bytes(d.file("back.txt")) == read_bytes(data_file("davis346_apriltag.txt")));
}

TEST(Hdf5, ReadsADsecFile) {
  TempDir d;
  DsecFile f;
  f.write(d.file("dsec.h5"));
  const ReadResult r = read_all(d.file("dsec.h5"), {}, 3);
  EXPECT_EQ(r.sensor, io::kHdf5DefaultSensor);  // DSEC stores no size
  ASSERT_EQ(r.events.size(), 4u);
  EXPECT_EQ(r.events[0], (Event{1'000'000, 1, 2, 1}));
  EXPECT_EQ(r.events[1], (Event{1'000'005, 639, 479, 0}));
  EXPECT_EQ(r.events[3], (Event{1'002'500, 7, 8, 1}));
  io::ReaderOptions o;
  o.sensor = SensorSize{1280, 720};
  EXPECT_EQ(read_all(d.file("dsec.h5"), o).sensor, (SensorSize{1280, 720}));
}

TEST(Hdf5, ReadsOtherIntegerTypesAndAUserBlock) {
  TempDir d;
  DsecFile f;
  f.t_type = H5T_STD_I64BE;
  f.xy_type = H5T_STD_I32LE;
  f.p_type = H5T_STD_I8LE;
  f.gzip = false;
  f.userblock = 512;
  f.write(d.file("other.h5"));
  EXPECT_EQ(io::detect_format(d.file("other.h5")), io::Format::Hdf5);
  EXPECT_EQ(read_all(d.file("other.h5")).events.size(), 4u);
}

TEST(Hdf5, BrokenFilesNameFileAndPlace) {
  TempDir d;
  {
    DsecFile f;
    f.skip = "p";
    f.write(d.file("no_p.h5"));
    expect_read_error(d.file("no_p.h5"), {"dataset events/p", "missing"});
  }
  {
    DsecFile f;
    f.y = {1, 2, 3};
    f.write(d.file("short.h5"));
    expect_read_error(d.file("short.h5"), {"dataset events/y", "3 entries", "events/t has 4"});
  }
  {
    DsecFile f;
    f.t_type = H5T_IEEE_F64LE;
    f.write(d.file("float.h5"));
    expect_read_error(d.file("float.h5"), {"dataset events/t", "not an integer"});
  }
  {
    DsecFile f;
    f.p = {1, 0, 2, 1};
    f.write(d.file("pol.h5"));
    expect_read_error(d.file("pol.h5"), {"event 2", "polarity 2"});
  }
  {
    DsecFile f;
    f.t = {0, 5, 4, 6};
    f.write(d.file("back.h5"));
    expect_read_error(d.file("back.h5"), {"event 2", "goes backwards"});
  }
  {
    DsecFile f;
    f.write(d.file("small.h5"));
    io::ReaderOptions o;
    o.sensor = SensorSize{346, 260};
    expect_read_error(d.file("small.h5"), {"event 1", "(639, 479) is outside the 346x260 sensor"}, o);
    o.drop_invalid = true;
    EXPECT_EQ(read_all(d.file("small.h5"), o).counts.dropped_outside, 1u);
  }
  // Cut short and overwritten: libhdf5 must refuse them, not crash.
  io::convert_events(d.file("small.h5"), d.file("whole.h5"));
  const std::string whole = read_bytes(d.file("whole.h5"));
  write_bytes(d.file("cut.h5"), whole.substr(0, whole.size() / 2));
  expect_read_error(d.file("cut.h5"), {});
  std::string garbage = whole;
  for (std::size_t i = 8; i < garbage.size(); ++i) garbage[i] = static_cast<char>(i * 37);
  write_bytes(d.file("garbage.h5"), garbage);
  expect_read_error(d.file("garbage.h5"), {"byte 0", "not a readable HDF5 file"});
}

// DSEC's files use the Blosc filter, which Debian's libhdf5 lacks: stand it
// in with a filter registered only while the file is written.
TEST(Hdf5, MissingFilterIsNamed) {
  TempDir d;
  constexpr H5Z_filter_t kBlosc = 32001;
  const H5Z_class2_t fake = {H5Z_CLASS_T_VERS, kBlosc, 1, 1, "blosc", nullptr, nullptr,
                             [](unsigned, std::size_t, const unsigned[], std::size_t n, std::size_t*, void**) { return n; }};
  ASSERT_GE(H5Zregister(&fake), 0);
  DsecFile f;
  f.gzip = false;
  f.extra_filter = kBlosc;
  f.write(d.file("blosc.h5"));
  ASSERT_GE(H5Zunregister(kBlosc), 0);
  expect_read_error(d.file("blosc.h5"), {"dataset events/t", "filter 32001 (blosc)", "h5repack"});
}

TEST(Hdf5, WriterRefusesWhatDoesNotFitAndKeepsTheOldFile) {
  TempDir d;
  write_bytes(d.file("out.h5"), "old content");
  write_bytes(d.file("long.txt"), "0.0 1 1 1\n5000.0 1 1 1\n");  // more than 71 minutes apart
  EXPECT_THROW(io::convert_events(d.file("long.txt"), d.file("out.h5")), std::runtime_error);
  EXPECT_EQ(read_bytes(d.file("out.h5")), "old content");
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(d.path())) ++files;
  EXPECT_EQ(files, 2u) << "temporary file left behind";
}

TEST(Hdf5, EmptyStreamGivesAnEmptyFile) {
  TempDir d;
  auto w = io::open_writer(d.file("empty.h5"), SensorSize{640, 480});
  w->finish();
  const ReadResult r = read_all(d.file("empty.h5"));
  EXPECT_TRUE(r.events.empty());
  EXPECT_EQ(r.sensor, (SensorSize{640, 480}));
}


// ---- the helper process (io/hdf5_isolated.cpp) ----

// Everything a column source gives: the header, every value (as a sum and
// a hash), and the failure with its position, in one comparable string.
std::string trace(const std::function<std::unique_ptr<io::Hdf5Columns>()>& open) {
  std::string out;
  try {
    auto c = open();
    const io::Hdf5Header& h = c->header();
    out += "header " + std::to_string(h.stored.width) + "x" + std::to_string(h.stored.height) + " t_offset " +
           std::to_string(h.t_offset) + " size " + std::to_string(h.size) + "\n";
    io::Hdf5Chunk chunk;
    while (c->next_chunk(chunk)) {
      std::uint64_t hash = 1469598103934665603ull;
      for (const auto& column : chunk) {
        EXPECT_EQ(column.size(), chunk[0].size());
        for (const std::int64_t v : column) hash = (hash ^ static_cast<std::uint64_t>(v)) * 1099511628211ull;
      }
      out += "chunk " + std::to_string(chunk[0].size()) + " " + std::to_string(hash) + "\n";
    }
    out += "end\n";
  } catch (const io::Hdf5Failure& f) {
    out += "failure at " + f.where + ": " + f.what + "\n";
  }
  return out;
}

// Sets an environment variable for one scope (the tests that need the
// reader itself to pick another helper).
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    ::setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (old_) {
      ::setenv(name_, old_->c_str(), 1);
    } else {
      ::unsetenv(name_);
    }
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  std::optional<std::string> old_;
};

std::string script(TempDir& d, const std::string& name, const std::string& body) {
  const std::string path = d.file(name);
  write_bytes(path, "#!/bin/sh\n" + body + "\n");
  ::chmod(path.c_str(), 0755);
  return path;
}

// A DSEC file of n events (more than one chunk for n > 65536).
void write_long_file(const std::string& path, std::size_t n) {
  DsecFile f;
  f.chunk = 8192;
  f.t.resize(n);
  f.x.resize(n);
  f.y.resize(n);
  f.p.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    f.t[i] = static_cast<std::int64_t>(i / 3);
    f.x[i] = static_cast<std::int64_t>(i % 640);
    f.y[i] = static_cast<std::int64_t>(i % 480);
    f.p[i] = static_cast<std::int64_t>(i % 2);
  }
  f.write(path);
}

TEST(Hdf5Helper, TheBuildFindsItsHelper) {
  const std::string helper = io::find_hdf5_helper();
  ASSERT_FALSE(helper.empty()) << "pltrack-hdf5-reader not found: libhdf5 would run in the tracker's process";
  EXPECT_NE(helper.find("libexec/pltrack/pltrack-hdf5-reader"), std::string::npos) << helper;
  ScopedEnv none("PLTRACK_HDF5_HELPER", "in-process");
  EXPECT_EQ(io::find_hdf5_helper(), "");
}

// The helper gives what libhdf5 in this process gives, value for value and
// failure for failure, on good, broken, cut and garbage files.
TEST(Hdf5Helper, GivesWhatLibhdf5GivesInProcess) {
  TempDir d;
  const std::string helper = io::find_hdf5_helper();
  ASSERT_FALSE(helper.empty());
  std::vector<std::string> files;
  const auto add = [&](const std::string& name, const std::function<void(DsecFile&)>& change) {
    DsecFile f;
    change(f);
    f.write(d.file(name));
    files.push_back(d.file(name));
  };
  add("good.h5", [](DsecFile&) {});
  add("no_p.h5", [](DsecFile& f) { f.skip = "p"; });
  add("short.h5", [](DsecFile& f) { f.y = {1, 2, 3}; });
  add("float.h5", [](DsecFile& f) { f.t_type = H5T_IEEE_F64LE; });
  add("pol.h5", [](DsecFile& f) { f.p = {1, 0, 2, 1}; });  // a value the reader refuses, not the columns
  add("user.h5", [](DsecFile& f) { f.userblock = 512; });
  write_long_file(d.file("long.h5"), 150000);
  files.push_back(d.file("long.h5"));
  const std::string whole = read_bytes(d.file("long.h5"));
  write_bytes(d.file("cut.h5"), whole.substr(0, whole.size() / 2));
  files.push_back(d.file("cut.h5"));
  std::string garbage = read_bytes(d.file("good.h5"));
  for (std::size_t i = 8; i < garbage.size(); ++i) garbage[i] = static_cast<char>(i * 37);
  write_bytes(d.file("garbage.h5"), garbage);
  files.push_back(d.file("garbage.h5"));
  for (const std::string& f : files) {
    const std::string local = trace([&] { return io::open_local_hdf5_columns(f); });
    const std::string isolated = trace([&] { return io::open_isolated_hdf5_columns(f, helper); });
    EXPECT_EQ(isolated, local) << f;
  }
  const std::string long_trace = trace([&] { return io::open_isolated_hdf5_columns(d.file("long.h5"), helper); });
  EXPECT_NE(long_trace.find("chunk 65536"), std::string::npos) << long_trace;
  EXPECT_NE(long_trace.find("chunk 18928"), std::string::npos) << long_trace;  // 150000 = 2 x 65536 + 18928
}

// A crash of libhdf5 ends the helper only: the reader says so, naming the
// file and the place, and the process goes on.
TEST(Hdf5Helper, AHelperThatCrashesIsAnErrorNamingTheFile) {
  TempDir d;
  const std::string helper = io::find_hdf5_helper();
  ASSERT_FALSE(helper.empty());
  write_long_file(d.file("long.h5"), 150000);
  {
    ScopedEnv env("PLTRACK_HDF5_HELPER", script(d, "segv.sh", "kill -SEGV $$"));
    expect_read_error(d.file("long.h5"), {"byte 0", "libhdf5 crashed on this file", "signal 11", "malformed"});
  }
  {
    // The first chunk (32 + 8 + 65536 x 32 bytes) through, the second cut short, then the crash.
    ScopedEnv env("PLTRACK_HDF5_HELPER",
                  script(d, "late.sh", "'" + helper + "' \"$1\" | head -c 2200000\nkill -SEGV $$"));
    expect_read_error(d.file("long.h5"), {"event 65536", "libhdf5 crashed on this file"});
  }
  {
    ScopedEnv env("PLTRACK_HDF5_HELPER", script(d, "oom.sh", "exit 3"));
    expect_read_error(d.file("long.h5"), {"byte 0", "ran out of memory"});
  }
  {
    ScopedEnv env("PLTRACK_HDF5_HELPER", d.file("missing-helper"));
    expect_read_error(d.file("long.h5"), {"byte 0", "cannot start the HDF5 reader"});
  }
  {
    // Another pltrack's helper (or anything else) on the other end of the pipe.
    ScopedEnv env("PLTRACK_HDF5_HELPER", script(d, "other.sh", "printf 'not our records at all'"));
    expect_read_error(d.file("long.h5"), {"byte 0", "sent something unexpected"});
  }
  // And the reader itself is whole afterwards.
  EXPECT_EQ(read_all(d.file("long.h5")).events.size(), 150000u);
}

// A helper that sends nothing (libhdf5 looping on a malformed file) is
// stopped after the stall limit: the read is an error naming the file and
// the place, not a hang, and no helper is left behind.
TEST(Hdf5Helper, AHelperThatSendsNothingIsStopped) {
  TempDir d;
  const std::string helper = io::find_hdf5_helper();
  ASSERT_FALSE(helper.empty());
  write_long_file(d.file("long.h5"), 150000);
  ScopedEnv limit("PLTRACK_HDF5_STALL_S", "1");
  const auto t0 = std::chrono::steady_clock::now();
  {
    ScopedEnv env("PLTRACK_HDF5_HELPER", script(d, "stuck.sh", "exec sleep 120"));
    expect_read_error(d.file("long.h5"), {"byte 0", "libhdf5 sent nothing for 1 s", "stopped", "PLTRACK_HDF5_STALL_S"});
  }
  {
    // The first chunk through, then nothing.
    ScopedEnv env("PLTRACK_HDF5_HELPER",
                  script(d, "late-stuck.sh", "'" + helper + "' \"$1\" | head -c 2200000\nexec sleep 120"));
    expect_read_error(d.file("long.h5"), {"event 65536", "libhdf5 sent nothing for 1 s"});
  }
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(30));
  EXPECT_EQ(::waitpid(-1, nullptr, WNOHANG), -1);  // both helpers were stopped and reaped
  {
    ScopedEnv env("PLTRACK_HDF5_STALL_S", "soon");
    expect_read_error(d.file("long.h5"), {"byte 0", "PLTRACK_HDF5_STALL_S is \"soon\"", "whole seconds"});
  }
  // A working helper is not hurried by the limit: 150000 events through.
  EXPECT_EQ(read_all(d.file("long.h5")).events.size(), 150000u);
}

// Real files that crash libhdf5 (Debian's 1.10, found by the hdf5lib fuzz
// campaign and kept in fuzz/libhdf5-crashes): through the helper each
// is an error naming the file, and this process goes on. (A libhdf5 that no
// longer crashes on one gives its own error: any InputError passes.)
TEST(Hdf5Helper, FilesThatCrashLibhdf5AreErrorsNamingTheFile) {
  ASSERT_FALSE(io::find_hdf5_helper().empty());
  const std::filesystem::path kept = std::filesystem::path(PLTRACK_SOURCE_DIR) / "fuzz" / "libhdf5-crashes";
  TempDir d;
  int files = 0, crashed = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kept)) {
    ++files;
    const std::string path = d.file("crash-" + std::to_string(files) + ".h5");
    write_bytes(path, read_bytes(entry.path().string()));
    try {
      read_all(path);
      ADD_FAILURE() << entry.path() << ": read without an error";
    } catch (const io::InputError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind(path + ": ", 0), 0u) << msg;
      crashed += msg.find("crashed") != std::string::npos;
    }
  }
  EXPECT_GE(files, 1) << "no files in " << kept;
  RecordProperty("files_that_crashed_libhdf5", crashed);
  // The reader is whole afterwards.
  write_long_file(d.file("long.h5"), 10000);
  EXPECT_EQ(read_all(d.file("long.h5")).events.size(), 10000u);
}

// Records that end before the header's count of events are refused, not
// read as a shorter file.
TEST(Hdf5Helper, RecordsThatEndEarlyAreRefused) {
  TempDir d;
  const auto words = [](std::initializer_list<std::uint32_t> w) {
    return std::string(reinterpret_cast<const char*>(std::data(w)), w.size() * 4);
  };
  const auto records = [&](std::uint32_t size) {
    std::string r = words({0x31354850, 1, 640, 480, 0, 0, size, 0}) + words({0x4b4e4843, 2});
    for (int column = 0; column < 3; ++column) r += words({1, 0, 2, 0});  // t, x, y: two int64 each, 1 and 2
    r += words({0, 0, 1, 0});                                             // p: 0 and 1
    return r + words({0x21444e45});
  };
  write_bytes(d.file("whole.rec"), records(2));
  auto r = io::open_hdf5_pipe_reader(d.file("whole.rec"), {});
  EventBatch b;
  ASSERT_TRUE(r->next_batch(b, 100));
  EXPECT_EQ(b.size(), 2u);
  write_bytes(d.file("short.rec"), records(3));
  try {
    auto s = io::open_hdf5_pipe_reader(d.file("short.rec"), {});
    while (s->next_batch(b, 100)) {
    }
    FAIL() << "records ending after 2 of 3 events were read";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("event 2: the HDF5 reader"), std::string::npos) << e.what();
  }
}

// The reader stops early (a consumer that gives up): the helper, maybe
// blocked on a full pipe, is stopped and reaped, and nothing waits.
TEST(Hdf5Helper, AReaderClosedEarlyStopsItsHelper) {
  TempDir d;
  write_long_file(d.file("long.h5"), 300000);
  for (int i = 0; i < 20; ++i) {
    auto r = io::open_events(d.file("long.h5"));
    EventBatch b;
    ASSERT_TRUE(r->next_batch(b, 1000));
  }
  // No child left: every helper was reaped.
  EXPECT_EQ(::waitpid(-1, nullptr, WNOHANG), -1);
}

}  // namespace
}  // namespace pltrack::test
