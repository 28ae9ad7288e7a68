#include "sim/scenarios.hpp"

#include <cmath>
#include <stdexcept>

#include "sim/flight_plan.hpp"
#include "sim/random.hpp"

namespace pltrack::sim {

namespace {

constexpr double kDeg = M_PI / 180.0;

void declare_common(SimParams& p, double duration_s) {
  p.declare("duration_s", duration_s, "simulated time, s (--duration sets it too)");
  p.declare("threshold", 0.25, "mean contrast threshold (ON and OFF), log-intensity units");
  p.declare("threshold_sigma", 0.03, "per-pixel threshold mismatch (standard deviation)");
  p.declare("refractory_us", 100, "refractory period of a pixel after an event, us");
  p.declare("noise_rate", 0.1, "background activity, events per pixel per second");
  p.declare("hot_pixels", 4, "number of hot pixels");
  p.declare("hot_rate", 50, "event rate of each hot pixel, events/s");
  p.declare("psf_px", 1.0, "width of a pixel's footprint (box), px: 1 = sharp optics, more = blur");
  p.declare("sky_gradient", 0.3, "sky brightness gradient top to bottom, log units");
  p.declare("sky_clouds", 0.03, "contrast of the static clouds, log units");
  p.declare("max_step_px", 0.2, "largest image motion per simulation step, px");
  p.declare("max_step_us", 5000, "longest simulation step, us");
  p.declare("truth_interval_us", 1000, "ground-truth sampling interval, us");
  p.declare("visible_min_px", 20, "a true line counts as visible when at least this long in the image, px");
}

void declare_lines(SimParams& p, int lines, double spacing, double angle, double spread, double width,
                   double contrast) {
  p.declare("lines", lines, "number of lines");
  p.declare("spacing_px", spacing, "distance between neighbouring lines at the rest pose, px");
  p.declare("angle_deg", angle, "image angle of the lines at the rest pose, deg (x right, y down)");
  p.declare("angle_spread_deg", spread, "angle difference between neighbouring lines (near-parallel), deg");
  p.declare("width_px", width, "line width, px (each line varies by up to +-15%)");
  p.declare("contrast", contrast, "fraction of the sky's light a line blocks (0..1): dark lines");
  p.declare("parallax_spread", 0.08, "parallax difference between neighbouring lines (different depths)");
}

void declare_moves(SimParams& p, double speed, double range, double pause_prob, double roll_deg) {
  p.declare("speed_px_s", speed, "peak image speed of a camera move across the lines, px/s");
  p.declare("range_px", range, "largest camera excursion across the lines from the centre, px");
  p.declare("move_min_px", 40, "shortest move, px");
  p.declare("pause_prob", pause_prob, "probability that a move ends in a pause (else the camera turns at once)");
  p.declare("pause_min_s", 0.3, "shortest pause, s");
  p.declare("pause_max_s", 0.8, "longest pause, s (the tracker keeps hibernated lines for 1 s)");
  p.declare("roll_deg", roll_deg, "largest camera roll, deg (changes during moves only)");
}

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("simulation parameter out of range: " + what);
}

// The sensor settings and the common parts of every scenario.
Scenario common(const SimParams& p, SensorSize sensor) {
  Scenario s;
  s.scene.sensor = sensor;
  const double th = p.get("threshold");
  require(th > 0, "threshold > 0");
  require(p.get("threshold_sigma") >= 0, "threshold_sigma >= 0");
  require(p.get("refractory_us") >= 0, "refractory_us >= 0");
  require(p.get("noise_rate") >= 0, "noise_rate >= 0");
  require(p.get_int("hot_pixels") >= 0, "hot_pixels >= 0");
  require(p.get("hot_rate") >= 0, "hot_rate >= 0");
  require(p.get("psf_px") >= 0.1, "psf_px >= 0.1");
  require(p.get("max_step_px") > 0, "max_step_px > 0");
  require(p.get("max_step_us") >= 1, "max_step_us >= 1");
  require(p.get("truth_interval_us") >= 1, "truth_interval_us >= 1");
  require(p.get("duration_s") > 0 && p.get("duration_s") <= 1e6, "0 < duration_s <= 1e6");
  s.sensor.pixel.threshold_on = th;
  s.sensor.pixel.threshold_off = th;
  s.sensor.pixel.threshold_sigma = p.get("threshold_sigma");
  s.sensor.pixel.threshold_min = std::min(0.05, th);
  s.sensor.pixel.refractory_us = static_cast<Micros>(std::llround(p.get("refractory_us")));
  s.sensor.noise.rate_hz = p.get("noise_rate");
  s.sensor.noise.hot_pixels = p.get_int("hot_pixels");
  s.sensor.noise.hot_rate_hz = p.get("hot_rate");
  s.sensor.step.max_step_px = p.get("max_step_px");
  s.sensor.step.max_step_us = static_cast<Micros>(std::llround(p.get("max_step_us")));
  s.scene.psf_px = p.get("psf_px");
  s.scene.background.sky_gradient = p.get("sky_gradient");
  s.scene.background.sky_clouds = p.get("sky_clouds");
  s.duration_us = static_cast<Micros>(std::llround(p.get("duration_s") * 1e6));
  s.truth_interval_us = static_cast<Micros>(std::llround(p.get("truth_interval_us")));
  s.visible_min_px = p.get("visible_min_px");
  return s;
}

// n lines across the whole frame, `spacing_px` apart along the normal of
// `angle` around the image centre, neighbours `spread` (rad) apart in angle
// and `parallax_spread` in parallax; line i gets width(i). Returns that
// normal (the axis of camera moves).
template <class Width>
Vec2 place_lines(Scenario& s, const SimParams& p, int n, double angle, double spread, double contrast, Width width) {
  const Vec2 normal{-std::sin(angle), std::cos(angle)};
  for (int i = 0; i < n; ++i) {
    const double k = i - (n - 1) / 2.0;
    LineSpec l;
    l.point = s.scene.centre() + normal * (k * p.get("spacing_px"));
    l.angle = angle + k * spread;
    l.width_px = width(i);
    l.contrast = contrast;
    l.parallax = 1.0 + k * p.get("parallax_spread");
    require(l.parallax > 0, "parallax_spread small enough that every parallax is > 0");
    s.scene.lines.push_back(l);
  }
  return normal;
}

// Near-parallel lines (declare_lines' parameters); each width varies by
// up to +-15 %.
Vec2 add_parallel_lines(Scenario& s, const SimParams& p, Rng& rng) {
  const int n = p.get_int("lines");
  require(n >= 1 && n <= 1000, "1 <= lines <= 1000");
  const double width = p.get("width_px"), contrast = p.get("contrast");
  require(width > 0, "width_px > 0");
  require(contrast >= 0 && contrast < 1, "0 <= contrast < 1");
  return place_lines(s, p, n, p.get("angle_deg") * kDeg, p.get("angle_spread_deg") * kDeg, contrast,
                     [&](int) { return width * rng.uniform(0.85, 1.15); });
}

MovePlan move_plan(const SimParams& p) {
  MovePlan m;
  m.duration_s = p.get("duration_s");
  m.range_px = p.get("range_px");
  m.speed_px_s = p.get("speed_px_s");
  m.move_min_px = p.get("move_min_px");
  m.pause_prob = p.get("pause_prob");
  m.pause_min_s = p.get("pause_min_s");
  m.pause_max_s = p.get("pause_max_s");
  m.roll_rad = p.get("roll_deg") * kDeg;
  require(m.pause_prob >= 0 && m.pause_prob <= 1, "0 <= pause_prob <= 1");
  require(m.pause_min_s >= 0 && m.pause_max_s >= m.pause_min_s, "0 <= pause_min_s <= pause_max_s");
  return m;
}

// Camera translation along `axis` by the planned position.
void apply_moves(Scenario& s, const PlannedMoves& moves, Vec2 axis) {
  s.scene.motion.tx = Curve();
  s.scene.motion.ty = Curve();
  for (const auto& k : moves.position.keys()) {
    s.scene.motion.tx.add(k.t, axis.x * k.value, axis.x * k.slope);
    s.scene.motion.ty.add(k.t, axis.y * k.value, axis.y * k.slope);
  }
  s.scene.motion.roll = moves.roll;
}

// A triangle wave for `curve`: from 0 at t = 0 at `speed` (per s) towards
// +amplitude, reversing at each extreme (amplitude varied by +-jitter per
// swing) within 2 * turn_s: linear between the turns, a Hermite bump (the
// two keys around each extreme carry opposite slopes) through them. Ends
// after `duration` s.
Curve triangle_wave(double amplitude, double speed, double turn_s, double jitter, double duration, Rng& rng) {
  require(amplitude > 0 && speed > 0 && turn_s > 0 && jitter >= 0 && jitter < 1,
          "amplitude > 0, speed > 0, turn >= 0, turn > 0, 0 <= jitter < 1");
  require(speed * turn_s < amplitude * (1 - jitter), "the turn shorter than a swing (speed * turn < amplitude)");
  Curve c;
  c.add(0, 0, speed);
  double sign = 1, t = 0, prev = 0;  // prev: |value| of the previous extreme (0: the start)
  while (t <= duration) {
    const double a = amplitude * rng.uniform(1 - jitter, 1 + jitter);
    t += (prev + a) / speed;  // a linear swing from -prev to +a (signs alternate)
    const double edge = sign * (a - speed * turn_s);
    c.add(t - turn_s, edge, sign * speed);
    c.add(t + turn_s, edge, -sign * speed);
    prev = a;
    sign = -sign;
  }
  return c;
}

// ---- powerline-flight
void declare_powerline(SimParams& p) {
  declare_lines(p, 3, 55, 20, 1.5, 2.0, 0.5);
  declare_moves(p, 80, 70, 0.5, 3);
}
void build_powerline(Scenario& s, const SimParams& p, Rng& rng, std::uint64_t) {
  const Vec2 axis = add_parallel_lines(s, p, rng);
  apply_moves(s, plan_moves(move_plan(p), rng), axis);
}

// ---- rope-yaw
void declare_rope(SimParams& p) {
  p.declare("angle_deg", 80, "image angle of the rope, deg");
  p.declare("width_px", 3.0, "rope width, px");
  p.declare("contrast", 0.55, "fraction of the sky's light the rope blocks");
  p.declare("amplitude_px", 60, "yaw oscillation: image shift amplitude, px");
  p.declare("frequency_hz", 1.5, "yaw oscillation frequency, Hz");
  p.declare("amplitude_jitter", 0.2, "relative random variation of each swing's amplitude and duration");
  p.declare("swing_deg", 3, "rope swing (angle oscillation) amplitude, deg");
  p.declare("swing_hz", 0.4, "rope swing frequency, Hz");
}
void build_rope(Scenario& s, const SimParams& p, Rng& rng, std::uint64_t) {
  const double amp = p.get("amplitude_px"), f = p.get("frequency_hz"), jit = p.get("amplitude_jitter");
  require(amp > 0 && f > 0 && jit >= 0 && jit < 1, "amplitude_px > 0, frequency_hz > 0, 0 <= amplitude_jitter < 1");
  LineSpec l;
  l.point = s.scene.centre();
  l.angle = p.get("angle_deg") * kDeg;
  l.width_px = p.get("width_px");
  l.contrast = p.get("contrast");
  require(l.width_px > 0 && l.contrast >= 0 && l.contrast < 1, "width_px > 0, 0 <= contrast < 1");
  s.scene.lines.push_back(l);
  // Yaw: the image shifts along x; extremes at every half period, where the
  // direction changes within a few tens of milliseconds.
  const double duration = p.get("duration_s");
  double t = 0, sign = 1;
  s.scene.motion.pan_x = Curve();
  s.scene.motion.pan_x.add(0, 0, 2 * M_PI * f * amp);
  t = 0.25 / f;
  while (true) {
    s.scene.motion.pan_x.add(t, sign * amp * rng.uniform(1 - jit, 1 + jit), 0);
    if (t > duration) break;
    t += 0.5 / f * rng.uniform(1 - jit, 1 + jit);
    sign = -sign;
  }
  const double swing = p.get("swing_deg") * kDeg, fs = p.get("swing_hz");
  require(fs > 0, "swing_hz > 0");
  s.scene.motion.roll = Curve();
  for (double ts = 0; ts <= duration + 1 / fs; ts += 0.05) {
    const double w = 2 * M_PI * fs;
    s.scene.motion.roll.add(ts, swing * std::sin(w * ts), swing * w * std::cos(w * ts));
  }
}

// ---- parallel-pass
void declare_parallel(SimParams& p) {
  declare_lines(p, 3, 55, 20, 1.5, 2.0, 0.5);
  p.declare("cross_speed_px_s", 4, "image speed across the lines (the flight is almost parallel to them), px/s");
  p.declare("roll_deg", 1, "camera roll wobble amplitude, deg");
  p.declare("roll_period_s", 7, "camera roll wobble period, s");
}
void build_parallel(Scenario& s, const SimParams& p, Rng& rng, std::uint64_t) {
  const Vec2 axis = add_parallel_lines(s, p, rng);
  const double duration = p.get("duration_s"), v = p.get("cross_speed_px_s");
  // Constant drift across the lines (travel along them is invisible).
  s.scene.motion.tx = Curve();
  s.scene.motion.ty = Curve();
  s.scene.motion.tx.add(0, -axis.x * v * duration / 2, axis.x * v);
  s.scene.motion.ty.add(0, -axis.y * v * duration / 2, axis.y * v);
  s.scene.motion.tx.add(duration, axis.x * v * duration / 2, axis.x * v);
  s.scene.motion.ty.add(duration, axis.y * v * duration / 2, axis.y * v);
  const double roll = p.get("roll_deg") * kDeg, period = p.get("roll_period_s");
  require(period > 0, "roll_period_s > 0");
  const double phase = rng.uniform(0, 2 * M_PI);
  s.scene.motion.roll = Curve();
  for (double ts = 0; ts <= duration + 0.1; ts += 0.05) {
    const double w = 2 * M_PI / period;
    s.scene.motion.roll.add(ts, roll * std::sin(w * ts + phase), roll * w * std::cos(w * ts + phase));
  }
}

// Textured ground (trees, fields) in the lower `texture_rows` of the image,
// moving with the camera at its own parallax: declared and built alike by
// every scenario that shows it.
void declare_ground(SimParams& p, double rows) {
  p.declare("texture_rows", rows, "fraction of the image (from the bottom) that shows textured ground");
  p.declare("texture_contrast", 0.3, "standard deviation of the ground texture, log units");
  p.declare("texture_feature_px", 16, "feature size of the ground texture, px");
  p.declare("texture_strokes", 1500, "dark strokes (twigs, edges) in the 1024 x 1024 px ground texture");
  p.declare("stroke_contrast", 0.5, "fraction of light a stroke blocks");
  p.declare("texture_parallax", 0.5, "parallax of the ground (smaller: farther than the lines)");
  p.declare("texture_offset", -0.7, "ground brightness relative to the sky, log units");
}
void add_ground(Scenario& s, const SimParams& p, std::uint64_t seed) {
  TextureSpec ts;
  ts.contrast = p.get("texture_contrast");
  ts.feature_px = p.get("texture_feature_px");
  ts.strokes = p.get_int("texture_strokes");
  ts.stroke_contrast = p.get("stroke_contrast");
  const double rows = p.get("texture_rows");
  require(rows >= 0 && rows <= 1, "0 <= texture_rows <= 1");
  require(ts.contrast >= 0 && ts.feature_px >= 2 && ts.strokes >= 0, "texture_contrast >= 0, feature >= 2, strokes >= 0");
  require(ts.stroke_contrast >= 0 && ts.stroke_contrast < 1, "0 <= stroke_contrast < 1");
  require(p.get("texture_parallax") > 0, "texture_parallax > 0");
  if (rows == 0) return;  // sky only
  s.scene.background.texture = std::make_shared<Texture>(ts, seed);
  s.scene.background.texture_parallax = p.get("texture_parallax");
  s.scene.background.texture_row = static_cast<int>(std::lround(s.scene.sensor.height * (1.0 - rows)));
  s.scene.background.texture_offset = p.get("texture_offset");
}

// ---- texture-clutter
void declare_texture(SimParams& p) {
  declare_lines(p, 2, 70, 10, 1.0, 2.0, 0.5);
  declare_moves(p, 80, 60, 0.0, 2);
  declare_ground(p, 0.55);
}
void build_texture(Scenario& s, const SimParams& p, Rng& rng, std::uint64_t seed) {
  const Vec2 axis = add_parallel_lines(s, p, rng);
  apply_moves(s, plan_moves(move_plan(p), rng), axis);
  add_ground(s, p, seed);
}

// ---- dense-64
void declare_dense(SimParams& p) {
  p.declare("lines", 64, "number of line segments");
  p.declare("length_min_px", 80, "shortest segment, px (the tracker initialises lines of 70 px and more)");
  p.declare("length_max_px", 160, "longest segment, px");
  p.declare("width_min_px", 1.5, "thinnest segment, px");
  p.declare("width_max_px", 3.0, "widest segment, px");
  p.declare("contrast", 0.5, "fraction of the sky's light a segment blocks");
  p.declare("speed_px_s", 60, "typical image speed of the camera wandering, px/s");
  p.declare("range_px", 30, "camera wandering range, px");
  p.declare("roll_deg", 8, "camera roll wandering range, deg");
}
void build_dense(Scenario& s, const SimParams& p, Rng& rng, std::uint64_t) {
  const SensorSize sensor = s.scene.sensor;
  const int n = p.get_int("lines");
  require(n >= 1 && n <= 100000, "1 <= lines <= 100000");
  const double lmin = p.get("length_min_px"), lmax = p.get("length_max_px");
  const double wmin = p.get("width_min_px"), wmax = p.get("width_max_px");
  require(lmin > 0 && lmax >= lmin && wmin > 0 && wmax >= wmin, "0 < length_min <= length_max, 0 < width_min <= width_max");
  for (int i = 0; i < n; ++i) {
    LineSpec l;
    l.point = {rng.uniform(0, sensor.width - 1.0), rng.uniform(0, sensor.height - 1.0)};
    l.angle = rng.uniform(-M_PI / 2, M_PI / 2);
    l.half_length = rng.uniform(lmin, lmax) / 2;
    l.width_px = rng.uniform(wmin, wmax);
    l.contrast = p.get("contrast");
    l.parallax = rng.uniform(0.8, 1.2);
    s.scene.lines.push_back(l);
  }
  const double d = p.get("duration_s"), range = p.get("range_px"), speed = p.get("speed_px_s");
  s.scene.motion.tx = plan_wander(d, range, speed, rng);
  s.scene.motion.ty = plan_wander(d, range, speed, rng);
  const double roll = p.get("roll_deg") * kDeg;
  s.scene.motion.roll = roll > 0 ? plan_wander(d, roll, roll * speed / range, rng) : Curve(0.0);
}

// ---- reversal
void declare_reversal(SimParams& p) {
  declare_lines(p, 3, 60, 20, 1.5, 2.0, 0.5);
  p.declare("parallax_spread", 0.35, "parallax difference between neighbouring lines: the lines move at different speeds");
  p.declare("speed_px_s", 180, "image speed across the lines at parallax 1 (the outer lines: 117 and 243 px/s), px/s");
  p.declare("range_px", 35, "excursion from the centre at parallax 1, px");
  p.declare("turn_ms", 10, "half the duration of each reversal, ms (sharp: the speed flips within 2 * turn_ms)");
  p.declare("amplitude_jitter", 0.15, "relative random variation of each swing's amplitude");
}
void build_reversal(Scenario& s, const SimParams& p, Rng& rng, std::uint64_t) {
  const Vec2 axis = add_parallel_lines(s, p, rng);
  const Curve wave = triangle_wave(p.get("range_px"), p.get("speed_px_s"), p.get("turn_ms") * 1e-3,
                                   p.get("amplitude_jitter"), p.get("duration_s"), rng);
  s.scene.motion.tx = Curve();
  s.scene.motion.ty = Curve();
  for (const auto& k : wave.keys()) {
    s.scene.motion.tx.add(k.t, axis.x * k.value, axis.x * k.slope);
    s.scene.motion.ty.add(k.t, axis.y * k.value, axis.y * k.slope);
  }
}

// ---- fast-turn
void declare_fast_turn(SimParams& p) {
  declare_lines(p, 3, 60, 20, 1.5, 2.0, 0.5);
  p.declare("turn_deg_s", 60, "camera roll rate, deg/s (the outer lines move at about 63 px/s)");
  p.declare("roll_deg", 12, "roll excursion from the rest pose, deg; the roll reverses sharply at each extreme");
  p.declare("turn_ms", 10, "half the duration of each roll reversal, ms");
  p.declare("amplitude_jitter", 0.15, "relative random variation of each roll swing's amplitude");
  p.declare("sway_px", 20, "sinusoidal translation across the lines on top of the roll, amplitude px");
  p.declare("sway_hz", 1, "frequency of that sway, Hz");
}
void build_fast_turn(Scenario& s, const SimParams& p, Rng& rng, std::uint64_t) {
  const Vec2 axis = add_parallel_lines(s, p, rng);
  s.scene.motion.roll = triangle_wave(p.get("roll_deg") * kDeg, p.get("turn_deg_s") * kDeg, p.get("turn_ms") * 1e-3,
                                      p.get("amplitude_jitter"), p.get("duration_s"), rng);
  const double amp = p.get("sway_px"), f = p.get("sway_hz");
  require(amp >= 0 && f > 0, "sway_px >= 0, sway_hz > 0");
  s.scene.motion.tx = Curve();
  s.scene.motion.ty = Curve();
  const double w = 2 * M_PI * f;
  for (double ts = 0; ts <= p.get("duration_s") + 0.1; ts += 0.02) {
    const double v = amp * std::sin(w * ts), dv = amp * w * std::cos(w * ts);
    s.scene.motion.tx.add(ts, axis.x * v, axis.x * dv);
    s.scene.motion.ty.add(ts, axis.y * v, axis.y * dv);
  }
}

// ---- hover
// The paper's closed loop: the drone holds a cable near the image centre and
// oscillates across it. Each swing draws its own amplitude and frequency;
// each extreme is a sharp reversal (the speed flips within 2 * turn_ms) or
// a smooth one (the speed falls to 0 along a cubic, like a sine).
void declare_hover(SimParams& p) {
  p.declare("cables", 3, "number of cables (parallel, around the image centre)");
  p.declare("spacing_px", 45, "distance between neighbouring cables, px");
  p.declare("angle_deg", 15, "image angle of the cables, deg");
  p.declare("cable_width_px", 0, "width of every cable, px (two edges this far apart); 0: a mix, the cables' "
                                 "widths spread evenly over 1.5-9 px");
  p.declare("contrast", 0.5, "fraction of the sky's light a cable blocks");
  p.declare("parallax_spread", 0.05, "parallax difference between neighbouring cables");
  p.declare("amplitude_min_px", 10, "smallest swing amplitude from the centre, px");
  p.declare("amplitude_max_px", 60, "largest swing amplitude from the centre, px");
  p.declare("frequency_min_hz", 0.3, "slowest oscillation, Hz (each swing is half a period)");
  p.declare("frequency_max_hz", 3, "fastest oscillation, Hz");
  p.declare("sharp_fraction", 0.5, "fraction of the reversals that are sharp (the rest are smooth)");
  p.declare("turn_ms", 10, "half the duration of a sharp reversal, ms");
  p.declare("edge_truth_min_px", 4, "a cable at least this wide has one true line per edge (at -+ width / 2); "
                                    "a thinner one is one true line (the tracker sees its edges as one line)");
  declare_ground(p, 0.0);
}
Curve hover_wave(const SimParams& p, Rng& rng) {
  const double amin = p.get("amplitude_min_px"), amax = p.get("amplitude_max_px");
  const double fmin = p.get("frequency_min_hz"), fmax = p.get("frequency_max_hz");
  const double sharp = p.get("sharp_fraction"), turn = p.get("turn_ms") * 1e-3, duration = p.get("duration_s");
  require(amin > 0 && amax >= amin, "0 < amplitude_min_px <= amplitude_max_px");
  require(fmin > 0 && fmax >= fmin, "0 < frequency_min_hz <= frequency_max_hz");
  require(sharp >= 0 && sharp <= 1 && turn > 0, "0 <= sharp_fraction <= 1, turn_ms > 0");
  // The extremes first (time, offset, sharp), alternating sides from -a0
  // at rest at t = 0, then the keys: a sharp extreme passes at the lower
  // of its two swings' mean speeds, so that no swing overshoots its ends
  // (a cubic with end slopes within its mean slope is monotone).
  struct Extreme {
    double t, offset;
    bool sharp;
  };
  std::vector<Extreme> ext{{0.0, -rng.uniform(amin, amax), false}};
  while (ext.back().t <= duration + 1.0 / fmin) {
    const Extreme& last = ext.back();
    const double half_period = 0.5 / rng.uniform(fmin, fmax);
    const double offset = (last.offset < 0 ? 1 : -1) * rng.uniform(amin, amax);
    ext.push_back({last.t + half_period, offset, rng.uniform(0, 1) < sharp});
  }
  Curve c;
  c.add(0, ext[0].offset, 0);
  for (std::size_t k = 1; k + 1 < ext.size(); ++k) {
    const Extreme& e = ext[k];
    if (!e.sharp) {
      c.add(e.t, e.offset, 0);
      continue;
    }
    const double v = std::min(std::fabs(e.offset - ext[k - 1].offset) / (e.t - ext[k - 1].t),
                              std::fabs(ext[k + 1].offset - e.offset) / (ext[k + 1].t - e.t));
    const double side = e.offset > 0 ? 1 : -1, a = std::fabs(e.offset);
    // At speed v into the extreme and out of it, within 2 h (the peak of
    // that cubic is at a); h shortened so that the turn stays a small part
    // of the swing.
    const double h = std::min(turn, 0.2 * a / v);
    c.add(e.t - h, side * (a - v * h / 2), side * v);
    c.add(e.t + h, side * (a - v * h / 2), -side * v);
  }
  return c;
}
void build_hover(Scenario& s, const SimParams& p, Rng& rng, std::uint64_t seed) {
  const int n = p.get_int("cables");
  require(n >= 1 && n <= 100, "1 <= cables <= 100");
  const double width = p.get("cable_width_px"), contrast = p.get("contrast");
  require(width >= 0 && width <= 50, "0 <= cable_width_px <= 50");
  require(contrast >= 0 && contrast < 1, "0 <= contrast < 1");
  require(p.get("edge_truth_min_px") > 0, "edge_truth_min_px > 0");
  const Vec2 normal = place_lines(s, p, n, p.get("angle_deg") * kDeg, 0.0, contrast, [&](int i) {
    return width > 0 ? width : (n == 1 ? 5.0 : 1.5 + 7.5 * i / (n - 1));
  });
  const Curve wave = hover_wave(p, rng);
  s.scene.motion.tx = Curve();
  s.scene.motion.ty = Curve();
  for (const auto& k : wave.keys()) {
    s.scene.motion.tx.add(k.t, normal.x * k.value, normal.x * k.slope);
    s.scene.motion.ty.add(k.t, normal.y * k.value, normal.y * k.slope);
  }
  s.edge_truth_min_px = p.get("edge_truth_min_px");
  add_ground(s, p, seed);
}

// A scenario: its own parameters (after the common ones) and what it adds to
// the common scene: lines, and the camera-motion curves it drives (the
// others stay still). `build` draws from the scene random stream in a fixed
// order, so a seed always gives the same scene.
struct Entry {
  ScenarioInfo info;
  double default_duration_s;
  void (*declare)(SimParams&);
  void (*build)(Scenario&, const SimParams&, Rng&, std::uint64_t seed);
};

const std::vector<Entry>& entries() {
  static const std::vector<Entry> e = {
      {{"powerline-flight", "3 near-parallel power lines across the frame; flight with moves, slow turns and pauses"},
       60, declare_powerline, build_powerline},
      {{"rope-yaw", "one rope, fast yaw oscillation: swift direction changes"}, 10, declare_rope, build_rope},
      {{"parallel-pass", "flight almost parallel to 3 lines: slow drift across them, few events"}, 20,
       declare_parallel, build_parallel},
      {{"texture-clutter", "2 lines over moving textured ground with twigs: the spurious-line case"}, 10,
       declare_texture, build_texture},
      {{"dense-64", "64 line segments (80-160 px), random angles, wandering camera: throughput and scaling"}, 5,
       declare_dense, build_dense},
      {{"reversal", "3 lines moving back and forth at 117-243 px/s with sharp reversals (20 ms): the motion model's worst case"},
       20, declare_reversal, build_reversal},
      {{"fast-turn", "3 lines under a camera roll that reverses sharply (60 deg/s) plus a 1 Hz sway"}, 20,
       declare_fast_turn, build_fast_turn},
      {{"hover", "3 cables 1.5-9 px wide held near the centre, oscillating across (10-60 px, 0.3-3 Hz), sharp and smooth reversals"},
       20, declare_hover, build_hover},
  };
  return e;
}

const Entry& entry(const std::string& name) {
  for (const Entry& e : entries()) {
    if (e.info.name == name) return e;
  }
  std::string known;
  for (const Entry& e : entries()) known += (known.empty() ? "" : ", ") + e.info.name;
  throw std::invalid_argument("unknown scenario \"" + name + "\" (known: " + known + ")");
}

}  // namespace

const std::vector<ScenarioInfo>& scenario_list() {
  static const std::vector<ScenarioInfo> list = [] {
    std::vector<ScenarioInfo> l;
    for (const Entry& e : entries()) l.push_back(e.info);
    return l;
  }();
  return list;
}

SimParams scenario_params(const std::string& scenario) {
  const Entry& e = entry(scenario);
  SimParams p;
  declare_common(p, e.default_duration_s);
  e.declare(p);
  return p;
}

Scenario build_scenario(const std::string& scenario, const SimParams& params, SensorSize sensor, std::uint64_t seed) {
  if (sensor.width < 1 || sensor.height < 1 || sensor.width > 65535 || sensor.height > 65535) {
    throw std::invalid_argument("bad sensor size");
  }
  const Entry& e = entry(scenario);
  Scenario s = common(params, sensor);
  s.scene.motion = CameraMotion{};  // still camera; the scenario drives its curves
  Rng rng(seed, Stream::Scene);
  e.build(s, params, rng, seed);
  return s;
}

}  // namespace pltrack::sim
