// Device selection, kernel sources (embedded or from a directory), build
// errors with their log, and the CLI: pltrack devices, track --backend opencl.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "host/runtime.hpp"
#include "opencl_support.hpp"
#include "tests/support/cli.hpp"
#include "tests/support/test_data.hpp"

namespace pltrack {
namespace {

TEST(OpenClRuntime, ThereIsADevice) {
  // CI installs PoCL: no device is an error, not a reason to skip.
  const auto devices = opencl::enumerate_devices();
  ASSERT_FALSE(devices.empty()) << "no OpenCL device (scripts/install-deps.sh installs pocl-opencl-icd)";
  PLTRACK_REQUIRE_OPENCL(rt);
  EXPECT_FALSE(rt->device_name().empty());
  EXPECT_EQ(rt->sources_origin(), "embedded");
}

TEST(OpenClRuntime, EmbeddedSourcesEqualTheSourceTree) {
  const auto embedded = opencl::kernel_sources("");
  const auto tree = opencl::kernel_sources(std::string(PLTRACK_SOURCE_DIR) + "/kernels");
  ASSERT_EQ(embedded.size(), tree.size());
  ASSERT_GE(embedded.size(), 3u);
  EXPECT_EQ(embedded[0].name, "shared_types.h");
  for (std::size_t i = 0; i < tree.size(); ++i) {
    EXPECT_EQ(embedded[i].name, tree[i].name);
    EXPECT_TRUE(embedded[i].text == tree[i].text) << tree[i].name << " changed: rebuild embeds it again";
  }
}

TEST(OpenClRuntime, KernelsFromADirectoryAndBuildErrors) {
  test::TempDir tmp;
  const std::filesystem::path src = std::filesystem::path(PLTRACK_SOURCE_DIR) / "kernels";
  for (const char* f : {"shared_types.h", "filter.cl", "match.cl"}) std::filesystem::copy_file(src / f, tmp.path() / f);
  opencl::RuntimeOptions o;
  o.kernels_dir = tmp.path().string();
  o.disk_cache = false;
  const opencl::Runtime from_dir(o);
  EXPECT_EQ(from_dir.sources_origin(), tmp.path().string());
  EXPECT_EQ(from_dir.cache_status(), "off");

  // A syntax error: the message carries the build log.
  test::write_file((tmp.path() / "match.cl").string(), test::read_file((src / "match.cl").string()) +
                                                            "\n__kernel void broken(__global int* a) { a[0] = undefined_name; }\n");
  try {
    const opencl::Runtime bad(o);
    ADD_FAILURE() << "a broken kernel built";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("build log"), std::string::npos) << msg;
    EXPECT_NE(msg.find("undefined_name"), std::string::npos) << msg;
  }
  // A missing file names the file.
  std::filesystem::remove(tmp.path() / "filter.cl");
  try {
    const opencl::Runtime missing(o);
    ADD_FAILURE() << "built without filter.cl";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("filter.cl"), std::string::npos) << e.what();
  }
}

TEST(OpenClRuntime, DeviceIndexOutOfRangeIsAnError) {
  opencl::RuntimeOptions o;
  o.device = 999;
  try {
    const opencl::Runtime rt(o);
    ADD_FAILURE() << "device 999 accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("out of range"), std::string::npos) << e.what();
  }
}

TEST(OpenClCli, DevicesListsTheDevice) {
  test::TempDir tmp;
  const auto r = test::run_cli("devices", tmp);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("device 0"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("[default]"), std::string::npos) << r.out;
}

