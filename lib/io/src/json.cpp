#include "gaitgen/io/json.hpp"

#include <chrono>
#include <cmath>
#include <limits>

#include "gaitgen/core/parameters.hpp"
#include "gaitgen/core/simd.hpp"

namespace gaitgen::io {

Json Number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

Json LegArray(const LegVector& v, int n_legs) {
  Json a = Json::array();
  for (int i = 0; i < n_legs && i < kMaxLegs; ++i) a.push_back(Number(v[i]));
  return a;
}

namespace {
Json VectorJson(const CpgVector& v, int dim) {
  Json a = Json::array();
  for (int k = 0; k < dim; ++k) a.push_back(Number(v[k]));
  return a;
}
// Indices of the robot's legs outside the pattern's mask.
Json LostLegs(const GaitPattern& g) {
  Json a = Json::array();
  for (int i = 0; i < g.n_legs; ++i)
    if (!HasLeg(g.active, i)) a.push_back(i);
  return a;
}
}  // namespace

Json LearnedJson(const ControllerSnapshot& s) {
  Json centers = Json::array();
  for (int i = 0; i < s.n_legs && i < kMaxLegs; ++i) centers.push_back(VectorJson(s.centers.col(i), s.dim));
  return Json{{"a", Number(s.a)},
              {"phases", LegArray(s.phases, s.n_legs)},
              {"centers", centers},
              {"pivot", VectorJson(s.pivot_center, s.dim)},
              {"epsilon", Number(s.epsilon)},
              {"s", Number(s.s)},
              {"pulses", s.pulses}};
}

Json MetricsJson(const LearningEvaluation& e) {
  return Json{{"period_measured", Number(e.period_measured)},
              {"frequency_error", Number(e.frequency_error)},
              {"order_error", Number(e.order_error)},
              {"timing_error", Number(e.timing_error)},
              {"min_peak_activation", Number(e.min_peak_activation)},
              {"peak_phases", LegArray(e.peak_phases, e.n_legs)},
              {"peak_heights", LegArray(e.peak_heights, e.n_legs)},
              {"lift_offs_per_period", LegArray(e.lift_offs_per_period, e.n_legs)},
              {"diverged", e.diverged}};
}

namespace {
// The registry's oscillator parameters of one Matsuoka oscillator, in registry order.
Json OscillatorJson(const MatsuokaParams& o) {
  Json j = Json::object();
  for (const Parameter& p : Parameters())
    if (p.field.oscillator != nullptr) j[std::string(p.name)] = o.*p.field.oscillator;
  return j;
}
}  // namespace

Json ConfigJson(const ControllerConfig& c, CpgKind kind) {
  const LearnerParams& l = c.learner;
  Json cpg = Json::object();
  switch (kind) {
    case CpgKind::kMatsuoka: cpg = OscillatorJson(c.matsuoka); break;
    case CpgKind::kVanDerPol:
      for (const Parameter& p : Parameters())
        if (p.field.vdp != nullptr) cpg[std::string(p.name)] = c.vdp.*p.field.vdp;
      break;
    case CpgKind::kCoupledMatsuoka: {
      for (const Parameter& p : Parameters())
        if (p.field.network != nullptr) cpg[std::string(p.name)] = c.coupled.*p.field.network;
      Json osc = Json::array();
      for (const auto& o : c.coupled.oscillators) osc.push_back(OscillatorJson(o));
      cpg["oscillators"] = osc;
      break;
    }
  }
  Json j{{"cpg", CpgName(kind)},
         {"cpg_params", cpg},
         {"gait", GaitName(l.gait.gait)},
         {"phase_offset", l.gait.phase_offset},
         {"legs", l.gait.n_legs},
         {"duty_factor", l.gait.DutyFactor()},
         {"intact_duty_factor", l.gait.intact_duty_factor},
         {"legs_lost", LostLegs(l.gait)},
         {"min_feet_down", l.gait.min_feet_down},
         {"ordering", OrderingName(l.ordering.form)},
         {"reset", l.frequency.reset == ResetMode::kEdge ? "edge" : "level"}};
  // Every learner parameter of the registry, by its name, in registry order.
  for (const Parameter& p : Parameters())
    if (p.field.learner != nullptr) j[std::string(p.name)] = *FieldIn(p, c, kind);
  j["init"] = {{"a", c.init.a},
               {"epsilon", c.init.epsilon},
               {"center_spread", c.init.center_spread},
               {"random_phases", c.init.random_phases}};
  return j;
}

LearningRun RunLearning(AnyController& c, int iterations, double dt,
                        const std::function<void(const AnyController&, int)>& after_step) {
  LearningRun run;
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < iterations; ++k) {
    StepController(c, dt);
    run.steps = k + 1;
    if (after_step) after_step(c, k);
    if ((k % 100 == 99 || k + 1 == iterations) && !IsFiniteSnapshot(Snapshot(c))) {
      run.diverged = true;
      run.diverged_at = k + 1;
      break;
    }
  }
  run.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.learned = Snapshot(c);
  if (!run.diverged) run.evaluation = Evaluate(c, dt);
  else {
    // Not evaluated: the metrics say so (diverged, every figure unknown) rather than keep the
    // defaults, so that the JSON's "metrics" agree with its top-level "diverged".
    const double nan = std::numeric_limits<double>::quiet_NaN();
    run.evaluation.diverged = true;
    run.evaluation.n_legs = run.learned.n_legs;
    run.evaluation.peak_phases.setConstant(nan);
    run.evaluation.peak_heights.setConstant(nan);
  }
  run.diverged = run.diverged || run.evaluation.diverged;
  return run;
}

Json LearnJson(const LearningRun& run, const ControllerConfig& config, CpgKind kind, std::uint64_t seed, int iterations,
               double dt, const std::string& preset, double random_cpg_state, const std::string& version) {
  return Json{{"command", "learn"},
              {"version", version},
              {"seed", seed},
              {"iterations", iterations},
              {"iterations_run", run.steps},
              {"dt", dt},
              {"preset", preset},
              {"random_cpg_state", random_cpg_state},
              {"isa", SimdIsaName(ControllerIsa())},
              {"config", ConfigJson(config, kind)},
              {"diverged", run.diverged},
              {"diverged_at_step", run.diverged_at},
              {"learned", LearnedJson(run.learned)},
              {"metrics", MetricsJson(run.evaluation)},
              {"wall_time_s", run.wall_time_s}};
}

}  // namespace gaitgen::io
