// The simulation loop: steps small enough that nothing moves more than a
// fraction of a pixel, renders the pixels that can change, turns their log
// intensity changes into events, adds noise, and hands out sorted batches.
#pragma once

#include <cstdint>
#include <vector>

#include "core/batching.hpp"
#include "core/events.hpp"
#include "sim/noise.hpp"
#include "sim/pixel_array.hpp"
#include "sim/scene.hpp"

namespace pltrack::sim {

struct StepModel {
  double max_step_px = 0.2;    // nothing moves more than this per step
  Micros max_step_us = 5000;   // and no step is longer than this
};

struct SensorSettings {
  PixelModel pixel;
  NoiseModel noise;
  StepModel step;
};

// Receives the events in time order (ties: by y, x, polarity), in batches.
class EventSink {
 public:
  virtual ~EventSink() = default;
  virtual void consume(const EventBatch& batch) = 0;
};

struct SimStats {
  std::uint64_t events = 0;
  std::uint64_t on_events = 0;
  std::uint64_t noise_events = 0;     // background activity and hot pixels
  std::uint64_t refractory_drops = 0;
  std::uint64_t steps = 0;
  std::uint64_t pixel_updates = 0;    // pixel evaluations, the main cost
};

// Simulates [0, duration_us) and feeds `sink`. Deterministic: the same
// scene, settings and seed give the same events.
SimStats simulate(const Scene& scene, const SensorSettings& settings, std::uint64_t seed, Micros duration_us,
                  EventSink& sink, std::size_t batch_size = kDefaultReadChunk);

// A sink that keeps everything (tests, small runs).
class CollectSink final : public EventSink {
 public:
  void consume(const EventBatch& batch) override {
    for (std::size_t i = 0; i < batch.size(); ++i) events.push_back(batch[i]);
  }
  std::vector<Event> events;
};

}  // namespace pltrack::sim
