// pltrack batch: many recordings at once, whole recordings in parallel.
#include <unistd.h>

#include <cstdio>
#include <string>

#include "apps/commands.hpp"
#include "apps/common.hpp"
#include "pipeline/batch.hpp"

namespace pltrack::cli {

int cmd_batch(Args& args) {
  BatchOptions o;
  o.track = take_track_options(args, false);
  o.out_dir = args.value("--out").value_or("");
  if (o.out_dir.empty()) throw UsageError("--out DIR is required");
  if (auto j = args.value("--jobs")) {
    const double n = parse_number("--jobs", *j);
    if (n < 1 || n != static_cast<int>(n)) throw UsageError("--jobs must be a whole number >= 1");
    o.jobs = static_cast<unsigned>(n);
  }
  o.labels = args.flag("--labels");
  o.force = args.flag("--force");
  const bool quiet = args.flag("--quiet");
  const std::vector<std::string> inputs = args.positionals(1, static_cast<std::size_t>(-1));
  std::vector<BatchItem> items;
  try {
    items = batch_inputs(inputs);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  if (items.empty()) throw UsageError("no recording found in the inputs");
  const bool terminal = !quiet && isatty(STDERR_FILENO);
  o.progress = [&](std::size_t done, std::size_t total, const BatchRow& row) {
    if (terminal) {
      std::fprintf(stderr, "\r\033[Kbatch: %zu/%zu, %s %s", done, total, row.status.c_str(), row.file.c_str());
    } else if (!quiet && row.status == "error") {
      std::fprintf(stderr, "pltrack batch: %s\n", row.error.c_str());
    }
  };
  const BatchResult r = run_batch(items, o);
  if (terminal) std::fprintf(stderr, "\r\033[K");
  if (!quiet) {
    if (terminal) {
      for (const BatchRow& row : r.rows) {
        if (row.status == "error") std::fprintf(stderr, "pltrack batch: %s\n", row.error.c_str());
      }
    }
    std::fprintf(stderr, "pltrack batch: %zu recordings: %zu tracked, %zu kept from an earlier run, %zu failed; %s/summary.csv\n",
                 r.rows.size(), r.rows.size() - r.kept - r.failed, r.kept, r.failed, o.out_dir.c_str());
  }
  return r.failed > 0 ? 1 : 0;
}

}  // namespace pltrack::cli
