#include "gaitgen/core/pivot_neuron.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace gaitgen {
namespace {

constexpr double kDt = 0.01;
constexpr double kTol = 1e-12;
using V2 = Eigen::Vector2d;

TEST(PivotNeuron, InsideTheNeighbourhoodTheCentreMovesByEquation4) {
  PivotNeuronParams p;
  PivotNeuronState<2> s;
  s.w = V2(0.0, 0.0);
  s.epsilon = 1.0;
  const V2 y(0.6, 0.0);  // d = 0.6 < ε: μ = 1
  const double d2 = StepPivotNeuron<2>(p, s, y, kDt);
  EXPECT_NEAR(d2, 0.36, kTol);
  // ẇ = (1 − d²/ε²)(y − w) = 0.64 · 0.6
  EXPECT_NEAR(s.w[0], kDt * 0.64 * 0.6, kTol);
  EXPECT_NEAR(s.w[1], 0.0, kTol);
  // r = 0.6 ≥ 0.5: ε̇ = (0.1)³ σ2 ε²
  EXPECT_NEAR(s.epsilon, 1.0 + kDt * 0.001 * p.sigma2, kTol);
}

TEST(PivotNeuron, OutsideTheNeighbourhoodTheCentreStaysAndEpsilonGrows) {
  PivotNeuronParams p;
  p.sigma2 = 2.0;  // the paper's value
  PivotNeuronState<2> s;
  s.epsilon = 0.5;
  const V2 y(3.0, 4.0);  // d = 5 > ε: μ = 0, clip(d/ε) = 1
  StepPivotNeuron<2>(p, s, y, kDt);
  EXPECT_EQ(s.w, V2::Zero());
  EXPECT_NEAR(s.epsilon, 0.5 + kDt * 0.125 * 2.0 * 0.25, kTol);  // (1 − 0.5)³ σ2 ε²
}

TEST(PivotNeuron, WithinHalfTheRadiusEpsilonContractsWithSigma1) {
  PivotNeuronParams p;
  PivotNeuronState<2> s;
  s.epsilon = 1.0;
  const V2 y(0.1, 0.0);  // r = 0.1 < 0.5: γ = σ1
  StepPivotNeuron<2>(p, s, y, kDt);
  EXPECT_NEAR(s.epsilon, 1.0 + kDt * std::pow(0.1 - 0.5, 3) * p.sigma1, kTol);
}

TEST(PivotNeuron, EpsilonNeverReachesZero) {
  PivotNeuronParams p;
  PivotNeuronState<2> s;
  s.epsilon = 1e-3;
  for (int k = 0; k < 100; ++k) StepPivotNeuron<2>(p, s, V2::Zero(), 1.0);  // huge steps on the centre
  EXPECT_GE(s.epsilon, p.epsilon_min);
  EXPECT_TRUE(std::isfinite(s.epsilon));
}

TEST(PivotNeuron, ClipIsTheUnitInterval) {
  EXPECT_EQ(Clip01(-1.0), 0.0);
  EXPECT_EQ(Clip01(0.25), 0.25);
  EXPECT_EQ(Clip01(7.0), 1.0);
}

}  // namespace
}  // namespace gaitgen
