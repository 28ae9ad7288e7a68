// The progress line: shown when stderr is a terminal (run under script(1),
// which gives the command a pseudo-terminal), never into a file or with --quiet.
#include <gtest/gtest.h>

#include "tests/apps/apps_support.hpp"

namespace pltrack::test {
namespace {

bool have_script() { return run_shell("script -V >/dev/null 2>&1").code == 0; }

ShellResult on_terminal(const std::string& args) {
  return run_shell("script -qec " + shell_quote(pltrack() + " " + args) + " /dev/null");
}

TEST(Progress, OnATerminalOnly) {
  if (!have_script()) GTEST_SKIP() << "script(1) not found (util-linux)";
  TempDir tmp;
  const std::string rec = small_recording(tmp);
  const std::string track = "track " + shell_quote(rec) + " --tracks " + shell_quote(tmp.file("t.csv"));
  const ShellResult tty = on_terminal(track);
  ASSERT_EQ(tty.code, 0) << tty.out;
  EXPECT_NE(tty.out.find("events/s"), std::string::npos) << tty.out;
  EXPECT_NE(tty.out.find('%'), std::string::npos) << tty.out;  // a fraction of the input
  EXPECT_NE(tty.out.find("\r\033[K"), std::string::npos) << tty.out;  // redrawn in place, cleared at the end

  const ShellResult quiet = on_terminal(track + " --quiet");
  ASSERT_EQ(quiet.code, 0);
  EXPECT_EQ(quiet.out.find("events/s"), std::string::npos) << quiet.out;

  const CliResult file = run_cli(track, tmp);  // stderr into a file
  ASSERT_EQ(file.code, 0);
  EXPECT_EQ(file.err.find('\r'), std::string::npos) << file.err;
  EXPECT_NE(file.err.find("lines with ID"), std::string::npos);  // the final report stays

  for (const std::string& cmd : {"simulate rope-yaw --duration 0.3 --out " + shell_quote(tmp.file("s.bin")),
                                 "convert " + shell_quote(rec) + " " + shell_quote(tmp.file("c.txt")),
                                 "render " + shell_quote(rec) + " --from 0.1 --to 0.2 --out " + shell_quote(tmp.file("f"))}) {
    const ShellResult r = on_terminal(cmd);
    ASSERT_EQ(r.code, 0) << cmd << "\n" << r.out;
    EXPECT_NE(r.out.find("events/s"), std::string::npos) << cmd << "\n" << r.out;
  }
}

}  // namespace
}  // namespace pltrack::test
