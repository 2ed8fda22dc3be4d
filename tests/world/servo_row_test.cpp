// The one-sided servo rows (lib/world/src/servo_row.hpp) against Bullet's joint motor: the same
// servo, so whole walks must be bit-identical, limp legs included.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "gaitgen/world/walker.hpp"

namespace gaitgen::world {
namespace {

/// Walking time of each comparison, s: several gait cycles, a limp leg and its recovery.
constexpr double kSeconds = 6.0;
/// When the limp leg goes limp and comes back, s of walking.
constexpr double kLimpAt = 2.0, kRecoverAt = 4.0;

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

std::vector<double> Trace(CpgKind cpg, Gait gait, bool one_sided, WalkMeasures& measures) {
  WalkConfig c = MakeWalkConfig(cpg, gait, 3);
  c.duration_s = kSeconds;
  c.world.one_sided_servo_rows = one_sided;
  Walker w(c);
  RawTrace sink;
  w.SetTraceSink(&sink, c.world.physics_step_s);
  const long steps = std::lround(kSeconds / c.world.physics_step_s);
  for (long k = 0; k < steps && !w.diverged(); ++k) {
    if (k == std::lround(kLimpAt / c.world.physics_step_s)) w.SetLegEnabled(4, false);
    if (k == std::lround(kRecoverAt / c.world.physics_step_s)) w.SetLegEnabled(4, true);
    w.Step();
  }
  measures = w.Measures();
  return sink.values;
}

class ServoRows : public ::testing::TestWithParam<std::pair<CpgKind, Gait>> {};

TEST_P(ServoRows, OneSidedRowsWalkBitIdenticallyToBulletsMotor) {
  const auto [cpg, gait] = GetParam();
  WalkMeasures one, two;
  const std::vector<double> a = Trace(cpg, gait, true, one), b = Trace(cpg, gait, false, two);
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(a, b);                        // every step's pose, joint angles and contacts, bit for bit
  EXPECT_EQ(one.energy_J, two.energy_J);  // the servos' impulses, read back from the rows
  EXPECT_EQ(one.distance_m, two.distance_m);
  EXPECT_GT(one.distance_m, 0.1);
}

INSTANTIATE_TEST_SUITE_P(Walks, ServoRows,
                         ::testing::Values(std::pair{CpgKind::kMatsuoka, Gait::kTripod},
                                           std::pair{CpgKind::kVanDerPol, Gait::kWave}));

}  // namespace
}  // namespace gaitgen::world
