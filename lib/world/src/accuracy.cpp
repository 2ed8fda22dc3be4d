#include "gaitgen/world/accuracy.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace gaitgen::world {

namespace {

/// Distances below this are compared as if they were this long, m: a walk that barely moves has
/// no meaningful relative error.
constexpr double kMinDistanceScale = 0.1;

struct FieldSetter {
  const char* name;
  void (*set)(WorldParams&, double);
  const char* expected;
  bool (*valid)(double);
};

const std::array<FieldSetter, 17>& Fields() {
  static const std::array<FieldSetter, 17> fields{{
      {"physics_step_s", [](WorldParams& w, double v) { w.physics_step_s = v; }, "in (0, 0.05]",
       [](double v) { return v > 0.0 && v <= 0.05; }},
      {"solver_iterations", [](WorldParams& w, double v) { w.solver_iterations = static_cast<int>(v); },
       "an integer in [1, 1000]", [](double v) { return v >= 1.0 && v <= 1000.0 && v == std::floor(v); }},
      {"merge_fixed_links", [](WorldParams& w, double v) { w.merge_fixed_links = v != 0.0; }, "0 or 1",
       [](double v) { return v == 0.0 || v == 1.0; }},
      {"warm_start_servos", [](WorldParams& w, double v) { w.warm_start_servos = v != 0.0; }, "0 or 1",
       [](double v) { return v == 0.0 || v == 1.0; }},
      {"one_sided_servo_rows", [](WorldParams& w, double v) { w.one_sided_servo_rows = v != 0.0; }, "0 or 1",
       [](double v) { return v == 0.0 || v == 1.0; }},
      {"joint_space_servo_response", [](WorldParams& w, double v) { w.joint_space_servo_response = v != 0.0; }, "0 or 1",
       [](double v) { return v == 0.0 || v == 1.0; }},
      {"joint_space_contact_response", [](WorldParams& w, double v) { w.joint_space_contact_response = v != 0.0; }, "0 or 1",
       [](double v) { return v == 0.0 || v == 1.0; }},
      {"compact_solver_rows", [](WorldParams& w, double v) { w.compact_solver_rows = v != 0.0; }, "0 or 1",
       [](double v) { return v == 0.0 || v == 1.0; }},
      {"skip_distant_ground_pairs", [](WorldParams& w, double v) { w.skip_distant_ground_pairs = v != 0.0; }, "0 or 1",
       [](double v) { return v == 0.0 || v == 1.0; }},
      {"solver_residual_threshold", [](WorldParams& w, double v) { w.solver_residual_threshold = v; }, ">= 0",
       [](double v) { return v >= 0.0; }},
      {"warm_start_factor", [](WorldParams& w, double v) { w.warm_start_factor = v; }, "in [0, 1]",
       [](double v) { return v >= 0.0 && v <= 1.0; }},
      {"contact_erp", [](WorldParams& w, double v) { w.contact_erp = v; }, "in (0, 1]",
       [](double v) { return v > 0.0 && v <= 1.0; }},
      {"contact_cfm", [](WorldParams& w, double v) { w.contact_cfm = v; }, ">= 0", [](double v) { return v >= 0.0; }},
      {"gyroscopic_term", [](WorldParams& w, double v) { w.gyroscopic_term = v != 0.0; }, "0 or 1",
       [](double v) { return v == 0.0 || v == 1.0; }},
      // Not solver settings: a change of these at the level of rounding (say a relative 1e-6) is
      // the control for chaos, how many walks flip when nothing but the last digits change.
      {"gravity_mps2", [](WorldParams& w, double v) { w.gravity_mps2 = v; }, "> 0", [](double v) { return v > 0.0; }},
      {"ground_friction", [](WorldParams& w, double v) { w.ground_friction = v; }, "> 0", [](double v) { return v > 0.0; }},
      {"servo_time_constant_s", [](WorldParams& w, double v) { w.servo_time_constant_s = v; }, "in (0, 1]",
       [](double v) { return v > 0.0 && v <= 1.0; }},
  }};
  return fields;
}

/// Running minimum and maximum.
struct Range {
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  void Add(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  double Width() const { return hi >= lo ? hi - lo : 0.0; }
};

double Relative(double candidate, double reference) {
  return (candidate - reference) / std::max(std::abs(reference), kMinDistanceScale);
}

}  // namespace

WorldSetting ReferenceSetting() {
  // Every physics field written out, so that a change of the world's defaults cannot move the
  // reference: a 4x finer step and 4x the iterations, the solver otherwise as converged as it gets.
  WorldSetting s{"reference", WorldParams{}};
  s.world.physics_step_s = 0.0025;
  s.world.solver_iterations = 40;
  s.world.merge_fixed_links = true;
  s.world.warm_start_servos = true;
  s.world.solver_residual_threshold = 0.0;
  s.world.warm_start_factor = 0.85;
  s.world.one_sided_servo_rows = true;
  s.world.joint_space_servo_response = false;
  s.world.joint_space_contact_response = false;
  s.world.compact_solver_rows = false;
  s.world.skip_distant_ground_pairs = false;
  s.world.contact_erp = 0.2;
  s.world.contact_cfm = 0.0;
  s.world.gyroscopic_term = true;
  return s;
}

WorldSetting DefaultSetting() { return {"default", WorldParams{}}; }

WorldSetting BeforeSetting() {
  WorldSetting s{"before", WorldParams{}};
  s.world.physics_step_s = 0.01;
  s.world.solver_iterations = 10;
  s.world.merge_fixed_links = false;
  s.world.warm_start_servos = false;
  s.world.solver_residual_threshold = 0.0;
  s.world.warm_start_factor = 0.85;
  s.world.one_sided_servo_rows = false;
  s.world.joint_space_servo_response = false;
  s.world.joint_space_contact_response = false;
  s.world.compact_solver_rows = false;
  s.world.skip_distant_ground_pairs = false;
  s.world.contact_erp = 0.2;
  s.world.contact_cfm = 0.0;
  s.world.gyroscopic_term = true;
  return s;
}

const std::vector<std::string>& WorldFieldNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const FieldSetter& f : Fields()) n.emplace_back(f.name);
    return n;
  }();
  return names;
}

