#include "gaitgen/core/frequency_estimator.hpp"

#include <gtest/gtest.h>

namespace gaitgen {
namespace {

constexpr double kDt = 0.01;
constexpr double kTol = 1e-12;

TEST(FrequencyEstimator, DescendsWithSlopeAOutsideAPulse) {
  FrequencyEstimatorParams p;
  FrequencyEstimatorState s;
  s.s = 0.7;
  s.a = 0.5;
  EXPECT_FALSE(StepFrequencyEstimator(p, s, 0.1, kDt));
  EXPECT_NEAR(s.s, 0.7 - kDt * 0.5, kTol);  // ṡ = −a
  EXPECT_EQ(s.a, 0.5);
}

TEST(FrequencyEstimator, SlopeUpdatesOncePerPulseOnItsRisingEdge) {
  FrequencyEstimatorParams p;  // edge reset, ξ·dt = 1
  FrequencyEstimatorState s;
  s.s = 0.2;
  s.a = 0.5;
  EXPECT_TRUE(StepFrequencyEstimator(p, s, 0.99, kDt));
  const double s_minus = 0.2 - kDt * 0.5;           // s(t−)
  EXPECT_NEAR(s.a, 0.5 + p.kappa * s_minus, kTol);  // eq. 9
  EXPECT_NEAR(s.s, 1.0, kTol);                      // eq. 8 with ξ·dt = 1: reset to 1
  const double a_after = s.a;
  // The pulse goes on for several steps: no second update, s descends again.
  for (int k = 0; k < 5; ++k) EXPECT_FALSE(StepFrequencyEstimator(p, s, 0.99, kDt));
  EXPECT_EQ(s.a, a_after);
  EXPECT_NEAR(s.s, 1.0 - 5 * kDt * a_after, 1e-12);
  EXPECT_EQ(s.pulses, 1);
}

TEST(FrequencyEstimator, FlickerAroundTheThresholdIsOnePulse) {
  // Noise on the state makes p_sig flicker around θ = 0.9 inside one pass; the release level
  // (hysteresis) keeps it one pulse. Without hysteresis (release = θ) it would be five.
  for (const double release : {0.5, 0.9}) {
    FrequencyEstimatorParams p;
    p.pulse_release = release;
    FrequencyEstimatorState s;
    for (double p_sig : {0.1, 0.95, 0.85, 0.95, 0.85, 0.95, 0.85, 0.95, 0.85, 0.95, 0.3, 0.1})
      StepFrequencyEstimator(p, s, p_sig, kDt);
    EXPECT_EQ(s.pulses, release == 0.5 ? 1 : 5) << "release " << release;
  }
}

TEST(FrequencyEstimator, LevelResetHoldsSAtOneThroughThePulse) {
  FrequencyEstimatorParams p;
  p.reset = ResetMode::kLevel;
  FrequencyEstimatorState s;
  s.s = 0.2;
  s.a = 0.5;
  StepFrequencyEstimator(p, s, 0.99, kDt);
  EXPECT_NEAR(s.a, 0.5 + p.kappa * 0.2, kTol);
  for (int k = 0; k < 5; ++k) StepFrequencyEstimator(p, s, 0.99, kDt);
  EXPECT_NEAR(s.s, 1.0, kTol);
}

/// Feeds a pulse train: `width` steps of p_sig = 1 every `period` steps.
double LearnedSlope(FrequencyEstimatorParams p, int period, int width, int pulses) {
  FrequencyEstimatorState s;
  for (int k = 0; k < period * pulses; ++k) StepFrequencyEstimator(p, s, (k % period) < width ? 1.0 : 0.0, kDt);
  return s.a;
}

TEST(FrequencyEstimator, EdgeResetLearnsExactlyOneOverThePeriod) {
  // A pulse every 250 steps = 2.5 time units: a → 0.4, whatever the pulse's width.
  FrequencyEstimatorParams p;
  for (int width : {1, 5, 20}) EXPECT_NEAR(LearnedSlope(p, 250, width, 400), 0.4, 1e-6) << width;
}

TEST(FrequencyEstimator, LevelResetIsBiasedByThePulseWidth) {
  // As printed, s rests at 1 during the pulse: a → 1/(T − width·dt), not 1/T.
  FrequencyEstimatorParams p;
  p.reset = ResetMode::kLevel;
  const double a = LearnedSlope(p, 250, 20, 400);
  EXPECT_NEAR(a, 1.0 / ((250 - 20) * kDt), 0.01 * a);
  EXPECT_GT(a, 0.4 * 1.05);
}

TEST(FrequencyEstimator, PaperKappaConvergesSlowly) {
  // e_{n+1} = (1 − κT) e_n: with κ = 0.02 and T = 2.5 the error shrinks 5% per period.
  FrequencyEstimatorParams p;
  p.kappa = 0.02;
  const double after_20 = LearnedSlope(p, 250, 1, 20);
  const double after_200 = LearnedSlope(p, 250, 1, 200);
  EXPECT_GT(std::abs(after_20 - 0.4), 0.1);
  EXPECT_LT(std::abs(after_200 - 0.4), 1e-3);
}

// period_jump: where the interval since the last pulse is off 1/a by more than J, eq. 9 sets
// a = 1/T_pulse (= a/(1 − s(t−))) at once; nearer, the relative law of kappa_relative applies.
TEST(FrequencyEstimator, PeriodJumpLearnsAFarIntervalAtOnceAndFiltersANearOne) {
  FrequencyEstimatorParams p;
  p.kappa = 0.05;
  p.kappa_relative = 0.6;
  constexpr double kA = 0.45;  // learned 1/a = 2.22 time units (Matsuoka)
  for (const double jump : {0.0, 0.05}) {
    p.period_jump = jump;
    // τ × 0.7: the interval is 0.7/a, s(t−) = 0.3.
    const double far = LearnedSlope<double>(p, kA, 0.3);
    if (jump == 0.0) EXPECT_NEAR(far, kA * (1.0 + 0.6 * 0.3), kTol);  // a·T 0.70 → 0.83
    else EXPECT_NEAR(far, kA / 0.7, kTol);                            // exactly 1/T_pulse
    // A late interval (ζ 1 → 3: 1.36/a, s(t−) = −0.36).
    const double late = LearnedSlope<double>(p, kA, -0.36);
    if (jump == 0.0) EXPECT_NEAR(late, kA / (1.0 + 0.6 * 0.36), kTol);
    else EXPECT_NEAR(late, kA / 1.36, kTol);
    // 3% off (jitter, or what the relative law has left): filtered by g either way.
    EXPECT_NEAR(LearnedSlope<double>(p, kA, 0.03), kA * (1.0 + 0.6 * 0.03), kTol) << jump;
    EXPECT_NEAR(LearnedSlope<double>(p, kA, -0.03), kA / (1.0 + 0.6 * 0.03), kTol) << jump;
    // Below the relative regime (g·a ≤ κ, e.g. a from its start −0.4) the printed a + κ s(t−).
    EXPECT_NEAR(LearnedSlope<double>(p, -0.4, 0.5), -0.4 + 0.05 * 0.5, kTol) << jump;
  }
  // Without kappa_relative, period_jump does nothing (it acts in the relative regime only).
  p.kappa_relative = 0.0;
  EXPECT_NEAR(LearnedSlope<double>(p, kA, 0.3), kA + 0.05 * 0.3, kTol);
}

TEST(FrequencyEstimator, PhaseEstimateWrapsWhenSLeavesTheUnitInterval) {
  FrequencyEstimatorState s;
  s.s = 1.0;
  EXPECT_NEAR(EstimatedPhase(s), 0.0, kTol);
  s.s = 0.25;
  EXPECT_NEAR(EstimatedPhase(s), 1.5 * kPi, kTol);
  s.s = -0.25;  // a too small: s overshoots below 0
  EXPECT_NEAR(EstimatedPhase(s), 0.5 * kPi, kTol);
  s.s = 1.5;  // a negative: s climbs above 1
  EXPECT_NEAR(EstimatedPhase(s), kPi, kTol);
}

}  // namespace
}  // namespace gaitgen
