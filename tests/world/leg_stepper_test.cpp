#include "gaitgen/world/leg_stepper.hpp"

#include <gtest/gtest.h>

namespace gaitgen::world {
namespace {

constexpr double kH = 1e-3;  // s
constexpr double kTol = 1e-9;

TEST(LegStepper, SwingLiftsToStepHeightAndLandsAtTheFrontOfTheStride) {
  const StepParams p;
  LegStepper leg;
  leg.Trigger(0.5, 0.5, p);
  EXPECT_TRUE(leg.swinging());
  double highest = 0.0;
  double landed_at = -1.0;
  for (int k = 1; k <= 500; ++k) {
    const Eigen::Vector3d o = leg.Advance(kH, p);
    highest = std::max(highest, o.z());
    if (landed_at < 0.0 && o.z() < 0.0) landed_at = k * kH;
  }
  EXPECT_NEAR(highest, p.step_height_m, 1e-5);
  EXPECT_NEAR(landed_at, p.air_fraction * 0.5, 2 * kH);
  EXPECT_NEAR(leg.offset().x(), 0.5 * p.stride_m, kTol);
  EXPECT_NEAR(leg.offset().z(), -p.press_m, kTol);
  EXPECT_FALSE(leg.swinging());
}

TEST(LegStepper, StancePushesBackAWholeStrideInTheStanceTime) {
  const StepParams p;
  LegStepper leg;
  leg.Trigger(0.2, 0.8, p);
  for (int k = 0; k < 200; ++k) leg.Advance(kH, p);
  const double front = leg.offset().x();
  for (int k = 0; k < 800; ++k) leg.Advance(kH, p);
  EXPECT_NEAR(front - leg.offset().x(), p.stride_m, 1e-9);
  // A late trigger: the foot carries on to the overreach and stops there.
  for (int k = 0; k < 5000; ++k) leg.Advance(kH, p);
  EXPECT_NEAR(leg.offset().x(), -0.5 * p.stride_m * (1.0 + p.overreach), kTol);
}

TEST(LegStepper, AnEarlyTriggerSwingsFromWhereTheFootIs) {
  const StepParams p;
  LegStepper leg;
  leg.Trigger(0.2, 0.8, p);
  for (int k = 0; k < 400; ++k) leg.Advance(kH, p);
  const double x = leg.offset().x();
  leg.Trigger(0.2, 0.8, p);
  const Eigen::Vector3d first = leg.Advance(kH, p);
  EXPECT_NEAR(first.x(), x, 1e-4);  // continuous start
  EXPECT_GT(first.z(), 0.0);
}

}  // namespace
}  // namespace gaitgen::world