void SetWorldField(WorldParams& world, const std::string& key, double value) {
  for (const FieldSetter& f : Fields()) {
    if (key != f.name) continue;
    if (!std::isfinite(value) || !f.valid(value))
      throw std::invalid_argument(fmt::format("world setting {} = {} is invalid; expected {}", key, value, f.expected));
    f.set(world, value);
    return;
  }
  throw std::invalid_argument(
      fmt::format("world setting '{}' is unknown; expected one of {}", key, fmt::join(WorldFieldNames(), ", ")));
}

AccuracyWalk MeasureAccuracyWalk(CpgKind cpg, Gait gait, std::uint64_t seed, double duration_s, const WorldParams& world) {
  WalkConfig config = MakeWalkConfig(cpg, gait, seed);
  // The controller is held fixed at the plain preset, the one every setting of the README's
  // accuracy table was measured with: the check compares worlds, and the same controller on every
  // side keeps those figures comparable across the change of the default preset (2026-12-24).
  config.controller = WalkControllerConfig(cpg, gait, Preset::kPlain);
  config.duration_s = duration_s;
  config.world = world;
  Walker walker(config);
  AccuracyWalk a;
  a.cpg = cpg;
  a.gait = gait;
  a.seed = seed;
  const double h = world.physics_step_s, transient = world.monitor.transient_s;
  const long steps = std::lround(duration_s / h);
  Range height, roll, pitch;
  std::uint8_t waiting = 0;  // bit i: leg i triggered, its foot has not left the ground yet
  for (long k = 0; k < steps && !walker.diverged(); ++k) {
    walker.Step();
    const double t = walker.time();
    waiting = static_cast<std::uint8_t>(waiting | walker.triggers());
    const std::uint8_t left = static_cast<std::uint8_t>(waiting & ~walker.contacts());
    for (int i = 0; i < kLegs; ++i)
      if (((left >> i) & 1u) != 0u) a.lift_off_s[static_cast<std::size_t>(i)].push_back(t);
    waiting = static_cast<std::uint8_t>(waiting & ~left);
    if (t > transient) {
      const BodyState b = walker.body();
      height.Add(b.position.z());
      roll.Add(b.roll);
      pitch.Add(b.pitch);
    }
  }
  const WalkMeasures m = walker.Measures();
  a.distance_m = m.distance_m;
  a.mean_speed_mps = m.mean_speed_mps;
  a.duty_factor = m.duty_factor;
  a.body_height_m = m.body_height_m;
  a.height_range_m = height.Width();
  a.roll_range_rad = roll.Width();
  a.pitch_range_rad = pitch.Width();
  a.icr_violations = m.icr_violations.Total();
  a.fell = m.fell;
  a.diverged = m.diverged;
  a.wall_per_step_s = steps > 0 ? m.wall_time_s / static_cast<double>(steps) : 0.0;
  return a;
}

