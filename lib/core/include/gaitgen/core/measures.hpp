#pragma once
/// \file measures.hpp
/// Controller-level measures (the checks of a learned controller; docs/glossary.md): the CPG
/// period measured from the CPG signal itself
/// (independent of a), the leg outputs' peak timing, and the evaluation of a learning run.

#include <cstdint>
#include <limits>

#include "gaitgen/core/controller.hpp"

namespace gaitgen {

/// Streaming period of a scalar signal: upward crossings of the mid-range of the previous cycle,
/// located by linear interpolation between samples. Fixed size; no allocation.
struct PeriodMeter {
  /// Last measured period, time units; NaN until two crossings were seen.
  double period = std::numeric_limits<double>::quiet_NaN();
  /// Crossings seen so far.
  long crossings = 0;
  /// Time of the last upward crossing, time units.
  double last_crossing = std::numeric_limits<double>::quiet_NaN();
  // Internal: level of the crossing, extremes of the current cycle, previous sample.
  double level = std::numeric_limits<double>::quiet_NaN();
  double cycle_min = std::numeric_limits<double>::infinity();
  double cycle_max = -std::numeric_limits<double>::infinity();
  double previous = std::numeric_limits<double>::quiet_NaN();
  double previous_time = 0.0;
  double hysteresis = 0.0;
  bool armed = false;
  bool been_high = true;
  /// Fraction of the last cycle's range the signal must fall below the level to arm a crossing.
  static constexpr double kHysteresis = 0.1;
  /// With no crossing for this many periods the level is taken afresh from the signal.
  static constexpr double kStallPeriods = 3.0;
  /// Before the first period is known: re-level after this long without a crossing, time units,
  /// > the longest period to be measured.
  double stall_time = 30.0;
  /// Times the level was taken afresh after a stall (diagnostics).
  long relevels = 0;
  double window_min = std::numeric_limits<double>::infinity();
  double window_max = -std::numeric_limits<double>::infinity();
  double window_start = std::numeric_limits<double>::quiet_NaN();
  /// Feeds one sample `value` taken at `time`. Returns true when a new period was measured.
  bool Update(double value, double time);
};

/// The signal PeriodMeter watches: the first component of the observed CPG state (u1 or u).
inline double PeriodSignal(const ControllerSnapshot& s) { return s.y[0]; }

/// Streaming lift-off timing: the time of each leg's last output peak (its trigger).
struct PeakTracker {
  /// Time of leg i's last trigger, time units; NaN before its first.
  LegVector last_peak = LegVector::Constant(std::numeric_limits<double>::quiet_NaN());
  /// Records the triggers of a step taken at `time` (a trigger marks the peak of the step before).
  void Update(std::uint8_t triggers, double time, double dt);
  /// Phase of each leg's last peak at period T, rad in [0, 2π); meaningful in differences only.
  LegVector PeakPhases(double period) const;
  /// Whether every leg of `legs` has peaked at least once (default: the six of the hexapod).
  bool Complete(LegMask legs = AllLegs(kLegs)) const;
};

/// What a learning run's result is judged by (the `metrics` of `gaitgen learn --json`).
struct LearningEvaluation {
  /// CPG period measured from the CPG signal, time units.
  double period_measured = std::numeric_limits<double>::quiet_NaN();
  /// |a·T − 1|: relative error of the learned frequency against 1/period_measured.
  double frequency_error = std::numeric_limits<double>::quiet_NaN();
  /// OrderError of the learned phases φ_i, rad.
  double order_error = std::numeric_limits<double>::quiet_NaN();
  /// OrderError of the phases at which each leg's output actually peaks within one period, rad.
  double timing_error = std::numeric_limits<double>::quiet_NaN();
  /// Smallest per-leg output peak within that period over the pattern's active legs, in (0, 1].
  double min_peak_activation = std::numeric_limits<double>::quiet_NaN();
  /// Phase of each leg's output peak within the period (from its start), rad. Here and below,
  /// entries of legs outside the pattern's active legs are NaN.
  LegVector peak_phases = LegVector::Zero();
  /// Height of each leg's output peak within the period.
  LegVector peak_heights = LegVector::Zero();
  /// Lift-off triggers of each leg per period, counted over the last settle_periods − 1 of the
  /// measured periods (between upward crossings of the CPG signal): 1 for a leg that lifts off once
  /// per period, as reaching the gait requires; 2 for a leg whose output has a second peak above
  /// the trigger threshold that re-armed the trigger.
  LegVector lift_offs_per_period = LegVector::Constant(std::numeric_limits<double>::quiet_NaN());
  /// True when the evaluation saw NaN, infinity or blow-up.
  bool diverged = false;
  /// The pattern's leg count (how many entries of the per-leg vectors mean something).
  int n_legs = kLegs;
};

/// Whether every quantity of `s` is finite and bounded by `limit` in magnitude (blow-up check).
bool IsFiniteSnapshot(const ControllerSnapshot& s, double limit = 1e6);

/// Evaluates a controller by running a copy of it on: `settle_periods` periods to measure the
/// period, then one period in which each leg's output peak is located. `c` itself is unchanged.
LearningEvaluation Evaluate(const AnyController& c, double dt, int settle_periods = 4);

}  // namespace gaitgen
