// The hand-set reference controller: its rule (measure the period, hand-set phases, centres on
// the CPG states at those phases), that it reaches every gait by the project's one definition, that
// it never learns, and what it does after an event when told and when not.

#include "gaitgen/core/reference_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "gaitgen/core/controller_variants.hpp"
#include "gaitgen/core/convergence.hpp"

namespace gaitgen {
namespace {

constexpr double kDt = 0.01;
constexpr CpgKind kKinds[] = {CpgKind::kMatsuoka, CpgKind::kVanDerPol, CpgKind::kCoupledMatsuoka};
constexpr Gait kGaits[] = {Gait::kTripod, Gait::kTransition, Gait::kWave};

ReferenceController Reference(CpgKind kind, Gait gait, std::uint64_t seed = 1) {
  return MakeReferenceController(kind, FindControllerVariant("reference")->config(kind, gait), seed);
}

/// Steps `r` (and a detector watching it) until the detector holds convergence or `max_time`
/// passes; returns the convergence time (NaN if never) measured from `restart`.
double RunUntilConverged(ReferenceController& r, ConvergenceDetector& d, double& time, double max_time, double restart) {
  d.Restart(restart);
  while (time < max_time) {
    StepReference(r, kDt);
    time += kDt;
    d.Update(Snapshot(r.controller), LearnerParamsOf(r.controller).gait, time, kDt);
    if (d.converged) return d.converged_since - restart;
  }
  return std::nan("");
}

TEST(HandSetPhases, MeetEveryGaitsRelationsExactly) {
  for (Gait gait : kGaits) {
    const GaitPattern g = MakeGaitPattern(gait);
    const LegVector phi = HandSetPhases(g);
    EXPECT_LT(OrderError(g, phi), 1e-12) << GaitName(gait);
    EXPECT_EQ(phi[0], 0.0);
    for (int i = 0; i < kLegs; ++i) {
      EXPECT_GE(phi[i], 0.0);
      EXPECT_LT(phi[i], kTwoPi);
    }
  }
}

TEST(HandSetPhases, ALegWithoutRelationsStaysAtZero) {
  GaitPattern g = MakeGaitPattern(Gait::kWave);
  // Leg 4 (index 3) loses its relations: the others are still solved.
  g.alpha.row(3).setZero();
  g.alpha.col(3).setZero();
  g.UpdateRelations();
  const LegVector phi = HandSetPhases(g);
  EXPECT_EQ(phi[3], 0.0);
  EXPECT_LT(OrderError(g, phi), 1e-12);
}

// The rule's steps in order: measuring, then placing over one cycle, then placed, with a = 1/T
// and every centre on the CPG state of its phase.
TEST(ReferenceController, MeasuresThePeriodThenPlacesEveryCentreWithinOneCycle) {
  ReferenceController r = Reference(CpgKind::kMatsuoka, Gait::kWave);
  EXPECT_EQ(r.state.stage, ReferenceStage::kMeasuring);
  int steps = 0;
  while (r.state.stage == ReferenceStage::kMeasuring && steps < 100000) {
    // Nothing placed: no leg is driven.
    EXPECT_EQ(Snapshot(r.controller).outputs.maxCoeff(), 0.0);
    EXPECT_EQ(Snapshot(r.controller).triggers, 0);
    StepReference(r, kDt);
    ++steps;
  }
  ASSERT_EQ(r.state.stage, ReferenceStage::kPlacing);
  const double period = r.state.period, placing_started = r.state.time;
  EXPECT_NEAR(period, 2.2169, 0.005);  // the Euler-integrated Matsuoka period (README's table)
  EXPECT_DOUBLE_EQ(Snapshot(r.controller).a, 1.0 / period);
  while (r.state.stage == ReferenceStage::kPlacing) StepReference(r, kDt);
  EXPECT_EQ(r.state.stage, ReferenceStage::kPlaced);
  EXPECT_LE(r.state.time - placing_started, period + kDt);
  EXPECT_EQ(r.state.placed, 0x3F);
  EXPECT_EQ(r.state.placements, 1);
}

TEST(ReferenceController, EachCentreIsTheCpgStateAtItsPhase) {
  ReferenceController r = Reference(CpgKind::kVanDerPol, Gait::kTransition);
  while (r.state.stage != ReferenceStage::kPlaced) StepReference(r, kDt);
  // Continue the CPG over one more cycle: each centre is within one step of a state on it.
  AnyController probe = r.controller;
  const ControllerSnapshot s = Snapshot(r.controller);
  LegVector nearest = LegVector::Constant(1e9);
  for (int k = 0; k < static_cast<int>(r.state.period / kDt) + 2; ++k) {
    StepController(probe, kDt);  // the learner steps too, but the CPG does not depend on it
    for (int i = 0; i < kLegs; ++i) nearest[i] = std::min(nearest[i], (Snapshot(probe).y - s.centers.col(i)).norm());
  }
  const double worst = nearest.head<kLegs>().maxCoeff();  // the hexapod's six (LegVector holds kMaxLegs)
  // One step of the Van der Pol cycle moves the state by at most |ẏ|·dt ≈ 0.1 at ζ = 3.
  EXPECT_LT(worst, 0.1);
}

// Reaching the gait by the full definition (the ConvergenceDetector) for every CPG × gait, and
// how long it takes: the cost self-organisation is compared against.
TEST(ReferenceController, ReachesEveryGaitWithinTenPeriods) {
  for (CpgKind kind : kKinds)
    for (Gait gait : kGaits) {
      ReferenceController r = Reference(kind, gait);
      ConvergenceDetector d;
      double time = 0.0;
      const double t = RunUntilConverged(r, d, time, 400.0, 0.0);
      ASSERT_TRUE(std::isfinite(t)) << CpgName(kind) << " " << GaitName(gait);
      const double periods = t / d.meter.period;
      EXPECT_LE(periods, 10.0) << CpgName(kind) << " " << GaitName(gait);
      std::printf("reference %s %s: converged after %.2f periods (timing error %.3f rad)\n", std::string(CpgName(kind)).c_str(),
                  std::string(GaitName(gait)).c_str(), periods, d.last.timing_error);
    }
}

TEST(ReferenceController, NeverLearnsOncePlaced) {
  ReferenceController r = Reference(CpgKind::kCoupledMatsuoka, Gait::kTripod);
  while (r.state.stage != ReferenceStage::kPlaced) StepReference(r, kDt);
  const ControllerSnapshot before = Snapshot(r.controller);
  for (int k = 0; k < 20000; ++k) StepReference(r, kDt, CpgVector::Constant(0.01 * std::sin(k)));
  const ControllerSnapshot after = Snapshot(r.controller);
  EXPECT_EQ(before.centers, after.centers);
  EXPECT_EQ(before.phases, after.phases);
  EXPECT_EQ(before.a, after.a);
  EXPECT_EQ(r.state.placements, 1);
}

// What the reference cannot do: after Van der Pol ζ 3 → 1 it keeps the ζ = 3 centres and a, and
// does not reach the gait again; told (Recalibrate), it measures and places again.
TEST(ReferenceController, KeepsItsOldCentresAfterTheCycleChangesUnlessTold) {
  for (bool told : {false, true}) {
    ReferenceController r = Reference(CpgKind::kVanDerPol, Gait::kTripod);
    ConvergenceDetector d;
    double time = 0.0;
    ASSERT_TRUE(std::isfinite(RunUntilConverged(r, d, time, 400.0, 0.0)));
    const ControllerSnapshot before = Snapshot(r.controller);
    ASSERT_TRUE(SetParameter(r.controller, "zeta", 1.0));
    if (told) Recalibrate(r);
    const double event = time;
    const double t = RunUntilConverged(r, d, time, event + 100 * 6.7, event);
    if (told) {
      ASSERT_TRUE(std::isfinite(t));
      EXPECT_LE(t / d.meter.period, 10.0);
      EXPECT_NE(Snapshot(r.controller).centers, before.centers);
      EXPECT_NEAR(Snapshot(r.controller).a * d.meter.period, 1.0, 0.01);
      std::printf("told: re-converged after %.2f periods\n", t / d.meter.period);
    } else {
      EXPECT_TRUE(std::isnan(t)) << "re-converged after " << t;
      EXPECT_EQ(Snapshot(r.controller).centers, before.centers);
      EXPECT_EQ(Snapshot(r.controller).a, before.a);
      std::printf("not told: frequency error %.3f, timing error %.3f at the end\n", d.last.frequency_error, d.last.timing_error);
    }
  }
}

TEST(ReferenceController, AGaitSwitchPlacesTheNewGaitOnTheKnownPeriod) {
  ReferenceController r = Reference(CpgKind::kMatsuoka, Gait::kTripod);
  ConvergenceDetector d;
  double time = 0.0;
  ASSERT_TRUE(std::isfinite(RunUntilConverged(r, d, time, 400.0, 0.0)));
  const double a = Snapshot(r.controller).a;
  SetGait(r.controller, Gait::kWave);
  const double event = time;
  const double t = RunUntilConverged(r, d, time, event + 200.0, event);
  ASSERT_TRUE(std::isfinite(t));
  EXPECT_LE(t / d.meter.period, 5.0);
  EXPECT_EQ(r.state.placements, 2);
  EXPECT_EQ(r.state.measurements, 1);
  EXPECT_EQ(Snapshot(r.controller).a, a);
  EXPECT_LT(OrderError(MakeGaitPattern(Gait::kWave), Snapshot(r.controller).phases), 1e-12);
}

TEST(ReferenceController, SameSeedGivesTheSameRun) {
  ReferenceController a = Reference(CpgKind::kVanDerPol, Gait::kWave, 7), b = Reference(CpgKind::kVanDerPol, Gait::kWave, 7);
  for (int k = 0; k < 5000; ++k) {
    StepReference(a, kDt);
    StepReference(b, kDt);
  }
  EXPECT_EQ(Snapshot(a.controller).centers, Snapshot(b.controller).centers);
  EXPECT_EQ(Snapshot(a.controller).y, Snapshot(b.controller).y);
}

}  // namespace
}  // namespace gaitgen
