#include "apps/help.hpp"

namespace pltrack::cli {
namespace {

// Shared by every command that reads events.
#define PLTRACK_READER_OPTIONS                                                                        \
  "  --sensor S           sensor size WxH or davis346, davis240, dvs128, vga, gen4\n"                \
  "                       (default: the file's own size; text files: davis346 = 346x260)\n"          \
  "  --drop-invalid       drop and count events outside the sensor, going backwards in time or\n"    \
  "                       incomplete, instead of stopping with an error (default: stop)\n"

struct Entry {
  std::string_view command;
  std::string_view options;
};

constexpr Entry kOptions[] = {
    {"info", PLTRACK_READER_OPTIONS},
    {"track",
     PLTRACK_READER_OPTIONS
     "  --backend NAME       auto, reference, opencl or tbb, where built in (default: auto: opencl where\n"
     "                       there is a GPU, tbb with 2 or more hardware threads, else reference; the\n"
     "                       outputs are the same, the summary's \"backend\" says which ran)\n"
     "  --threads N          tbb backend: worker threads (default: all hardware threads)\n"
     "  --tbb-design D       tbb backend: coarse (only decoding and filtering on another thread, one\n"
     "                       hand-over per read chunk), medium (also one hand-over per large microbatch\n"
     "                       and per tick's per-line work) or fine (small chunks handed over many times a\n"
     "                       microbatch: fastest where the cores pass data quickly) (default: medium;\n"
     "                       docs/tbb.md)\n"
     "  --tbb-guard on|off   tbb backend: run solo (the reference's work on this thread) while other\n"
     "                       work holds the cores, back to parallel once one is free (default: on;\n"
     "                       docs/tbb.md, \"A busy core\")\n"
     "  --batch N            most events per microbatch (default: 65536)\n"
     "  --device N           OpenCL device, as numbered by `pltrack devices` (default:\n"
     "                       $PLTRACK_OPENCL_DEVICE, else the first GPU, else 0)\n"
     "  --kernels-dir DIR    build the OpenCL kernels from DIR (default: $PLTRACK_KERNELS_DIR, else embedded)\n"
     "  --opencl-match-min N opencl backend: microbatches with fewer than N filtered events are matched on\n"
     "                       the host, the others by the match kernel; 0: all by the kernel (default: the\n"
     "                       device's, docs/opencl.md)\n"
     "  --opencl-filter-piece N  opencl backend: events per filter launch; the host commits a piece while\n"
     "                       the device filters the next ones (default: 8192)\n"
     "  --opencl-compute-units N  opencl backend: run the kernels on a sub-device of N compute units\n"
     "                       (default: the whole device)\n"
     "  --opencl-start async|wait  opencl backend: async tracks the first batches on the host while the\n"
     "                       OpenCL runtime comes up, then hands over (the same bytes); wait: the device\n"
     "                       from the first event (default: async)\n"
     "  --opencl-read-ahead N  opencl backend: input batches decoded ahead on a thread of their own while\n"
     "                       the tracking thread matches and commits; 0: none (default: 2)\n"
     "  --preset NAME        starting parameters: paper (the spec) or robust (docs/algorithm.md \"Presets\")\n"
     "                       (default: robust)\n"
     "  --params F.json      tracker parameters from a JSON file, on top of the preset (`pltrack params`)\n"
     "  --set name=value     one parameter, after --params; repeatable\n"
     "  --no-hibernation     never hibernate lines: the Everding-style baseline (default: hibernation on)\n"
     "  --tracks OUT.csv     tracks, one row per line with an ID at every check (default: not written)\n"
     "  --labels OUT.csv|OUT.bin  one label per input event; .bin: 5 bytes an event (docs/formats.md)\n"
     "                       (default: not written)\n"
     "  --relative-time      tracks get a last column t_rel_s: seconds since the first event (default: off)\n"
     "  --summary OUT.json   counts, lifetimes, parameters, timing (default: not written)\n"
     "  --max-lag-ms N       live input (FILE -) only: a read chunk more than N ms behind the stream is shed\n"
     "                       whole, its events labelled dropped (summary: shed_events, shed_batches), until\n"
     "                       the tracker has caught up (default: off, every event counts)\n"
     "  --stream-speed X     stream seconds per wall second of the live input, for --max-lag-ms: 1 for a\n"
     "                       camera, X behind `pltrack replay --speed X` (default: 1)\n"
     "  --time-markers       EVT 2.0 / 3.0: the time words decide ticks too, so that a live stream's rows\n"
     "                       come while no events do (a still scene); an event earlier than a time word is\n"
     "                       then going backwards (default: off: ticks by events, as the spec)\n"
     "  --quiet              no progress line and no report on stderr (default: both, progress on a terminal)\n"
     "  An output \"-\" is standard output; missing folders of outputs are created.\n"},
    {"params",
     "  --preset NAME        starting parameters: paper (the spec) or robust (default: robust)\n"
     "  --params F.json      a JSON file on top of the preset\n"
     "  --set name=value     one parameter; repeatable\n"},
    {"simulate",
     "  --list               list the scenarios and their parameters, then exit\n"
     "  --seed N             random seed (default: 1)\n"
     "  --duration S         simulated seconds (default: the scenario's duration_s)\n"
     "  --sensor WxH         sensor size or name (default: davis346 = 346x260)\n"
     "  --set name=value     one scenario parameter (see --list); repeatable\n"
     "  --out EVENTS.bin|.txt  the events (required)\n"
     "  --truth TRUTH.csv    ground truth lines (default: not written)\n"
     "  --summary OUT.json   scenario, seed, figures, parameters (default: not written)\n"
     "  --quiet              no progress line and no report on stderr\n"},
    {"evaluate",
     "  --tracks T.csv       tracks of `pltrack track` (required)\n"
     "  --truth G.csv        ground truth of `pltrack simulate` (required)\n"
     "  --summary OUT.json   also write the JSON there (default: standard output only)\n"
     "  --max-angle-deg X    match gate: angle difference (default: 3)\n"
     "  --max-distance-px X  match gate: midpoint to the true line (default: 3)\n"
     "  --along-margin-px X  match gate: along the visible segment (default: 10)\n"
     "  --interval-us N      evaluation grid, the tracker's check interval (default: 20000)\n"
     "  --still-speed X      px/s below which a true line counts as still (default: 5)\n"},
    {"convert",
     PLTRACK_READER_OPTIONS
     "  --quiet              no progress line and no report on stderr\n"},
    {"batch",
     "  --out DIR            the outputs: DIR/<name>.tracks.csv, .summary.json (and .labels.csv), DIR/summary.csv\n"
     "                       (required; <name>: the file name, or the path inside a folder given as INPUT)\n"
     "  --jobs N             recordings at once (default: every hardware thread)\n"
     "  --labels             also write DIR/<name>.labels.csv\n"
     "  --force              track again recordings whose outputs are complete (default: kept)\n"
     "  --quiet              no progress line and no report on stderr\n"
     "  and every option of `pltrack track` but the input, the outputs and the live-input ones\n"
     "  (--backend default: reference per recording when the recordings fill the cores, else auto)\n"},
    {"replay",
     PLTRACK_READER_OPTIONS
     "  --speed X            stream seconds per wall second (default: 1, the recording's own pace)\n"
     "  --from S             start S seconds after the first event (default: 0)\n"
     "  --to S               stop S seconds after the first event (default: the end)\n"
     "  --loop N             play that part N times, each pass 1 ms after the one before (default: 1)\n"
     "  --format F           bin (pltrack binary, with the sensor size) or txt (default: bin)\n"
     "  --quiet              no report on stderr\n"},
    {"devices", ""},
    {"render",
     PLTRACK_READER_OPTIONS
     "  --out OUT            .mp4 (ffmpeg), .gif, .png (one frame) or a folder of PNGs (required)\n"
     "  --tracks T.csv       tracked lines to draw (default: none, events only)\n"
     "  --truth G.csv        true lines, thin (default: none)\n"
     "  --fps N              frames per second of event time (default: 30)\n"
     "  --window MS          events accumulated per frame, ms (default: 20)\n"
     "  --from S             first frame, seconds from the first event (default: one window in)\n"
     "  --to S               last frame at most, seconds from the first event (default: the last event)\n"
     "  --at S               one frame at S (--from S --to S)\n"
     "  --scale K            image pixels per sensor pixel, 1..16 (default: 2)\n"
     "  --hold MS            a tracks row is drawn this long after its time (default: 20, the check interval)\n"
     "  --quiet              no progress line and no report on stderr\n"},
    {"plot",
     "  --out PLOT.png       the chart (required)\n"
     "  --kind K             tracks, evaluate or bench (default: from the input: a tracks CSV, evaluate's\n"
     "                       JSON, else a benchmark table)\n"
     "  --column C           bench: the value column (default: real_time, or the first numeric column)\n"},
};

}  // namespace

std::string_view command_options(std::string_view command) {
  for (const Entry& e : kOptions) {
    if (e.command == command) return e.options;
  }
  return {};
}

std::string_view version_line() { return "pltrack " PLTRACK_VERSION; }

}  // namespace pltrack::cli
