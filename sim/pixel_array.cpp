#include "sim/pixel_array.hpp"

#include <algorithm>
#include <stdexcept>

#include "sim/random.hpp"

namespace pltrack::sim {

PixelArray::PixelArray(SensorSize sensor, const PixelModel& model, std::uint64_t seed, const std::vector<double>& initial)
    : width_(sensor.width), refractory_us_(model.refractory_us) {
  const auto n = static_cast<std::size_t>(sensor.width) * static_cast<std::size_t>(sensor.height);
  if (initial.size() != n) throw std::invalid_argument("PixelArray: initial image has the wrong size");
  level_ = initial;
  ref_.resize(n);
  on_.resize(n);
  off_.resize(n);
  last_event_.assign(n, kNever);
  for (std::size_t i = 0; i < n; ++i) {
    on_[i] = std::max(model.threshold_min, model.threshold_on + model.threshold_sigma * normal_from(seed, Stream::ThresholdOn, i));
    off_[i] = std::max(model.threshold_min, model.threshold_off + model.threshold_sigma * normal_from(seed, Stream::ThresholdOff, i));
    // level - ref uniform in (-off, on): the next event needs a partial change.
    const double u = unit_double(hash_u64(seed, Stream::InitialLevel, i));
    ref_[i] = initial[i] - on_[i] + u * (on_[i] + off_[i]);
  }
}

void PixelArray::update(std::uint32_t pixel, double value, Micros t0, Micros t1, std::vector<Event>& out) {
  const double l0 = level_[pixel];
  level_[pixel] = value;
  const double dl = value - l0;
  if (dl == 0) return;
  double ref = ref_[pixel];
  const double span = static_cast<double>(t1 - t0);
  const auto x = static_cast<std::uint16_t>(pixel % static_cast<std::uint32_t>(width_));
  const auto y = static_cast<std::uint16_t>(pixel / static_cast<std::uint32_t>(width_));
  auto emit = [&](double level, std::uint8_t p) {
    // The crossing time of `level`, interpolated linearly inside the step.
    const double frac = (level - l0) / dl;
    Micros t = t0 + static_cast<Micros>(std::floor(frac * span));
    t = std::clamp<Micros>(t, t0, t1 - 1);
    if (t - last_event_[pixel] < refractory_us_) {
      ++refractory_drops_;  // the pixel is still resetting: the change is lost
      return;
    }
    last_event_[pixel] = t;
    out.push_back(Event{t, x, y, p});
  };
  if (dl > 0) {
    const double c = on_[pixel];
    while (value - ref >= c) {
      ref += c;
      emit(ref, 1);
    }
  } else {
    const double c = off_[pixel];
    while (ref - value >= c) {
      ref -= c;
      emit(ref, 0);
    }
  }
  ref_[pixel] = ref;
}

}  // namespace pltrack::sim
