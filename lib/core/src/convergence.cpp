#include "gaitgen/core/convergence.hpp"

#include <cmath>

namespace gaitgen {

bool ConvergenceDetector::Update(const ControllerSnapshot& s, const GaitPattern& gait, double time, double dt) {
  if (s.triggers != 0 && meter.period > 0.0)
    for (int i = 0; i < kMaxLegs; ++i)
      if ((s.triggers & (1u << i)) != 0 && time - dt - peaks.last_peak[i] < kMinLiftOffIntervalPeriods * meter.period)
        ++extra_lift_offs;
  peaks.Update(s.triggers, time, dt);
  if (!meter.Update(PeriodSignal(s), time)) return false;
  const int extra = extra_lift_offs;
  extra_lift_offs = 0;
  const double period = meter.period;
  const double cycle_start = meter.last_crossing - period;
  if (cycle_start < ignore_before) return false;

  ConvergenceCheck c;
  c.time = meter.last_crossing;
  c.period = period;
  c.frequency_error = std::abs(s.a * period - 1.0);
  c.order_error = OrderError(gait, s.phases);
  bool fresh = peaks.Complete(gait.active);
  for (int i = 0; i < kMaxLegs && fresh; ++i)
    if (HasLeg(gait.active, i)) fresh = time - peaks.last_peak[i] <= kStalePeriods * period;
  if (fresh) c.timing_error = OrderError(gait, peaks.PeakPhases(period));
  c.extra_lift_offs = extra;
  // NaN compares false, so an unmeasurable error fails the check.
  c.pass = c.frequency_error <= tolerances.frequency && c.order_error <= tolerances.order &&
           c.timing_error <= tolerances.timing && c.extra_lift_offs == 0;
  last = c;
  ++checks;

  if (c.pass) {
    if (streak == 0) streak_start = c.time;
    ++streak;
    if (!converged && streak >= tolerances.hold_periods) {
      converged = true;
      converged_since = streak_start;
    }
  } else {
    streak = 0;
    streak_start = std::numeric_limits<double>::quiet_NaN();
    converged = false;
    converged_since = std::numeric_limits<double>::quiet_NaN();
  }
  return true;
}

void ConvergenceDetector::Restart(double time) {
  streak = 0;
  streak_start = std::numeric_limits<double>::quiet_NaN();
  converged = false;
  converged_since = std::numeric_limits<double>::quiet_NaN();
  ignore_before = time;
}

}  // namespace gaitgen
