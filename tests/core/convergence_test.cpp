#include "gaitgen/core/convergence.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "gaitgen/core/circle.hpp"

namespace gaitgen {
namespace {

/// Step of the synthetic signals, time units.
constexpr double kDt = 0.01;
/// Period of the synthetic CPG signal, time units.
constexpr double kPeriod = 2.0;
/// Slack on a convergence time located by the detector: one step.
constexpr double kTimeTol = kDt + 1e-9;

/// A synthetic controller: y0 = sin(2πt/T) with learned frequency `a`, lift-off phases `phases`,
/// and each leg triggering when the signal's phase passes its `peak_phases` entry.
struct Synthetic {
  double a = 1.0 / kPeriod;
  LegVector phases;
  LegVector peak_phases;
  double t = 0.0;
  ControllerSnapshot Next() {
    const double t0 = t;
    t += kDt;
    ControllerSnapshot s;
    s.dim = 2;
    s.y[0] = std::sin(kTwoPi * t / kPeriod);
    s.a = a;
    s.phases = phases;
    for (int i = 0; i < kLegs; ++i) {
      // The trigger is reported one step after the peak (as the controller does).
      const double peak0 = std::floor((t0 - kDt) / kPeriod - peak_phases[i] / kTwoPi);
      const double peak1 = std::floor((t - kDt) / kPeriod - peak_phases[i] / kTwoPi);
      if (peak1 > peak0 && t > kDt) s.triggers |= static_cast<std::uint8_t>(1u << i);
    }
    return s;
  }
};

/// Phases that meet the tripod pattern exactly: left middle 0, left front/hind π, right +π.
LegVector TripodPhases() {
  LegVector p;
  p[kMiddleLeft] = 0.0;
  p[kFrontLeft] = kPi;
  p[kHindLeft] = kPi;
  p[kMiddleRight] = kPi;
  p[kFrontRight] = 0.0;
  p[kHindRight] = 0.0;
  return p;
}

Synthetic PerfectTripod() {
  Synthetic x;
  x.phases = TripodPhases();
  x.peak_phases = TripodPhases();
  return x;
}

const GaitPattern kTripod = MakeGaitPattern(Gait::kTripod);

TEST(ConvergenceDetector, PerfectSignalConvergesAfterHoldPeriods) {
  ASSERT_LT(OrderError(kTripod, TripodPhases()), 1e-12);
  ConvergenceTolerances tol;
  tol.hold_periods = 4;
  ConvergenceDetector d(tol);
  Synthetic x = PerfectTripod();
  double first_pass = NAN;
  double converged_at = NAN;
  for (int k = 0; k < 4000 && std::isnan(converged_at); ++k) {
    const ControllerSnapshot s = x.Next();
    // The first measured period may span the meter's start-up; later ones are exact.
    if (d.Update(s, kTripod, x.t, kDt) && d.checks > 1) {
      EXPECT_NEAR(d.last.period, kPeriod, 1e-6);
      EXPECT_LT(d.last.frequency_error, 1e-6);
      if (d.last.pass && std::isnan(first_pass)) first_pass = d.last.time;
    }
    if (d.converged) converged_at = x.t;
  }
  ASSERT_TRUE(d.converged);
  EXPECT_EQ(d.streak, tol.hold_periods);
  EXPECT_NEAR(d.converged_since, first_pass, kTimeTol);
  // Convergence is declared hold_periods − 1 periods after the first passing check.
  EXPECT_NEAR(converged_at - first_pass, (tol.hold_periods - 1) * kPeriod, kTimeTol);
  EXPECT_LT(d.last.timing_error, 1e-6);
}

TEST(ConvergenceDetector, WrongFrequencyNeverConverges) {
  ConvergenceTolerances tol;
  ConvergenceDetector d(tol);
  Synthetic x = PerfectTripod();
  x.a = (1.0 + 2.0 * tol.frequency) / kPeriod;
  for (int k = 0; k < 4000; ++k) d.Update(x.Next(), kTripod, x.t, kDt);
  EXPECT_GT(d.checks, 10);
  EXPECT_FALSE(d.converged);
  EXPECT_NEAR(d.last.frequency_error, 2.0 * tol.frequency, 1e-6);
}

TEST(ConvergenceDetector, WrongOrderNeverConverges) {
  ConvergenceTolerances tol;
  ConvergenceDetector d(tol);
  Synthetic x = PerfectTripod();
  x.phases[kFrontLeft] += 2.0 * tol.order;
  for (int k = 0; k < 4000; ++k) d.Update(x.Next(), kTripod, x.t, kDt);
  EXPECT_FALSE(d.converged);
  EXPECT_NEAR(d.last.order_error, 2.0 * tol.order, 1e-9);
}

TEST(ConvergenceDetector, MistimedPeaksNeverConverge) {
  ConvergenceTolerances tol;
  ConvergenceDetector d(tol);
  Synthetic x = PerfectTripod();
  x.peak_phases[kHindRight] += 2.0 * tol.timing;
  for (int k = 0; k < 4000; ++k) d.Update(x.Next(), kTripod, x.t, kDt);
  EXPECT_FALSE(d.converged);
  EXPECT_NEAR(d.last.timing_error, 2.0 * tol.timing, 2.0 * kTwoPi * kDt / kPeriod);
}

TEST(ConvergenceDetector, LegThatStopsTriggeringFailsTheTimingCheck) {
  ConvergenceDetector d;
  Synthetic x = PerfectTripod();
  for (int k = 0; k < 2000; ++k) d.Update(x.Next(), kTripod, x.t, kDt);
  ASSERT_TRUE(d.converged);
  // Leg 3 goes silent: its last peak becomes stale after kStalePeriods periods.
  for (int k = 0; k < 1000; ++k) {
    ControllerSnapshot s = x.Next();
    s.triggers &= static_cast<std::uint8_t>(~(1u << kHindLeft));
    d.Update(s, kTripod, x.t, kDt);
  }
  EXPECT_FALSE(d.converged);
  EXPECT_TRUE(std::isnan(d.last.timing_error));
}

/// "Reaches the gait" includes exactly one lift-off per leg per period: a leg that lifts off a
/// second time each cycle (a side peak 1.2 rad before its main one, so its last peak, which the
/// timing check reads, is still on time) never counts as converged.
TEST(ConvergenceDetector, ASecondLiftOffPerPeriodNeverConverges) {
  auto run = [](bool side_peak) {
    ConvergenceDetector d;
    Synthetic x = PerfectTripod();
    Synthetic side = PerfectTripod();
    side.peak_phases[kFrontLeft] -= 1.2;
    int extra = 0;
    for (int k = 0; k < 4000; ++k) {
      ControllerSnapshot s = x.Next();
      const ControllerSnapshot o = side.Next();
      if (side_peak) s.triggers |= o.triggers & (1u << kFrontLeft);
      if (d.Update(s, kTripod, x.t, kDt)) extra = std::max(extra, d.last.extra_lift_offs);
    }
    EXPECT_LT(d.last.timing_error, 0.05);
    EXPECT_LT(d.last.order_error, 1e-9);
    return std::pair(d.converged, extra);
  };
  EXPECT_EQ(run(false), std::pair(true, 0));
  EXPECT_EQ(run(true), std::pair(false, 1));
}

TEST(ConvergenceDetector, RestartMeasuresReconvergenceFromTheEvent) {
  ConvergenceTolerances tol;
  ConvergenceDetector d(tol);
  Synthetic x = PerfectTripod();
  for (int k = 0; k < 2000; ++k) d.Update(x.Next(), kTripod, x.t, kDt);
  ASSERT_TRUE(d.converged);
  const double event = x.t;
  d.Restart(event);
  EXPECT_FALSE(d.converged);
  EXPECT_TRUE(std::isnan(d.converged_since));
  for (int k = 0; k < 2000 && !d.converged; ++k) {
    const long before = d.checks;
    d.Update(x.Next(), kTripod, x.t, kDt);
    // No check of a cycle that began before the event.
    if (d.checks > before) {
      EXPECT_GE(d.last.time - d.last.period, event - 1e-9);
    }
  }
  ASSERT_TRUE(d.converged);
  // The first cycle wholly after the event ends within two periods of it.
  EXPECT_GT(d.converged_since, event);
  EXPECT_LE(d.converged_since, event + 2.0 * kPeriod + kTimeTol);
}

TEST(ConvergenceDetector, MeterStuckAfterALargeTransientIsRestarted) {
  // A start far outside the cycle (a spike to 50, then the unit oscillation) gives the period
  // meter a first level it never crosses again; the meter re-levels and the detector converges.
  ConvergenceTolerances tol;
  ConvergenceDetector d(tol);
  Synthetic x = PerfectTripod();
  ControllerSnapshot s = x.Next();
  for (int k = 0; k < 50; ++k) {
    s = x.Next();
    s.y[0] = 50.0 * (k < 25 ? k : 50 - k) / 25.0;
    d.Update(s, kTripod, x.t, kDt);
  }
  const int steps = static_cast<int>(3.0 * PeriodMeter{}.stall_time / kDt);
  for (int k = 0; k < steps; ++k) d.Update(x.Next(), kTripod, x.t, kDt);
  EXPECT_GE(d.meter.relevels, 1);
  EXPECT_TRUE(d.converged);
  EXPECT_NEAR(d.last.period, kPeriod, 1e-6);
}

TEST(ConvergenceDetector, LearnedMatsuokaControllerConverges) {
  // A real controller: the paper's learning from a random start must satisfy the detector
  // within a long run (the default tolerances are meant to accept a learned gait).
  const ControllerConfig cfg = MakeConfig(CpgKind::kMatsuoka, Gait::kTripod, Preset::kPlain);
  AnyController c = MakeController(CpgKind::kMatsuoka, cfg, 1);
  ConvergenceDetector d;
  constexpr double kRunTime = 600.0;
  const long steps = static_cast<long>(kRunTime / kDt);
  for (long k = 1; k <= steps && !d.converged; ++k) {
    StepController(c, kDt);
    d.Update(Snapshot(c), LearnerParamsOf(c).gait, static_cast<double>(k) * kDt, kDt);
  }
  ASSERT_TRUE(d.converged);
  EXPECT_LE(d.last.frequency_error, d.tolerances.frequency);
  EXPECT_LE(d.last.order_error, d.tolerances.order);
  EXPECT_LE(d.last.timing_error, d.tolerances.timing);
  EXPECT_GT(d.converged_since, 0.0);
}

}  // namespace
}  // namespace gaitgen
