// The root causes of the controller failures of issue 10, each shown on the default preset, and
// the robust preset's mechanism that removes it (each mechanism alone, the others off):
//  - a side peak takes a leg's lift-off (trigger_dominance);
//  - a pivot stranded after Van der Pol ζ 3 → 1 never pulses again (reanchor_periods);
//  - a fixed κ re-learns a slowly after τ × 0.7 (kappa_relative);
//  - the centres re-learn slowly after a gait switch on Matsuoka (learning_rate_relative);
//  - under observation noise a learned output's shoulder lifts its leg a second time
//    (dominance_memory);
//  - after an event that changes the period, the relative eq. 9 needs about five pulses to bring a
//    within 1%, and the centres learn wrong phases meanwhile (period_jump);
//  - a pivot re-anchored on the state after Van der Pol ζ 3 → 1 pulses one new period after the
//    re-anchor, although the new cycle passed it nearly a period earlier (reanchor_near_pass);
//  - after that re-anchor the legs' centres are off the new cycle too, and a tripod group goes two
//    to three new periods without a lift-off (fallback_lift_off);
//  - under observation noise a Van der Pol hind leg lifts off on the first of the noise's maxima on
//    its slow rise (trigger_confirm: tests/core/trigger_confirm_test.cpp).
// "Reaches the gait" is the ConvergenceDetector's definition, as in the robustness suite.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "gaitgen/core/controller.hpp"
#include "gaitgen/core/convergence.hpp"

