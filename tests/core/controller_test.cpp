// The checks of a learned controller (frequency, order, timing, one lift-off per period, centres
// on the cycle), run over every CPG (the parameterised suite), plus the paper's
// own values where they fail.

#include "gaitgen/core/controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "gaitgen/core/measures.hpp"

namespace gaitgen {
namespace {

constexpr double kDt = 0.01;
constexpr int kIterations = 20000;
/// |a·T − 1| after learning (the 1%).
constexpr double kFrequencyTolerance = 0.01;
/// Order error of the learned phases, rad.
constexpr double kOrderTolerance = 1e-3;
/// Timing error of the leg outputs' peaks, rad (4% of a period; the wave gait's legs are π/3 apart).
constexpr double kTimingTolerance = 0.25;
/// Pivot and centres: distance to the limit cycle relative to the cycle's diameter.
constexpr double kPivotOnCycle = 0.02;
constexpr double kCentreNearCycle = 0.10;

struct CpgCase {
  CpgKind kind;
  double zeta;  // Van der Pol only
  std::string name;
};

ControllerConfig ConfigFor(const CpgCase& c, Gait gait, Preset preset = Preset::kPlain) {
  ControllerConfig config = MakeConfig(c.kind, gait, preset);
  config.vdp.zeta = c.zeta;
  return config;
}

AnyController Learned(const CpgCase& c, Gait gait, std::uint64_t seed, double a0 = -0.4) {
  ControllerConfig config = ConfigFor(c, gait);
  config.init.a = a0;
  AnyController x = MakeController(c.kind, config, seed);
  for (int k = 0; k < kIterations; ++k) StepController(x, kDt);
  return x;
}

/// Samples of the CPG's state over `steps` more steps (the limit cycle once settled).
std::vector<CpgVector> CycleSamples(AnyController x, int steps) {
  std::vector<CpgVector> ys;
  for (int k = 0; k < steps; ++k) {
    StepController(x, kDt);
    ys.push_back(Snapshot(x).y);
  }
  return ys;
}

double DistanceToCycle(const CpgVector& p, const std::vector<CpgVector>& cycle) {
  double best = std::numeric_limits<double>::infinity();
  for (const CpgVector& y : cycle) best = std::min(best, (y - p).norm());
  return best;
}

double Diameter(const std::vector<CpgVector>& cycle) {
  double d = 0.0;
  for (std::size_t i = 0; i < cycle.size(); i += 7)
    for (std::size_t j = 0; j < cycle.size(); j += 7) d = std::max(d, (cycle[i] - cycle[j]).norm());
  return d;
}

class EveryCpg : public ::testing::TestWithParam<CpgCase> {};

TEST_P(EveryCpg, LearnsTheFrequencyFromFourInitialSlopes) {
  // Fig. 6 uses four initial values of a; −0.4 is the paper's.
  for (double a0 : {-0.4, 0.1, 0.5, 1.0}) {
    const AnyController x = Learned(GetParam(), Gait::kTransition, 1, a0);
    const LearningEvaluation e = Evaluate(x, kDt);
    ASSERT_FALSE(e.diverged);
    EXPECT_LT(e.frequency_error, kFrequencyTolerance)
        << "a0 = " << a0 << ", a = " << Snapshot(x).a << ", T = " << e.period_measured;
  }
}

TEST_P(EveryCpg, OrdersThePhasesOfEveryGait) {
  for (Gait gait : {Gait::kTripod, Gait::kTransition, Gait::kWave})
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      const AnyController x = Learned(GetParam(), gait, seed);
      EXPECT_LT(OrderError(LearnerParamsOf(x).gait, Snapshot(x).phases), kOrderTolerance) << GaitName(gait) << " seed " << seed;
    }
}

TEST_P(EveryCpg, LegOutputsPeakInTheGaitsOrderHighEnoughToTrigger) {
  for (Gait gait : {Gait::kTripod, Gait::kTransition, Gait::kWave}) {
    const AnyController x = Learned(GetParam(), gait, 4);
    const LearningEvaluation e = Evaluate(x, kDt);
    EXPECT_LT(e.timing_error, kTimingTolerance) << GaitName(gait);
    EXPECT_GT(e.min_peak_activation, LearnerParamsOf(x).trigger_threshold) << GaitName(gait);
  }
}

TEST_P(EveryCpg, EachLegTriggersOncePerPeriod) {
  AnyController x = Learned(GetParam(), Gait::kWave, 5);
  const LearningEvaluation e = Evaluate(x, kDt);
  const int periods = 10;
  const int steps = static_cast<int>(periods * e.period_measured / kDt);
  LegVector count = LegVector::Zero();
  for (int k = 0; k < steps; ++k) {
    StepController(x, kDt);
    const std::uint8_t t = Snapshot(x).triggers;
    for (int i = 0; i < kLegs; ++i) count[i] += (t >> i) & 1;
  }
  for (int i = 0; i < kLegs; ++i) EXPECT_NEAR(count[i], periods, 1.0) << "leg " << i + 1;
  // The evaluation counts the same triggers over whole periods: exactly one per leg.
  EXPECT_EQ(e.lift_offs_per_period.head<kLegs>(), (Eigen::Matrix<double, kLegs, 1>::Ones()));
  // Legs the robot does not have are not counted.
  EXPECT_TRUE(std::isnan(e.lift_offs_per_period[kLegs]));
}

TEST_P(EveryCpg, PivotEndsOnTheLimitCycleAndCentresNearIt) {
  // Paper Figs. 4, 8, 10.
  const AnyController x = Learned(GetParam(), Gait::kTransition, 6);
  const LearningEvaluation e = Evaluate(x, kDt);
  const auto cycle = CycleSamples(x, static_cast<int>(e.period_measured / kDt) + 2);
  const double diameter = Diameter(cycle);
  const ControllerSnapshot s = Snapshot(x);
  EXPECT_LT(DistanceToCycle(s.pivot_center, cycle) / diameter, kPivotOnCycle);
  for (int i = 0; i < kLegs; ++i)
    EXPECT_LT(DistanceToCycle(s.centers.col(i), cycle) / diameter, kCentreNearCycle) << "leg " << i + 1;
}

TEST_P(EveryCpg, SameSeedSameRunDifferentSeedDifferentStart) {
  const CpgCase& c = GetParam();
  const ControllerConfig config = ConfigFor(c, Gait::kTripod);
  AnyController x = MakeController(c.kind, config, 42);
  AnyController y = MakeController(c.kind, config, 42);
  const AnyController z = MakeController(c.kind, config, 43);
  EXPECT_NE(Snapshot(x).phases, Snapshot(z).phases);
  for (int k = 0; k < 3000; ++k) {
    StepController(x, kDt);
    StepController(y, kDt);
  }
  const ControllerSnapshot a = Snapshot(x), b = Snapshot(y);
  EXPECT_EQ(a.a, b.a);
  EXPECT_EQ(a.phases, b.phases);
  EXPECT_EQ(a.centers, b.centers);
  EXPECT_EQ(a.y, b.y);
}

TEST_P(EveryCpg, DivergenceIsDetectedNotCrashedOn) {
  const CpgCase& c = GetParam();
  AnyController x = MakeController(c.kind, ConfigFor(c, Gait::kTripod), 1);
  bool finite = true;
  for (int k = 0; k < 2000 && finite; ++k) {
    StepController(x, 5.0);  // far beyond explicit Euler's stability
    finite = IsFiniteSnapshot(Snapshot(x));
  }
  EXPECT_FALSE(finite);
}

TEST_P(EveryCpg, EveryInstructionSetPathLearnsTheSameRunToRounding) {
  // A controller step's code paths (SSE2, AVX2 + FMA, AVX-512 + FMA) differ only in rounding: FMA
  // contraction and the vector width change the last bits, which the contracting learning
  // dynamics keep small. 1e-9 is loose for round-off and tight for any change of formula; the
  // discrete events (pulses, lift-offs) agree exactly.
  const CpgCase& c = GetParam();
  const ControllerConfig config = ConfigFor(c, Gait::kTripod);
  const SimdIsa saved = ControllerIsa();
  auto run = [&](SimdIsa isa, std::vector<std::uint8_t>& triggers) {
    SetControllerIsa(isa);
    AnyController x = MakeController(c.kind, config, 7);
    for (int k = 0; k < 5000; ++k) {
      StepController(x, kDt);
      triggers.push_back(Snapshot(x).triggers);
    }
    return Snapshot(x);
  };
  std::vector<std::uint8_t> reference_triggers;
  const ControllerSnapshot reference = run(SimdIsa::kGeneric, reference_triggers);
  for (SimdIsa isa : {SimdIsa::kAvx2, SimdIsa::kAvx512}) {
    std::vector<std::uint8_t> triggers;
    const ControllerSnapshot s = run(isa, triggers);
    EXPECT_EQ(ControllerIsa(), SupportedSimdIsa(isa)) << "a path the CPU lacks falls back to the widest it has";
    EXPECT_EQ(s.pulses, reference.pulses) << SimdIsaName(isa);
    EXPECT_EQ(triggers, reference_triggers) << SimdIsaName(isa);
    EXPECT_NEAR(s.a, reference.a, 1e-9) << SimdIsaName(isa);
    EXPECT_LT((s.centers - reference.centers).cwiseAbs().maxCoeff(), 1e-9) << SimdIsaName(isa);
    for (int i = 0; i < kLegs; ++i)
      EXPECT_LT(CircleDistance(s.phases[i], reference.phases[i]), 1e-9) << SimdIsaName(isa) << " leg " << i;
  }
  SetControllerIsa(saved);
}

INSTANTIATE_TEST_SUITE_P(Cpgs, EveryCpg,
                         ::testing::Values(CpgCase{CpgKind::kMatsuoka, 3.0, "matsuoka"},
                                           CpgCase{CpgKind::kCoupledMatsuoka, 3.0, "coupled_matsuoka"},
                                           CpgCase{CpgKind::kVanDerPol, 3.0, "vdp_zeta3"},
                                           CpgCase{CpgKind::kVanDerPol, 1.0, "vdp_zeta1"}),
                         [](const auto& test_info) { return test_info.param.name; });

// The paper's own values, where they do not give the result the paper reports.

TEST(PaperPreset, KappaOf002DoesNotSettleWithin1PercentIn20000Iterations) {
  // From a = −0.4 the error shrinks by 1 − κT per period (T ≈ 2.2 for Matsuoka: 4.4%), and the
  // pivot needs ~25 periods to lock first. After 20000 iterations a is still 2–4% off; 60000
  // bring it within 1%. The default preset uses κ = 0.05.
  ControllerConfig config = MakeConfig(CpgKind::kMatsuoka, Gait::kTransition, Preset::kPlain);
  config.learner.frequency.kappa = 0.02;
  AnyController x = MakeController(CpgKind::kMatsuoka, config, 1);
  for (int k = 0; k < kIterations; ++k) StepController(x, kDt);
  const double after_20000 = Evaluate(x, kDt).frequency_error;
  EXPECT_GT(after_20000, 0.02);
  EXPECT_LT(after_20000, 0.04);
  for (int k = 0; k < 2 * kIterations; ++k) StepController(x, kDt);
  EXPECT_LT(Evaluate(x, kDt).frequency_error, kFrequencyTolerance);
}

TEST(PaperPreset, PivotNeverLocksOnTheVanDerPolZeta1Cycle) {
  // σ2 = 2: ε grows like ε̇ ∝ ε², swallows the near-circular ζ = 1 cycle before w_sig reaches
  // it, and w_sig ends circling inside the cycle behind the state: no pulse, a never moves.
  ControllerConfig config = MakeConfig(CpgKind::kVanDerPol, Gait::kTransition, Preset::kPaper);
  config.vdp.zeta = 1.0;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    AnyController x = MakeController(CpgKind::kVanDerPol, config, seed);
    for (int k = 0; k < kIterations; ++k) StepController(x, kDt);
    const ControllerSnapshot s = Snapshot(x);
    EXPECT_LE(s.pulses, 2) << "seed " << seed;
    EXPECT_GT(s.epsilon, 1.0) << "seed " << seed;  // ε spans the cycle
    EXPECT_GT(Evaluate(x, kDt).frequency_error, 0.5) << "seed " << seed;
  }
}

