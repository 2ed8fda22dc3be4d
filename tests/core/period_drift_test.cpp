// period_drift (FrequencyEstimatorParams::period_drift): eq. 9 follows a rhythm that drifts over
// several periods. Root cause and figures: docs/choices.md, "β changes".
#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <vector>

#include "gaitgen/core/controller.hpp"
#include "gaitgen/core/convergence.hpp"
#include "gaitgen/core/frequency_estimator.hpp"

namespace gaitgen {
namespace {

constexpr double kDt = 0.01;

/// The robust preset's eq. 9 (κ = 0.05, g = 0.6, J = 0.05) with period_drift `d`.
FrequencyEstimatorParams RobustEq9(double d) {
  FrequencyEstimatorParams p;
  p.kappa = 0.05;
  p.kappa_relative = 0.6;
  p.period_jump = 0.05;
  p.period_drift = d;
  return p;
}

/// Feeds pulses (p_sig = 1 for 5 steps) whose rising edges are `intervals` steps apart, after
/// 60 pulses every 200 steps (a settles at 1/2 exactly: the relative law shrinks its error by 0.4
/// per pulse). Returns the final state.
FrequencyEstimatorState Feed(const FrequencyEstimatorParams& p, std::initializer_list<int> intervals) {
  FrequencyEstimatorState s;
  s.a = 0.5;
  std::vector<int> all(60, 200);
  all.insert(all.end(), intervals);
  for (const int n : all)
    for (int k = 0; k < n; ++k) StepFrequencyEstimator(p, s, k < 5 ? 1.0 : 0.0, kDt);
  // The last interval's rising edge: one more pulse.
  StepFrequencyEstimator(p, s, 1.0, kDt);
  return s;
}

TEST(PeriodDrift, TwoIntervalsOffTheSameWaySetTheLastOneAndAlternatingJitterIsFiltered) {
  // A drift: 2.00 → 2.06 → 2.10 time units. Each interval is within J = 5% of 1/a, so without D
  // the relative law keeps 40% of each error: a = 0.4821 after the second, 1.2% off 1/2.10.
  // Both intervals are longer than 1/a by more than D = 1% (s(t−) = −0.030 and −0.031), so with D
  // the second sets a = 1/2.10.
  const double drift_off = Feed(RobustEq9(0.0), {200, 206, 210}).a;
  const double drift_on = Feed(RobustEq9(0.01), {200, 206, 210}).a;
  EXPECT_NEAR(drift_on, 1.0 / 2.10, 1e-12);
  EXPECT_GT(std::abs(drift_off * 2.10 - 1.0), 0.01) << drift_off;  // measured 1.2%
  // Jitter: intervals alternately 2% long and short (s(t−) alternates in sign): never followed,
  // bit for bit the relative law.
  const std::initializer_list<int> jitter = {200, 204, 196, 204, 196, 204, 196};
  EXPECT_EQ(Feed(RobustEq9(0.01), jitter).a, Feed(RobustEq9(0.0), jitter).a);
  // An interval within D of 1/a is not followed either (one 3% long, then one 0.5% long).
  EXPECT_EQ(Feed(RobustEq9(0.01), {200, 206, 203}).a, Feed(RobustEq9(0.0), {200, 206, 203}).a);
}

TEST(PeriodDrift, OffIsTheLawWithoutIt) {
  // period_drift = 0 reads no previous s(t−): the three-argument law.
  const FrequencyEstimatorParams p = RobustEq9(0.0);
  for (const double s_minus : {-0.2, -0.03, 0.0, 0.02, 0.3})
    EXPECT_EQ(LearnedSlope(p, 0.5, s_minus, -0.03), LearnedSlope(p, 0.5, s_minus)) << s_minus;
}

/// What happens after β2 2.0 → 2.5 on the coupled network (the last event of the nightly goal row
/// goal-coupled-tripod-beta-robust, fixed start of seed 1, 300 time units at each β2).
struct AfterBeta {
  /// Re-convergence, periods (the suite's figure: event → first check of the held streak, in T).
  double periods = 1e9;
  /// |a·T_pulse − 1| at the 2nd and 3rd pulses after the event: a against the pulse interval it
  /// has just measured.
  double own_interval_error[2] = {0.0, 0.0};
};

AfterBeta RunBetaEvent(double drift) {
  ControllerConfig config = MakeConfig(CpgKind::kCoupledMatsuoka, Gait::kTripod, Preset::kRobust);
  config.learner.frequency.period_drift = drift;
  AnyController c = MakeController(CpgKind::kCoupledMatsuoka, config, 1);
  // The goal rows' tolerances (issue 10): frequency 1%, order 0.15, timing 0.3 rad, 5 cycles.
  ConvergenceDetector d(ConvergenceTolerances{0.01, 0.15, 0.3, 5});
  const GaitPattern& gait = LearnerParamsOf(c).gait;
  AfterBeta r;
  // The suite's schedule: β2 2.5 → 2.0 at t = 300, 2.0 → 2.5 at t = 600 (the event measured).
  constexpr long kFirst = 30000, kSecond = 60000, kEnd = 90000;
  constexpr double kEvent = static_cast<double>(kSecond) * kDt;
  double last_pulse = 0.0;
  int pulses_after = 0;
  for (long k = 1; k <= kEnd; ++k) {
    if (k - 1 == kFirst || k - 1 == kSecond) {
      EXPECT_TRUE(d.converged) << k;
      EXPECT_TRUE(SetParameter(c, "beta2", k - 1 == kFirst ? 2.0 : 2.5));
      d.Restart(static_cast<double>(k - 1) * kDt);
    }
    StepController(c, kDt);
    const double t = static_cast<double>(k) * kDt;
    const ControllerSnapshot s = Snapshot(c);
    d.Update(s, gait, t, kDt);
    if (s.pulse) {
      if (k > kSecond) {
        ++pulses_after;
        if (pulses_after == 2 || pulses_after == 3)
          r.own_interval_error[pulses_after - 2] = std::abs(s.a * (t - last_pulse) - 1.0);
      }
      last_pulse = t;
    }
    if (k > kSecond && d.converged) {
      r.periods = (d.converged_since - kEvent) / d.meter.period;
      break;
    }
  }
  return r;
}

// The ring of five finds its new common rhythm over about three periods after β2 changes on
// oscillator 0, and each pulse interval is within J of 1/a, so without D `a` trails it: even
// against the interval it has just measured, a is 1.9% and 1.4% off at the 2nd and 3rd pulses.
// The check's own sampling (T of the cycle that just ended against the a of a pulse half a period
// earlier) is not what fails: the estimator lags. With D = 0.01 it follows the drift.
TEST(PeriodDrift, CoupledBeta2To25TakesMoreThanFivePeriodsUnlessTheDriftIsFollowed) {
  constexpr double kGoalPeriods = 5.0;  // issue 10: median at most 5 periods
  constexpr double kFrequencyTolerance = 0.01;
  const AfterBeta off = RunBetaEvent(0.0);
  const AfterBeta on = RunBetaEvent(0.01);
  // Measured: 5.2 periods without (the nightly row's median), 3.2 with.
  EXPECT_GT(off.periods, kGoalPeriods);
  EXPECT_LT(on.periods, kGoalPeriods - 1.0);
  // Measured without: 1.9% and 1.4%; with: 1.9% (the second pulse: the first interval after the
  // event jumped, so no two same-sign errors yet) and 0%.
  EXPECT_GT(off.own_interval_error[0], kFrequencyTolerance);
  EXPECT_GT(off.own_interval_error[1], kFrequencyTolerance);
  EXPECT_LT(on.own_interval_error[1], 1e-9);
}

}  // namespace
}  // namespace gaitgen
