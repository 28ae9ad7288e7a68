// Shared by the CLI tests: a small simulated recording, and shell commands.
#pragma once

#include <cstdio>
#include <string>

#include "tests/support/cli.hpp"
#include "tests/support/test_data.hpp"

namespace pltrack::test {

struct ShellResult {
  int code = -1;
  std::string out;  // stdout (stderr too where the command merges it)
};

inline ShellResult run_shell(const std::string& cmd) {
  ShellResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

inline std::string pltrack() { return PLTRACK_BINARY; }

// 0.5 s of the rope-yaw scenario (one line): about 100k events, made in a test's TempDir.
inline std::string small_recording(const TempDir& tmp) {
  const std::string f = tmp.file("rope.bin");
  const auto r = run_cli("simulate rope-yaw --seed 2 --duration 0.5 --quiet --out " + shell_quote(f), tmp);
  EXPECT_EQ(r.code, 0) << r.err;
  return f;
}

}  // namespace pltrack::test