TEST(PaperPreset, ZetaThreeLearnsTheFrequencyButNotTheGait) {
  // With σ2 = 2 the elongated ζ = 3 cycle is caught, a converges (slowly), but eq. 3 as
  // printed never orders the phases.
  ControllerConfig config = MakeConfig(CpgKind::kVanDerPol, Gait::kTransition, Preset::kPaper);
  AnyController x = MakeController(CpgKind::kVanDerPol, config, 1);
  for (int k = 0; k < kIterations; ++k) StepController(x, kDt);
  const LearningEvaluation e = Evaluate(x, kDt);
  EXPECT_LT(e.frequency_error, 0.05);
  EXPECT_GT(e.order_error, 0.5);
}

// Observation noise (the robustness suite's noise event): σ = 0.02 on each component of the
// state the learner sees, 4% of the Matsuoka cycle's amplitude.

struct NoisyCount {
  long pulses = 0;
  LegVector triggers = LegVector::Zero();
  double frequency_error = 0.0;
};

NoisyCount RunNoisy(double pulse_release, double trigger_rearm, int periods) {
  ControllerConfig config = MakeConfig(CpgKind::kMatsuoka, Gait::kTripod, Preset::kPlain);
  config.learner.frequency.pulse_release = pulse_release;
  config.learner.trigger_rearm = trigger_rearm;
  AnyController x = MakeController(CpgKind::kMatsuoka, config, 7);
  for (int k = 0; k < kIterations; ++k) StepController(x, kDt);
  const double period = Evaluate(x, kDt).period_measured;
  Rng rng(99);
  NoisyCount n;
  const long pulses_before = Snapshot(x).pulses;
  const int steps = static_cast<int>(periods * period / kDt);
  for (int k = 0; k < steps; ++k) {
    CpgVector noise = CpgVector::Zero();
    for (int j = 0; j < Matsuoka::kDim; ++j) noise[j] = 0.02 * rng.Normal();
    StepController(x, kDt, noise);
    const std::uint8_t t = Snapshot(x).triggers;
    for (int i = 0; i < kLegs; ++i) n.triggers[i] += (t >> i) & 1;
  }
  n.pulses = Snapshot(x).pulses - pulses_before;
  n.frequency_error = std::abs(Snapshot(x).a * period - 1.0);
  return n;
}

