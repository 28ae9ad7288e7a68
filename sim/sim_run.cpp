#include "sim/sim_run.hpp"

#include <stdexcept>

#include "io/json.hpp"
#include "io/writer.hpp"
#include "sim/truth.hpp"

namespace pltrack::sim {

namespace {

class WriterSink final : public EventSink {
 public:
  WriterSink(io::EventWriter& w, const SimRunOptions& o, Micros duration) : w_(w), o_(o), duration_(duration) {}
  void consume(const EventBatch& batch) override {
    w_.write(batch);
    events_ += batch.size();
    if (o_.progress && !batch.empty() && duration_ > 0) {
      o_.progress(events_, static_cast<double>(batch.t.back()) / static_cast<double>(duration_));
    }
  }

 private:
  io::EventWriter& w_;
  const SimRunOptions& o_;
  Micros duration_;
  std::uint64_t events_ = 0;
};

}  // namespace

SimRunResult simulate_files(const SimRunOptions& o) {
  if (o.events_path.empty()) throw std::invalid_argument("no event output path");
  SimParams params = scenario_params(o.scenario);
  for (const auto& [name, value] : o.sets) params.set(name, value);
  if (o.duration_s) params.set("duration_s", *o.duration_s);
  const Scenario s = build_scenario(o.scenario, params, o.sensor, o.seed);

  SimRunResult r;
  r.duration_us = s.duration_us;
  auto writer = io::open_writer(o.events_path, o.sensor);
  WriterSink sink(*writer, o, s.duration_us);
  r.stats = simulate(s.scene, s.sensor, o.seed, s.duration_us, sink);
  writer->finish();
  if (!o.truth_path.empty()) {
    r.truth_rows = write_truth_csv(s.scene, s.duration_us, s.truth_interval_us, s.visible_min_px, o.truth_path,
                                  s.edge_truth_min_px);
  }

  io::JsonObject p;
  for (const SimParam& q : params.all()) p.add(q.name, q.value, 6);
  io::JsonObject j;
  j.add("scenario", o.scenario)
      .add("seed", o.seed)
      .add("width", o.sensor.width)
      .add("height", o.sensor.height)
      .add("duration_s", static_cast<double>(s.duration_us) * 1e-6, 6)
      .add("lines", static_cast<std::uint64_t>(s.scene.lines.size()))
      .add("events", r.stats.events)
      .add("on_events", r.stats.on_events)
      .add("noise_events", r.stats.noise_events)
      .add("refractory_drops", r.stats.refractory_drops)
      .add("events_per_s", static_cast<double>(r.stats.events) / (static_cast<double>(s.duration_us) * 1e-6), 1)
      .add("steps", r.stats.steps)
      .add("pixel_updates", r.stats.pixel_updates)
      .add("truth_rows", r.truth_rows)
      .add("events_file", o.events_path)
      .add("truth_file", o.truth_path)
      .raw("params", p.str());
  r.summary_json = j.str();
  return r;
}

}  // namespace pltrack::sim
