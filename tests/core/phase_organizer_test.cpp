#include "gaitgen/core/phase_organizer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "gaitgen/core/random.hpp"

namespace gaitgen {
namespace {

constexpr double kDt = 0.01;
constexpr double kTol = 1e-12;
/// Order error below which phases count as having reached the gait's pattern, rad.
constexpr double kReached = 0.05;
constexpr int kIterations = 20000;
constexpr int kStarts = 150;

LegVector RandomPhases(std::uint64_t seed) {
  Rng rng(seed);
  LegVector phi;
  for (int i = 0; i < kLegs; ++i) phi[i] = rng.Uniform(0.0, kTwoPi);
  return phi;
}

TEST(PhaseOrganizer, VelocityOfEachFormByHand) {
  const GaitPattern g = MakeGaitPattern(Gait::kWave);
  LegVector phi = LegVector::Zero();
  phi[kFrontLeft] = 0.5;    // φ1
  phi[kFrontRight] = 5.5;   // φ2
  phi[kMiddleLeft] = 0.2;   // φ5
  phi[kMiddleRight] = 4.0;  // φ6
  const double d = kPi / 3.0;
  // Leg 1 has relations to 2 (Δ = π) and 5 (Δ = π/3).
  PhaseOrganizerParams p;
  p.form = OrderingForm::kPaper;  // Δ + sign(φi − φj)‖φi − φj‖, raw sign
  const double paper = (kPi + (-1.0) * CircleDistance(0.5, 5.5)) + (d + 1.0 * 0.3);
  EXPECT_NEAR(PhaseVelocity(p, g, phi)[kFrontLeft], paper, kTol);
  p.form = OrderingForm::kWrapped;  // wrap(Δ − (φi − φj))
  const double wrapped = WrapPi(kPi - (0.5 - 5.5)) + WrapPi(d - 0.3);
  EXPECT_NEAR(PhaseVelocity(p, g, phi)[kFrontLeft], wrapped, kTol);
  p.form = OrderingForm::kSine;
  const double sine = std::sin(kPi - (0.5 - 5.5)) + std::sin(d - 0.3);
  EXPECT_NEAR(PhaseVelocity(p, g, phi)[kFrontLeft], sine, kTol);
  // The middle legs are driven only by each other.
  EXPECT_NEAR(PhaseVelocity(p, g, phi)[kMiddleLeft], std::sin(kPi - (0.2 - 4.0)), kTol);
}

TEST(PhaseOrganizer, StepKeepsPhasesInTheHalfOpenCircle) {
  const GaitPattern g = MakeGaitPattern(Gait::kTripod);
  PhaseOrganizerParams p;
  p.form = OrderingForm::kPaper;
  LegVector phi = RandomPhases(7);
  for (int k = 0; k < 5000; ++k) {
    StepPhaseOrganizer(p, g, phi, kDt);
    for (int i = 0; i < kLegs; ++i) {
      ASSERT_GE(phi[i], 0.0);
      ASSERT_LT(phi[i], kTwoPi);
    }
  }
}

/// Fraction of kStarts random starts whose order error is below kReached after kIterations and
/// stays below it over kIterations more.
double ReachedFraction(OrderingForm form, Gait gait) {
  const GaitPattern g = MakeGaitPattern(gait);
  PhaseOrganizerParams p;
  p.form = form;
  int reached = 0;
  for (int seed = 1; seed <= kStarts; ++seed) {
    LegVector phi = RandomPhases(static_cast<std::uint64_t>(seed));
    for (int k = 0; k < kIterations; ++k) StepPhaseOrganizer(p, g, phi, kDt);
    bool ok = OrderError(g, phi) < kReached;
    for (int k = 0; k < kIterations && ok; ++k) {
      StepPhaseOrganizer(p, g, phi, kDt);
      ok = OrderError(g, phi) < kReached;
    }
    reached += ok ? 1 : 0;
  }
  const double fraction = static_cast<double>(reached) / kStarts;
  std::printf("ordering %s, %s gait: %d of %d random starts reach and hold the pattern (%.1f%%)\n",
              std::string(OrderingName(form)).c_str(), std::string(GaitName(gait)).c_str(), reached, kStarts, 100.0 * fraction);
  ::testing::Test::RecordProperty(std::string(OrderingName(form)) + "_" + std::string(GaitName(gait)), reached);
  return fraction;
}

// Measured over 150 random starts per gait (seeds 1..150). The bands are tight enough that a
// change in the dynamics fails them.
TEST(PhaseOrganizer, PaperFormAsPrintedNeverReachesAnyGait) {
  for (Gait gait : {Gait::kTripod, Gait::kTransition, Gait::kWave})
    EXPECT_EQ(ReachedFraction(OrderingForm::kPaper, gait), 0.0) << GaitName(gait);
}

TEST(PhaseOrganizer, WrappedFormReachesEachGaitFromAboutHalfOfTheStarts) {
  // Not "most": the twisted equilibria (next test) hold the rest.
  for (Gait gait : {Gait::kTripod, Gait::kTransition, Gait::kWave}) {
    const double f = ReachedFraction(OrderingForm::kWrapped, gait);
    EXPECT_GT(f, 0.40) << GaitName(gait);
    EXPECT_LT(f, 0.60) << GaitName(gait);
  }
}

TEST(PhaseOrganizer, SineFormReachesEveryGaitFromEveryStart) {
  for (Gait gait : {Gait::kTripod, Gait::kTransition, Gait::kWave})
    EXPECT_EQ(ReachedFraction(OrderingForm::kSine, gait), 1.0) << GaitName(gait);
}

/// The pattern with the front pair twisted: φ1 off by +2π/3, φ2 by −2π/3.
LegVector TwistedFrontPair(Gait gait) {
  const double d = PhaseOffset(gait);
  LegVector phi;
  phi[kMiddleLeft] = 1.0;
  phi[kMiddleRight] = 1.0 + kPi;
  phi[kFrontLeft] = phi[kMiddleLeft] + d + 2.0 * kPi / 3.0;
  phi[kFrontRight] = phi[kMiddleRight] + d - 2.0 * kPi / 3.0;
  phi[kHindLeft] = phi[kMiddleLeft] - d;
  phi[kHindRight] = phi[kMiddleRight] - d;
  for (int i = 0; i < kLegs; ++i) phi[i] = WrapTwoPi(phi[i] + 1e-3 * i);  // slightly off the point
  return phi;
}

TEST(PhaseOrganizer, WrappedFormHasAStableTwistedEquilibrium) {
  const GaitPattern g = MakeGaitPattern(Gait::kTransition);
  PhaseOrganizerParams p;
  p.form = OrderingForm::kWrapped;
  LegVector phi = TwistedFrontPair(Gait::kTransition);
  for (int k = 0; k < kIterations; ++k) StepPhaseOrganizer(p, g, phi, kDt);
  EXPECT_NEAR(OrderError(g, phi), 2.0 * kPi / 3.0, 1e-6);  // it stays twisted
  p.form = OrderingForm::kSine;
  phi = TwistedFrontPair(Gait::kTransition);
  for (int k = 0; k < kIterations; ++k) StepPhaseOrganizer(p, g, phi, kDt);
  EXPECT_LT(OrderError(g, phi), kReached);  // the sine form unwinds it
}

TEST(PhaseOrganizer, WrappingOnlyTheDifferenceLeavesTheFixedPointOnADiscontinuity) {
  // The literal reading "Δ_ij − wrap(φ_i − φ_j)": the contralateral target ±π sits where the wrap
  // jumps. Reached at 20000 iterations it is not held: round-off throws pairs around the circle.
  const GaitPattern g = MakeGaitPattern(Gait::kTripod);
  int held = 0;
  for (int seed = 1; seed <= 30; ++seed) {
    LegVector phi = RandomPhases(static_cast<std::uint64_t>(seed));
    double worst_late = 0.0;
    for (int k = 0; k < 4 * kIterations; ++k) {
      LegVector v = LegVector::Zero();
      for (int i = 0; i < kLegs; ++i)
        for (int j = 0; j < kLegs; ++j)
          if (g.alpha(i, j) > 0.0) v[i] += g.delta(i, j) - WrapPi(phi[i] - phi[j]);
      for (int i = 0; i < kLegs; ++i) phi[i] = WrapTwoPi(phi[i] + kDt * v[i]);
      if (k >= kIterations) worst_late = std::max(worst_late, OrderError(g, phi));
    }
    held += worst_late < kReached ? 1 : 0;
  }
  EXPECT_LT(held, 3);
}

}  // namespace
}  // namespace gaitgen