TEST(ObservationNoise, HysteresisKeepsOnePulseAndOneLiftOffPerPeriod) {
  const int periods = 10;
  const NoisyCount n = RunNoisy(0.5, 0.25, periods);  // the defaults
  EXPECT_NEAR(static_cast<double>(n.pulses), periods, 1.0);
  for (int i = 0; i < kLegs; ++i) EXPECT_NEAR(n.triggers[i], periods, 1.0) << "leg " << i + 1;
  EXPECT_LT(n.frequency_error, kFrequencyTolerance);
}

TEST(ObservationNoise, WithoutHysteresisPulsesAndLiftOffsMultiply) {
  // Release at θ and re-arm at the trigger threshold: the plain threshold and peak detectors.
  const int periods = 10;
  const NoisyCount n = RunNoisy(0.9, 0.5, periods);
  EXPECT_GT(n.pulses, 2 * periods);  // a is pushed to about twice the frequency
  EXPECT_GT(n.frequency_error, 0.5);
  EXPECT_GT(n.triggers.head<kLegs>().minCoeff(), 3 * periods);
}

// Mid-run changes (the robustness suite's events), on the plain value types.

TEST(MidRun, VanDerPolZetaThreeToOneReconverges) {
  AnyController x = Learned(CpgCase{CpgKind::kVanDerPol, 3.0, "vdp"}, Gait::kTransition, 1);
  ASSERT_TRUE(SetParameter(x, "zeta", 1.0));
  for (int k = 0; k < kIterations; ++k) StepController(x, kDt);
  const LearningEvaluation e = Evaluate(x, kDt);
  EXPECT_LT(e.period_measured, 7.0);  // the new, faster rhythm
  EXPECT_LT(e.frequency_error, kFrequencyTolerance);
  EXPECT_LT(e.order_error, kOrderTolerance);
  EXPECT_LT(e.timing_error, kTimingTolerance);
}

