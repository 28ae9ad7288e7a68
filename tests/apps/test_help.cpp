// Every command's --help lists every option the command reads, with its
// default; --version names the version.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <set>

#include "tests/apps/apps_support.hpp"

namespace pltrack::test {
namespace {

// The "--name" literals a command's source file reads: a string literal that
// is exactly an option name and an argument, as in args.value("--x"),
// flag("--x"), number_option(args, "--x", ...); plus the reader options when
// it takes them. (No std::regex: GCC 12 warns inside it under ASan.)
std::set<std::string> options_in_source(const std::string& file) {
  const std::string src = read_file(std::string(PLTRACK_SOURCE_DIR) + "/apps/" + file);
  EXPECT_FALSE(src.empty()) << file;
  std::set<std::string> out;
  for (std::size_t at = src.find("\"--"); at != std::string::npos; at = src.find("\"--", at + 1)) {
    std::size_t end = at + 3;
    while (end < src.size() && (std::islower(static_cast<unsigned char>(src[end])) || src[end] == '-')) ++end;
    const bool argument = at >= 1 && (src[at - 1] == '(' || (at >= 2 && src[at - 1] == ' ' && src[at - 2] == ','));
    if (end > at + 3 && end < src.size() && src[end] == '"' && argument) out.insert(src.substr(at + 1, end - at - 1));
  }
  if (src.find("take_reader_options(args)") != std::string::npos) {
    out.insert("--sensor");
    out.insert("--drop-invalid");
  }
  return out;
}

TEST(Help, EveryCommandListsEveryOptionItReads) {
  TempDir tmp;
  const std::pair<const char*, const char*> commands[] = {
      {"info", "cmd_info.cpp"},         {"track", "cmd_track.cpp"},    {"simulate", "cmd_simulate.cpp"},
      {"evaluate", "cmd_evaluate.cpp"}, {"convert", "cmd_convert.cpp"}, {"render", "cmd_render.cpp"},
      {"plot", "cmd_plot.cpp"},
  };
  for (const auto& [command, file] : commands) {
    const CliResult r = run_cli(std::string(command) + " --help", tmp);
    ASSERT_EQ(r.code, 0) << command;
    const std::set<std::string> options = options_in_source(file);
    EXPECT_FALSE(options.empty()) << command;
    for (const std::string& o : options) {
      if (o == "--help") continue;
      EXPECT_NE(r.out.find("  " + o + " "), std::string::npos) << command << " --help misses " << o << ":\n" << r.out;
    }
    if (std::string(command) != "info") {
      EXPECT_NE(r.out.find("default"), std::string::npos) << command;
    }
  }
  // The option the newcomer missed.
  EXPECT_NE(run_cli("track --help", tmp).out.find("--drop-invalid"), std::string::npos);
}

TEST(Help, VersionAndTopLevelHelp) {
  TempDir tmp;
  const CliResult v = run_cli("--version", tmp);
  EXPECT_EQ(v.code, 0);
  EXPECT_EQ(v.out.rfind("pltrack ", 0), 0u) << v.out;
  EXPECT_EQ(std::count(v.out.begin(), v.out.end(), '.'), 2) << v.out;  // MAJOR.MINOR.PATCH
  EXPECT_TRUE(std::isdigit(static_cast<unsigned char>(v.out[8]))) << v.out;
  EXPECT_EQ(v.out.back(), '\n');
  const CliResult h = run_cli("--help", tmp);
  EXPECT_EQ(h.code, 0);
  for (const char* c : {"info", "track", "params", "simulate", "evaluate", "convert", "devices", "render", "plot"}) {
    EXPECT_NE(h.out.find(std::string("  ") + c + " "), std::string::npos) << c;
  }
}

}  // namespace
}  // namespace pltrack::test
