#pragma once
/// \file convergence.hpp
/// Streaming, allocation-free (re-)convergence detection of a running controller: what the
/// robustness suite measures after each event (docs/robustness.md).
///
/// Once per CPG cycle — at each upward crossing that PeriodMeter reports — three errors are
/// checked against stated tolerances:
///  - frequency: |a·T − 1|, the learned frequency a against the period T measured from the CPG
///    signal itself (independent of a);
///  - order: OrderError of the learned lift-off phases φ_i (rad);
///  - timing: OrderError of the phases at which each leg's output actually peaked (its lift-off
///    trigger, tracked by PeakTracker), every leg having peaked within the last `kStalePeriods`·T;
///  - one lift-off per leg per period: no leg lifted off twice less than
///    `kMinLiftOffIntervalPeriods`·T apart during the cycle (a second output peak, e.g. a side
///    peak of a wrongly learned centre, is a second lift-off). With the staleness rule above, every
///    leg lifts off about once per period, never twice.
/// This is what "reaches the gait" means everywhere in the project (README, tests, the suite):
/// all four checks passing for `hold_periods` consecutive cycles.
/// The controller counts as converged once every check of `hold_periods` consecutive cycles
/// passed; its convergence time is the time of the first check of that streak. `Restart(t)`
/// (called at a perturbation event) clears the streak and ignores cycles that began before t, so
/// the next convergence time measures re-convergence after the event.

#include <cstdint>
#include <limits>

#include "gaitgen/core/controller.hpp"
#include "gaitgen/core/gait_pattern.hpp"
#include "gaitgen/core/peak_tracker.hpp"
#include "gaitgen/core/period_meter.hpp"

namespace gaitgen {

/// Tolerances of the convergence check.
struct ConvergenceTolerances {
  /// Largest |a·T − 1| (relative frequency error), dimensionless, > 0.
  double frequency = 0.05;
  /// Largest OrderError of φ_i, rad, in (0, π].
  double order = 0.15;
  /// Largest OrderError of the leg-output peak phases, rad, in (0, π].
  double timing = 0.6;
  /// Consecutive passing cycles needed to count as converged, ≥ 1.
  int hold_periods = 5;
};

/// The errors of one cycle's check (NaN where not measurable yet).
struct ConvergenceCheck {
  /// Time of the check (an upward crossing of the CPG signal), time units.
  double time = std::numeric_limits<double>::quiet_NaN();
  /// T: the period that ended at `time`, time units.
  double period = std::numeric_limits<double>::quiet_NaN();
  /// |a·T − 1|.
  double frequency_error = std::numeric_limits<double>::quiet_NaN();
  /// OrderError of φ_i, rad.
  double order_error = std::numeric_limits<double>::quiet_NaN();
  /// OrderError of the peak phases, rad; NaN when some leg has not peaked within kStalePeriods·T.
  double timing_error = std::numeric_limits<double>::quiet_NaN();
  /// Lift-offs in this cycle that came less than kMinLiftOffIntervalPeriods·T after the same leg's
  /// previous one, summed over the legs (0 when each leg lifts off once per period).
  int extra_lift_offs = 0;
  /// All four checks passed.
  bool pass = false;
};

/// Streaming convergence detector. Plain value, fixed size, no allocation.
struct ConvergenceDetector {
  /// A leg whose last peak is older than this many periods counts as not triggering.
  static constexpr double kStalePeriods = 1.5;
  /// Two lift-offs of one leg closer than this many periods are two lift-offs in one period. Half
  /// a period: a converged leg lifts off every T (± one step); any second peak lies within T of
  /// the first on one side or the other, so one of its two intervals is ≤ T/2.
  static constexpr double kMinLiftOffIntervalPeriods = 0.5;

  ConvergenceTolerances tolerances{};
  PeriodMeter meter{};
  PeakTracker peaks{};
  /// The last check made (valid once `checks` > 0).
  ConvergenceCheck last{};
  /// Checks made since the start.
  long checks = 0;
  /// Passing checks in a row since the last failing one (or the last Restart).
  int streak = 0;
  /// Time of the first check of the current streak, time units.
  double streak_start = std::numeric_limits<double>::quiet_NaN();
  /// True once `streak` ≥ hold_periods; false again at the first failing check.
  bool converged = false;
  /// Time the current convergence began (streak_start of the streak that reached hold), or NaN.
  double converged_since = std::numeric_limits<double>::quiet_NaN();
  /// Extra lift-offs (see ConvergenceCheck::extra_lift_offs) since the last check.
  int extra_lift_offs = 0;
  /// Checks of cycles that began before this time are ignored (set by Restart), time units.
  double ignore_before = -std::numeric_limits<double>::infinity();

  explicit ConvergenceDetector(const ConvergenceTolerances& t = {}) : tolerances(t) {}

  /// Feeds the snapshot `s` of a controller after the step that ended at `time` (step `dt`),
  /// judged against `gait`. Returns true when a cycle was checked on this step.
  bool Update(const ControllerSnapshot& s, const GaitPattern& gait, double time, double dt);

  /// Forgets the current streak and convergence (a perturbation happened at `time`); cycles that
  /// began before `time` are not checked.
  void Restart(double time);
};

}  // namespace gaitgen