TEST(MidRun, SwitchToTheCoupledNetworkKeepsTheLearnedStateAndReconverges) {
  AnyController x = Learned(CpgCase{CpgKind::kMatsuoka, 3.0, "m"}, Gait::kTransition, 1);
  const ControllerSnapshot before = Snapshot(x);
  const ControllerConfig config = MakeConfig(CpgKind::kCoupledMatsuoka, Gait::kTransition, Preset::kPlain);
  ASSERT_TRUE(SwitchCpg(x, CpgKind::kCoupledMatsuoka, config));
  EXPECT_EQ(KindOf(x), CpgKind::kCoupledMatsuoka);
  const ControllerSnapshot after = Snapshot(x);
  EXPECT_EQ(after.centers, before.centers);
  EXPECT_EQ(after.a, before.a);
  EXPECT_EQ(after.y, before.y);
  for (int k = 0; k < kIterations; ++k) StepController(x, kDt);
  const LearningEvaluation e = Evaluate(x, kDt);
  EXPECT_LT(e.frequency_error, kFrequencyTolerance);
  EXPECT_LT(e.timing_error, kTimingTolerance);
  ASSERT_TRUE(SwitchCpg(x, CpgKind::kMatsuoka, MakeConfig(CpgKind::kMatsuoka, Gait::kTransition, Preset::kPlain)));
  EXPECT_EQ(KindOf(x), CpgKind::kMatsuoka);
}

