// One simulation run to files: what `pltrack simulate` does, callable from
// C++ (tests, scripts). Events stream through io::open_writer in batches;
// the ground truth goes to a CSV.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sim/scenarios.hpp"

namespace pltrack::sim {

struct SimRunOptions {
  std::string scenario = "powerline-flight";
  std::uint64_t seed = 1;
  std::optional<double> duration_s;  // overrides the scenario's duration_s
  SensorSize sensor;                 // default DAVIS346
  std::vector<std::pair<std::string, std::string>> sets;  // --set name=value, in order
  std::string events_path;           // .bin or .txt (required)
  std::string truth_path;            // empty: not written
  // Called after every simulated batch: events so far, fraction of the duration done.
  std::function<void(std::uint64_t events, double fraction)> progress;
};

struct SimRunResult {
  SimStats stats;
  std::uint64_t truth_rows = 0;
  Micros duration_us = 0;
  std::string summary_json;  // one JSON object: scenario, seed, figures, parameters
};

// Throws std::invalid_argument for bad options, std::runtime_error for I/O.
SimRunResult simulate_files(const SimRunOptions& options);

}  // namespace pltrack::sim
