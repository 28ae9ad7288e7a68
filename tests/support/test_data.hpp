// Where the shared recordings are: $PLTRACK_DATA_DIR, else ../shared/data
// relative to the project root. Tests that need them skip with a message
// when the folder is missing.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include <unistd.h>

namespace pltrack::test {

inline std::filesystem::path data_dir() {
  if (const char* env = std::getenv("PLTRACK_DATA_DIR"); env && *env) return env;
  return std::filesystem::path(PLTRACK_SOURCE_DIR) / ".." / "shared" / "data";
}

inline std::string data_file(const std::string& name) { return (data_dir() / name).string(); }

inline bool have_data(const std::string& name) { return std::filesystem::exists(data_dir() / name); }

// A scratch directory per test, removed at the end.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "pltrack";
    for (char& c : name) {
      if (c == '/') c = '_';
    }
    path_ = std::filesystem::temp_directory_path() / ("pltrack-test-" + name + "-" + std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace pltrack::test

#define PLTRACK_REQUIRE_DATA(name)                                                                     \
  do {                                                                                                 \
    if (!::pltrack::test::have_data(name))                                                             \
      GTEST_SKIP() << "shared data file " << (name) << " not found under "                            \
                   << ::pltrack::test::data_dir() << " (set PLTRACK_DATA_DIR)";                        \
  } while (0)
