#include "sim/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>

#include "sim/renderer.hpp"

namespace pltrack::sim {

SimStats simulate(const Scene& scene, const SensorSettings& settings, std::uint64_t seed, Micros duration_us,
                  EventSink& sink, std::size_t batch_size) {
  if (duration_us <= 0) throw std::invalid_argument("simulation duration must be > 0");
  if (!(settings.step.max_step_px > 0) || settings.step.max_step_us < 1) {
    throw std::invalid_argument("step limits must be > 0");
  }
  Renderer renderer(scene);
  std::vector<double> image;
  renderer.render_all(0.0, image);
  PixelArray pixels(scene.sensor, settings.pixel, seed, image);
  NoiseSource noise(scene.sensor, settings.noise, seed);

  SimStats stats;
  std::vector<std::uint32_t> changed;
  std::vector<double> values;
  std::vector<Event> step_events;
  EventBatch batch;
  batch.reserve(batch_size + 4096);
  Micros t0 = 0;
  while (t0 < duration_us) {
    // Step length: as long as allowed, shortened so that nothing moves more
    // than max_step_px (motion is smooth, so the linear estimate is close).
    Micros dt = std::min<Micros>(settings.step.max_step_us, duration_us - t0);
    const double disp = renderer.max_displacement(t0 * 1e-6, (t0 + dt) * 1e-6);
    if (disp > settings.step.max_step_px) {
      dt = std::max<Micros>(1, static_cast<Micros>(std::floor(static_cast<double>(dt) * settings.step.max_step_px / disp)));
    }
    const Micros t1 = t0 + dt;
    renderer.render_changes(t0 * 1e-6, t1 * 1e-6, changed, values);
    step_events.clear();
    for (std::size_t k = 0; k < changed.size(); ++k) pixels.update(changed[k], values[k], t0, t1, step_events);
    const std::size_t signal = step_events.size();
    noise.generate_until(t1, step_events);
    stats.noise_events += step_events.size() - signal;
    std::sort(step_events.begin(), step_events.end(), [](const Event& a, const Event& b) {
      return std::tie(a.t, a.y, a.x, a.p) < std::tie(b.t, b.y, b.x, b.p);
    });
    for (const Event& e : step_events) {
      batch.push_back(e);
      stats.on_events += e.p;
    }
    stats.events += step_events.size();
    stats.pixel_updates += changed.size();
    ++stats.steps;
    if (batch.size() >= batch_size) {
      sink.consume(batch);
      batch.clear();
    }
    t0 = t1;
  }
  if (!batch.empty()) sink.consume(batch);
  stats.refractory_drops = pixels.refractory_drops();
  return stats;
}

}  // namespace pltrack::sim
