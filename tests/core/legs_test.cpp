// Controllers of N legs and with a leg mask: the six-leg step is unchanged, other leg counts and
// masks learn their pattern, and random starts (learner and CPG state) reach every pattern.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "gaitgen/core/controller.hpp"
#include "gaitgen/core/controller_batch.hpp"
#include "gaitgen/core/convergence.hpp"
#include "gaitgen/core/measures.hpp"

namespace gaitgen {
namespace {

constexpr double kDt = 0.01;

/// Steps of learning before the detector starts judging, and how long it may take after that.
constexpr long kLearnSteps = 20000;
constexpr double kJudgeTime = 400.0;

/// A Matsuoka controller on `pattern` from `seed`, its CPG state kicked uniformly in ±0.5 per
/// component as the suite's `random_cpg_state: 0.5` does (lib/robustness/src/run.cpp).
AnyController RandomStart(const GaitPattern& pattern, std::uint64_t seed) {
  AnyController c = MakeController(CpgKind::kMatsuoka, MakeConfig(CpgKind::kMatsuoka, pattern, Preset::kPlain), seed);
  Rng rng(seed ^ 0xC2B2AE3D27D4EB4Full);
  CpgVector kick = CpgVector::Zero();
  for (int k = 0; k < DimensionOf(c); ++k) kick[k] = rng.Uniform(-0.5, 0.5);
  KickCpg(c, kick);
  return c;
}

/// Whether the controller reaches its gait by the suite's full definition (ConvergenceDetector:
/// frequency, order, trigger timing and one lift-off per leg per period, for hold_periods cycles)
/// within kLearnSteps steps plus kJudgeTime, and is still there at the end; `time` gets the start
/// of the convergence.
bool Reaches(AnyController c, double& time) {
  ConvergenceDetector d;
  const long steps = kLearnSteps + static_cast<long>(kJudgeTime / kDt);
  for (long k = 1; k <= steps; ++k) {
    StepController(c, kDt);
    d.Update(Snapshot(c), LearnerParamsOf(c).gait, static_cast<double>(k) * kDt, kDt);
  }
  time = d.converged_since;
  return d.converged;
}

TEST(Legs, SixLegStepIsTheSameWhateverTheMaximumLegCount) {
  // The six-leg controller never reads legs 6 and 7 and never triggers them.
  AnyController c = MakeController(CpgKind::kMatsuoka, MakeConfig(CpgKind::kMatsuoka, Gait::kTripod, Preset::kPlain), 3);
  std::uint8_t seen = 0;
  for (int k = 0; k < 5000; ++k) {
    StepController(c, kDt);
    seen |= Snapshot(c).triggers;
  }
  EXPECT_EQ(seen, AllLegs(6));
  const ControllerSnapshot s = Snapshot(c);
  EXPECT_EQ(s.phases[6], 0.0);
  EXPECT_EQ(s.phases[7], 0.0);
  EXPECT_EQ(s.n_legs, 6);
}

TEST(Legs, LostLegsNeverTriggerAndEnablingThemRestoresTheIntactPattern) {
  AnyController c = MakeController(CpgKind::kMatsuoka, MakeConfig(CpgKind::kMatsuoka, Gait::kTripod, Preset::kPlain), 2);
  for (int k = 0; k < 20000; ++k) StepController(c, kDt);
  const GaitPattern intact = LearnerParamsOf(c).gait;
  SetLegMask(c, static_cast<LegMask>(AllLegs(6) & ~(1u << kMiddleLeft)));
  EXPECT_EQ(LegMaskOf(c), 0b101111);
  EXPECT_NEAR(LearnerParamsOf(c).gait.DutyFactor(), 2.0 / 3.0, 1e-15);
  std::uint8_t seen = 0;
  for (int k = 0; k < 10000; ++k) {
    StepController(c, kDt);
    seen |= Snapshot(c).triggers;
  }
  EXPECT_EQ(seen, 0b101111);
  // The organizer re-orders the five phases to the subset's pattern.
  EXPECT_LT(OrderError(LearnerParamsOf(c).gait, Snapshot(c).phases), 1e-3);
  // SetGait keeps the mask.
  ASSERT_TRUE(SetGait(c, Gait::kWave));
  EXPECT_EQ(LegMaskOf(c), 0b101111);
  EXPECT_NEAR(LearnerParamsOf(c).gait.DutyFactor(), 5.0 / 6.0, 1e-15);
  ASSERT_TRUE(SetGait(c, Gait::kTripod));
  SetLegMask(c, AllLegs(6));
  EXPECT_EQ(LearnerParamsOf(c).gait.delta, intact.delta);
  EXPECT_EQ(LearnerParamsOf(c).gait.alpha, intact.alpha);
  EXPECT_EQ(LearnerParamsOf(c).gait.phase_offset, intact.phase_offset);
  EXPECT_FALSE(SetGait(c, Gait::kTrot));  // six legs have no trot
}

TEST(Legs, TheBatchAgreesWithTheScalarControllerOnEightLegsAndOnAMask) {
  for (const GaitPattern& pattern :
       {*MakeNamedGaitPattern(8, Gait::kWave), MaskGaitPattern(MakeGaitPattern(Gait::kTripod), 0b011111)}) {
    ControllerParams<Matsuoka> params;
    params.learner = MakeConfig(CpgKind::kMatsuoka, pattern, Preset::kPlain).learner;
    Controller<Matsuoka> scalar;
    scalar.params = params;
    Rng rng(5);
    scalar.state.learner = InitialLearnerState<Matsuoka::kDim>(LearnerInit{}, rng, pattern.n_legs);
    ControllerBatch<Matsuoka> batch(params, 1);
    batch.set_isa(BatchIsa::kGeneric);
    batch.Set(0, scalar.state);
    std::uint8_t scalar_seen = 0, batch_seen = 0;
    for (int k = 0; k < 20000; ++k) {
      scalar.Step(kDt);
      batch.Step(kDt);
      scalar_seen |= scalar.state.learner.triggers;
      batch_seen |= batch.Get(0).learner.triggers;
    }
    const auto b = batch.Get(0);
    for (int i = 0; i < kMaxLegs; ++i) EXPECT_NEAR(b.learner.phases[i], scalar.state.learner.phases[i], 1e-6) << i;
    EXPECT_EQ(scalar_seen, pattern.active);
    EXPECT_EQ(batch_seen, pattern.active);
  }
}

struct Case {
  int n_legs;
  std::string gait;  // a name, or a duty factor
  GaitPattern pattern;
};

std::vector<Case> Cases() {
  std::vector<Case> out;
  out.push_back({4, "trot", *MakeNamedGaitPattern(4, Gait::kTrot)});
  out.push_back({4, "walk", *MakeNamedGaitPattern(4, Gait::kWalk)});
  for (Gait g : {Gait::kTripod, Gait::kTransition, Gait::kWave})
    out.push_back({6, std::string(GaitName(g)), *MakeNamedGaitPattern(6, g)});
  out.push_back({8, "duty 0.5", MakeGaitPattern(8, 0.5)});
  out.push_back({8, "duty 0.75", MakeGaitPattern(8, 0.75)});
  out.push_back({8, "wave", *MakeNamedGaitPattern(8, Gait::kWave)});
  // Masks: a hexapod without its middle left leg (the suite's disable_leg: 4), without both
  // middles, and an octopod without a front leg.
  out.push_back({6, "tripod, leg 4 lost", MaskGaitPattern(MakeGaitPattern(Gait::kTripod), 0b101111)});
  out.push_back({6, "tripod, legs 4,5 lost", MaskGaitPattern(MakeGaitPattern(Gait::kTripod), 0b001111)});
  out.push_back({8, "duty 0.5, leg 0 lost", MaskGaitPattern(MakeGaitPattern(8, 0.5), 0b11111110)});
  return out;
}

/// Random starts (learner drawn from the seed, CPG state kicked) reach every pattern: each pattern
/// is reached, and held to the end of the run, from at least 7 of 10 random starts. The counts are
/// printed.
TEST(Legs, RandomStartsReachEveryPattern) {
  constexpr int kSeeds = 10;
  int total = 0, reached = 0;
  for (const Case& c : Cases()) {
    int n = 0;
    double latest = 0.0;
    for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
      double t = 0.0;
      if (Reaches(RandomStart(c.pattern, seed), t)) {
        ++n;
        latest = std::max(latest, t);
      }
    }
    std::printf("  %d legs, %-22s reached %d of %d random starts (latest from t = %.0f)\n", c.n_legs, c.gait.c_str(), n, kSeeds,
                latest);
    // Measured (AVX2 path, seeds 1..10): 10 of 10 for trot, tripod, β = 1/2 on eight legs with and
    // without a lost leg; 9 for walk, β = 3/4 on eight legs, the hexapod without its middles; 8 for
    // transition, wave, the hexapod without leg 4; 7 for the eight-legged wave. The misses are not
    // traced here; six-leg transition and wave miss at a similar rate in the suite (issue 10).
    EXPECT_GE(n, 7) << c.n_legs << " legs " << c.gait;
    total += kSeeds;
    reached += n;
  }
  std::printf("  all: %d of %d\n", reached, total);
}

}  // namespace
}  // namespace gaitgen
