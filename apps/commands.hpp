// One function per subcommand, each in its own file (cmd_*.cpp).
// Each returns the process exit code; UsageError means "print usage".
#pragma once

#include "apps/args.hpp"
#include "pipeline/track_run.hpp"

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
int cmd_batch(Args& args);

// The tracking options `track` and `batch` share (reader, parameters,
// backend and its options, --relative-time); not the input, outputs or
// live-input options. `resolve_auto`: "auto" becomes the backend it names
// here (batch decides per run).
TrackOptions take_track_options(Args& args, bool resolve_auto);

struct Command {
  const char* name;
  const char* usage;    // one line of synopsis
  const char* summary;  // what it does
  int (*run)(Args&);
};

}  // namespace pltrack::cli
