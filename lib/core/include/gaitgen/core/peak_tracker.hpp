#pragma once
/// \file peak_tracker.hpp
/// Lift-off timing: when each leg's output last peaked (its trigger), and the phases of those peaks
/// within a period. Implemented in src/measures.cpp.

#include <cstdint>
#include <limits>

#include "gaitgen/core/gait_pattern.hpp"

namespace gaitgen {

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

}  // namespace gaitgen
