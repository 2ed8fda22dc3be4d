#pragma once
// The walk the world's bit-identity tests compare between two settings (servo rows, solver rows,
// skipped ground pairs): several gait cycles with the middle-left leg limp for a while, so the
// two-sided limit rows of a limp joint are in it too, traced at full precision.

#include <cmath>
#include <vector>

#include "gaitgen/world/walker.hpp"

namespace gaitgen::world::test_support {

/// Walking time of each comparison, s, and when the limp leg goes limp and comes back.
inline constexpr double kLimpWalkSeconds = 6.0, kLimpAt = 2.0, kRecoverAt = 4.0;

/// Every traced value at full precision (the CSV trace rounds).
class RawTrace : public TraceSink {
 public:
  void Write(const TraceRow& row) override {
    values.insert(values.end(), {row.t, row.body.position.x(), row.body.position.y(), row.body.position.z(), row.body.roll,
                                 row.body.pitch, row.body.yaw, static_cast<double>(row.contacts)});
    values.insert(values.end(), row.joints.begin(), row.joints.end());
  }
  std::vector<double> values;
};

/// Walks `c` for kLimpWalkSeconds (its duration is set to that) with kMiddleLeft limp from
/// kLimpAt to kRecoverAt. Returns every step's pose, joint angles and contacts; the walk's
/// measures go to `measures`.
inline std::vector<double> LimpWalkTrace(WalkConfig c, WalkMeasures& measures) {
  c.duration_s = kLimpWalkSeconds;
  Walker w(c);
  RawTrace sink;
  w.SetTraceSink(&sink, c.world.physics_step_s);
  const long steps = std::lround(kLimpWalkSeconds / c.world.physics_step_s);
  for (long k = 0; k < steps && !w.diverged(); ++k) {
    if (k == std::lround(kLimpAt / c.world.physics_step_s)) w.SetLegEnabled(kMiddleLeft, false);
    if (k == std::lround(kRecoverAt / c.world.physics_step_s)) w.SetLegEnabled(kMiddleLeft, true);
    w.Step();
  }
  measures = w.Measures();
  return sink.values;
}

}  // namespace gaitgen::world::test_support
