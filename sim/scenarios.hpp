// The built-in scenarios: each has named parameters (defaults, help) and
// builds a scene, a camera motion and sensor settings from them.
//
//   powerline-flight  3 near-parallel power lines across the frame, flight
//                     with moves, slow turns and pauses (60 s)
//   rope-yaw          one rope, fast yaw oscillation (10 s)
//   parallel-pass     flight almost parallel to the lines: few events (20 s)
//   texture-clutter   2 lines over moving textured ground: spurious lines (10 s)
//   dense-64          64 line segments (80-160 px), for throughput and scaling (5 s)
//   reversal          3 lines moving to and fro, sharp reversals (20 s)
//   fast-turn         3 lines under a sharply reversing roll (20 s)
//   hover             3 cables 1.5-9 px wide near the centre, oscillating
//                     across them (the paper's closed loop, 20 s)
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sim/sim_params.hpp"
#include "sim/simulator.hpp"

namespace pltrack::sim {

struct ScenarioInfo {
  std::string name;
  std::string summary;
};

const std::vector<ScenarioInfo>& scenario_list();

// Defaults of a scenario: its own parameters and the common sensor ones.
// Throws std::invalid_argument for an unknown scenario name.
SimParams scenario_params(const std::string& scenario);

struct Scenario {
  Scene scene;
  SensorSettings sensor;
  Micros duration_us = 0;
  Micros truth_interval_us = 1000;
  double visible_min_px = 20;
  // Lines at least this wide have one true line per edge (truth.hpp).
  double edge_truth_min_px = kInfinite;
};

// Throws std::invalid_argument for an unknown scenario or a parameter out of range.
Scenario build_scenario(const std::string& scenario, const SimParams& params, SensorSize sensor, std::uint64_t seed);

}  // namespace pltrack::sim
