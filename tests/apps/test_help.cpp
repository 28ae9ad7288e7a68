// Every command's --help lists every option the command reads, with its
// default; --version names the version.
#include <gtest/gtest.h>

#include <regex>
#include <set>

#include "tests/apps/apps_support.hpp"

namespace pltrack::test {
namespace {

// The "--name" literals a command's source file reads (its options), plus
// the reader options when it takes them.
std::set<std::string> options_in_source(const std::string& file) {
  const std::string src = read_file(std::string(PLTRACK_SOURCE_DIR) + "/apps/" + file);
  EXPECT_FALSE(src.empty()) << file;
  std::set<std::string> out;
  const std::regex opt("\\(\"(--[a-z][a-z-]*)\"");  // args.value("--x"), flag("--x"), values("--x"), number_option(.., "--x")
  for (auto it = std::sregex_iterator(src.begin(), src.end(), opt); it != std::sregex_iterator(); ++it) {
    out.insert((*it)[1]);
  }
  const std::regex opt2(", \"(--[a-z][a-z-]*)\"");
  for (auto it = std::sregex_iterator(src.begin(), src.end(), opt2); it != std::sregex_iterator(); ++it) {
    out.insert((*it)[1]);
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
  EXPECT_TRUE(std::regex_match(v.out, std::regex("pltrack [0-9]+\\.[0-9]+\\.[0-9]+\n"))) << v.out;
  const CliResult h = run_cli("--help", tmp);
  EXPECT_EQ(h.code, 0);
  for (const char* c : {"info", "track", "params", "simulate", "evaluate", "convert", "devices", "render", "plot"}) {
    EXPECT_NE(h.out.find(std::string("  ") + c + " "), std::string::npos) << c;
  }
}

}  // namespace
}  // namespace pltrack::test
