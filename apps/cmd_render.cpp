// pltrack render: frames of events with tracked lines drawn on them.
#include <cstdio>
#include <string>

#include "apps/commands.hpp"
#include "apps/common.hpp"
#include "apps/progress.hpp"
#include "render/render_run.hpp"
#include "render/sink.hpp"

namespace pltrack::cli {
int cmd_render(Args& args) {
  render::RenderOptions o;
  o.reader = take_reader_options(args);
  o.tracks_path = args.value("--tracks").value_or("");
  o.truth_path = args.value("--truth").value_or("");
  o.out_path = args.value("--out").value_or("");
  o.fps = take_number(args, "--fps").value_or(o.fps);
  o.window_ms = take_number(args, "--window").value_or(o.window_ms);
  o.from_s = take_number(args, "--from");
  o.to_s = take_number(args, "--to");
  if (const auto at = take_number(args, "--at")) {
    o.from_s = at;
    o.to_s = at;
  }
  const double scale = take_number(args, "--scale").value_or(o.scale);
  if (scale != static_cast<int>(scale) || scale < 1 || scale > 16) throw UsageError("--scale must be an integer 1..16");
  o.scale = static_cast<int>(scale);
  o.track_hold_ms = take_number(args, "--hold").value_or(o.track_hold_ms);
  const bool quiet = args.flag("--quiet");
  o.input = args.positionals(1, 1)[0];
  if (o.out_path.empty()) throw UsageError("--out is required (.mp4, .gif, .png or a folder)");
  // Frames are files (a folder, a video): "-" would silently become a folder named "-".
  if (o.out_path == "-") throw UsageError("--out - (standard output) is not supported: give .mp4, .gif, .png or a folder");
  Progress progress(o.input, quiet);
  o.progress = [&](std::uint64_t events, double fraction) { progress.update(events, fraction); };

  const render::RenderResult r = render::render_file(o);
  progress.done();
  if (!quiet) {
    std::fprintf(stderr, "%s -> %s: %llu frames of %dx%d\n", o.input.c_str(), o.out_path.c_str(),
                 static_cast<unsigned long long>(r.frames), r.width, r.height);
  }
  return 0;
}

}  // namespace pltrack::cli
