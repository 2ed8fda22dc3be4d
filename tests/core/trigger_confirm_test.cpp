// The confirmation of a lift-off peak (LearnerParams::trigger_confirm, ConfirmLiftOff in
// lift_off.hpp), the remedy for Van der Pol under observation noise (issue 10): on the slow branch
// of the cycle the noise outweighs a hind leg's output's own rise per step, the output has dozens
// of local maxima above the dominance floor, and without the confirmation the leg lifts off on
// the first. The law on a synthetic output first, then in the controller.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <variant>
#include <vector>

#include "gaitgen/core/circle.hpp"
#include "gaitgen/core/controller.hpp"
#include "gaitgen/core/lift_off.hpp"
#include "gaitgen/core/random.hpp"

namespace gaitgen {
namespace {

constexpr double kDt = 0.01;
/// The floor of the robust preset's Van der Pol runs once learned (trigger_dominance 0.8 of a
/// remembered largest output ≈ 1) and the re-arm level.
constexpr double kFloor = 0.8;
constexpr double kRearm = 0.25;
/// Steps of the slow rise: from 0.55 by 0.0012 per step (the hind leg's rise traced on the slow
/// branch, README "What the default still fails", (a)) to ≈ 0.97.
constexpr int kRiseSteps = 350;
constexpr double kRisePerStep = 0.0012;
/// The fall after the peak, per step (the fast jump of the cycle: 0.017).
constexpr double kFallPerStep = 0.017;
/// Output noise, sd per step (the traced 0.006–0.008).
constexpr double kNoise = 0.007;

/// `cycles` cycles of a leg output: a slow noisy rise, then a fast fall to 0.1 (below the re-arm
/// level), as a hind leg's output under σ = 0.01 on the slow branch of the Van der Pol cycle.
std::vector<double> NoisySlowRises(std::uint64_t seed, int cycles) {
  Rng rng(seed);
  std::vector<double> out;
  for (int c = 0; c < cycles; ++c) {
    for (int k = 0; k < kRiseSteps; ++k) out.push_back(0.55 + kRisePerStep * k + kNoise * rng.Normal());
    for (double v = 0.55 + kRisePerStep * kRiseSteps; v > 0.1; v -= kFallPerStep) out.push_back(v);
  }
  return out;
}

/// The steps at which the lift-off rule (LiftOffTrigger, floor kFloor, re-arm kRearm) reports a
/// lift-off on `out`, with the confirmation `confirm` (learned periods; 0 = the rule alone) at
/// the learned frequency `a`.
std::vector<int> LiftOffSteps(const std::vector<double>& out, double confirm, double a) {
  bool rising = false, armed = true, pending = false;
  double peak = 0.0, since = 0.0;
  std::vector<int> steps;
  for (int k = 1; k < static_cast<int>(out.size()); ++k) {
    bool trigger = LiftOffTrigger<double>(out[k], out[k - 1], kFloor, kRearm, rising, armed);
    if (confirm > 0.0)
      trigger = ConfirmLiftOff<double>(trigger, out[k], out[k - 1], a, kDt, confirm, pending, peak, since, armed);
    if (trigger) steps.push_back(k);
  }
  return steps;
}

/// Per cycle of NoisySlowRises: the first local maximum at or above kFloor, the largest output,
/// and how many local maxima reach kFloor (k: the step of the maximum).
struct Cycle {
  int first = -1, largest = -1, maxima = 0;
};
std::vector<Cycle> Cycles(const std::vector<double>& out) {
  std::vector<Cycle> cycles;
  Cycle c;
  for (int k = 1; k + 1 < static_cast<int>(out.size()); ++k) {
    if (out[k] >= kFloor && out[k] > out[k - 1] && out[k + 1] <= out[k]) {
      if (c.first < 0) c.first = k;
      ++c.maxima;
    }
    if (out[k] >= kFloor && (c.largest < 0 || out[k] > out[c.largest])) c.largest = k;
    if (out[k] < kRearm && c.first >= 0) {
      cycles.push_back(c);
      c = Cycle{};
    }
  }
  return cycles;
}

TEST(TriggerConfirm, ANoisySlowRiseLiftsOffOnItsFirstMaximumUnlessThePeakIsConfirmed) {
  // 20 steps at a = 0.125 (a period of 8 time units), as the learned periods of 19.5 steps, so
  // that the time since the peak, a sum of dt's and not exactly 20·dt, passes it on step 20.
  constexpr double kA = 0.125;
  constexpr int kConfirmSteps = 20;
  const double confirm = (kConfirmSteps - 0.5) * kDt * kA;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const std::vector<double> out = NoisySlowRises(seed, 3);
    const std::vector<Cycle> cycles = Cycles(out);
    ASSERT_EQ(cycles.size(), 3u) << seed;
    const std::vector<int> plain = LiftOffSteps(out, 0.0, kA);
    const std::vector<int> confirmed = LiftOffSteps(out, confirm, kA);
    ASSERT_EQ(plain.size(), 3u) << seed;
    ASSERT_EQ(confirmed.size(), 3u) << seed;
    for (int c = 0; c < 3; ++c) {
      // Dozens of maxima reach the floor, the first long before the largest.
      EXPECT_GT(cycles[c].maxima, 20) << seed;
      EXPECT_GT(cycles[c].largest - cycles[c].first, 100) << seed;
      // The rule alone: one step after the first; with the confirmation: 20 steps after the largest.
      EXPECT_EQ(plain[c], cycles[c].first + 1) << seed << " cycle " << c;
      EXPECT_EQ(confirmed[c], cycles[c].largest + kConfirmSteps) << seed << " cycle " << c;
    }
  }
}

TEST(TriggerConfirm, OffOrBeforeAFrequencyIsLearnedConfirmsOnTheRulesOwnStep) {
  const std::vector<double> out = NoisySlowRises(4, 2);
  const std::vector<int> plain = LiftOffSteps(out, 0.0, 0.125);
  ASSERT_FALSE(plain.empty());
  // a ≤ 0 (the learner's start, a = −0.4): at once, whatever the confirmation.
  EXPECT_EQ(LiftOffSteps(out, 0.2, -0.4), plain);
  EXPECT_EQ(LiftOffSteps(out, 0.2, 0.0), plain);
  // The law itself with confirm = 0: every candidate confirmed on its step, no state left.
  bool rising = false, armed = true, pending = false;
  double peak = 0.0, since = 0.0;
  for (int k = 1; k < static_cast<int>(out.size()); ++k) {
    const bool candidate = LiftOffTrigger<double>(out[k], out[k - 1], kFloor, kRearm, rising, armed);
    EXPECT_EQ(ConfirmLiftOff<double>(candidate, out[k], out[k - 1], 0.125, kDt, 0.0, pending, peak, since, armed), candidate);
    EXPECT_FALSE(pending);
    EXPECT_EQ(peak, 0.0);
    EXPECT_EQ(since, 0.0);
  }
}

TEST(TriggerConfirm, AHigherOutputDropsThePendingPeakAndReArmsTheLeg) {
  bool armed = false, pending = false;
  double peak = 0.0, since = 0.0;
  // A candidate at 0.85 (the output peaked one step ago), then 0.84, then 0.86 > 0.85.
  EXPECT_FALSE(ConfirmLiftOff<double>(true, 0.84, 0.85, 0.125, kDt, 0.025, pending, peak, since, armed));
  EXPECT_TRUE(pending);
  EXPECT_EQ(peak, 0.85);
  EXPECT_EQ(since, kDt);
  EXPECT_FALSE(ConfirmLiftOff<double>(false, 0.83, 0.84, 0.125, kDt, 0.025, pending, peak, since, armed));
  EXPECT_EQ(since, 2 * kDt);
  EXPECT_FALSE(armed);
  EXPECT_FALSE(ConfirmLiftOff<double>(false, 0.86, 0.83, 0.125, kDt, 0.025, pending, peak, since, armed));
  EXPECT_FALSE(pending);
  EXPECT_TRUE(armed);
  EXPECT_EQ(peak, 0.0);
  EXPECT_EQ(since, 0.0);
}

/// What a learned Van der Pol transition controller of the robust preset does per leg under
/// observation noise `sigma`: 500 time units of learning from the fixed start of `seed`, then 300
/// under the noise (one normal draw per state component and step). Per leg: the mean of φ̂ − φ_i
/// at its lift-offs (wrapped into [−π, π], rad; > 0 late) and the local maxima of its output at or
/// above the trigger floor per learned period.
struct LegTiming {
  std::array<double, kLegs> mean_offset{};
  std::array<double, kLegs> maxima_per_cycle{};
};
LegTiming TimingUnderNoise(double confirm, double sigma, std::uint64_t seed) {
  ControllerConfig config = MakeConfig(CpgKind::kVanDerPol, Gait::kTransition, Preset::kRobust);
  config.learner.trigger_confirm = confirm;
  Controller<VanDerPol> c = std::get<Controller<VanDerPol>>(MakeController(CpgKind::kVanDerPol, config, seed));
  for (int k = 0; k < 50000; ++k) c.Step(kDt);
  Rng rng(seed * 7919 + 1);
  std::array<double, kLegs> before{}, last{}, sum{};
  std::array<int, kLegs> lift_offs{}, maxima{};
  for (int i = 0; i < kLegs; ++i) before[i] = last[i] = c.state.learner.outputs[i];
  constexpr int kSteps = 30000;
  for (int k = 0; k < kSteps; ++k) {
    ControllerInput<2> input;
    for (int d = 0; d < 2; ++d) input.observation_offset[d] = sigma * rng.Normal();
    c.Step(kDt, input);
    const auto& s = c.state.learner;
    const double floor = std::max(config.learner.trigger_threshold, config.learner.trigger_dominance * s.remembered_output);
    for (int i = 0; i < kLegs; ++i) {
      const double now = s.outputs[i];
      if (last[i] > before[i] && last[i] >= now && last[i] >= floor) ++maxima[i];
      before[i] = last[i];
      last[i] = now;
      if (((s.triggers >> i) & 1u) != 0u) {
        sum[i] += std::remainder(s.phase_estimate - s.phases[i], kTwoPi);
        ++lift_offs[i];
      }
    }
  }
  LegTiming t;
  const double cycles = kSteps * kDt * c.state.learner.frequency.a;
  for (int i = 0; i < kLegs; ++i) {
    t.mean_offset[i] = lift_offs[i] > 0 ? sum[i] / lift_offs[i] : std::nan("");
    t.maxima_per_cycle[i] = maxima[i] / cycles;
  }
  return t;
}

// The root cause at the controller (docs/choices.md, "A confirmed peak"), seed 1, measured: under
// σ = 0.01 the hind legs' (3, 4) outputs have 84–85 local maxima above the floor per cycle and
// the legs lift off 1.17 rad early, the middle legs (5, 6) 71 and 0.32–0.33 rad early, the front
// legs (1, 2) on time (1.1–1.2 maxima). With the confirmation every leg lifts off 0.15–0.16 rad
// after its phase, noise or not: the cost, 0.025 of a period (0.157 rad) less the step's rounding.
TEST(TriggerConfirm, VanDerPolHindLegsLiftOffOnTheirOwnPeakUnderNoiseOnlyWithAConfirmation) {
  const LegTiming without = TimingUnderNoise(0.0, 0.01, 1);
  const LegTiming with = TimingUnderNoise(0.025, 0.01, 1);
  const LegTiming quiet = TimingUnderNoise(0.025, 0.0, 1);
  for (int leg : {2, 3}) {  // the hind legs (index = paper number − 1)
    EXPECT_GT(without.maxima_per_cycle[leg], 50.0) << leg;
    EXPECT_LT(without.mean_offset[leg], -1.0) << leg;
  }
  for (int leg : {4, 5}) EXPECT_LT(without.mean_offset[leg], -0.25) << leg;
  for (int leg = 0; leg < kLegs; ++leg) {
    EXPECT_GT(with.mean_offset[leg], 0.1) << leg;
    EXPECT_LT(with.mean_offset[leg], 0.2) << leg;
    EXPECT_NEAR(with.mean_offset[leg], quiet.mean_offset[leg], 0.03) << leg;
  }
}

TEST(TriggerConfirm, RobustPresetConfirmsOnEveryCpg) {
  for (CpgKind kind : {CpgKind::kMatsuoka, CpgKind::kVanDerPol, CpgKind::kCoupledMatsuoka}) {
    EXPECT_EQ(MakeConfig(kind, Gait::kTransition, Preset::kRobust).learner.trigger_confirm,
              kind == CpgKind::kVanDerPol ? 0.025 : 0.05);
    EXPECT_EQ(MakeConfig(kind, Gait::kTransition, Preset::kPlain).learner.trigger_confirm, 0.0);
    EXPECT_EQ(MakeConfig(kind, Gait::kTransition, Preset::kPaper).learner.trigger_confirm, 0.0);
  }
}

}  // namespace
}  // namespace gaitgen
