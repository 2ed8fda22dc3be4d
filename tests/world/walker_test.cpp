#include "gaitgen/world/walker.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "gaitgen/core/circle.hpp"
#include "gaitgen/world/trace_csv.hpp"

namespace gaitgen::world {
namespace {

/// The walks the README's world figures are about: every gait walks this long.
constexpr double kWalkSeconds = 60.0;
/// Shorter runs for the perturbation checks, s.
constexpr double kShortSeconds = 12.0;
/// A walk "goes forward" when the body advances at least this far in kWalkSeconds, m
/// (the slowest gait, wave, covers about 3.9 m).
constexpr double kMinDistance = 2.0;
/// Duty factors: nominal 1 − Δφ/2π (0.5, 0.67, 0.83) within this; the swing's air fraction
/// (StepParams::air_fraction) makes the measured ones a little larger.
constexpr double kDutyNominalTol = 0.06;
/// … and against the trajectory's own in-air time 1 − air_fraction·Δφ/2π within this.
constexpr double kDutyTrajectoryTol = 0.03;
/// Body height on ice against on grip, m: the same within a millimetre.
constexpr double kIceHeightTol = 0.001;
/// Learning counted as converged (checked before asserting zero violations).
constexpr double kConvergedFrequencyError = 0.05, kConvergedOrderError = 0.1;

WalkResult Walk(Gait gait, double seconds, std::uint64_t seed = 1, Preset preset = kDefaultPreset) {
  WalkConfig c = MakeWalkConfig(CpgKind::kMatsuoka, gait, seed);
  c.controller = WalkControllerConfig(CpgKind::kMatsuoka, gait, preset);
  c.duration_s = seconds;
  return RunWalk(c);
}

/// The three 60 s walks, run once per test process and shared by the tests that judge them
/// (ctest runs every test in its own process, so each test below runs the walks it needs).
/// Seed 3: a seed whose learned outputs peak once per cycle in every gait. At seeds 1 and 2 some
/// Matsuoka transition and wave outputs have a side peak that lifts the leg off out of its slot
/// (issue 10, with the plain preset; Walker.SidePeaksOfALearnedOutputBreakThePlainPresetsOrderButNotTheDefaults).
constexpr std::uint64_t kCleanSeed = 3;
/// Order violations the clean wave walk may have by chance: the most that rounding-level changes
/// of the world gave it in the accuracy check (12 of its 49 cycles; see the test below).
constexpr long kWaveChanceOrderViolations = 12;

const WalkResult& SixtySeconds(Gait gait) {
  static std::map<Gait, WalkResult> cache;
  auto it = cache.find(gait);
  if (it == cache.end()) it = cache.emplace(gait, Walk(gait, kWalkSeconds, kCleanSeed)).first;
  return it->second;
}

constexpr Gait kGaits[] = {Gait::kTripod, Gait::kTransition, Gait::kWave};

/// One 60 s walk per gait: forward without falling, at the gait's duty factor, without ICR
/// violations after the transient (the README's "In the world" finding; lib/world/README.md).
class SixtySecondWalk : public ::testing::TestWithParam<Gait> {};

TEST_P(SixtySecondWalk, GoesForwardWithoutFalling) {
  const Gait g = GetParam();
  const WalkMeasures& m = SixtySeconds(g).measures;
  EXPECT_FALSE(m.diverged);
  EXPECT_FALSE(m.fell);
  EXPECT_NEAR(m.sim_time_s, kWalkSeconds, 1e-6);
  EXPECT_GT(m.distance_m, kMinDistance);
  EXPECT_NEAR(m.mean_speed_mps, m.distance_m / m.sim_time_s, 1e-12);
  // Standing height of the body (PhantomX class: 0.08–0.09 m; models/README.md) kept while walking.
  EXPECT_GT(m.body_height_m, 0.08);
  EXPECT_LT(m.body_height_m, 0.09);
  EXPECT_GT(m.cost_of_transport, 0.0);
  EXPECT_LT(m.max_roll_rad, 0.2);
  EXPECT_LT(m.max_pitch_rad, 0.2);

  // Duty factors of the gait.
  const double swing = MakeGaitPattern(g).SwingFraction();
  const StepParams step;
  for (int i = 0; i < kLegs; ++i) {
    const double d = m.duty_factor[static_cast<std::size_t>(i)];
    EXPECT_NEAR(d, 1.0 - swing, kDutyNominalTol) << "leg " << i;
    EXPECT_NEAR(d, 1.0 - step.air_fraction * swing, kDutyTrajectoryTol) << "leg " << i;
  }

  // No ICR violations after the transient, with converged learning.
  const WalkResult& r = SixtySeconds(g);
  ASSERT_LT(r.learning.frequency_error, kConvergedFrequencyError);
  ASSERT_LT(r.learning.order_error, kConvergedOrderError);
  EXPECT_GT(m.cycles_counted, 40);
  EXPECT_EQ(m.icr_violations.contralateral, 0);
  EXPECT_EQ(m.icr_violations.ipsilateral, 0);
  // Order violations: none for tripod and transition. The wave walk's count follows the last
  // digits of the solve: 0 for the 2.5 ms reference and for Bullet's contact rows, 4 with the
  // joint-space contact rows (the default), 6 and 12 for Bullet's rows with gravity or the servo
  // time constant changed by a relative 1e-6 (the 10-seed check, README "World speed and
  // accuracy"): lift-offs at the 40 ms contact-timing tolerance. A wrongly learned output gives
  // hundreds (Walker.SidePeaksOfALearnedOutputBreakThePlainPresetsOrderButNotTheDefaults).
  EXPECT_LE(m.icr_violations.order, g == Gait::kWave ? kWaveChanceOrderViolations : 0);
}

INSTANTIATE_TEST_SUITE_P(Gaits, SixtySecondWalk, ::testing::ValuesIn(kGaits),
                         [](const ::testing::TestParamInfo<Gait>& gait) { return std::string(GaitName(gait.param)); });

TEST(Walker, TripodIsFastestAndWaveSlowest) {
  const double tripod = SixtySeconds(Gait::kTripod).measures.mean_speed_mps;
  const double transition = SixtySeconds(Gait::kTransition).measures.mean_speed_mps;
  const double wave = SixtySeconds(Gait::kWave).measures.mean_speed_mps;
  EXPECT_GT(tripod, transition);
  EXPECT_GT(transition, wave);
}

/// A walk whose phases are set to `phases` with the ordering switched off, so they stay there
/// while the centres learn them.
WalkMeasures WalkWithFrozenPhases(Gait gait, const LegVector& phases) {
  WalkConfig c = MakeWalkConfig(CpgKind::kMatsuoka, gait, 1);
  c.learn_iterations = 0;
  Walker w(c);
  if (!SetParameter(w.controller(), "ordering_gain", 0.0)) ADD_FAILURE() << "no ordering_gain";
  std::visit([&](auto& ctl) { ctl.state.learner.phases = phases; }, w.controller());
  for (int k = 0; k < 20000; ++k) StepController(w.controller(), c.controller_dt);
  const long steps = std::lround(30.0 / c.world.physics_step_s);
  for (long k = 0; k < steps; ++k) w.Step();
  return w.Measures();
}

TEST(Walker, MisorderedPhasesDoProduceViolations) {
  // Tripod groups scrambled: legs 1–3 lift together, then 4–6; the front pair lifts at once.
  LegVector scrambled;
  scrambled << 0.0, 0.0, 0.0, kPi, kPi, kPi;
  const WalkMeasures m = WalkWithFrozenPhases(Gait::kTripod, scrambled);
  EXPECT_GT(m.icr_violations.contralateral, 0);
  EXPECT_GT(m.icr_violations.order, 0);
  // A wave with the left front leg moved into the left middle leg's slot: the two lift together
  // (four legs still stand, so they really are in the air together).
  const double d = kPi / 3.0;
  LegVector wave;  // middle-left at 0, front = middle + Δφ, hind = middle − Δφ, right side + π
  wave << d, kPi + d, -d + kTwoPi, kPi - d, 0.0, kPi;
  wave[kFrontLeft] = wave[kMiddleLeft];
  const WalkMeasures side = WalkWithFrozenPhases(Gait::kWave, wave);
  EXPECT_GT(side.icr_violations.ipsilateral, 0);
  EXPECT_GT(side.icr_violations.order, 0);
}

TEST(Walker, SameConfigurationGivesBitIdenticalResults) {
  WalkConfig c = MakeWalkConfig(CpgKind::kMatsuoka, Gait::kTripod, 5);
  c.duration_s = kShortSeconds;
  CsvTraceSink a, b;
  const WalkResult ra = RunWalk(c, &a), rb = RunWalk(c, &b);
  EXPECT_EQ(a.text(), b.text());
  const WalkMeasures &ma = ra.measures, &mb = rb.measures;
  EXPECT_EQ(ma.distance_m, mb.distance_m);
  EXPECT_EQ(ma.lateral_drift_m, mb.lateral_drift_m);
  EXPECT_EQ(ma.heading_change_rad, mb.heading_change_rad);
  EXPECT_EQ(ma.energy_J, mb.energy_J);
  EXPECT_EQ(ma.body_height_m, mb.body_height_m);
  EXPECT_EQ(ma.max_roll_rad, mb.max_roll_rad);
  EXPECT_EQ(ma.duty_factor, mb.duty_factor);
  EXPECT_EQ(ma.icr_violations.Total(), mb.icr_violations.Total());
  EXPECT_EQ(ra.controller.a, rb.controller.a);
  EXPECT_EQ(ra.controller.phases, rb.controller.phases);
  // And the seed matters: another seed draws another initialisation.
  c.seed = 6;
  EXPECT_NE(RunWalk(c).controller.phases, ra.controller.phases);
}

/// A short tripod walk, with `perturb` applied to the walker after settling.
template <class F>
WalkMeasures ShortWalk(F perturb) {
  WalkConfig c = MakeWalkConfig(CpgKind::kMatsuoka, Gait::kTripod, 1);
  Walker w(c);
  perturb(w);
  const long steps = std::lround(kShortSeconds / c.world.physics_step_s);
  for (long k = 0; k < steps && !w.diverged(); ++k) w.Step();
  return w.Measures();
}

TEST(Walker, StandsOnAllSixFeetAtTheStandingHeightAfterSettling) {
  Walker w(MakeWalkConfig(CpgKind::kMatsuoka, Gait::kTripod, 1));
  EXPECT_EQ(w.contacts(), 0x3F);
  EXPECT_NEAR(w.body().position.z(), WorldParams{}.standing_height_m, 0.005);
  EXPECT_GT(w.Measures().learn_time_s, 0.0);
  EXPECT_EQ(w.time(), 0.0);
}

TEST(Walker, SidewaysPushMovesTheBodySideways) {
  const WalkMeasures base = ShortWalk([](Walker&) {});
  // 40 N is more than the feet's friction can hold (μ m g ≈ 17 N).
  const WalkMeasures pushed = ShortWalk([](Walker& w) { w.Push(Eigen::Vector3d(0.0, 40.0, 0.0), 0.3); });
  EXPECT_GT(pushed.lateral_drift_m - base.lateral_drift_m, 0.05);
}

TEST(Walker, ALimpLegStopsSteppingAndTheOrderMetricSeesIt) {
  const WalkMeasures base = ShortWalk([](Walker&) {});
  const WalkMeasures limp = ShortWalk([](Walker& w) { w.SetLegEnabled(kMiddleLeft, false); });
  EXPECT_EQ(base.icr_violations.order, 0);
  EXPECT_GT(limp.icr_violations.order, 0);
}

TEST(Walker, OnSlipperyGroundThePushSlidesTheRobotAndTheFeetSplay) {
  // 10 N sideways: held by the feet at μ = 0.9 (μ m g ≈ 17 N), not at μ = 0.05 (≈ 1 N).
  auto push = [](double mu) {
    return ShortWalk([mu](Walker& w) {
      w.SetGroundFriction(mu);
      w.Push(Eigen::Vector3d(0.0, 10.0, 0.0), 0.5);
    });
  };
  const WalkMeasures grip = push(0.9), ice = push(0.05);
  EXPECT_GT(ice.lateral_drift_m - grip.lateral_drift_m, 0.1);
  // The servos hold the posture on ice too: the feet slide together and the body keeps its height.
  // (It sank by 4 mm before the servo rows were warm-started: the unconverged solver let the
  // servos sag, more so with sliding feet. The 2.5 ms reference of gaitgen world-accuracy keeps
  // it within 0.01 mm.)
  EXPECT_NEAR(ice.body_height_m, grip.body_height_m, kIceHeightTol);
  EXPECT_THROW(ShortWalk([](Walker& w) { w.SetGroundFriction(0.0); }), std::invalid_argument);
}

TEST(Walker, RoughTerrainIsWalkable) {
  const WalkMeasures m = ShortWalk([](Walker& w) { w.SetTerrain(0.01, 3); });
  EXPECT_FALSE(m.diverged);
  EXPECT_GT(m.distance_m, 0.3);
  EXPECT_THROW(ShortWalk([](Walker& w) { w.SetTerrain(-1.0, 3); }), std::invalid_argument);
}

TEST(Walker, OnlineModeLearnsWhileWalking) {
  WalkConfig c = MakeWalkConfig(CpgKind::kMatsuoka, Gait::kTripod, 1);
  c.mode = WalkMode::kOnline;
  c.duration_s = kShortSeconds;
  const WalkResult r = RunWalk(c);
  EXPECT_EQ(r.measures.learn_time_s, 0.0);
  EXPECT_FALSE(r.measures.diverged);
  EXPECT_NEAR(r.measures.sim_time_s, kShortSeconds, 1e-6);
  // It started from the paper's a = −0.4 and has been learning on the way.
  EXPECT_GT(r.controller.a, 0.0);
}

TEST(Walker, ABlownUpControllerIsReportedAsDivergedNotACrash) {
  Walker w(MakeWalkConfig(CpgKind::kMatsuoka, Gait::kTripod, 1));
  ASSERT_TRUE(SetParameter(w.controller(), "tau2", 1e-6));  // explicit Euler far past its stability limit
  const double h = w.config().world.physics_step_s;
  for (long k = 0; k < std::lround(kShortSeconds / h) && !w.diverged(); ++k) w.Step();
  EXPECT_TRUE(w.diverged());
  const WalkMeasures m = w.Measures();
  EXPECT_TRUE(m.diverged);
  EXPECT_LT(m.sim_time_s, kShortSeconds);
  // Stepping on is a no-op, not a crash.
  const double t = w.time();
  w.Step();
  EXPECT_EQ(w.time(), t);
}

TEST(Walker, BadConfigurationNamesTheField) {
  WalkConfig c = MakeWalkConfig(CpgKind::kMatsuoka, Gait::kTripod, 1);
  c.duration_s = -1.0;
  try {
    Walker w(c);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("duration_s"), std::string::npos) << e.what();
  }
  c = MakeWalkConfig(CpgKind::kMatsuoka, Gait::kTripod, 1);
  c.world.ground_friction = 0.0;
  EXPECT_THROW(Walker w(c), std::invalid_argument);
}

TEST(Walker, NamedParametersAreSetBeforeLearning) {
  WalkConfig c = MakeWalkConfig(CpgKind::kMatsuoka, Gait::kTripod, 1);
  c.parameters = {{"ordering_gain", 0.0}};
  Walker w(c);
  EXPECT_EQ(GetParameter(w.controller(), "ordering_gain"), 0.0);
  // Without ordering the random initial phases stay unordered through the 20000 learning steps.
  EXPECT_GT(w.learning_at_start().order_error, 0.5);
  c.parameters = {{"no_such_parameter", 1.0}};
  EXPECT_THROW(Walker bad(c), std::invalid_argument);
}

/// The world lifts a leg on exactly the controller's own triggers: an independent copy of the
/// controller, stepped as often as the walker stepped its own, gives per physics step the same OR
/// of trigger bits as Walker::triggers(), and every one of those bits started a swing. Van der Pol
/// at its time map takes 8 controller steps per physics step, so a one-step bit would be missed
/// by anything that looked only at the controller's last step.
TEST(Walker, LiftsOffOnExactlyTheControllersTriggersEvenWithSeveralControllerStepsPerPhysicsStep) {
  for (const CpgKind kind : {CpgKind::kVanDerPol, CpgKind::kMatsuoka}) {
    WalkConfig c = MakeWalkConfig(kind, Gait::kTripod, 1);
    Walker w(c);
    AnyController copy = w.controller();
    long bits = 0, multi_step = 0;
    const long steps = std::lround(kShortSeconds / c.world.physics_step_s);
    for (long k = 0; k < steps; ++k) {
      const std::int64_t before = Snapshot(w.controller()).steps;
      w.Step();
      const std::int64_t n = Snapshot(w.controller()).steps - before;
      multi_step += n > 1 ? 1 : 0;
      std::uint8_t expected = 0;
      for (std::int64_t j = 0; j < n; ++j) {
        StepController(copy, c.controller_dt);
        expected |= Snapshot(copy).triggers;
      }
      ASSERT_EQ(w.triggers(), expected) << CpgName(kind) << " physics step " << k;
      for (int i = 0; i < kLegs; ++i) bits += (expected >> i) & 1u;
    }
    EXPECT_EQ(Snapshot(copy).phases, Snapshot(w.controller()).phases);
    EXPECT_GT(multi_step, steps / 2) << CpgName(kind);
    EXPECT_GT(bits, 6 * 5) << CpgName(kind);  // every leg lifted off in most of the ~10 cycles
    EXPECT_EQ(w.Measures().triggers, bits) << CpgName(kind);
  }
}

/// One threshold: the world's controller has the core's trigger rule unchanged.
TEST(Walker, UsesTheCoresTriggerThreshold) {
  const ControllerConfig core = MakeConfig(CpgKind::kMatsuoka, Gait::kTransition, Preset::kPlain);
  const WalkConfig c = MakeWalkConfig(CpgKind::kMatsuoka, Gait::kTransition, 1);
  EXPECT_EQ(c.controller.learner.trigger_threshold, core.learner.trigger_threshold);
  EXPECT_EQ(c.controller.learner.trigger_rearm, core.learner.trigger_rearm);
}

/// Fraction of physics steps in [from, to) s of walking that leg `leg` touched the ground.
template <class F>
LegVector StanceFractions(Walker& w, double from, double to, F at_from) {
  const double h = w.config().world.physics_step_s;
  while (w.time() < from - 1e-9) w.Step();
  at_from(w);
  LegVector stance = LegVector::Zero();
  long n = 0;
  while (w.time() < to - 1e-9) {
    w.Step();
    for (int i = 0; i < kLegs; ++i) stance[i] += (w.contacts() >> i) & 1u;
    ++n;
  }
  (void)h;
  return stance / static_cast<double>(n);
}

/// A gait switch mid-walk reaches the legs: the swings take the new gait's Δφ/2π of the period,
/// so the feet's stance fraction moves from the tripod's ≈ 0.54 to the wave's ≈ 0.85.
TEST(Walker, AGaitSwitchMidWalkChangesTheSwingsOfTheLegs) {
  WalkConfig c = MakeWalkConfig(CpgKind::kMatsuoka, Gait::kTripod, 3);
  Walker w(c);
  const LegVector tripod = StanceFractions(w, 5.0, 15.0, [](Walker&) {});
  const LegVector wave = StanceFractions(w, 15.0, 45.0, [](Walker& x) { SetGait(x.controller(), Gait::kWave); });
  const LegVector wave_late = StanceFractions(w, 45.0, 55.0, [](Walker&) {});
  for (int i = 0; i < kLegs; ++i) {
    EXPECT_NEAR(tripod[i], 0.54, 0.08) << "leg " << i;
    EXPECT_GT(wave[i], tripod[i] + 0.15) << "leg " << i;
    EXPECT_NEAR(wave_late[i], 0.85, 0.08) << "leg " << i;
  }
}

/// A parameter change mid-walk reaches the legs through the learned rhythm: τ × 0.7 makes the
/// Matsuoka rhythm faster, the controller re-learns a, and the legs step more often.
TEST(Walker, FasterTimeConstantsMidWalkMakeTheLegsStepMoreOften) {
  WalkConfig c = MakeWalkConfig(CpgKind::kMatsuoka, Gait::kTripod, 1);
  Walker w(c);
  const double h = c.world.physics_step_s;
  auto triggers_in = [&](double seconds) {
    const long before = w.Measures().triggers;
    for (long k = 0; k < std::lround(seconds / h); ++k) w.Step();
    return w.Measures().triggers - before;
  };
  const long slow = triggers_in(20.0);
  for (const char* name : {"tau1", "tau2"})
    ASSERT_TRUE(SetParameter(w.controller(), name, *GetParameter(w.controller(), name) * 0.7));
  triggers_in(20.0);  // re-learning
  const long fast = triggers_in(20.0);
  EXPECT_NEAR(static_cast<double>(fast) / static_cast<double>(slow), 1.0 / 0.7, 0.1);
}

/// A failure of the plain preset that the world shows since it lifts off on the controller's own
/// triggers (threshold 0.5): Matsuoka, transition, seed 1 learns phases in the right order, but a
/// leg's output has a side peak above the threshold, the leg lifts off there, and the order rule
/// fails about twice per cycle. The default (robust: trigger_dominance lifts a leg only on a
/// dominant peak) walks the same seed without one order violation.
TEST(Walker, SidePeaksOfALearnedOutputBreakThePlainPresetsOrderButNotTheDefaults) {
  const WalkResult plain = Walk(Gait::kTransition, 30.0, 1, Preset::kPlain);
  ASSERT_LT(plain.learning.order_error, kConvergedOrderError);
  EXPECT_FALSE(plain.measures.fell);
  EXPECT_GT(static_cast<double>(plain.measures.icr_violations.order), 1.5 * static_cast<double>(plain.measures.cycles_counted));
  const WalkResult robust = Walk(Gait::kTransition, 30.0, 1);
  ASSERT_LT(robust.learning.order_error, kConvergedOrderError);
  EXPECT_FALSE(robust.measures.fell);
  EXPECT_GT(robust.measures.cycles_counted, 10);
  EXPECT_EQ(robust.measures.icr_violations.order, 0);
}

TEST(Walker, MissingUrdfNamesTheFile) {
  WalkConfig c = MakeWalkConfig(CpgKind::kMatsuoka, Gait::kTripod, 1);
  c.urdf = "/nonexistent/hexapod.urdf";
  try {
    Walker w(c);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/hexapod.urdf"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace gaitgen::world