TEST(OpenClCli, TrackWithTheOpenClBackendGivesTheReferenceBytes) {
  PLTRACK_REQUIRE_DATA("ecd/shapes_rotation.txt");
  test::TempDir tmp;
  const std::string in = test::shell_quote(test::data_file("ecd/shapes_rotation.txt"));
  const auto a = test::run_cli("track " + in + " --tracks " + tmp.file("a.csv") + " --labels " + tmp.file("a.lab"), tmp);
  ASSERT_EQ(a.code, 0) << a.err;
  const auto b = test::run_cli("track " + in + " --backend opencl --opencl-start wait --device 0 --batch 777 --kernels-dir " +
                                   test::shell_quote(std::string(PLTRACK_SOURCE_DIR) + "/kernels") + " --tracks " +
                                   tmp.file("b.csv") + " --labels " + tmp.file("b.lab") + " --summary " + tmp.file("b.json"),
                               tmp);
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_NE(b.err.find("host_confirmations"), std::string::npos) << "the backend's figures are printed: " << b.err;
  const auto c = test::run_cli("track " + in + " --batch 777 --tracks " + tmp.file("c.csv") + " --labels " + tmp.file("c.lab"), tmp);
  ASSERT_EQ(c.code, 0) << c.err;
  EXPECT_TRUE(test::read_file(tmp.file("b.csv")) == test::read_file(tmp.file("c.csv")));
  EXPECT_TRUE(test::read_file(tmp.file("b.lab")) == test::read_file(tmp.file("c.lab")));
  EXPECT_TRUE(test::read_file(tmp.file("a.lab")) == test::read_file(tmp.file("c.lab")));
  const std::string summary = test::read_file(tmp.file("b.json"));
  EXPECT_NE(summary.find("\"host_start_batches\": 0,"), std::string::npos) << "--opencl-start wait: the device from the first batch";
  // The default start: the host tracks until the runtime is up; the same bytes.
  const auto d = test::run_cli("track " + in + " --backend opencl --batch 777 --tracks " + tmp.file("d.csv") + " --labels " +
                                   tmp.file("d.lab"), tmp);
  ASSERT_EQ(d.code, 0) << d.err;
  EXPECT_TRUE(test::read_file(tmp.file("d.csv")) == test::read_file(tmp.file("c.csv")));
  EXPECT_TRUE(test::read_file(tmp.file("d.lab")) == test::read_file(tmp.file("c.lab")));
  const auto bad = test::run_cli("track " + in + " --backend opencl --opencl-start soon", tmp);
  EXPECT_EQ(bad.code, 2) << bad.err;
  EXPECT_NE(bad.err.find("async or wait"), std::string::npos) << bad.err;
  for (const char* key : {"host_confirmations", "host_tests_new_objects", "time_filter_kernel_s", "time_match_kernel_s",
                          "time_transfer_s", "time_host_commit_s"}) {
    EXPECT_NE(summary.find(key), std::string::npos) << key;
  }
}

TEST(OpenClCli, ComputeUnitsOption) {
  PLTRACK_REQUIRE_DATA("ecd/shapes_rotation.txt");
  test::TempDir tmp;
  const std::string in = test::shell_quote(test::data_file("ecd/shapes_rotation.txt"));
  const auto a = test::run_cli("track " + in + " --batch 777 --tracks " + tmp.file("a.csv") + " --labels " + tmp.file("a.lab"), tmp);
  ASSERT_EQ(a.code, 0) << a.err;
  const auto b = test::run_cli("track " + in + " --backend opencl --opencl-compute-units 1 --batch 777 --tracks " +
                                   tmp.file("b.csv") + " --labels " + tmp.file("b.lab") + " --summary " + tmp.file("b.json"),
                               tmp);
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_TRUE(test::read_file(tmp.file("a.csv")) == test::read_file(tmp.file("b.csv")));
  EXPECT_TRUE(test::read_file(tmp.file("a.lab")) == test::read_file(tmp.file("b.lab")));
  EXPECT_NE(test::read_file(tmp.file("b.json")).find("\"opencl_compute_units\": 1"), std::string::npos);
  const auto zero = test::run_cli("track " + in + " --backend opencl --opencl-compute-units 0", tmp);
  EXPECT_NE(zero.code, 0);
  EXPECT_NE(zero.err.find("--opencl-compute-units must be >= 1"), std::string::npos) << zero.err;
  const auto many = test::run_cli("track " + in + " --backend opencl --opencl-compute-units 100000", tmp);
  EXPECT_EQ(many.code, 1);
  EXPECT_NE(many.err.find("compute units"), std::string::npos) << many.err;
  const auto ref = test::run_cli("track " + in + " --opencl-compute-units 1", tmp);
  EXPECT_NE(ref.code, 0);
  EXPECT_NE(ref.err.find("applies to --backend opencl only"), std::string::npos) << ref.err;
}

TEST(OpenClCli, BadDeviceFailsClearly) {
  PLTRACK_REQUIRE_DATA("ecd/shapes_rotation.txt");
  test::TempDir tmp;
  const std::string in = test::shell_quote(test::data_file("ecd/shapes_rotation.txt"));
  const auto r = test::run_cli("track " + in + " --backend opencl --device 42", tmp);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("out of range"), std::string::npos) << r.err;
  const auto u = test::run_cli("track " + in + " --backend opencl --device x", tmp);
  EXPECT_EQ(u.code, 2) << u.err;
}

}  // namespace
}  // namespace pltrack
