// pltrack plot: charts of outputs. The drawing is tools/plot.py (matplotlib);
// this command finds it next to the build and picks the chart from the input.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "apps/commands.hpp"

namespace pltrack::cli {
namespace {

namespace fs = std::filesystem;

// Where plot.py is: $PLTRACK_TOOLS_DIR, else beside the binary as the
// install and the build lay it out (P/bin/pltrack -> P/share/pltrack/plot.py;
// BUILD/pltrack -> BUILD/share/pltrack/plot.py, copied there at configure
// time), else tools/plot.py of a source tree above the binary.
fs::path find_script() {
  if (const char* dir = std::getenv("PLTRACK_TOOLS_DIR"); dir && *dir) return fs::path(dir) / "plot.py";
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  const fs::path bin = exe.parent_path();
  for (const fs::path& p : {bin.parent_path() / "share" / "pltrack" / "plot.py", bin / "share" / "pltrack" / "plot.py"}) {
    if (fs::exists(p, ec)) return p;
  }
  for (fs::path d = bin; !d.empty() && d != d.root_path(); d = d.parent_path()) {
    if (fs::exists(d / "tools" / "plot.py", ec)) return d / "tools" / "plot.py";
  }
  return {};
}

// tracks CSV -> "tracks"; evaluate's JSON -> "evaluate"; anything else (benchmark JSON or CSV) -> "bench".
std::string chart_for(const std::string& input) {
  std::ifstream in(input);
  if (!in) throw UsageError("cannot read " + input);
  std::string head(4096, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  if (head.rfind("t_us,id,state", 0) == 0) return "tracks";
  if (head.find("\"benchmarks\"") != std::string::npos) return "bench";
  if (head.find("\"coverage\"") != std::string::npos) return "evaluate";
  return "bench";
}

}  // namespace

int cmd_plot(Args& args) {
  const std::string out = args.value("--out").value_or("");
  std::string kind = args.value("--kind").value_or("");
  const std::string column = args.value("--column").value_or("");
  const std::string input = args.positionals(1, 1)[0];
  if (out.empty()) throw UsageError("--out PLOT.png is required");
  if (kind.empty()) kind = chart_for(input);
  if (kind != "tracks" && kind != "evaluate" && kind != "bench") throw UsageError("--kind must be tracks, evaluate or bench");
  const fs::path script = find_script();
  if (script.empty() || !fs::exists(script)) {
    std::fprintf(stderr, "pltrack plot: plot.py not found (share/pltrack/ beside bin/, or set PLTRACK_TOOLS_DIR to the folder holding it)\n");
    return 1;
  }
  std::vector<std::string> argv_s = {"/usr/bin/python3", script.string(), kind, input, "--out", out};
  if (!column.empty() && kind == "bench") argv_s.insert(argv_s.end(), {"--column", column});
  std::vector<char*> argv;
  for (std::string& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("cannot start /usr/bin/python3");
  if (pid == 0) {
    ::execv(argv[0], argv.data());
    std::fprintf(stderr, "pltrack plot: cannot run /usr/bin/python3 (scripts/install-deps.sh installs python3-matplotlib)\n");
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1;
}

}  // namespace pltrack::cli
