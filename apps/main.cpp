// pltrack: track straight lines (power lines) in event-camera streams.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "apps/commands.hpp"
#include "apps/help.hpp"
#include "io/input_error.hpp"

namespace pltrack::cli {
namespace {

const Command kCommands[] = {
    {"info", "pltrack info FILE|- [--sensor S] [--drop-invalid] [--topic NAME]",
     "print one JSON object with the file's event figures (events, on, sums, times, size, format; a bag's topics)",
     cmd_info},
    {"track", "pltrack track FILE|- [--sensor S] [--topic NAME] [--backend auto|reference|tbb|opencl] [--batch N] [--threads N] [--tbb-design coarse|medium|fine] [--tbb-guard on|off] "
              "[--device N] [--kernels-dir DIR] [--opencl-match-min N] [--opencl-filter-piece N] [--opencl-compute-units N] [--opencl-start async|wait] [--opencl-read-ahead N] [--preset paper|robust] [--no-hibernation] [--drop-invalid] "
              "[--params F.json] [--set name=value]... [--tracks OUT.csv|-] [--labels OUT.csv|OUT.bin] [--summary OUT.json] "
              "[--max-lag-ms N [--stream-speed X]] [--time-markers]",
     "run the line tracker over an event file (--threads N: the tbb backend's threads, default every hardware "
     "thread)",
     cmd_track},
    {"params", "pltrack params [--preset paper|robust] [--params F.json] [--set name=value]...",
     "list every tracker parameter with its value and meaning", cmd_params},
    {"simulate", "pltrack simulate SCENARIO [--seed N] [--duration S] [--sensor WxH] [--set name=value]... "
                 "--out EVENTS.bin [--truth TRUTH.csv] [--summary OUT.json] | pltrack simulate --list",
     "simulate an event camera over a scenario, with ground truth (--list: scenarios and parameters)", cmd_simulate},
    {"evaluate", "pltrack evaluate --tracks T.csv --truth G.csv [--summary OUT.json] [--max-angle-deg 3] "
                 "[--max-distance-px 3] [--along-margin-px 10] [--interval-us 20000] [--still-speed 5]",
     "tracking quality of tracks against ground truth, as one JSON object", cmd_evaluate},
    {"convert", "pltrack convert IN|- OUT.txt|OUT.bin|OUT.h5 [--sensor S] [--drop-invalid] [--topic NAME] [--quiet]",
     "convert any readable event file (text, binary, EVT 2.0/3.0, AEDAT 4.0, HDF5, ROS bag) to text, pltrack binary "
     "or HDF5",
     cmd_convert},
    {"batch", "pltrack batch INPUT... --out DIR [--jobs N] [--labels] [--force] [--quiet] [track options]",
     "track many recordings (files, folders searched recursively, @list.txt) into DIR/<name>.tracks.csv and "
     ".summary.json, with DIR/summary.csv; whole recordings in parallel; a second run keeps what is done",
     cmd_batch},
    {"replay", "pltrack replay FILE [--speed X] [--from S] [--to S] [--loop N] [--format bin|txt] [--sensor S] [--topic NAME] [--quiet]",
     "write a recording's events to standard output at its own pace (times --speed), for a live pipeline without a "
     "camera: pltrack replay rec.raw | pltrack track - --tracks -",
     cmd_replay},
    {"devices", "pltrack devices",
     "list the OpenCL platforms and devices (what --device N of track --backend opencl selects)", cmd_devices},
    {"render", "pltrack render FILE --out OUT.mp4|OUT.gif|OUT.png|FOLDER [--tracks T.csv] [--truth G.csv] [--fps 30] "
               "[--window 20 (ms)] [--from S] [--to S] [--at S] [--scale 2] [--hold 20 (ms)] [--sensor S] "
               "[--drop-invalid] [--quiet]",
     "draw events with tracked lines (active red, hibernated yellow, initializing grey) as video, GIF or PNGs", cmd_render},
    {"plot", "pltrack plot TRACKS.csv|QUALITY.json|BENCH --out PLOT.png [--kind tracks|evaluate|bench] [--column C]",
     "charts: lifetimes by state and their histogram, coverage per true line, benchmark bars (tools/plot.py)", cmd_plot},
};

void print_help() {
  std::printf(
      "pltrack: tracks straight lines (power lines) in event-camera streams.\n\n"
      "usage: pltrack COMMAND [options]   (pltrack COMMAND --help for details; pltrack --version)\n\ncommands:\n");
  for (const auto& c : kCommands) std::printf("  %-10s %s\n", c.name, c.summary);
  std::printf(
      "\nEvent files: text \"t x y p\" (t in seconds), pltrack binary (.bin), Prophesee RAW EVT 2.0 /\n"
      "EVT 3.0, AEDAT 4.0, HDF5 (DSEC layout), ROS bag 2.0 (--topic; default: the first event topic); the format\n"
      "is detected from the content. FILE - reads standard input (a pipe); --tracks - writes the rows to standard\n"
      "output tick by tick. Sensors: --sensor WxH or davis346, davis240, dvs128, vga, gen4.\n");
}

}  // namespace
}  // namespace pltrack::cli

int main(int argc, char** argv) {
  using namespace pltrack::cli;
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h" || std::string(argv[1]) == "help") {
    print_help();
    return argc < 2 ? 2 : 0;
  }
  if (std::string(argv[1]) == "--version" || std::string(argv[1]) == "version") {
    std::printf("%.*s\n", static_cast<int>(version_line().size()), version_line().data());
    return 0;
  }
  const std::string name = argv[1];
  for (const auto& c : kCommands) {
    if (name != c.name) continue;
    std::vector<std::string> rest(argv + 2, argv + argc);
    for (const auto& a : rest) {
      if (a == "--help" || a == "-h") {
        std::printf("usage: %s\n\n%s\n", c.usage, c.summary);
        if (const auto o = command_options(c.name); !o.empty()) {
          std::printf("\noptions:\n%.*s", static_cast<int>(o.size()), o.data());
        }
        return 0;
      }
    }
    try {
      Args args(std::move(rest));
      return c.run(args);
    } catch (const UsageError& e) {
      std::fprintf(stderr, "pltrack %s: %s\nusage: %s\n", c.name, e.what(), c.usage);
      return 2;
    } catch (const pltrack::io::InputError& e) {
      std::fprintf(stderr, "pltrack %s: error: %s\n", c.name, e.what());
      return 1;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "pltrack %s: error: %s\n", c.name, e.what());
      return 1;
    }
  }
  std::fprintf(stderr, "pltrack: unknown command \"%s\" (pltrack --help lists them)\n", name.c_str());
  return 2;
}
