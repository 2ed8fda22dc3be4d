// ControllerBatch<Cpg> against the scalar Controller<Cpg>: same parameters, same initial states
// (MakeController with one seed per controller), stepped side by side.

#include "gaitgen/core/controller_batch.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <utility>
#include <vector>

#include "gaitgen/core/controller.hpp"

namespace gaitgen {
namespace {

/// The paper's Euler step, CPG time units.
constexpr double kDt = 0.01;
/// Controllers per batch: not a multiple of kBatchLanes, so a partly filled block is exercised.
constexpr int kControllers = 2 * kBatchLanes + 3;
/// Steps compared state by state (a few CPG periods, through the learning transient).
constexpr int kSteps = 3000;
/// Largest difference allowed in any continuous quantity after kSteps, state units / rad /
/// (1/time). The batch's exp, sin and wrap differ from std::exp, std::sin and std::fmod by an
/// ulp or two (and its AVX paths contract to FMA); on the contracting learning dynamics those
/// round-off differences stay near 1e-13 over thousands of steps, so 1e-9 is loose for round-off
/// and tight for any change of formula.
constexpr double kStateTolerance = 1e-9;
/// Steps of the full learning run whose learned frequency is compared at the end.
constexpr int kLearningSteps = 20000;
/// Largest |a_batch − a_scalar| after the full run, 1/time (a ≈ 0.7–1; a formula error moves it
/// by more than 1e-3).
constexpr double kLearnedFrequencyTolerance = 1e-7;

template <class Cpg>
std::vector<Controller<Cpg>> MakeScalars(const ControllerConfig& config, int n) {
  std::vector<Controller<Cpg>> out;
  for (int i = 0; i < n; ++i)
    out.push_back(std::get<Controller<Cpg>>(MakeController(Cpg::kKind, config, 100 + static_cast<std::uint64_t>(i))));
  return out;
}

template <class Cpg>
ControllerBatch<Cpg> MakeBatch(const std::vector<Controller<Cpg>>& scalars) {
  ControllerBatch<Cpg> batch(scalars.front().params, static_cast<int>(scalars.size()));
  for (int i = 0; i < static_cast<int>(scalars.size()); ++i) batch.Set(i, scalars[i].state);
  return batch;
}

/// Steps the batch and each scalar controller `steps` times, comparing every lane's lift-off
/// triggers after each step. Returns {triggers the scalars produced, steps × lanes that differ}.
template <class Cpg>
std::pair<long, long> StepBothComparingTriggers(ControllerBatch<Cpg>& batch, std::vector<Controller<Cpg>>& scalars, int steps) {
  long mismatches = 0, triggers = 0;
  for (int k = 0; k < steps; ++k) {
    batch.Step(kDt);
    for (int i = 0; i < static_cast<int>(scalars.size()); ++i) {
      scalars[i].Step(kDt);
      const std::uint8_t t = scalars[i].state.learner.triggers;
      triggers += __builtin_popcount(t);
      if (batch.Get(i).learner.triggers != t) ++mismatches;
    }
  }
  return {triggers, mismatches};
}

/// Largest difference between two controller states over every continuous quantity.
template <class Cpg>
double MaxDifference(const ControllerState<Cpg>& x, const ControllerState<Cpg>& y) {
  double d = 0.0;
  auto take = [&d](double a, double b) { d = std::max(d, std::abs(a - b)); };
  auto take_vec = [&take](const auto& a, const auto& b) {
    for (int k = 0; k < static_cast<int>(a.size()); ++k) take(a[k], b[k]);
  };
  if constexpr (std::is_same_v<Cpg, CoupledMatsuoka>) {
    for (int o = 0; o < kNetworkOscillators; ++o) take_vec(x.cpg.y[o], y.cpg.y[o]);
  } else {
    take_vec(x.cpg.y, y.cpg.y);
  }
  const auto& a = x.learner;
  const auto& b = y.learner;
  take_vec(a.pivot.w, b.pivot.w);
  take(a.pivot.epsilon, b.pivot.epsilon);
  take_vec(a.pivot.near_w, b.pivot.near_w);
  take(a.pivot.near_s, b.pivot.near_s);
  take(a.fallback_left, b.fallback_left);
  take_vec(a.since_lift, b.since_lift);
  take_vec(a.pending_peak, b.pending_peak);
  take_vec(a.since_pending, b.since_pending);
  take(a.frequency.s, b.frequency.s);
  take(a.frequency.a, b.frequency.a);
  take(a.pivot_activation, b.pivot_activation);
  take(a.remembered_output, b.remembered_output);
  take_vec(a.targets, b.targets);
  take_vec(a.outputs, b.outputs);
  for (int i = 0; i < kLegs; ++i) take_vec(a.centers.col(i), b.centers.col(i));
  // Phases live on the circle: compare the shorter arc.
  for (int i = 0; i < kLegs; ++i) d = std::max(d, CircleDistance(a.phases[i], b.phases[i]));
  d = std::max(d, CircleDistance(a.phase_estimate, b.phase_estimate));
  return d;
}

template <class Cpg>
class ControllerBatchTest : public ::testing::Test {};
using CpgTypes = ::testing::Types<Matsuoka, VanDerPol, CoupledMatsuoka>;
TYPED_TEST_SUITE(ControllerBatchTest, CpgTypes);

TYPED_TEST(ControllerBatchTest, SetThenGetIsIdentity) {
  auto scalars = MakeScalars<TypeParam>(MakeConfig(TypeParam::kKind, Gait::kTripod, Preset::kPlain), kControllers);
  // The robust mechanisms' state too, with values a fresh start does not have (different per
  // controller, so a field stored in the wrong lane shows).
  for (int i = 0; i < kControllers; ++i) {
    auto& x = scalars[i].state.learner;
    for (int k = 0; k < TypeParam::kDim; ++k) x.pivot.near_w[k] = 0.1 * (i + 1) + k;
    x.pivot.near_s = 0.5 - 0.01 * i;
    x.pivot.near_pass = i % 2 == 0;
    x.pivot.rising = i % 3 == 0;
    x.pivot.reanchored_on_near_pass = i % 5 == 0;
    x.fallback_left = 0.25 * i;
    for (int leg = 0; leg < kMaxLegs; ++leg) x.since_lift[leg] = 0.5 * i + leg;
    x.pending = static_cast<std::uint8_t>(37 * i + 11);
    for (int leg = 0; leg < kMaxLegs; ++leg) x.pending_peak[leg] = 0.9 - 0.01 * i - 0.001 * leg;
    for (int leg = 0; leg < kMaxLegs; ++leg) x.since_pending[leg] = 0.01 * i + 0.1 * leg;
  }
  const auto batch = MakeBatch(scalars);
  ASSERT_EQ(batch.size(), kControllers);
  for (int i = 0; i < kControllers; ++i) {
    const auto s = batch.Get(i);
    const auto& ref = scalars[i].state;
    EXPECT_EQ(MaxDifference<TypeParam>(s, ref), 0.0) << "controller " << i;
    EXPECT_EQ(s.steps, ref.steps);
    EXPECT_EQ(s.learner.frequency.pulses, ref.learner.frequency.pulses);
    EXPECT_EQ(s.learner.pivot.near_pass, ref.learner.pivot.near_pass) << "controller " << i;
    EXPECT_EQ(s.learner.pivot.rising, ref.learner.pivot.rising) << "controller " << i;
    EXPECT_EQ(s.learner.pivot.reanchored_on_near_pass, ref.learner.pivot.reanchored_on_near_pass) << "controller " << i;
    for (int leg = kLegs; leg < kMaxLegs; ++leg) EXPECT_EQ(s.learner.since_lift[leg], ref.learner.since_lift[leg]);
    EXPECT_EQ(s.learner.pending, ref.learner.pending) << "controller " << i;
    for (int leg = kLegs; leg < kMaxLegs; ++leg) {
      EXPECT_EQ(s.learner.pending_peak[leg], ref.learner.pending_peak[leg]);
      EXPECT_EQ(s.learner.since_pending[leg], ref.learner.since_pending[leg]);
    }
  }
}

TYPED_TEST(ControllerBatchTest, MatchesScalarControllersStepByStep) {
  auto scalars = MakeScalars<TypeParam>(MakeConfig(TypeParam::kKind, Gait::kTripod, Preset::kPlain), kControllers);
  auto batch = MakeBatch(scalars);
  double worst = 0.0;
  for (int k = 0; k < kSteps; ++k) {
    batch.Step(kDt);
    for (auto& c : scalars) c.Step(kDt);
  }
  for (int i = 0; i < kControllers; ++i) {
    const auto s = batch.Get(i);
    const auto& ref = scalars[i].state;
    worst = std::max(worst, MaxDifference<TypeParam>(s, ref));
    // Discrete quantities agree exactly: the same pulses and the same lift-off triggers.
    EXPECT_EQ(s.steps, ref.steps) << "controller " << i;
    EXPECT_EQ(s.learner.frequency.pulses, ref.learner.frequency.pulses) << "controller " << i;
    EXPECT_EQ(s.learner.frequency.in_pulse, ref.learner.frequency.in_pulse) << "controller " << i;
    EXPECT_EQ(s.learner.rising, ref.learner.rising) << "controller " << i;
    EXPECT_EQ(s.learner.triggers, ref.learner.triggers) << "controller " << i;
  }
  EXPECT_LE(worst, kStateTolerance);
}

TYPED_TEST(ControllerBatchTest, EveryTriggerOfARunMatches) {
  // The lift-off triggers are what the world consumes: compare them on every step.
  auto scalars = MakeScalars<TypeParam>(MakeConfig(TypeParam::kKind, Gait::kWave, Preset::kPlain), kBatchLanes);
  auto batch = MakeBatch(scalars);
  const auto [triggers, mismatches] = StepBothComparingTriggers(batch, scalars, kSteps);
  EXPECT_GT(triggers, 0) << "the run must produce triggers for the comparison to mean anything";
  EXPECT_EQ(mismatches, 0);
}

TYPED_TEST(ControllerBatchTest, LearnedFrequencyOfAWholeRunMatches) {
  auto scalars = MakeScalars<TypeParam>(MakeConfig(TypeParam::kKind, Gait::kTripod, Preset::kPlain), kBatchLanes);
  auto batch = MakeBatch(scalars);
  for (int k = 0; k < kLearningSteps; ++k) batch.Step(kDt);
  for (auto& c : scalars)
    for (int k = 0; k < kLearningSteps; ++k) c.Step(kDt);
  for (int i = 0; i < kBatchLanes; ++i) {
    const double a_scalar = scalars[i].state.learner.frequency.a;
    EXPECT_GT(a_scalar, 0.0) << "controller " << i << " did not learn; the comparison would be vacuous";
    EXPECT_NEAR(batch.Get(i).learner.frequency.a, a_scalar, kLearnedFrequencyTolerance) << "controller " << i;
  }
}

TYPED_TEST(ControllerBatchTest, RobustPresetMatches) {
  // The robust preset (trigger_dominance, the relative eq. 9, reanchor_periods): every trigger,
  // the learned frequency and the re-anchor count of a whole learning run from a fresh start.
  auto scalars = MakeScalars<TypeParam>(MakeConfig(TypeParam::kKind, Gait::kWave, Preset::kRobust), kBatchLanes);
  auto batch = MakeBatch(scalars);
  const auto [triggers, mismatches] = StepBothComparingTriggers(batch, scalars, kLearningSteps);
  EXPECT_GT(triggers, 0);
  EXPECT_EQ(mismatches, 0);
  for (int i = 0; i < kBatchLanes; ++i) {
    EXPECT_NEAR(batch.Get(i).learner.frequency.a, scalars[i].state.learner.frequency.a, kLearnedFrequencyTolerance) << i;
    EXPECT_EQ(batch.Get(i).learner.frequency.reanchors, scalars[i].state.learner.frequency.reanchors) << i;
  }
}

TYPED_TEST(ControllerBatchTest, EveryOrderingFormMatches) {
  for (OrderingForm form : {OrderingForm::kPaper, OrderingForm::kWrapped, OrderingForm::kSine}) {
    ControllerConfig config = MakeConfig(TypeParam::kKind, Gait::kTransition, Preset::kPlain);
    config.learner.ordering.form = form;
    auto scalars = MakeScalars<TypeParam>(config, kBatchLanes);
    auto batch = MakeBatch(scalars);
    for (int k = 0; k < kSteps / 3; ++k) {
      batch.Step(kDt);
      for (auto& c : scalars) c.Step(kDt);
    }
    double worst = 0.0;
    for (int i = 0; i < kBatchLanes; ++i) worst = std::max(worst, MaxDifference<TypeParam>(batch.Get(i), scalars[i].state));
    EXPECT_LE(worst, kStateTolerance) << "ordering form " << static_cast<int>(form);
  }
}

TYPED_TEST(ControllerBatchTest, EveryCodePathMatches) {
  // Each instruction-set path this CPU has (generic, AVX2, AVX-512) against the scalar.
  for (BatchIsa isa : {BatchIsa::kGeneric, BatchIsa::kAvx2, BatchIsa::kAvx512}) {
    auto scalars = MakeScalars<TypeParam>(MakeConfig(TypeParam::kKind, Gait::kTripod, Preset::kPlain), kControllers);
    auto batch = MakeBatch(scalars);
    batch.set_isa(isa);
    if (batch.isa() != isa) continue;  // not on this CPU
    for (int k = 0; k < kSteps; ++k) {
      batch.Step(kDt);
      for (auto& c : scalars) c.Step(kDt);
    }
    double worst = 0.0;
    for (int i = 0; i < kControllers; ++i) {
      worst = std::max(worst, MaxDifference<TypeParam>(batch.Get(i), scalars[i].state));
      EXPECT_EQ(batch.Get(i).learner.triggers, scalars[i].state.learner.triggers) << BatchIsaName(isa);
    }
    EXPECT_LE(worst, kStateTolerance) << BatchIsaName(isa);
  }
}

/// What a run through Van der Pol ζ 3 → 1 counted: in the scalar controllers, the re-anchors on a
/// near pass and the fallback lift-offs (lift-offs the step would not have made with
/// fallback_lift_off off: a copy of the controller stepped without it); the steps × controllers
/// at which a batch lane's triggers or near-pass re-anchor differed from its scalar controller's;
/// the largest state difference at the end.
struct Zeta3To1Run {
  long near_pass_reanchors = 0;
  long fallback_lift_offs = 0;
  /// trigger_confirm: steps × legs with a candidate peak pending, and candidates dropped for a
  /// higher output (a pending bit cleared without a lift-off of the leg).
  long pending = 0;
  long dropped = 0;
  long mismatches = 0;
  double worst = 0.0;
};

/// kBatchLanes Van der Pol tripod controllers of `preset` (seeds 1 .. kBatchLanes, the fixed start),
/// as a batch on `isa` and as scalar controllers: kZetaSteps steps at ζ = 3, then ζ = 1 on both
/// (params().cpg, as an event changes it mid-run) and kAfterSteps more, compared on every step.
Zeta3To1Run RunThroughZeta3To1(Preset preset, BatchIsa isa) {
  // 360 time units at ζ = 3 (the world scenario's learning and walk before the event), then 40
  // (about six ζ = 1 periods): the re-anchors come 1.5 learned periods after the event
  // (NearPassReanchor.*, FallbackLiftOff.* in robust_preset_test.cpp).
  constexpr int kZetaSteps = 36000;
  constexpr int kAfterSteps = 4000;
  const ControllerConfig config = MakeConfig(CpgKind::kVanDerPol, Gait::kTripod, preset);
  std::vector<Controller<VanDerPol>> scalars;
  for (int i = 0; i < kBatchLanes; ++i)
    scalars.push_back(
        std::get<Controller<VanDerPol>>(MakeController(CpgKind::kVanDerPol, config, 1 + static_cast<std::uint64_t>(i))));
  auto batch = MakeBatch(scalars);
  batch.set_isa(isa);
  Zeta3To1Run run;
  for (int k = 0; k < kZetaSteps + kAfterSteps; ++k) {
    if (k == kZetaSteps) {
      batch.params().cpg.zeta = 1.0;
      for (auto& c : scalars) c.params.cpg.zeta = 1.0;
    }
    batch.Step(kDt);
    for (int i = 0; i < kBatchLanes; ++i) {
      Controller<VanDerPol> without = scalars[i];
      without.params.learner.fallback_lift_off = 0.0;
      const std::uint8_t pending_before = scalars[i].state.learner.pending;
      scalars[i].Step(kDt);
      const auto& x = scalars[i].state.learner;
      run.pending += __builtin_popcount(x.pending);
      run.dropped += __builtin_popcount(pending_before & ~x.pending & ~x.triggers);
      if (x.fallback_left > 0.0 || x.pivot.reanchored_on_near_pass) {
        without.Step(kDt);
        run.fallback_lift_offs += __builtin_popcount(x.triggers & ~without.state.learner.triggers);
      }
      run.near_pass_reanchors += x.pivot.reanchored_on_near_pass ? 1 : 0;
      const auto lane = batch.Get(i).learner;
      if (lane.triggers != x.triggers || lane.pivot.reanchored_on_near_pass != x.pivot.reanchored_on_near_pass ||
          lane.pending != x.pending)
        ++run.mismatches;
    }
  }
  for (int i = 0; i < kBatchLanes; ++i) {
    const auto s = batch.Get(i);
    const auto& ref = scalars[i].state;
    run.worst = std::max(run.worst, MaxDifference<VanDerPol>(s, ref));
    EXPECT_EQ(s.learner.frequency.pulses, ref.learner.frequency.pulses) << BatchIsaName(isa) << " controller " << i;
    EXPECT_EQ(s.learner.frequency.reanchors, ref.learner.frequency.reanchors) << BatchIsaName(isa) << " controller " << i;
    EXPECT_EQ(s.learner.pivot.near_pass, ref.learner.pivot.near_pass) << BatchIsaName(isa) << " controller " << i;
    EXPECT_EQ(s.learner.armed, ref.learner.armed) << BatchIsaName(isa) << " controller " << i;
  }
  return run;
}

TEST(ControllerBatch, RobustPresetMatchesThroughVanDerPolZeta3To1) {
  // The event that strands the pivot: the robust controllers re-anchor on a near pass and take
  // fallback lift-offs, and every batch lane does what its scalar controller does, on every path.
  for (BatchIsa isa : {BatchIsa::kGeneric, BatchIsa::kAvx2, BatchIsa::kAvx512}) {
    if (SupportedSimdIsa(isa) != isa) continue;  // not on this CPU
    const Zeta3To1Run run = RunThroughZeta3To1(Preset::kRobust, isa);
    // Measured on each path: 12 near-pass re-anchors and 57 fallback lift-offs in the 16 runs,
    // largest state difference 2.3e-13. A batch without the two mechanisms differs at 235 steps ×
    // controllers (state 11 apart), with the near pass but without the fallback at 27.
    EXPECT_GT(run.near_pass_reanchors, 0) << BatchIsaName(isa) << ": the run must exercise the near-pass re-anchor";
    EXPECT_GT(run.fallback_lift_offs, 0) << BatchIsaName(isa) << ": the run must exercise the fallback lift-off";
    // trigger_confirm (Van der Pol 0.025), measured on each path: 85658 steps × legs with a candidate
    // pending, 15 candidates dropped for a higher output.
    EXPECT_GT(run.pending, 0) << BatchIsaName(isa) << ": the run must exercise the confirmation (trigger_confirm)";
    EXPECT_GT(run.dropped, 0) << BatchIsaName(isa) << ": the run must drop a pending candidate";
    EXPECT_EQ(run.mismatches, 0) << BatchIsaName(isa);
    EXPECT_LE(run.worst, kStateTolerance) << BatchIsaName(isa);
  }
}

TEST(ControllerBatch, PlainPresetMatchesThroughVanDerPolZeta3To1) {
  // The same event with the mechanisms off: neither acts, and the lanes still match.
  for (BatchIsa isa : {BatchIsa::kGeneric, BatchIsa::kAvx2, BatchIsa::kAvx512}) {
    if (SupportedSimdIsa(isa) != isa) continue;
    const Zeta3To1Run run = RunThroughZeta3To1(Preset::kPlain, isa);
    EXPECT_EQ(run.near_pass_reanchors, 0) << BatchIsaName(isa);
    EXPECT_EQ(run.fallback_lift_offs, 0) << BatchIsaName(isa);
    EXPECT_EQ(run.pending, 0) << BatchIsaName(isa);
    EXPECT_EQ(run.mismatches, 0) << BatchIsaName(isa);
    EXPECT_LE(run.worst, kStateTolerance) << BatchIsaName(isa);
  }
}

TEST(ControllerBatch, LevelResetModeMatches) {
  ControllerConfig config = MakeConfig(CpgKind::kMatsuoka, Gait::kTripod, Preset::kPlain);
  config.learner.frequency.reset = ResetMode::kLevel;
  auto scalars = MakeScalars<Matsuoka>(config, kBatchLanes);
  auto batch = MakeBatch(scalars);
  for (int k = 0; k < kSteps; ++k) {
    batch.Step(kDt);
    for (auto& c : scalars) c.Step(kDt);
  }
  double worst = 0.0;
  for (int i = 0; i < kBatchLanes; ++i) worst = std::max(worst, MaxDifference<Matsuoka>(batch.Get(i), scalars[i].state));
  EXPECT_LE(worst, kStateTolerance);
}

TEST(ControllerBatch, ControllersAreIndependent) {
  // Changing one controller's state changes no other controller's trajectory.
  const ControllerConfig config = MakeConfig(CpgKind::kMatsuoka, Gait::kTripod, Preset::kPlain);
  auto scalars = MakeScalars<Matsuoka>(config, kBatchLanes);
  auto a = MakeBatch(scalars);
  auto b = MakeBatch(scalars);
  auto kicked = scalars[3].state;
  kicked.cpg.y[0] += 0.3;
  b.Set(3, kicked);
  for (int k = 0; k < 500; ++k) {
    a.Step(kDt);
    b.Step(kDt);
  }
  for (int i = 0; i < kBatchLanes; ++i) {
    const double d = MaxDifference<Matsuoka>(a.Get(i), b.Get(i));
    if (i == 3) EXPECT_GT(d, 1e-3);
    else EXPECT_EQ(d, 0.0) << "controller " << i;
  }
}

TYPED_TEST(ControllerBatchTest, ParametersChangedBetweenStepsTakeEffect) {
  // Step computes what it derives from the parameters (the relations grouped by leg, the CPG's
  // 1/tau) once per call: a gait pattern and CPG constants changed between steps, as an event
  // changes them, are the ones the next step uses, as in the scalar controllers. A batch left
  // with the old parameters is far from them, so the comparison can fail.
  auto scalars = MakeScalars<TypeParam>(MakeConfig(TypeParam::kKind, Gait::kTripod, Preset::kRobust), kBatchLanes);
  auto batch = MakeBatch(scalars);
  auto unchanged = MakeBatch(scalars);
  auto change = [](ControllerParams<TypeParam>& p) {
    p.learner.gait = MakeGaitPattern(Gait::kWave);
    if constexpr (std::is_same_v<TypeParam, Matsuoka>) {
      p.cpg.tau1 *= 1.6;
      p.cpg.tau2 *= 1.6;
    } else if constexpr (std::is_same_v<TypeParam, CoupledMatsuoka>) {
      for (MatsuokaParams& o : p.cpg.oscillators) {
        o.tau1 *= 1.6;
        o.tau2 *= 1.6;
      }
    } else {
      p.cpg.zeta = 1.0;
    }
  };
  long mismatches = 0;
  for (int k = 0; k < kSteps; ++k) {
    if (k == kSteps / 3) {
      change(batch.params());
      for (auto& c : scalars) change(c.params);
    }
    batch.Step(kDt);
    unchanged.Step(kDt);
    for (int i = 0; i < kBatchLanes; ++i) {
      scalars[i].Step(kDt);
      if (batch.Get(i).learner.triggers != scalars[i].state.learner.triggers) ++mismatches;
    }
  }
  EXPECT_EQ(mismatches, 0);
  double worst = 0.0, stale = 0.0;
  for (int i = 0; i < kBatchLanes; ++i) {
    worst = std::max(worst, MaxDifference<TypeParam>(batch.Get(i), scalars[i].state));
    stale = std::max(stale, MaxDifference<TypeParam>(unchanged.Get(i), scalars[i].state));
  }
  EXPECT_LE(worst, kStateTolerance);
  EXPECT_GT(stale, 1e-3);
}

TEST(ControllerBatch, SetMidRunIntoASteppedBatchContinuesAsTheScalars) {
  // A batch keeps each controller's step count as the count it was Set with plus the batch's steps
  // since, and stores whether a controller is armed for fallback lift-offs beside the periods left.
  // So: Set scalar controllers into a batch that has already stepped, in the middle of the
  // ζ 3 → 1 event with one of them armed, and each lane goes on as its scalar controller does,
  // its step count included. (One of the 16 controllers is armed at the Set, measured. Set with
  // the flag cleared, or with the batch's count taken as 0, the comparison fails.)
  constexpr int kZetaSteps = 36000;
  const ControllerConfig config = MakeConfig(CpgKind::kVanDerPol, Gait::kTripod, Preset::kRobust);
  std::vector<Controller<VanDerPol>> scalars;
  for (int i = 0; i < kBatchLanes; ++i)
    scalars.push_back(
        std::get<Controller<VanDerPol>>(MakeController(CpgKind::kVanDerPol, config, 1 + static_cast<std::uint64_t>(i))));
  auto armed = [&scalars] {
    int n = 0;
    for (const auto& c : scalars) n += c.state.learner.fallback_left > 0.0 ? 1 : 0;
    return n;
  };
  for (int k = 0; k < kZetaSteps; ++k)
    for (auto& c : scalars) c.Step(kDt);
  for (auto& c : scalars) c.params.cpg.zeta = 1.0;
  for (int k = 0; k < 4000 && armed() == 0; ++k)
    for (auto& c : scalars) c.Step(kDt);
  ASSERT_GT(armed(), 0) << "the event must arm a fallback lift-off";
  for (BatchIsa isa : {BatchIsa::kGeneric, BatchIsa::kAvx2, BatchIsa::kAvx512}) {
    if (SupportedSimdIsa(isa) != isa) continue;
    std::vector<Controller<VanDerPol>> ref = scalars;
    ControllerBatch<VanDerPol> batch(ref.front().params, kBatchLanes);
    batch.set_isa(isa);
    for (int k = 0; k < 123; ++k) batch.Step(kDt);
    for (int i = 0; i < kBatchLanes; ++i) batch.Set(i, ref[i].state);
    for (int i = 0; i < kBatchLanes; ++i) EXPECT_EQ(batch.Get(i).steps, ref[i].state.steps) << BatchIsaName(isa);
    long mismatches = 0, fallback_left = 0;
    for (int k = 0; k < 3000; ++k) {
      batch.Step(kDt);
      for (int i = 0; i < kBatchLanes; ++i) {
        ref[i].Step(kDt);
        fallback_left += ref[i].state.learner.fallback_left > 0.0 ? 1 : 0;
        const auto lane = batch.Get(i);
        if (lane.learner.triggers != ref[i].state.learner.triggers || lane.steps != ref[i].state.steps) ++mismatches;
      }
    }
    EXPECT_GT(fallback_left, 0) << BatchIsaName(isa);
    EXPECT_EQ(mismatches, 0) << BatchIsaName(isa);
    for (int i = 0; i < kBatchLanes; ++i) {
      EXPECT_LE(MaxDifference<VanDerPol>(batch.Get(i), ref[i].state), kStateTolerance) << BatchIsaName(isa) << " " << i;
      EXPECT_EQ(batch.Get(i).learner.frequency.pulses, ref[i].state.learner.frequency.pulses) << BatchIsaName(isa);
    }
  }
}

/// Mismatches of LoadFlags and StoreFlags on W lanes (the bytes of a block's flags, FlagBytes):
/// every pattern of W flags, at an offset so the vector's bytes have neighbours on both sides,
/// loads as its mask and stores back into exactly its W bytes.
template <int W>
inline __attribute__((always_inline)) int FlagRoundTripMismatches() {
  using V = simd::Vec<W>;
  using VI = simd::MaskOf<V>;
  constexpr int kAt = 8 - W;
  int bad = 0;
  for (unsigned bits = 0; bits < (1u << W); ++bits) {
    batch_detail::FlagBytes in{}, out{};
    in.fill(0x5A);
    out = in;
    for (int k = 0; k < W; ++k) in[kAt + k] = batch_detail::FlagByte(((bits >> k) & 1u) != 0);
    const VI m = batch_detail::LoadFlags<V>(&in[kAt]);
    for (int k = 0; k < W; ++k) bad += m[k] != (((bits >> k) & 1u) != 0 ? -1 : 0) ? 1 : 0;
    batch_detail::StoreFlags<V>(&out[kAt], m);
    for (int k = 0; k < kBatchLanes; ++k) bad += out[k] != (k >= kAt && k < kAt + W ? in[k] : 0x5A) ? 1 : 0;
  }
  return bad;
}
#if defined(__x86_64__) && defined(__GNUC__)
__attribute__((noinline, target("avx2,fma"))) int FlagRoundTripMismatchesAvx2() { return FlagRoundTripMismatches<4>(); }
__attribute__((noinline, target("avx512f,avx512dq"))) int FlagRoundTripMismatchesAvx512() { return FlagRoundTripMismatches<8>(); }
#endif

TEST(ControllerBatch, FlagBytesLoadAndStoreExactlyTheirLanes) {
  // The flags are one byte per controller, loaded and stored by instructions of each path (asm on
  // GCC: a sign-extending load, a truncating store, or the sign bits and a table on AVX2).
  EXPECT_EQ(FlagRoundTripMismatches<2>(), 0);
#if defined(__x86_64__) && defined(__GNUC__)
  if (SupportedSimdIsa(SimdIsa::kAvx2) == SimdIsa::kAvx2) {
    EXPECT_EQ(FlagRoundTripMismatchesAvx2(), 0);
  }
  if (SupportedSimdIsa(SimdIsa::kAvx512) == SimdIsa::kAvx512) {
    EXPECT_EQ(FlagRoundTripMismatchesAvx512(), 0);
  }
#endif
}

TEST(ControllerBatch, EmptyBatchSteps) {
  ControllerBatch<Matsuoka> batch(ControllerParams<Matsuoka>{}, 0);
  EXPECT_EQ(batch.size(), 0);
  batch.Step(kDt);
}

}  // namespace
}  // namespace gaitgen
