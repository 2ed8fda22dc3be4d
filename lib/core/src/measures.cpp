#include "gaitgen/core/measures.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gaitgen {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

bool PeriodMeter::Update(double value, double time) {
  bool measured = false;
  cycle_min = std::min(cycle_min, value);
  cycle_max = std::max(cycle_max, value);
  window_min = std::min(window_min, value);
  window_max = std::max(window_max, value);
  if (std::isnan(window_start)) window_start = time;
  if (std::isnan(level)) {
    // First cycle: no level yet; take the running mid-range once the signal has turned around.
    if (!std::isnan(previous) && value < previous && cycle_max > cycle_min) {
      level = 0.5 * (cycle_min + cycle_max);
      hysteresis = kHysteresis * (cycle_max - cycle_min);
    }
  } else {
    // Schmitt trigger: a crossing counts only after the signal has been clearly above and then
    // clearly below the level since the last one, so ripples near the level and a level that
    // moves at a crossing never count twice.
    if (value > level + hysteresis) been_high = true;
    if (been_high && value < level - hysteresis) armed = true;
    if (armed && previous < level && value >= level) {
      const double t = previous_time + (time - previous_time) * (level - previous) / (value - previous);
      if (!std::isnan(last_crossing)) {
        period = t - last_crossing;
        measured = true;
      }
      last_crossing = t;
      ++crossings;
      armed = false;
      been_high = false;
      // The next crossing uses this cycle's mid-range, so slow drifts of the waveform follow.
      level = 0.5 * (cycle_min + cycle_max);
      hysteresis = kHysteresis * (cycle_max - cycle_min);
      cycle_min = cycle_max = value;
      window_min = window_max = value;
      window_start = time;
    }
  }
  // Stall: a level taken from a transient (a random or kicked start) can lie outside the cycle the
  // signal settles on and would never be crossed again. With no crossing for kStallPeriods periods
  // (or stall_time before the first period), re-level on what the signal did meanwhile.
  const double stall_after = std::isnan(period) ? stall_time : kStallPeriods * period;
  if (time - window_start > stall_after && window_max > window_min) {
    level = 0.5 * (window_min + window_max);
    hysteresis = kHysteresis * (window_max - window_min);
    armed = been_high = false;
    cycle_min = cycle_max = value;
    window_min = window_max = value;
    window_start = time;
    ++relevels;
  }
  previous = value;
  previous_time = time;
  return measured;
}

void PeakTracker::Update(std::uint8_t triggers, double time, double dt) {
  if (triggers == 0) return;
  for (int i = 0; i < kMaxLegs; ++i)
    if ((triggers & (1u << i)) != 0) last_peak[i] = time - dt;
}

LegVector PeakTracker::PeakPhases(double period) const {
  LegVector phases;
  for (int i = 0; i < kMaxLegs; ++i) phases[i] = WrapTwoPi(kTwoPi * last_peak[i] / period);
  return phases;
}

bool PeakTracker::Complete(LegMask legs) const {
  for (int i = 0; i < kMaxLegs; ++i)
    if (HasLeg(legs, i) && !std::isfinite(last_peak[i])) return false;
  return true;
}

bool IsFiniteSnapshot(const ControllerSnapshot& s, double limit) {
  auto ok = [limit](double v) { return std::isfinite(v) && std::abs(v) <= limit; };
  if (!ok(s.a) || !ok(s.s) || !ok(s.epsilon)) return false;
  for (int k = 0; k < s.dim; ++k)
    if (!ok(s.y[k]) || !ok(s.pivot_center[k])) return false;
  return s.centers.allFinite() && s.phases.allFinite();
}

LearningEvaluation Evaluate(const AnyController& c, double dt, int settle_periods) {
  LearningEvaluation e;
  AnyController x = c;
  const LegMask legs = LearnerParamsOf(x).gait.active;
  e.n_legs = LearnerParamsOf(x).gait.n_legs;
  e.order_error = OrderError(LearnerParamsOf(x).gait, Snapshot(x).phases);
  // Measure the period over `settle_periods` cycles. The meter's first two periods are read at
  // levels taken from partial cycles, so they are skipped.
  constexpr int kSkipped = 2;
  PeriodMeter meter;
  double t = 0.0;
  const long max_steps = static_cast<long>(std::ceil(1e3 / dt));
  int periods = 0;
  double sum = 0.0;
  LegVector lift_offs = LegVector::Zero();
  for (long k = 0; k < max_steps && periods < settle_periods + kSkipped; ++k) {
    StepController(x, dt);
    t += dt;
    const ControllerSnapshot s = Snapshot(x);
    if (!IsFiniteSnapshot(s)) {
      e.diverged = true;
      return e;
    }
    if (meter.Update(PeriodSignal(s), t)) {
      if (periods >= kSkipped) sum += meter.period;
      ++periods;
    }
    // The triggers of whole measured periods: from the crossing that ends the first counted period
    // to the crossing that ends the last (settle_periods − 1 periods).
    if (periods > kSkipped && periods < settle_periods + kSkipped)
      for (int i = 0; i < kMaxLegs; ++i) lift_offs[i] += (s.triggers >> i) & 1u;
  }
  if (periods < settle_periods + kSkipped) return e;  // no steady oscillation found: period stays NaN
  e.period_measured = sum / settle_periods;
  if (settle_periods > 1) e.lift_offs_per_period = lift_offs / static_cast<double>(settle_periods - 1);
  for (int i = 0; i < kMaxLegs; ++i)
    if (!HasLeg(legs, i)) e.lift_offs_per_period[i] = kNaN;
  e.frequency_error = std::abs(Snapshot(x).a * e.period_measured - 1.0);
  // One more period: where does each leg's output peak, and how high?
  const long n = static_cast<long>(std::ceil(e.period_measured / dt));
  LegVector best = LegVector::Constant(-1.0);
  LegVector best_t = LegVector::Zero();
  for (long k = 0; k < n; ++k) {
    StepController(x, dt);
    const ControllerSnapshot s = Snapshot(x);
    for (int i = 0; i < kMaxLegs; ++i)
      if (s.outputs[i] > best[i]) {
        best[i] = s.outputs[i];
        best_t[i] = static_cast<double>(k) * dt;
      }
  }
  double lowest = std::numeric_limits<double>::infinity();
  for (int i = 0; i < kMaxLegs; ++i) {
    const bool used = HasLeg(legs, i);
    e.peak_phases[i] = used ? WrapTwoPi(kTwoPi * best_t[i] / e.period_measured) : kNaN;
    e.peak_heights[i] = used ? best[i] : kNaN;
    if (used) lowest = std::min(lowest, best[i]);
  }
  e.min_peak_activation = lowest;
  e.timing_error = OrderError(LearnerParamsOf(x).gait, e.peak_phases);
  return e;
}

}  // namespace gaitgen