TEST(MidRun, SwitchBetweenStateDimensionsIsRefused) {
  AnyController x = MakeController(CpgKind::kVanDerPol, MakeConfig(CpgKind::kVanDerPol, Gait::kTripod, Preset::kPlain), 1);
  EXPECT_FALSE(SwitchCpg(x, CpgKind::kMatsuoka, MakeConfig(CpgKind::kMatsuoka, Gait::kTripod, Preset::kPlain)));
  EXPECT_EQ(KindOf(x), CpgKind::kVanDerPol);
}

TEST(MidRun, GaitSwitchReordersThePhases) {
  AnyController x = Learned(CpgCase{CpgKind::kMatsuoka, 3.0, "m"}, Gait::kTripod, 2);
  SetGait(x, Gait::kWave);
  EXPECT_GT(OrderError(LearnerParamsOf(x).gait, Snapshot(x).phases), 1.0);
  for (int k = 0; k < kIterations; ++k) StepController(x, kDt);
  const LearningEvaluation e = Evaluate(x, kDt);
  EXPECT_LT(e.order_error, kOrderTolerance);
  EXPECT_LT(e.timing_error, kTimingTolerance);
}

TEST(MidRun, KickMovesTheCpgStateOnly) {
  AnyController x = MakeController(CpgKind::kMatsuoka, MakeConfig(CpgKind::kMatsuoka, Gait::kTripod, Preset::kPlain), 1);
  const ControllerSnapshot before = Snapshot(x);
  KickCpg(x, CpgVector(0.5, 0.0, 0.0, -0.25));
  const ControllerSnapshot after = Snapshot(x);
  EXPECT_NEAR(after.y[0] - before.y[0], 0.5, 1e-15);
  EXPECT_NEAR(after.y[3] - before.y[3], -0.25, 1e-15);
  EXPECT_EQ(after.centers, before.centers);
}

