// One function per subcommand, each in its own file (cmd_*.cpp).
// Each returns the process exit code; UsageError means "print usage".
#pragma once

#include "apps/args.hpp"

namespace pltrack::cli {

int cmd_info(Args& args);
int cmd_track(Args& args);
int cmd_params(Args& args);
int cmd_simulate(Args& args);
int cmd_evaluate(Args& args);
int cmd_convert(Args& args);
int cmd_devices(Args& args);
int cmd_render(Args& args);
int cmd_plot(Args& args);
int cmd_replay(Args& args);

struct Command {
  const char* name;
  const char* usage;    // one line of synopsis
  const char* summary;  // what it does
  int (*run)(Args&);
};

}  // namespace pltrack::cli
