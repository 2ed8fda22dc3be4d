// Walking on after losing a leg: the stability margin, the stance of the remaining legs, the
// detector, and whole walks in the told and detect modes (leg_loss.hpp, walker.hpp).

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "gaitgen/world/leg_loss.hpp"
#include "gaitgen/world/walker.hpp"

namespace gaitgen::world {
namespace {

constexpr std::uint8_t Bit(int leg) { return static_cast<std::uint8_t>(1u << leg); }
constexpr std::uint8_t Without(std::uint8_t mask, int leg) { return static_cast<std::uint8_t>(mask & ~Bit(leg)); }

// ---- Static stability margin -------------------------------------------------------------------

std::array<Eigen::Vector2d, kLegs> SquareFeet() {
  // Four feet on the corners of a 0.2 m square around the origin; legs 4 and 5 on the middle of
  // its left and right edges.
  return {Eigen::Vector2d(0.1, 0.1),   Eigen::Vector2d(0.1, -0.1), Eigen::Vector2d(-0.1, 0.1),
          Eigen::Vector2d(-0.1, -0.1), Eigen::Vector2d(0.0, 0.1),  Eigen::Vector2d(0.0, -0.1)};
}

TEST(StabilityMargin, IsTheDistanceToTheNearestEdgeInsideTheSupportPolygon) {
  const auto feet = SquareFeet();
  EXPECT_NEAR(StabilityMargin({0.0, 0.0}, feet, kAllLegs), 0.1, 1e-12);
  EXPECT_NEAR(StabilityMargin({0.05, 0.0}, feet, kAllLegs), 0.05, 1e-12);
  // Three corners: the triangle's hypotenuse runs through the origin.
  const std::uint8_t triangle = Bit(0) | Bit(1) | Bit(2);
  EXPECT_NEAR(StabilityMargin({0.05, 0.05}, feet, triangle), 0.05, 1e-12);
  EXPECT_NEAR(StabilityMargin({0.0, 0.0}, feet, triangle), 0.0, 1e-12);
}

TEST(StabilityMargin, IsMinusTheDistanceOutsideAndWithFewerThanThreeFeet) {
  const auto feet = SquareFeet();
  const std::uint8_t triangle = Bit(0) | Bit(1) | Bit(2);
  // Beyond the hypotenuse (x + y = 0) by 0.05·√2.
  EXPECT_NEAR(StabilityMargin({-0.05, -0.05}, feet, triangle), -0.05 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(StabilityMargin({0.3, 0.0}, feet, kAllLegs), -0.2, 1e-12);
  // Two feet: no inside; minus the distance to the segment.
  EXPECT_NEAR(StabilityMargin({0.0, 0.0}, feet, Bit(0) | Bit(2)), -0.1, 1e-12);
  // Collinear feet have no inside either.
  EXPECT_NEAR(StabilityMargin({0.0, 0.0}, feet, Bit(0) | Bit(4) | Bit(2)), -0.1, 1e-12);
  EXPECT_NEAR(StabilityMargin({0.0, 0.0}, feet, Bit(3)), -0.1 * std::sqrt(2.0), 1e-12);
  EXPECT_TRUE(std::isnan(StabilityMargin({0.0, 0.0}, feet, 0)));
}

TEST(StabilityTally, CountsPositiveStepsAndSkipsUndefinedOnesInTheMinimum) {
  StabilityTally t;
  EXPECT_TRUE(std::isnan(t.PositiveFraction()));
  EXPECT_TRUE(std::isnan(t.Min()));
  for (double m : {0.05, -0.02, std::nan(""), 0.01}) t.Add(m);
  EXPECT_EQ(t.steps, 4);
  EXPECT_DOUBLE_EQ(t.PositiveFraction(), 0.5);
  EXPECT_DOUBLE_EQ(t.Min(), -0.02);
  EXPECT_NEAR(t.Mean(), 0.04 / 3.0, 1e-15);
}

// ---- Stance of the remaining legs --------------------------------------------------------------

std::array<Eigen::Vector3d, kLegs> HexapodNeutral() {
  // Front legs at x = +0.12, middle at 0, hind at −0.12; left y > 0.
  std::array<Eigen::Vector3d, kLegs> n;
  n[kFrontLeft] = {0.12, 0.15, -0.08};
  n[kFrontRight] = {0.12, -0.15, -0.08};
  n[kHindLeft] = {-0.12, 0.15, -0.08};
  n[kHindRight] = {-0.12, -0.15, -0.08};
  n[kMiddleLeft] = {0.0, 0.2, -0.08};
  n[kMiddleRight] = {0.0, -0.2, -0.08};
  return n;
}

TEST(AdaptedNeutral, AllLegsKeepTheirPoints) {
  const auto n = HexapodNeutral();
  const auto a = AdaptedNeutral(n, kAllLegs, LegLossParams{});
  for (int i = 0; i < kLegs; ++i) EXPECT_EQ(a[static_cast<std::size_t>(i)], n[static_cast<std::size_t>(i)]) << i;
}

TEST(AdaptedNeutral, NeighboursOfALostMiddleLegMoveTowardTheMiddleAndTheBodyAwayFromTheGap) {
  LegLossParams p;
  p.neighbour_shift = 0.4;
  p.body_shift_m = 0.0;
  const auto n = HexapodNeutral();
  const auto a = AdaptedNeutral(n, Without(kAllLegs, kMiddleLeft), p);
  EXPECT_NEAR(a[kFrontLeft].x(), 0.12 - 0.4 * 0.12, 1e-12);
  EXPECT_NEAR(a[kHindLeft].x(), -0.12 + 0.4 * 0.12, 1e-12);
  EXPECT_EQ(a[kFrontRight], n[kFrontRight]);
  EXPECT_EQ(a[kMiddleRight], n[kMiddleRight]);
  // The body shift moves every remaining foot toward the lost leg (+y): the body moves away.
  p.neighbour_shift = 0.0;
  p.body_shift_m = 0.015;
  const auto b = AdaptedNeutral(n, Without(kAllLegs, kMiddleLeft), p);
  for (int i : {kFrontLeft, kFrontRight, kHindLeft, kHindRight, kMiddleRight}) {
    EXPECT_NEAR(b[static_cast<std::size_t>(i)].y() - n[static_cast<std::size_t>(i)].y(), 0.015, 1e-12) << i;
    EXPECT_NEAR(b[static_cast<std::size_t>(i)].x(), n[static_cast<std::size_t>(i)].x(), 1e-12) << i;
  }
  // A lost front leg: its middle neighbour moves forward.
  const auto c = AdaptedNeutral(n, Without(kAllLegs, kFrontRight), LegLossParams{});
  EXPECT_GT(c[kMiddleRight].x(), n[kMiddleRight].x());
  EXPECT_EQ(c[kHindRight].x() - n[kHindRight].x(), c[kFrontLeft].x() - n[kFrontLeft].x());  // body shift only
}

TEST(AdaptedNeutral, BothMiddlesLostCancelTheBodyShift) {
  const auto n = HexapodNeutral();
  const auto a = AdaptedNeutral(n, Without(Without(kAllLegs, kMiddleLeft), kMiddleRight), LegLossParams{});
  for (int i : {kFrontLeft, kFrontRight, kHindLeft, kHindRight})
    EXPECT_NEAR(a[static_cast<std::size_t>(i)].y(), n[static_cast<std::size_t>(i)].y(), 1e-12);
  EXPECT_LT(a[kFrontLeft].x(), n[kFrontLeft].x());
  EXPECT_GT(a[kHindRight].x(), n[kHindRight].x());
}

// ---- Detector ----------------------------------------------------------------------------------

TEST(LegLossDetector, DeclaresALegLostAfterSustainedTrackingErrorAndBackAfterSustainedTracking) {
  LegLossParams p;
  LegLossDetector d(p);
  const double h = 0.01;
  std::array<double, kLegs> e{};
  e.fill(0.05);
  for (int k = 0; k < 1000; ++k) EXPECT_EQ(d.Update(h, e), kAllLegs);
  e[kMiddleLeft] = 1.0;
  int steps = 0;
  while (d.Update(h, e) == kAllLegs) ++steps;
  EXPECT_NEAR((steps + 1) * h, p.lost_after_s, 1.5 * h);
  EXPECT_EQ(d.load_mask(), Without(kAllLegs, kMiddleLeft));
  // Back: tracking within recovered_error_rad for recovered_after_s without a break.
  e[kMiddleLeft] = 0.5 * p.recovered_error_rad;
  steps = 0;
  while (d.Update(h, e) != kAllLegs) {
    ++steps;
    if (steps == 50) {  // a break restarts the count
      e[kMiddleLeft] = 1.0;
      d.Update(h, e);
      e[kMiddleLeft] = 0.5 * p.recovered_error_rad;
    }
  }
  EXPECT_NEAR(steps * h, 0.5 + p.recovered_after_s, 2.0 * h);
}

TEST(LegLossDetector, ShortErrorsDoNotAddUp) {
  // A foot caught for 0.3 s in every second: evidence drains between the catches.
  LegLossDetector d;
  std::array<double, kLegs> e{};
  for (int k = 0; k < 6000; ++k) {
    e[kFrontLeft] = (k % 100) < 30 ? 1.0 : 0.05;
    ASSERT_EQ(d.Update(0.01, e), kAllLegs) << k;
  }
}

// ---- Whole walks -------------------------------------------------------------------------------

struct LossWalk {
  WalkMeasures before, end;
  double distance_after_settling = 0.0;  // from the 5th to the 10th gait-cycle end after the loss, m
  double first_mask_change_s = -1.0;     // after the loss, s
  std::uint8_t mask_after_loss = kAllLegs, controller_mask = kAllLegs;
  bool lost_leg_swung = false;  // a lost leg's stepper swung while the mask excluded it
};

/// Walks `total_s`, makes `legs` limp at `loss_s`, optionally brings them back at `back_s`.
/// `config` (optional) replaces MakeWalkConfig's for `gait` and `seed`.
LossWalk WalkWithLoss(LegAdapt adapt, Gait gait, std::uint64_t seed, std::vector<int> legs, double loss_s = 10.0,
                      double total_s = 25.0, double back_s = -1.0, const WalkConfig* config = nullptr) {
  WalkConfig c = config != nullptr ? *config : MakeWalkConfig(CpgKind::kMatsuoka, gait, seed);
  c.adapt = adapt;
  Walker w(c);
  const double h = w.config().world.physics_step_s;
  LossWalk r;
  long cycles_at_loss = -1;
  double settled_from = -1.0, settled_to = -1.0;
  for (long k = 0; k < std::lround(total_s / h); ++k) {
    if (k == std::lround(loss_s / h)) {
      r.before = w.Measures();
      for (int leg : legs) w.SetLegEnabled(leg, false);
      cycles_at_loss = w.cycles();
      if (w.load_mask() != kAllLegs) r.first_mask_change_s = 0.0;
    }
    if (back_s > 0 && k == std::lround(back_s / h))
      for (int leg : legs) w.SetLegEnabled(leg, true);
    w.Step();
    if (cycles_at_loss >= 0) {
      if (r.first_mask_change_s < 0 && w.load_mask() != kAllLegs) r.first_mask_change_s = w.time() - loss_s;
      if (settled_from < 0 && w.cycles() - cycles_at_loss >= 5) {
        settled_from = w.Measures().distance_m;
        r.mask_after_loss = w.load_mask();
      }
      if (settled_to < 0 && w.cycles() - cycles_at_loss >= 10) settled_to = w.Measures().distance_m;
      if ((w.swinging() & ~w.load_mask() & kAllLegs) != 0) r.lost_leg_swung = true;
    }
  }
  r.end = w.Measures();
  r.controller_mask = LegMaskOf(w.controller());
  r.distance_after_settling = settled_to - settled_from;
  return r;
}

TEST(LegLoss, OffKeepsTheSixLegPatternAndToldTellsTheControllerAtOnce) {
  const LossWalk off = WalkWithLoss(LegAdapt::kOff, Gait::kTripod, 1, {kMiddleLeft}, 10.0, 12.0);
  EXPECT_EQ(off.end.load_mask, kAllLegs);
  EXPECT_EQ(off.controller_mask, AllLegs(kLegs));
  EXPECT_EQ(off.end.legs_dropped, 0);
  const LossWalk told = WalkWithLoss(LegAdapt::kTold, Gait::kTripod, 1, {kMiddleLeft}, 10.0, 12.0);
  EXPECT_EQ(told.first_mask_change_s, 0.0);
  EXPECT_EQ(told.end.load_mask, Without(kAllLegs, kMiddleLeft));
  EXPECT_EQ(told.controller_mask, Without(kAllLegs, kMiddleLeft));
  EXPECT_EQ(told.end.legs_dropped, 1);
  EXPECT_EQ(told.end.false_drops, 0);
  EXPECT_FALSE(told.lost_leg_swung);
}

TEST(LegLoss, DetectFindsALimpLegFromTheTrackingErrorsAlone) {
  for (int leg : {kFrontLeft, kMiddleLeft, kHindRight}) {
    const LossWalk r = WalkWithLoss(LegAdapt::kDetect, Gait::kTripod, 1, {leg}, 10.0, 13.0);
    EXPECT_EQ(r.end.load_mask, Without(kAllLegs, leg)) << leg;
    EXPECT_EQ(r.controller_mask, Without(kAllLegs, leg)) << leg;
    // Measured 0.44–0.84 s (the evidence needs lost_after_s = 0.4 s of error above 0.35 rad).
    EXPECT_GE(r.first_mask_change_s, 0.4) << leg;
    EXPECT_LE(r.first_mask_change_s, 1.5) << leg;
    EXPECT_EQ(r.end.false_drops, 0) << leg;
  }
}

TEST(LegLoss, EnableLegReturnsToTheSixLegGaitToldAndDetected) {
  for (LegAdapt adapt : {LegAdapt::kTold, LegAdapt::kDetect}) {
    const LossWalk r = WalkWithLoss(adapt, Gait::kTripod, 1, {kMiddleLeft}, 8.0, 20.0, 12.0);
    EXPECT_EQ(r.end.load_mask, kAllLegs) << LegAdaptName(adapt);
    EXPECT_EQ(r.controller_mask, AllLegs(kLegs)) << LegAdaptName(adapt);
    EXPECT_EQ(r.end.legs_dropped, 1) << LegAdaptName(adapt);
    EXPECT_FALSE(r.end.fell) << LegAdaptName(adapt);
  }
}

TEST(LegLoss, ToldKeepsTheSpeedOfTheIntactGaitAfterAFrontLegIsLost) {
  // Seed 1, tripod, front left: over the 5th to 10th gait cycle after the loss told walked 0.92 of
  // the intact walk's distance in the same time on the controller's own lift-offs (the suite's
  // speed_fraction; on phase-timed lift-offs the nightly suite measures 1.01–1.03 at seeds 1–3). (Off, on the
  // six-leg pattern with a limp front leg, still walks 0.86 over those cycles; a lost middle leg
  // is what off cannot walk on, see the suite.)
  const LossWalk told = WalkWithLoss(LegAdapt::kTold, Gait::kTripod, 1, {kFrontLeft});
  const LossWalk intact = WalkWithLoss(LegAdapt::kOff, Gait::kTripod, 1, {});
  EXPECT_FALSE(told.end.fell);
  EXPECT_GT(told.distance_after_settling, 0.8 * intact.distance_after_settling);
}

TEST(LegLoss, ALostMiddleLegKeepsTheIntactSpeedToldAndDetected) {
  // Issue 11's target is 60% of the intact speed within 5 gait cycles. Over the 5th to 10th gait
  // cycle after the loss (seed 1, tripod, middle left) told and detect both walk 1.00 of the
  // intact walk's distance over its own 5th to 10th cycles (measured 1.001 and 1.005).
  constexpr double kTarget = 0.6;
  const LossWalk intact = WalkWithLoss(LegAdapt::kOff, Gait::kTripod, 1, {});
  for (LegAdapt adapt : {LegAdapt::kTold, LegAdapt::kDetect}) {
    const LossWalk r = WalkWithLoss(adapt, Gait::kTripod, 1, {kMiddleLeft});
    EXPECT_FALSE(r.end.fell) << LegAdaptName(adapt);
    EXPECT_GT(r.distance_after_settling, kTarget * intact.distance_after_settling) << LegAdaptName(adapt);
  }
}

TEST(LegLoss, WithThePlainControllersOwnLiftOffsALostMiddleLegWalksBelowTheTarget) {
  // The reason for phase_timed_lift_off: on the peaks of its leg outputs, which re-learn the new
  // order only slowly, the plain controller lifts the front and hind legs of the side that lost its
  // middle leg within 0.07 s of each other (seed 1), so that side has no foot down for a third of
  // a cycle; over cycles 5–10 the walk keeps 0.44 of the intact distance (the suite's measure at
  // seeds 1–3 before phase-timed lift-offs: 0.42, 0.77, 0.53).
  // The default (robust) controller's own lift-offs keep 1.04 of its intact walk at the same seed
  // (measured 2026-12-24 with trigger_confirm 0.05; 1.03 before it): one seed, so the option stays
  // on until the suite shows it at every seed.
  for (Preset preset : {Preset::kPlain, kDefaultPreset}) {
    WalkConfig c = MakeWalkConfig(CpgKind::kMatsuoka, Gait::kTripod, 1);
    c.controller = WalkControllerConfig(CpgKind::kMatsuoka, Gait::kTripod, preset);
    c.world.loss.phase_timed_lift_off = false;
    WalkConfig whole = MakeWalkConfig(CpgKind::kMatsuoka, Gait::kTripod, 1);
    whole.controller = c.controller;
    const LossWalk own = WalkWithLoss(LegAdapt::kTold, Gait::kTripod, 1, {kMiddleLeft}, 10.0, 25.0, -1.0, &c);
    const LossWalk intact = WalkWithLoss(LegAdapt::kOff, Gait::kTripod, 1, {}, 10.0, 25.0, -1.0, &whole);
    EXPECT_FALSE(own.end.fell) << PresetName(preset);
    if (preset == Preset::kPlain) {
      EXPECT_LT(own.distance_after_settling, 0.6 * intact.distance_after_settling);
      EXPECT_GT(own.distance_after_settling, 0.2 * intact.distance_after_settling);
    } else {
      EXPECT_GT(own.distance_after_settling, 0.9 * intact.distance_after_settling);
    }
  }
}

TEST(LegLoss, PhaseTimedLiftOffsLiftEachRemainingLegOncePerCycle) {
  // Seed 1, tripod, middle left lost at 10 s, told: from 15 s to 25 s (9.0 periods of 1.11 s) each
  // remaining leg lifts off once per period and the lost leg never.
  WalkConfig c = MakeWalkConfig(CpgKind::kMatsuoka, Gait::kTripod, 1);
  c.adapt = LegAdapt::kTold;
  Walker w(c);
  const double h = w.config().world.physics_step_s;
  std::array<int, kLegs> lift_offs{};
  long cycles_from = 0;
  for (long k = 0; k < std::lround(25.0 / h); ++k) {
    if (k == std::lround(10.0 / h)) w.SetLegEnabled(kMiddleLeft, false);
    if (k == std::lround(15.0 / h)) cycles_from = w.cycles();
    w.Step();
    if (k >= std::lround(15.0 / h))
      for (int i = 0; i < kLegs; ++i) lift_offs[static_cast<std::size_t>(i)] += (w.lift_offs() >> i) & 1;
  }
  const int cycles = static_cast<int>(w.cycles() - cycles_from);
  for (int i = 0; i < kLegs; ++i) {
    const int n = lift_offs[static_cast<std::size_t>(i)];
    if (i == kMiddleLeft) EXPECT_EQ(n, 0);
    else EXPECT_LE(std::abs(n - cycles), 1) << "leg " << i << ": " << n << " lift-offs in " << cycles << " cycles";
  }
}

TEST(LegLoss, BothMiddlesLostWalkOnFour) {
  const LossWalk r = WalkWithLoss(LegAdapt::kTold, Gait::kTripod, 1, {kMiddleLeft, kMiddleRight});
  EXPECT_EQ(r.end.load_mask, Without(Without(kAllLegs, kMiddleLeft), kMiddleRight));
  EXPECT_FALSE(r.end.fell);
  EXPECT_FALSE(r.lost_leg_swung);
  EXPECT_GT(r.distance_after_settling, 0.2);  // forward, on the four corner legs
}

TEST(LegLoss, DetectRaisesNoFalseAlarmOnRoughTerrainUnderPushesAndOnSlipperyGround) {
  // Intact walks with the detector on: what a robot feels that is not a lost leg.
  const std::vector<std::pair<const char*, std::function<void(Walker&)>>> disturbances = {
      {"rough 1 cm", [](Walker& w) { w.SetTerrain(0.01, 7); }},
      {"rough 2 cm", [](Walker& w) { w.SetTerrain(0.02, 3); }},
      {"push 15 N sideways 0.3 s", [](Walker& w) { w.Push(Eigen::Vector3d(0.0, 15.0, 0.0), 0.3); }},
      {"push 30 N forward 0.5 s", [](Walker& w) { w.Push(Eigen::Vector3d(30.0, 0.0, 0.0), 0.5); }},
      {"friction 0.4", [](Walker& w) { w.SetGroundFriction(0.4); }},
  };
  for (Gait gait : {Gait::kTripod, Gait::kTransition})
    for (const auto& [name, disturb] : disturbances) {
      WalkConfig c = MakeWalkConfig(CpgKind::kMatsuoka, gait, 2);
      c.adapt = LegAdapt::kDetect;
      Walker w(c);
      const double h = w.config().world.physics_step_s;
      double worst = 0.0;
      for (long k = 0; k < std::lround(15.0 / h); ++k) {
        if (k == std::lround(3.0 / h)) disturb(w);
        w.Step();
        for (double e : w.tracking_errors()) worst = std::max(worst, e);
      }
      const WalkMeasures m = w.Measures();
      EXPECT_EQ(m.legs_dropped, 0) << GaitName(gait) << ", " << name << ": worst tracking error " << worst;
      EXPECT_EQ(m.load_mask, kAllLegs) << GaitName(gait) << ", " << name;
    }
}

TEST(LegLoss, StabilityMarginIsMeasuredEveryStepAndPositiveOnAnIntactTripod) {
  WalkConfig c = MakeWalkConfig(CpgKind::kMatsuoka, Gait::kTripod, 1);
  c.duration_s = 10.0;
  const WalkMeasures m = RunWalk(c).measures;
  // Measured: always positive on six legs (min ≈ 0.09 m, about half the body's half-width).
  EXPECT_EQ(m.stability_positive_fraction, 1.0);
  EXPECT_GT(m.stability_margin_min_m, 0.05);
  EXPECT_GE(m.stability_margin_mean_m, m.stability_margin_min_m);
}

TEST(LegLoss, ToldAndDetectWalksAreBitIdenticalWhenRepeated) {
  for (LegAdapt adapt : {LegAdapt::kTold, LegAdapt::kDetect}) {
    const LossWalk a = WalkWithLoss(adapt, Gait::kTripod, 3, {kFrontRight}, 5.0, 9.0);
    const LossWalk b = WalkWithLoss(adapt, Gait::kTripod, 3, {kFrontRight}, 5.0, 9.0);
    EXPECT_EQ(a.end.distance_m, b.end.distance_m);
    EXPECT_EQ(a.end.energy_J, b.end.energy_J);
    EXPECT_EQ(a.end.stability_margin_min_m, b.end.stability_margin_min_m);
    EXPECT_EQ(a.first_mask_change_s, b.first_mask_change_s);
  }
}

TEST(LegLoss, AdaptNamesRoundTripAndBadLossParametersNameTheField) {
  for (LegAdapt a : {LegAdapt::kOff, LegAdapt::kTold, LegAdapt::kDetect}) EXPECT_EQ(ParseLegAdapt(LegAdaptName(a)), a);
  EXPECT_FALSE(ParseLegAdapt("sometimes"));
  WalkConfig c = MakeWalkConfig(CpgKind::kMatsuoka, Gait::kTripod, 1);
  c.world.loss.neighbour_shift = 1.5;
  try {
    Walker w(c);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("world.loss.neighbour_shift = 1.5"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace gaitgen::world
