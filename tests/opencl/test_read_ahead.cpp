// The OpenCL backend decodes its input ahead (OpenClOptions::read_ahead):
// a reader's error deep in a file still ends the run as the reference's
// does, whatever the depth.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "io/input_error.hpp"
#include "opencl_support.hpp"
#include "pipeline/backends.hpp"
#include "tests/support/event_files.hpp"
#include "tests/support/tracker_run.hpp"

namespace pltrack {
namespace {

TEST(OpenClReadAhead, TheReadersErrorIsTheReferences) {
  // A bad record deep in a file (x outside the sensor, 150,000 events in):
  // with decoding ahead (and without), the run fails with the reference's
  // InputError, after tracking what came before it.
  PLTRACK_REQUIRE_OPENCL(rt);
  test::TempDir tmp;
  const std::string input =
      test::prefix_file(test::simulate_file(tmp, "sim.bin", "powerline-flight", 1.5), 150000, tmp, "bad");
  test::append_record_outside_the_sensor(input);
  const auto message = [&](const std::string& backend, int read_ahead) {
    BackendOptions bo;
    bo.opencl_async_start = false;
    bo.opencl_read_ahead = read_ahead;
    try {
      test::track_file(input, backend, 4096, tmp, {}, bo);
    } catch (const io::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string want = message("reference", -1);
  EXPECT_NE(want.find("outside the"), std::string::npos) << want;
  for (const int read_ahead : {0, 1, 2, 8}) EXPECT_EQ(message("opencl", read_ahead), want) << "read ahead " << read_ahead;
}

}  // namespace
}  // namespace pltrack
