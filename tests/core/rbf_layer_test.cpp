#include "gaitgen/core/rbf_layer.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace gaitgen {
namespace {

constexpr double kDt = 0.01;
constexpr double kTol = 1e-12;

TEST(RbfLayer, TargetSignalsUseTheCircleMetric) {
  RbfLayerParams p;
  p.psi_phase = 2.0;
  LegVector phases;
  phases << 0.1, kTwoPi - 0.1, kPi, 1.0, 0.0, 3.0;
  const LegVector t = TargetSignals(p, 0.0, phases);
  EXPECT_NEAR(t[0], std::exp(-2.0 * 0.01), kTol);
  EXPECT_NEAR(t[1], std::exp(-2.0 * 0.01), kTol);  // across 0 ≡ 2π
  EXPECT_NEAR(t[2], std::exp(-2.0 * kPi * kPi), kTol);
  EXPECT_NEAR(t[4], 1.0, kTol);
}

TEST(RbfLayer, GrossbergStepMovesEachCentreByItsTarget) {
  RbfLayerParams p;
  LegCenters<2> w = LegCenters<2>::Zero();
  const Eigen::Vector2d y(1.0, -2.0);
  LegVector target;
  target << 1.0, 0.5, 0.0, 0.25, 0.0, 0.0;
  StepGrossberg<2>(p, w, y, target, kDt);
  // ẇ_i = (y − w_i) p_i
  EXPECT_TRUE(w.col(0).isApprox(kDt * y, kTol));
  EXPECT_TRUE(w.col(1).isApprox(kDt * 0.5 * y, kTol));
  EXPECT_EQ(w.col(2), Eigen::Vector2d::Zero());
  EXPECT_TRUE(w.col(3).isApprox(kDt * 0.25 * y, kTol));
}

TEST(RbfLayer, OutputsAreGaussianInStateDistance) {
  RbfLayerParams p;
  p.psi = 3.0;
  LegCenters<2> w = LegCenters<2>::Zero();
  w.col(1) = Eigen::Vector2d(1.0, 1.0);
  const LegVector out = LegOutputs<2>(p, w, Eigen::Vector2d(1.0, 0.0));
  EXPECT_NEAR(out[0], std::exp(-3.0), kTol);
  EXPECT_NEAR(out[1], std::exp(-3.0), kTol);
  const LegVector at = LegOutputs<2>(p, w, Eigen::Vector2d(1.0, 1.0));
  EXPECT_NEAR(at[1], 1.0, kTol);
}

}  // namespace
}  // namespace gaitgen
