#pragma once
/// \file period_meter.hpp
/// The CPG period measured from the CPG signal itself (independent of the learned a): the period
/// every check, ICR tally and re-convergence time of the project is expressed in. Implemented in
/// src/measures.cpp.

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

}  // namespace gaitgen
