#include "gaitgen/core/cpg.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "gaitgen/core/measures.hpp"
#include "gaitgen/core/simd.hpp"

namespace gaitgen {
namespace {

constexpr double kDt = 0.01;
constexpr double kTol = 1e-12;
/// Consecutive measured periods of a settled CPG agree to this relative tolerance.
constexpr double kPeriodStability = 1e-3;

TEST(Matsuoka, DerivativeMatchesEquations11To14ByHand) {
  MatsuokaParams p;  // τ1 = 0.5, τ2 = 0.25, β1 = β2 = 2.5
  const Matsuoka::Vector y(0.4, -0.2, 0.1, 0.3);
  const Matsuoka::Vector dy = Matsuoka::Derivative(p, y);
  // τ2 u̇1 = −u1 − β1 h(u2) − β2 v1 + 1 = −0.4 − 0 − 0.25 + 1 = 0.35 → 1.4
  EXPECT_NEAR(dy[0], 1.4, kTol);
  // τ2 u̇2 = −u2 − β1 h(u1) − β2 v2 + 1 = 0.2 − 1.0 − 0.75 + 1 = −0.55 → −2.2
  EXPECT_NEAR(dy[1], -2.2, kTol);
  // τ1 v̇1 = h(u1) − v1 = 0.3 → 0.6; τ1 v̇2 = h(u2) − v2 = −0.3 → −0.6
  EXPECT_NEAR(dy[2], 0.6, kTol);
  EXPECT_NEAR(dy[3], -0.6, kTol);
}

TEST(VanDerPol, DerivativeMatchesEquations16To17ByHand) {
  VanDerPolParams p;
  p.zeta = 3.0;
  const VanDerPol::Vector dy = VanDerPol::Derivative(p, VanDerPol::Vector(0.5, 2.0));
  EXPECT_NEAR(dy[0], 2.0, kTol);                             // u̇ = v
  EXPECT_NEAR(dy[1], 3.0 * (1.0 - 0.25) * 2.0 - 0.5, kTol);  // v̇ = ζ(1 − u²)v − u = 4
}

TEST(Cpg, EulerStepIsOneStepOfTheDerivative) {
  MatsuokaParams p;
  Matsuoka::State s;
  const Matsuoka::Vector before = s.y;
  Matsuoka::Step(p, s, kDt);
  EXPECT_TRUE(s.y.isApprox(before + kDt * Matsuoka::Derivative(p, before), kTol));
}

/// Runs a CPG `settle` steps, then returns the periods measured over the next `steps`.
template <class Cpg>
std::vector<double> Periods(const typename Cpg::Params& p, int settle, int steps) {
  typename Cpg::State s;
  for (int k = 0; k < settle; ++k) Cpg::Step(p, s, kDt);
  PeriodMeter meter;
  std::vector<double> periods;
  for (int k = 0; k < steps; ++k) {
    Cpg::Step(p, s, kDt);
    if (meter.Update(Cpg::Observe(s)[0], k * kDt) && meter.crossings > 3) periods.push_back(meter.period);
  }
  return periods;
}

void ExpectStable(const std::vector<double>& periods, double lo, double hi) {
  ASSERT_GE(periods.size(), 5u);
  for (double t : periods) {
    EXPECT_GT(t, lo);
    EXPECT_LT(t, hi);
    EXPECT_NEAR(t / periods.back(), 1.0, kPeriodStability);
  }
}

TEST(Matsuoka, ReachesALimitCycleWithAStablePeriod) {
  // Paper values; measured with explicit Euler at dt = 0.01: T ≈ 2.217 time units.
  ExpectStable(Periods<Matsuoka>(MatsuokaParams{}, 5000, 5000), 2.1, 2.3);
}

TEST(VanDerPol, ReachesALimitCycleWithAStablePeriod) {
  // The continuous system's periods are 8.86 (ζ = 3) and 6.66 (ζ = 1); Euler at dt = 0.01 runs
  // slightly slower, and the learned a must match what the integrated system does.
  ExpectStable(Periods<VanDerPol>(VanDerPolParams{3.0}, 5000, 10000), 8.8, 9.3);
  ExpectStable(Periods<VanDerPol>(VanDerPolParams{1.0}, 5000, 10000), 6.6, 6.8);
}

TEST(Matsuoka, TimeConstantsScaleThePeriod) {
  MatsuokaParams fast;
  fast.tau1 *= 0.5;
  fast.tau2 *= 0.5;
  const double t0 = Periods<Matsuoka>(MatsuokaParams{}, 5000, 5000).back();
  const double t1 = Periods<Matsuoka>(fast, 5000, 5000).back();
  EXPECT_NEAR(t1 / t0, 0.5, 0.01);  // Matsuoka's period is proportional to its time constants
}

TEST(CoupledMatsuoka, ZeroCouplingIsExactlyThePlainOscillator) {
  // On every instruction-set path of the network's step (it does not contract to FMA, so each
  // path does the plain oscillator's arithmetic, operation for operation).
  const SimdIsa saved = ControllerIsa();
  for (SimdIsa isa : {SimdIsa::kGeneric, SimdIsa::kAvx2, SimdIsa::kAvx512}) {
    SetControllerIsa(isa);
    CoupledMatsuokaParams p;
    p.coupling = 0.0;
    CoupledMatsuoka::State network;
    Matsuoka::State plain;
    plain.y = network.y[0];
    for (int k = 0; k < 3000; ++k) {
      CoupledMatsuoka::Step(p, network, kDt);
      Matsuoka::Step(p.oscillators[0], plain, kDt);
    }
    EXPECT_EQ(network.y[0], plain.y) << SimdIsaName(ControllerIsa());
  }
  SetControllerIsa(saved);
}

TEST(CoupledMatsuoka, DefaultCouplingPhaseLocksAllFiveAtAPerturbedRhythm) {
  CoupledMatsuokaParams p;  // ring, c = 0.1, detuned time constants
  CoupledMatsuoka::State s;
  for (int k = 0; k < 20000; ++k) CoupledMatsuoka::Step(p, s, kDt);
  std::array<PeriodMeter, kNetworkOscillators> meters;
  for (int k = 0; k < 4000; ++k) {
    CoupledMatsuoka::Step(p, s, kDt);
    for (int j = 0; j < kNetworkOscillators; ++j) meters[j].Update(s.y[j][0], k * kDt);
  }
  for (int j = 1; j < kNetworkOscillators; ++j) EXPECT_NEAR(meters[j].period / meters[0].period, 1.0, kPeriodStability);
  // The locked rhythm is the "small perturbation" of scenario 2: within 5–20% of unperturbed.
  const double unperturbed = Periods<Matsuoka>(MatsuokaParams{}, 5000, 5000).back();
  EXPECT_GT(meters[0].period / unperturbed, 1.05);
  EXPECT_LT(meters[0].period / unperturbed, 1.20);
}

TEST(CoupledMatsuoka, WeakerCouplingDoesNotLock) {
  // Why the default is 0.1: at 0.05 the detuned oscillators drift apart.
  CoupledMatsuokaParams p;
  p.coupling = 0.05;
  CoupledMatsuoka::State s;
  for (int k = 0; k < 20000; ++k) CoupledMatsuoka::Step(p, s, kDt);
  std::array<PeriodMeter, kNetworkOscillators> meters;
  for (int k = 0; k < 4000; ++k) {
    CoupledMatsuoka::Step(p, s, kDt);
    for (int j = 0; j < kNetworkOscillators; ++j) meters[j].Update(s.y[j][0], k * kDt);
  }
  double spread = 0.0;
  for (int j = 1; j < kNetworkOscillators; ++j) spread = std::max(spread, std::abs(meters[j].period / meters[0].period - 1.0));
  EXPECT_GT(spread, 0.01);
}

/// Oscillator 0's periods over `steps` after `settle` steps of the ring `p` (every crossing after
/// the third).
std::vector<double> RingPeriods(const CoupledMatsuokaParams& p, int settle, int steps) {
  CoupledMatsuoka::State s;
  for (int k = 0; k < settle; ++k) CoupledMatsuoka::Step(p, s, kDt);
  PeriodMeter meter;
  std::vector<double> periods;
  for (int k = 0; k < steps; ++k) {
    CoupledMatsuoka::Step(p, s, kDt);
    if (meter.Update(s.y[0][0], k * kDt) && meter.crossings > 3) periods.push_back(meter.period);
  }
  return periods;
}

/// The largest relative change of the period from one cycle to the next.
double LargestPeriodChange(const std::vector<double>& periods) {
  double change = 0.0;
  for (std::size_t k = 1; k < periods.size(); ++k) change = std::max(change, std::abs(periods[k] / periods[k - 1] - 1.0));
  return change;
}

TEST(CoupledMatsuoka, TheTempoScalesTheLockedRhythmWhereScalingOscillatorZerosTauDetunesIt) {
  // tau_scale at 1 is the ring's own rates bit for bit (1 · τ = τ).
  const CoupledMatsuokaParams own;
  CoupledMatsuokaParams one = own;
  one.tau_scale = 1.0;
  EXPECT_EQ(RingRatesOf(one).rate1, RingRatesOf(own).rate1);
  EXPECT_EQ(RingRatesOf(one).rate2, RingRatesOf(own).rate2);
  const std::vector<double> base = RingPeriods(own, 20000, 6000);
  ASSERT_GE(base.size(), 5u);
  // The ring's tempo × 0.7: the same locked rhythm, 0.7 times as long (to the Euler step's error).
  CoupledMatsuokaParams tempo = own;
  tempo.tau_scale = 0.7;
  const std::vector<double> fast = RingPeriods(tempo, 20000, 6000);
  ASSERT_GE(fast.size(), 5u);
  EXPECT_NEAR(fast.back() / base.back(), 0.7, 0.01);
  EXPECT_LT(LargestPeriodChange(fast), kPeriodStability);
  // Oscillator 0's τ alone × 0.7 (a suite's `scale: {tau1: 0.7, tau2: 0.7}` on the network) takes it
  // out of the ring's locking range: its period changes by more than 10% from cycle to cycle.
  CoupledMatsuokaParams detuned = own;
  detuned.oscillators[0].tau1 *= 0.7;
  detuned.oscillators[0].tau2 *= 0.7;
  EXPECT_GT(LargestPeriodChange(RingPeriods(detuned, 20000, 6000)), 0.10);
  // At × 0.8 it still locks.
  CoupledMatsuokaParams near = own;
  near.oscillators[0].tau1 *= 0.8;
  near.oscillators[0].tau2 *= 0.8;
  EXPECT_LT(LargestPeriodChange(RingPeriods(near, 20000, 6000)), kPeriodStability);
}

TEST(Cpg, NamesRoundTripAndUnknownNamesAreRejected) {
  for (CpgKind k : {CpgKind::kMatsuoka, CpgKind::kVanDerPol, CpgKind::kCoupledMatsuoka}) EXPECT_EQ(ParseCpg(CpgName(k)), k);
  EXPECT_FALSE(ParseCpg("hopf").has_value());
}

}  // namespace
}  // namespace gaitgen