TEST(Parameters, EveryListedNameCanBeReadAndSet) {
  for (CpgKind kind : {CpgKind::kMatsuoka, CpgKind::kVanDerPol, CpgKind::kCoupledMatsuoka}) {
    AnyController x = MakeController(kind, MakeConfig(kind, Gait::kTripod, Preset::kPlain), 1);
    for (std::string_view name : ParameterNames(kind)) {
      ASSERT_TRUE(GetParameter(x, name).has_value()) << name;
      ASSERT_TRUE(SetParameter(x, name, 0.123)) << name;
      EXPECT_EQ(*GetParameter(x, name), 0.123) << name;
    }
    EXPECT_FALSE(SetParameter(x, "no_such_parameter", 1.0));
    EXPECT_FALSE(GetParameter(x, "no_such_parameter").has_value());
  }
  AnyController v = MakeController(CpgKind::kVanDerPol, MakeConfig(CpgKind::kVanDerPol, Gait::kTripod, Preset::kPlain), 1);
  EXPECT_FALSE(SetParameter(v, "tau1", 1.0));  // not a Van der Pol parameter
}

TEST(Parameters, EveryNameHasOneRangeAndSetParameterEnforcesIt) {
  for (CpgKind kind : {CpgKind::kMatsuoka, CpgKind::kVanDerPol, CpgKind::kCoupledMatsuoka})
    for (std::string_view name : ParameterNames(kind)) ASSERT_NE(FindParameterRange(name), nullptr) << name;
  AnyController v = MakeController(CpgKind::kVanDerPol, MakeConfig(CpgKind::kVanDerPol, Gait::kTripod, Preset::kPlain), 1);
  AnyController m = MakeController(CpgKind::kMatsuoka, MakeConfig(CpgKind::kMatsuoka, Gait::kTripod, Preset::kPlain), 1);
  // Rejected values leave the parameter as it was.
  EXPECT_FALSE(SetParameter(v, "zeta", 0.0));
  EXPECT_EQ(*GetParameter(v, "zeta"), 3.0);
  EXPECT_FALSE(SetParameter(m, "tau1", -1.0));
  EXPECT_EQ(*GetParameter(m, "tau1"), 0.5);
  EXPECT_FALSE(SetParameter(m, "psi", 0.0));
  EXPECT_FALSE(SetParameter(m, "trigger_threshold", 1.0));
  EXPECT_FALSE(SetParameter(m, "kappa", std::nan("")));
  EXPECT_FALSE(SetParameter(m, "xi", std::numeric_limits<double>::infinity()));
  // Closed bounds: 0 is a meaningful setting for these.
  EXPECT_TRUE(SetParameter(m, "beta1", 0.0));
  EXPECT_TRUE(SetParameter(m, "ordering_gain", 0.0));
  EXPECT_TRUE(SetParameter(m, "trigger_rearm", 0.0));
  EXPECT_EQ(CheckParameter(CpgKind::kVanDerPol, "tau1", 1.0), ParameterCheck::kUnknownName);
  EXPECT_EQ(CheckParameter(CpgKind::kVanDerPol, "zeta", -3.0), ParameterCheck::kOutOfRange);
  EXPECT_EQ(CheckParameter(CpgKind::kVanDerPol, "zeta", 1.0), ParameterCheck::kOk);
  EXPECT_EQ(RangeText(*FindParameterRange("tau1")), "(0, inf) time units");
  EXPECT_EQ(RangeText(*FindParameterRange("trigger_rearm")), "[0, 1)");
}

TEST(Parameters, EveryDefaultValueIsInsideItsRange) {
  for (Preset preset : {Preset::kPlain, Preset::kPaper})
    for (CpgKind kind : {CpgKind::kMatsuoka, CpgKind::kVanDerPol, CpgKind::kCoupledMatsuoka}) {
      const AnyController c = MakeController(kind, MakeConfig(kind, Gait::kWave, preset), 1);
      for (std::string_view name : ParameterNames(kind))
        EXPECT_TRUE(InRange(*FindParameterRange(name), *GetParameter(c, name))) << name << " = " << *GetParameter(c, name);
    }
}

}  // namespace
}  // namespace gaitgen