AccuracyDifference Compare(const AccuracyWalk& candidate, const AccuracyWalk& reference) {
  AccuracyDifference d;
  d.distance_rel = Relative(candidate.distance_m, reference.distance_m);
  for (std::size_t i = 0; i < kLegs; ++i) {
    const double diff = std::abs(candidate.duty_factor[i] - reference.duty_factor[i]);
    d.duty_abs = std::isnan(diff) ? std::numeric_limits<double>::infinity() : std::max(d.duty_abs, diff);
  }
  d.height_abs_m = std::abs(candidate.body_height_m - reference.body_height_m);
  d.height_range_abs_m = std::abs(candidate.height_range_m - reference.height_range_m);
  d.roll_range_abs_rad = std::abs(candidate.roll_range_rad - reference.roll_range_rad);
  d.pitch_range_abs_rad = std::abs(candidate.pitch_range_rad - reference.pitch_range_rad);
  d.new_icr = candidate.icr_violations - reference.icr_violations;
  d.new_fall = (candidate.fell || candidate.diverged) && !(reference.fell || reference.diverged);
  double sum = 0.0;
  for (std::size_t i = 0; i < kLegs; ++i) {
    const std::vector<double>& c = candidate.lift_off_s[i];
    const std::vector<double>& r = reference.lift_off_s[i];
    const std::size_t n = std::min(c.size(), r.size());
    for (std::size_t k = 0; k < n; ++k) {
      const double e = std::abs(c[k] - r[k]);
      sum += e;
      d.lift_off_max_abs_s = std::max(d.lift_off_max_abs_s, e);
    }
    d.lift_offs_matched += static_cast<long>(n);
  }
  d.lift_off_mean_abs_s = d.lift_offs_matched > 0 ? sum / static_cast<double>(d.lift_offs_matched) : 0.0;
  return d;
}

bool WithinTolerances(const AccuracyDifference& d, const AccuracyTolerances& tol, std::string* why) {
  const auto fail = [why](std::string text) {
    if (why != nullptr) *why = std::move(text);
    return false;
  };
  // Written as !(x <= bound) so that NaN fails.
  if (!(std::abs(d.distance_rel) <= tol.distance_rel))
    return fail(fmt::format("distance differs by {:.1f}% (bound {:.1f}%)", 100.0 * d.distance_rel, 100.0 * tol.distance_rel));
  if (!(d.duty_abs <= tol.duty_abs))
    return fail(fmt::format("duty factor differs by {:.4f} (bound {})", d.duty_abs, tol.duty_abs));
  if (!(d.height_abs_m <= tol.height_abs_m))
    return fail(fmt::format("body height differs by {:.2f} mm (bound {} mm)", 1e3 * d.height_abs_m, 1e3 * tol.height_abs_m));
  if (!(d.roll_range_abs_rad <= tol.tilt_range_abs_rad))
    return fail(fmt::format("roll range differs by {:.4f} rad (bound {})", d.roll_range_abs_rad, tol.tilt_range_abs_rad));
  if (!(d.pitch_range_abs_rad <= tol.tilt_range_abs_rad))
    return fail(fmt::format("pitch range differs by {:.4f} rad (bound {})", d.pitch_range_abs_rad, tol.tilt_range_abs_rad));
  if (d.new_icr > 0) return fail(fmt::format("{} ICR violations more than the reference", d.new_icr));
  if (d.new_fall) return fail("fell or diverged where the reference did not");
  if (!(d.lift_off_mean_abs_s <= tol.lift_off_mean_abs_s))
    return fail(fmt::format("lift-off times differ by {:.1f} ms on average (bound {} ms)", 1e3 * d.lift_off_mean_abs_s,
                            1e3 * tol.lift_off_mean_abs_s));
  return true;
}

std::vector<AccuracyCase> AccuracyCases(const std::vector<std::uint64_t>& seeds) {
  std::vector<AccuracyCase> cases;
  for (CpgKind cpg : {CpgKind::kMatsuoka, CpgKind::kVanDerPol, CpgKind::kCoupledMatsuoka})
    for (Gait gait : {Gait::kTripod, Gait::kTransition, Gait::kWave})
      for (std::uint64_t seed : seeds) cases.push_back({cpg, gait, seed});
  return cases;
}

}  // namespace gaitgen::world
