#pragma once
/// \file evaluation.hpp
/// The evaluation of a learned controller (the `metrics` of `gaitgen learn --json`): period,
/// frequency, order and timing errors and the leg outputs' peaks over one period of a copy of the
/// controller, and the blow-up check. Implemented in src/measures.cpp.

#include <limits>

#include "gaitgen/core/controller.hpp"

namespace gaitgen {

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