namespace gaitgen {
namespace {

constexpr double kDt = 0.01;

/// A controller of `kind` and `gait` under `config`, started like the suite's reach scenarios
/// (learner drawn from `seed`, CPG state kicked by up to ±0.5 per component).
AnyController RandomStart(CpgKind kind, const ControllerConfig& config, std::uint64_t seed) {
  AnyController c = MakeController(kind, config, seed);
  RandomizeCpgState(c, 0.5, seed);
  return c;
}

/// Steps `c` for `steps` steps from time `t0`, feeding `d`; returns the end time.
double RunFor(AnyController& c, ConvergenceDetector& d, double t0, long steps) {
  double t = t0;
  for (long k = 0; k < steps; ++k) {
    StepController(c, kDt);
    t += kDt;
    d.Update(Snapshot(c), LearnerParamsOf(c).gait, t, kDt);
  }
  return t;
}

ConvergenceTolerances GoalTolerances() {
  ConvergenceTolerances t;
  t.frequency = 0.01;
  t.timing = 0.3;
  return t;
}

TEST(RandomCpgState, IsTheSuitesDrawAndLeavesTheLearnerStartAsItIs) {
  const ControllerConfig config = MakeConfig(CpgKind::kMatsuoka, Gait::kTripod, Preset::kPlain);
  AnyController plain = MakeController(CpgKind::kMatsuoka, config, 7);
  AnyController kicked = RandomStart(CpgKind::kMatsuoka, config, 7);
  AnyController again = RandomStart(CpgKind::kMatsuoka, config, 7);
  const ControllerSnapshot p = Snapshot(plain), k = Snapshot(kicked), a = Snapshot(again);
  EXPECT_EQ(k.pivot_center, p.pivot_center);  // the learner's draws are unchanged
  EXPECT_EQ(k.phases, p.phases);
  EXPECT_EQ(k.y, a.y);  // deterministic
  const CpgVector offset = k.y - p.y;
  EXPECT_GT(offset.norm(), 0.0);
  for (int i = 0; i < 4; ++i) EXPECT_LE(std::abs(offset[i]), 0.5);
  AnyController zero = MakeController(CpgKind::kMatsuoka, config, 7);
  RandomizeCpgState(zero, 0.0, 7);
  EXPECT_EQ(Snapshot(zero).y, p.y);
}

// Seed 106 of reach-matsuoka-transition: the phases are ordered and a is right, but leg 1's
// output has a side peak (≈ 0.58) where another leg peaks at ≈ 1; it reaches the trigger floor
// first and, never falling below the re-arm level before the leg's own peak, takes the lift-off.
TEST(SidePeak, TakesTheLiftOffOfARandomMatsuokaStartUnlessTheWinningNeuronTriggers) {
  ControllerConfig config = MakeConfig(CpgKind::kMatsuoka, Gait::kTransition, Preset::kPlain);
  ASSERT_EQ(config.learner.trigger_dominance, 0.0);
  for (double dominance : {0.0, 0.8}) {
    config.learner.trigger_dominance = dominance;
    AnyController c = RandomStart(CpgKind::kMatsuoka, config, 106);
    ConvergenceDetector d(GoalTolerances());
    double t = RunFor(c, d, 0.0, 50000);
    // The root cause, seen in the outputs: at leg 1's first trigger of the next period, is it the
    // winner, or is another leg's output far higher?
    double other_at_trigger = 0.0;
    double own_at_trigger = 0.0;
    ControllerSnapshot before = Snapshot(c);
    for (int k = 0; k < 300 && own_at_trigger == 0.0; ++k) {
      StepController(c, kDt);
      t += kDt;
      const ControllerSnapshot s = Snapshot(c);
      d.Update(s, config.learner.gait, t, kDt);
      if ((s.triggers & 1u) != 0) {
        own_at_trigger = before.outputs[0];  // the trigger reports the last step's peak
        for (int i = 1; i < kLegs; ++i) other_at_trigger = std::max(other_at_trigger, before.outputs[i]);
      }
      before = s;
    }
    RunFor(c, d, t, 2000);
    EXPECT_LT(d.last.order_error, 1e-6) << dominance;
    EXPECT_LT(d.last.frequency_error, 0.01) << dominance;
    if (dominance == 0.0) {
      EXPECT_LT(own_at_trigger, 0.7);    // a side peak …
      EXPECT_GT(other_at_trigger, 0.9);  // … where another leg peaks
      EXPECT_GT(d.last.timing_error, 1.0);
      EXPECT_FALSE(d.converged);
    } else {
      EXPECT_GT(own_at_trigger, 0.95);
      EXPECT_LT(d.last.timing_error, 0.1);
      EXPECT_TRUE(d.converged);
    }
  }
}

/// A Van der Pol tripod controller learned at ζ = 3 for 600 time units, then run at ζ = 1 for
/// 600 more; returns the detector (restarted at the change) and the pulses after it.
struct ZetaDrop {
  ConvergenceDetector detector;
  long pulses_after = 0;
  long reanchors = 0;
};
ZetaDrop DropZeta(const ControllerConfig& config, std::uint64_t seed) {
  AnyController c = MakeController(CpgKind::kVanDerPol, config, seed);
  ZetaDrop z{ConvergenceDetector(GoalTolerances())};
  double t = RunFor(c, z.detector, 0.0, 60000);
  EXPECT_TRUE(z.detector.converged);
  const long pulses_before = Snapshot(c).pulses;
  EXPECT_TRUE(SetParameter(c, "zeta", 1.0));
  z.detector.Restart(t);
  RunFor(c, z.detector, t, 60000);
  z.pulses_after = Snapshot(c).pulses - pulses_before;
  z.reanchors = std::get<Controller<VanDerPol>>(c).state.learner.frequency.reanchors;
  return z;
}

// Seed 3 of vdp-zeta-3-to-1-and-back (one of the 16 of 20 runs that do not re-converge).
TEST(StrandedPivot, NeverPulsesAfterVanDerPolZeta3To1UnlessItReanchors) {
  ControllerConfig config = MakeConfig(CpgKind::kVanDerPol, Gait::kTripod, Preset::kPlain);
  ASSERT_EQ(config.learner.pivot.reanchor_periods, 0.0);
  const ZetaDrop stranded = DropZeta(config, 3);
  // 600 time units at ζ = 1 are about 90 periods: not one pulse, so a keeps the ζ = 3 rhythm.
  EXPECT_EQ(stranded.pulses_after, 0);
  EXPECT_FALSE(stranded.detector.converged);
  EXPECT_GT(stranded.detector.last.frequency_error, 0.2);

  config.learner.pivot.reanchor_periods = 2.0;
  const ZetaDrop reanchored = DropZeta(config, 3);
  EXPECT_GE(reanchored.reanchors, 1);
  EXPECT_GT(reanchored.pulses_after, 80);
  EXPECT_TRUE(reanchored.detector.converged);
  EXPECT_LT(reanchored.detector.last.frequency_error, 0.01);
}

// Seed 105 of reach-vdp-tripod: the first pulse comes 40 time units after the start and eq. 9
// lifts a from −0.4 to 0.40, four times 1/T. s then falls below −1 within half a period: without
// the back-off the pivot re-anchored every half period and never pulsed again.
TEST(StrandedPivot, AnOverestimatedADoesNotKeepTheSoundPivotReanchoring) {
  ControllerConfig config = MakeConfig(CpgKind::kVanDerPol, Gait::kTripod, Preset::kPlain);
  config.learner.pivot.reanchor_periods = 2.0;
  AnyController c = RandomStart(CpgKind::kVanDerPol, config, 105);
  ConvergenceDetector d(GoalTolerances());
  RunFor(c, d, 0.0, 80000);
  EXPECT_TRUE(d.converged);
  EXPECT_LT(d.last.frequency_error, 0.01);
  EXPECT_GT(Snapshot(c).pulses, 70);
}

/// Periods (of the new rhythm) from τ × 0.7 until |a·T − 1| stays within 1%.
double PeriodsToRelearnA(const ControllerConfig& config) {
  AnyController c = MakeController(CpgKind::kMatsuoka, config, 3);
  ConvergenceDetector d(GoalTolerances());
  double t = RunFor(c, d, 0.0, 30000);
  EXPECT_TRUE(d.converged);
  SetParameter(c, "tau1", *GetParameter(c, "tau1") * 0.7);
  SetParameter(c, "tau2", *GetParameter(c, "tau2") * 0.7);
  const double change = t;
  double settled = -1.0;
  for (int k = 0; k < 30000; ++k) {
    t = RunFor(c, d, t, 1);
    const ControllerSnapshot s = Snapshot(c);
    if (d.meter.period > 0.0 && d.last.time > change + 2.0 * d.meter.period) {
      const bool within = std::abs(s.a * d.meter.period - 1.0) < 0.01;
      if (within && settled < 0.0) settled = t;
      if (!within) settled = -1.0;
    }
  }
  return settled < 0.0 ? 1e9 : (settled - change) / d.meter.period;
}

TEST(SlowFrequencyLearning, AFixedKappaNeedsMoreThanFifteenPeriodsAfterTauTimes07) {
  ControllerConfig config = MakeConfig(CpgKind::kMatsuoka, Gait::kWave, Preset::kPlain);
  ASSERT_EQ(config.learner.frequency.kappa_relative, 0.0);
  // The error shrinks by 1 − κT = 1 − 0.05·1.55 per period: 30% → 1% takes ≈ 43 periods.
  EXPECT_GT(PeriodsToRelearnA(config), 15.0);
  config.learner.frequency.kappa_relative = 0.5;
  // By 1 − g = ½ per period: 30% → 1% in about five.
  EXPECT_LT(PeriodsToRelearnA(config), 8.0);
}

/// Periods (of the new rhythm) from Van der Pol ζ 3 → 1 until the controller has re-converged by
/// the full definition (the first check of the held streak), as vdp-zeta-3-to-1-and-back of
/// The nightly goal rows run it: the fixed start of `seed`, 500 time units at ζ = 3, then 500 at ζ = 1.
double PeriodsToReconvergeAfterZeta3To1(const ControllerConfig& config, std::uint64_t seed) {
  AnyController c = MakeController(CpgKind::kVanDerPol, config, seed);
  ConvergenceDetector d(GoalTolerances());
  double t = RunFor(c, d, 0.0, 50000);
  EXPECT_TRUE(d.converged) << seed;
  EXPECT_TRUE(SetParameter(c, "zeta", 1.0));
  const double change = t;
  d.Restart(t);
  RunFor(c, d, t, 50000);
  return d.converged ? (d.converged_since - change) / d.meter.period : 1e9;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// τ × 0.7 (matsuoka-time-constants-scaled): the pulse interval is 0.7 of the learned period, and
// the relative eq. 9 (g = 0.6) multiplies a·T by 1 + g(1 − a·T) per pulse: 0.70, 0.83, 0.91, 0.96,
// 0.98, 0.99, so a is within 1% only after five or six pulses. With period_jump the first interval
// wholly at the new rhythm sets a = 1/T.
TEST(FrequencyLag, TheRelativeEq9NeedsFivePeriodsAfterTauTimes07UnlessAFarIntervalJumps) {
  ControllerConfig config = MakeConfig(CpgKind::kMatsuoka, Gait::kWave, Preset::kRobust);
  ASSERT_EQ(config.learner.frequency.period_jump, 0.05);
  config.learner.frequency.period_drift = 0.0;  // it would follow this drift too (period_drift_test.cpp)
  config.learner.frequency.period_jump = 0.0;
  const double relative = PeriodsToRelearnA(config);
  config.learner.frequency.period_jump = 0.05;
  const double jump = PeriodsToRelearnA(config);
  EXPECT_GT(relative, 4.5) << jump;  // measured 4.98 periods (seed 3)
  EXPECT_LT(jump, 3.0) << relative;  // measured 2.58
}

// Van der Pol ζ 3 → 1 (the event whose median was 7.0 periods in the nightly goal rows): the last check to
// hold was the frequency (|aT − 1| 1–3% after five periods) and, behind it, the timing of legs
// whose centres had learned the states of wrong phases while a was wrong. With period_jump a is
// right one pulse after the first whole interval at ζ = 1 (or after a re-anchor, one pulse
// later); re-anchoring after 1.5 learned periods instead of 2 starts that interval half a ζ = 3
// period sooner when the pivot is stranded.
TEST(FrequencyLag, VanDerPolZeta3To1TakesMoreThanFivePeriodsUnlessAFarIntervalJumps) {
  constexpr int kSeeds = 10;
  constexpr double kGoalPeriods = 5.0;  // issue 10: median at most 5 periods
  ControllerConfig config = MakeConfig(CpgKind::kVanDerPol, Gait::kTripod, Preset::kRobust);
  ASSERT_EQ(config.learner.pivot.reanchor_periods, 1.5);
  config.learner.frequency.period_drift = 0.0;  // it would follow this drift too (period_drift_test.cpp)
  for (const bool remedy : {false, true}) {
    config.learner.frequency.period_jump = remedy ? 0.05 : 0.0;
    config.learner.pivot.reanchor_periods = remedy ? 1.5 : 2.0;
    std::vector<double> periods;
    for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) periods.push_back(PeriodsToReconvergeAfterZeta3To1(config, seed));
    const double median = Median(periods);
    // Measured (seeds 1–10): median 7.0, worst 8.0 periods without; 4.0, worst 5.0 with.
    if (remedy) EXPECT_LE(median, kGoalPeriods);
    else EXPECT_GT(median, kGoalPeriods + 1.0);
  }
}

/// Periods from a switch tripod → wave (after 300 time units of tripod from the fixed start of
/// `seed`) until the controller has re-converged (the first check of the held streak), or 1e9.
double PeriodsToWaveAfterSwitch(const ControllerConfig& config, std::uint64_t seed) {
  AnyController c = MakeController(CpgKind::kMatsuoka, config, seed);
  ConvergenceDetector d(GoalTolerances());
  double t = RunFor(c, d, 0.0, 30000);
  EXPECT_TRUE(d.converged) << seed;
  EXPECT_TRUE(SetGait(c, Gait::kWave));
  const double change = t;
  d.Restart(t);
  RunFor(c, d, t, 30000);
  return d.converged ? (d.converged_since - change) / d.meter.period : 1e9;
}

// Matsuoka tripod → wave (matsuoka-gait-switch of the suite): the phases re-order within a period
// or two, but each leg's centre must travel to the state at its new phase, and eq. 1 at the rate
// 1 moves it only about 13% of the way per Matsuoka period (its target is non-zero for 6% of the
// cycle). The rate max(1, h·a) with h = 12 (≈ 5.4 on Matsuoka) brings every run back within 8.
TEST(SlowCentres, MatsuokaGaitSwitchTakesAboutFifteenPeriodsUnlessEq1FollowsA) {
  ControllerConfig config = MakeConfig(CpgKind::kMatsuoka, Gait::kTripod, Preset::kRobust);
  // Measured (seeds 1–10): 13.6–18.6 periods at h = 0, 6 of 10 beyond 15; 3.6–4.6 at h = 12.
  constexpr int kSeeds = 10;
  constexpr double kGoalPeriods = 15.0;
  constexpr double kFastPeriods = 8.0;
  for (double h : {0.0, 12.0}) {
    config.learner.rbf.learning_rate_relative = h;
    int within_goal = 0;
    double worst = 0.0;
    for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
      const double periods = PeriodsToWaveAfterSwitch(config, seed);
      within_goal += periods <= kGoalPeriods ? 1 : 0;
      worst = std::max(worst, periods);
    }
    if (h == 0.0) {
      EXPECT_LE(within_goal, kSeeds / 2);
      EXPECT_GT(worst, kGoalPeriods);
    } else {
      EXPECT_EQ(within_goal, kSeeds);
      EXPECT_LT(worst, kFastPeriods);
    }
  }
}

/// The local maxima of leg 0's output over `steps` noise-free steps of `c`.
std::vector<double> LocalMaximaOfLeg0(AnyController& c, int steps) {
  std::vector<double> maxima;
  double before = Snapshot(c).outputs[0], last = before;
  for (int k = 0; k < steps; ++k) {
    StepController(c, kDt);
    const double now = Snapshot(c).outputs[0];
    if (last > before && last >= now) maxima.push_back(last);
    before = last;
    last = now;
  }
  return maxima;
}

/// Lift-offs that came less than half a period after the same leg's previous one (the detector's
/// extra_lift_offs) in 600 time units under observation noise σ = 0.02, after 300 time units of
/// learning the Matsuoka tripod from the fixed start of `seed`.
long ExtraLiftOffsUnderNoise(const ControllerConfig& config, std::uint64_t seed) {
  AnyController c = MakeController(CpgKind::kMatsuoka, config, seed);
  ConvergenceDetector d(GoalTolerances());
  double t = RunFor(c, d, 0.0, 30000);
  EXPECT_TRUE(d.converged) << seed;
  d.Restart(t);
  Rng rng(seed * 7919 + 1);
  long extra = 0;
  for (int k = 0; k < 60000; ++k) {
    CpgVector offset = CpgVector::Zero();
    for (int i = 0; i < DimensionOf(c); ++i) offset[i] = 0.02 * rng.Normal();
    StepController(c, kDt, offset);
    t += kDt;
    if (d.Update(Snapshot(c), LearnerParamsOf(c).gait, t, kDt)) extra += d.last.extra_lift_offs;
  }
  return extra;
}

// matsuoka-kick-and-noise's noise event: the cycle passes a learned Matsuoka centre a second time
// half a period after its peak, and the output has a shoulder there below the trigger floor 0.5
// while no other leg is near its own peak. Noise σ = 0.02 moves the output by about ±0.05 there:
// the shoulder crosses the floor (the output fell below the re-arm level 0.25 in between) and the
// leg lifts off twice per period. The dominance rule of one step cannot see it (every output is
// low then); remembering the largest output over 8 learned periods raises the floor to ≈ 0.75.
TEST(NoiseShoulder, LiftsALegTwicePerPeriodUnlessTheDominanceRemembers) {
  ControllerConfig config = MakeConfig(CpgKind::kMatsuoka, Gait::kTripod, Preset::kRobust);
  config.learner.dominance_memory = 0.0;
  {
    // The shoulder, noise-free after learning (seed 4): the peak ≈ 1 and a second maximum that
    // the floor 0.5 rejects only by a small margin (measured 0.436).
    AnyController c = MakeController(CpgKind::kMatsuoka, config, 4);
    for (int k = 0; k < 30000; ++k) StepController(c, kDt);
    std::vector<double> maxima = LocalMaximaOfLeg0(c, 222);  // one period, T = 2.22
    std::sort(maxima.begin(), maxima.end());
    ASSERT_GE(maxima.size(), 2u);
    EXPECT_GT(maxima.back(), 0.95);
    EXPECT_GT(maxima[maxima.size() - 2], 0.35);
    EXPECT_LT(maxima[maxima.size() - 2], config.learner.trigger_threshold);
  }
  // Seeds 4, 8 and 10 (measured: 262, 131 and 266 of 270 checks had extra lift-offs without the
  // memory; none with it).
  for (double memory : {0.0, 8.0}) {
    config.learner.dominance_memory = memory;
    for (std::uint64_t seed : {4u, 8u, 10u}) {
      const long extra = ExtraLiftOffsUnderNoise(config, seed);
      if (memory == 0.0) EXPECT_GT(extra, 100) << seed;
      else EXPECT_EQ(extra, 0) << seed;
    }
  }
}

/// The smallest per-leg maximum of the outputs over `steps` steps, and the lift-offs per leg.
struct PeaksAndLiftOffs {
  double min_peak = 1.0;
  std::array<int, kLegs> lift_offs{};
};
PeaksAndLiftOffs MeasurePeaks(AnyController& c, int steps) {
  std::array<double, kLegs> peak{};
  PeaksAndLiftOffs r;
  for (int k = 0; k < steps; ++k) {
    StepController(c, kDt);
    const ControllerSnapshot s = Snapshot(c);
    for (int i = 0; i < kLegs; ++i) {
      peak[i] = std::max(peak[i], s.outputs[i]);
      if ((s.triggers & (1u << i)) != 0) ++r.lift_offs[i];
    }
  }
  for (double p : peak) r.min_peak = std::min(r.min_peak, p);
  return r;
}

TEST(JumpCentres, TwoVanDerPolLegsNeverLiftOffUnlessTheTargetWindowIsNarrow) {
  // Seed 104 of reach-vdp-transition (robustness/suites/nightly.yaml, goal-*): two legs' phases fall on
  // the fast jump of the ζ = 3 relaxation cycle. At ψ_φ = 20 eq. 1 averages the states of about
  // 0.4 rad of phase, a long curved stretch there, so the centre lies inside the curve and the
  // output peaks at ≈ 0.60 (gaitgen learn ... --seed 104 --random-cpg-state 0.5 --preset robust
  // --iterations 80000 --set psi_phase=20 learning_rate_relative=12: min peak 0.604, lift-offs
  // 1 1 0 0 1 1 per period); dominance_memory's floor ≈ 0.8 rejects both of its peaks. The robust
  // preset's ψ_φ = 80 on Van der Pol halves the window (min peak 0.886), and h = 36 keeps the share
  // of the way a centre moves per period (h·a·window) at least what it was.
  ControllerConfig config = MakeConfig(CpgKind::kVanDerPol, Gait::kTransition, Preset::kRobust);
  ASSERT_EQ(config.learner.rbf.psi_phase, 80.0);
  constexpr int kPeriods = 10;
  constexpr int kPeriodSteps = 911;  // T = 9.11 time units at ζ = 3 (gaitgen learn, seed 104)
  for (bool narrow : {false, true}) {
    if (!narrow) {
      config.learner.rbf.psi_phase = 20.0;
      config.learner.rbf.learning_rate_relative = 12.0;
    } else {
      config = MakeConfig(CpgKind::kVanDerPol, Gait::kTransition, Preset::kRobust);
    }
    AnyController c = RandomStart(CpgKind::kVanDerPol, config, 104);
    for (long k = 0; k < 80000; ++k) StepController(c, kDt);
    const PeaksAndLiftOffs m = MeasurePeaks(c, kPeriods * kPeriodSteps);
    int silent_legs = 0;
    for (int n : m.lift_offs) silent_legs += n == 0 ? 1 : 0;
    if (!narrow) {
      EXPECT_LT(m.min_peak, 0.7);  // measured 0.604
      EXPECT_EQ(silent_legs, 2);   // legs 2 and 3 never lift off
    } else {
      EXPECT_GT(m.min_peak, 0.85);  // measured 0.886, above dominance_memory's floor ≈ 0.8
      for (int n : m.lift_offs) EXPECT_NEAR(n, kPeriods, 1) << "lift-offs in " << kPeriods << " periods";
    }
  }
}

/// Time units from Van der Pol ζ 3 → 1 (after 360 time units at ζ = 3 from the fixed start of
/// `seed`, the world scenario's learning and 20 s of walking at 8 time units per second) until
/// |a·T − 1| ≤ `tolerance` with T the ζ = 1 period, or 1e9.
double TimeToASwingCanUse(const ControllerConfig& config, std::uint64_t seed, double tolerance) {
  constexpr double kZeta1Period = 6.71;  // measured pulse intervals at ζ = 1 (6.71–6.72)
  AnyController c = MakeController(CpgKind::kVanDerPol, config, seed);
  for (int k = 0; k < 36000; ++k) StepController(c, kDt);
  EXPECT_TRUE(SetParameter(c, "zeta", 1.0));
  for (int k = 1; k <= 6000; ++k) {
    StepController(c, kDt);
    if (std::abs(Snapshot(c).a * kZeta1Period - 1.0) <= tolerance) return k * kDt;
  }
  return 1e9;
}

// Van der Pol ζ 3 → 1 in the world (vdp-*-world-zeta of the nightly suite) lost 1.0–1.5 gait
// cycles, median of 10 walks, where every other world event lost at most one. Traced (seeds 3, 4,
// 9, 10): the walk loses its travel while `a` is still the ζ = 3 one, which times each swing 36%
// too long (two tripods in the air at once, short strides), or while the legs do not lift off at
// all. In those seeds the pivot is stranded, and the new cycle passes it at 0.37–0.38 state units
// (p_sig 0.86–0.87, below θ = 0.9) about one ζ = 1 period before the re-anchor (1.5 learned
// periods after the last pulse); re-anchored on the state at that moment, the pivot first pulses
// one ζ = 1 period later. Re-anchored on the near pass, it pulses one period after the near pass.
TEST(NearPassReanchor, VanDerPolZeta3To1LearnsTheNewPeriodSoonerWhenThePivotMovesToItsNearPass) {
  // A swing timed within 10% of the new period; the first interval after a re-anchor is a few
  // percent short (the pulse rises where the state enters its reach), so 1% would measure the
  // pulse after it, which period_jump brings one period later in both forms.
  constexpr double kSwingTolerance = 0.1;
  // At least half a ζ = 1 period sooner in every seed.
  constexpr double kNearPassGain = 3.4;
  ControllerConfig config = MakeConfig(CpgKind::kVanDerPol, Gait::kTripod, Preset::kRobust);
  ASSERT_EQ(config.learner.pivot.reanchor_near_pass, 0.5);
  std::vector<double> on_state, on_near_pass;
  for (std::uint64_t seed : {3, 4, 9, 10}) {
    config.learner.pivot.reanchor_near_pass = 0.0;
    on_state.push_back(TimeToASwingCanUse(config, seed, kSwingTolerance));
    config.learner.pivot.reanchor_near_pass = 0.5;
    on_near_pass.push_back(TimeToASwingCanUse(config, seed, kSwingTolerance));
  }
  for (std::size_t i = 0; i < on_state.size(); ++i) {
    // Measured (time units after the event, seeds 3, 4, 9, 10): 17.26, 16.53, 16.73, 12.39 on the
    // state; 10.95, 10.30, 10.44, 7.09 on the near pass (5.3–6.3 sooner).
    EXPECT_LT(on_near_pass[i], on_state[i] - kNearPassGain)
        << "seed index " << i << ": " << on_state[i] << " -> " << on_near_pass[i];
    EXPECT_LT(on_near_pass[i], 1e9);
  }
}

/// The longest and the shortest time (time units) between two lift-offs of one leg in the 40 time
/// units after Van der Pol ζ 3 → 1 (at the same moment as TimeToASwingCanUse), counted from the
/// event for each leg's first.
struct LiftOffGaps {
  double longest = 0.0;
  double shortest = 1e9;
};
LiftOffGaps LiftOffGapsAfterZeta3To1(const ControllerConfig& config, std::uint64_t seed) {
  AnyController c = MakeController(CpgKind::kVanDerPol, config, seed);
  for (int k = 0; k < 36000; ++k) StepController(c, kDt);
  EXPECT_TRUE(SetParameter(c, "zeta", 1.0));
  std::array<double, kLegs> last{};
  std::array<bool, kLegs> lifted{};
  LiftOffGaps g;
  for (int k = 1; k <= 4000; ++k) {
    StepController(c, kDt);
    const ControllerSnapshot s = Snapshot(c);
    for (int i = 0; i < kLegs; ++i) {
      if (((s.triggers >> i) & 1u) == 0) continue;
      const double t = k * kDt;
      g.longest = std::max(g.longest, t - last[i]);
      if (lifted[i]) g.shortest = std::min(g.shortest, t - last[i]);
      last[i] = t;
      lifted[i] = true;
    }
  }
  for (int i = 0; i < kLegs; ++i) g.longest = std::max(g.longest, 40.0 - last[i]);
  return g;
}

// After the near-pass re-anchor `a` is right from the first pulse (NearPassReanchor), yet the walk
// still lost more than a gait cycle on the tripod (nightly vdp-tripod-world-zeta, robust: median
// 1.31). Traced (the controller alone, seeds 1–10): in the seeds whose pivot re-anchors on a near
// pass (3, 4, 6, 8, 9, 10) the legs' centres are off the new cycle as the pivot was; each centre
// learns the new cycle's state on its first pass at the right phase estimate, so its output
// reaches the dominance floor only on the pass after: a tripod group goes 13.8–20.1 time units
// (2–3 ζ = 1 periods of 6.71) without a lift-off, and in the world its stance legs run off the
// back of their stride. The phase-timed fallback lifts those legs on the first pass, by φ̂.
TEST(FallbackLiftOff, LegsOffTheNewCycleLiftOffAPeriodSoonerAfterANearPassReanchor) {
  constexpr double kZeta1Period = 6.71;  // measured pulse intervals at ζ = 1
  // Without the fallback a leg misses at least one lift-off: a gap of more than two periods.
  constexpr double kMissedTwice = 2.0 * kZeta1Period;
  // With it every gap is shorter by at least this (measured 6.3–10.8 shorter).
  constexpr double kGain = 4.0;
  // No leg lifts off twice within half a new period (a fallback on top of the leg's own peak).
  constexpr double kNoDoubleLift = 0.5 * kZeta1Period;
  ControllerConfig config = MakeConfig(CpgKind::kVanDerPol, Gait::kTripod, Preset::kRobust);
  ASSERT_EQ(config.learner.fallback_lift_off, 2.0);
  for (std::uint64_t seed : {3, 6, 9, 10}) {
    config.learner.fallback_lift_off = 0.0;
    const LiftOffGaps off = LiftOffGapsAfterZeta3To1(config, seed);
    config.learner.fallback_lift_off = 2.0;
    const LiftOffGaps on = LiftOffGapsAfterZeta3To1(config, seed);
    // Measured longest gaps, seeds 3, 6, 9, 10: 20.1, 13.9, 19.0, 13.8 without; 9.3, 9.1, 12.7,
    // 7.3 with.
    EXPECT_GT(off.longest, kMissedTwice) << "seed " << seed;
    EXPECT_LT(on.longest, kMissedTwice) << "seed " << seed;
    EXPECT_LT(on.longest, off.longest - kGain) << "seed " << seed;
    EXPECT_GT(on.shortest, kNoDoubleLift) << "seed " << seed;
  }
}

// The fallback acts only after a near-pass re-anchor: from a fresh start, where none happens, the
// robust controller with and without it is the same controller, bit for bit.
TEST(FallbackLiftOff, LeavesARunWithoutANearPassReanchorUnchanged) {
  for (std::uint64_t seed : {1, 2}) {
    ControllerConfig config = MakeConfig(CpgKind::kMatsuoka, Gait::kTripod, Preset::kRobust);
    AnyController with = MakeController(CpgKind::kMatsuoka, config, seed);
    config.learner.fallback_lift_off = 0.0;
    AnyController without = MakeController(CpgKind::kMatsuoka, config, seed);
    for (int k = 0; k < 20000; ++k) {
      StepController(with, kDt);
      StepController(without, kDt);
      ASSERT_EQ(Snapshot(with).triggers, Snapshot(without).triggers) << "seed " << seed << " step " << k;
    }
    EXPECT_EQ(Snapshot(with).centers, Snapshot(without).centers);
    EXPECT_EQ(Snapshot(with).a, Snapshot(without).a);
  }
}

TEST(RobustPreset, HasEveryMechanismOnAndTheOtherPresetsNone) {
  for (CpgKind kind : {CpgKind::kMatsuoka, CpgKind::kVanDerPol, CpgKind::kCoupledMatsuoka}) {
    const ControllerConfig r = MakeConfig(kind, Gait::kWave, Preset::kRobust);
    EXPECT_EQ(r.learner.trigger_dominance, 0.8);
    EXPECT_EQ(r.learner.pivot.reanchor_periods, 1.5);
    EXPECT_EQ(r.learner.pivot.reanchor_near_pass, 0.5);
    EXPECT_EQ(r.learner.frequency.kappa_relative, 0.6);
    EXPECT_EQ(r.learner.frequency.period_jump, 0.05);
    EXPECT_EQ(r.learner.rbf.learning_rate_relative, kind == CpgKind::kVanDerPol ? 36.0 : 12.0);
    EXPECT_EQ(r.learner.rbf.psi_phase, kind == CpgKind::kVanDerPol ? 80.0 : 20.0);
    EXPECT_EQ(r.learner.dominance_memory, 8.0);
    EXPECT_EQ(r.learner.fallback_lift_off, 2.0);
    EXPECT_EQ(r.learner.trigger_confirm, kind == CpgKind::kVanDerPol ? 0.025 : 0.05);
    for (Preset p : {Preset::kPaper, Preset::kPlain}) {
      const ControllerConfig c = MakeConfig(kind, Gait::kWave, p);
      EXPECT_EQ(c.learner.trigger_dominance, 0.0);
      EXPECT_EQ(c.learner.pivot.reanchor_periods, 0.0);
      EXPECT_EQ(c.learner.pivot.reanchor_near_pass, 0.0);
      EXPECT_EQ(c.learner.frequency.kappa_relative, 0.0);
      EXPECT_EQ(c.learner.frequency.period_jump, 0.0);
      EXPECT_EQ(c.learner.rbf.learning_rate_relative, 0.0);
      EXPECT_EQ(c.learner.dominance_memory, 0.0);
      EXPECT_EQ(c.learner.fallback_lift_off, 0.0);
      EXPECT_EQ(c.learner.trigger_confirm, 0.0);
    }
  }
  EXPECT_EQ(ParsePreset("robust"), Preset::kRobust);
  EXPECT_EQ(PresetName(Preset::kRobust), "robust");
}

}  // namespace
}  // namespace gaitgen
