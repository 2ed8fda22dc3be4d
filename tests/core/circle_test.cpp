#include "gaitgen/core/circle.hpp"

#include <gtest/gtest.h>

namespace gaitgen {
namespace {

constexpr double kTol = 1e-12;

TEST(Circle, WrapTwoPiIsHalfOpen) {
  EXPECT_NEAR(WrapTwoPi(0.0), 0.0, kTol);
  EXPECT_NEAR(WrapTwoPi(kTwoPi), 0.0, kTol);
  EXPECT_NEAR(WrapTwoPi(-0.5), kTwoPi - 0.5, kTol);
  EXPECT_NEAR(WrapTwoPi(7.0 * kTwoPi + 1.0), 1.0, 1e-9);
  EXPECT_LT(WrapTwoPi(-1e-18), kTwoPi);
  EXPECT_GE(WrapTwoPi(-1e-18), 0.0);
}

TEST(Circle, WrapPiMapsIntoMinusPiPi) {
  EXPECT_NEAR(WrapPi(kPi), kPi, kTol);
  EXPECT_NEAR(WrapPi(-kPi), kPi, kTol);
  EXPECT_NEAR(WrapPi(1.5 * kPi), -0.5 * kPi, kTol);
  EXPECT_NEAR(WrapPi(-1.5 * kPi), 0.5 * kPi, kTol);
  EXPECT_NEAR(WrapPi(0.25), 0.25, kTol);
}

TEST(Circle, MetricIsTheShorterArc) {
  // ‖φ − φ'‖ = min(|φ − φ'|, 2π − |φ − φ'|) of paper §4.
  EXPECT_NEAR(CircleDistance(0.1, kTwoPi - 0.1), 0.2, kTol);
  EXPECT_NEAR(CircleDistance(0.0, kPi), kPi, kTol);
  EXPECT_NEAR(CircleDistance(1.0, 2.5), 1.5, kTol);
  EXPECT_NEAR(CircleDistance(2.5, 1.0), 1.5, kTol);
  EXPECT_NEAR(CircleDistance(0.0, 3.0 * kTwoPi + 0.3), 0.3, 1e-9);
}

}  // namespace
}  // namespace gaitgen
