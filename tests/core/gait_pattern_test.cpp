#include "gaitgen/core/gait_pattern.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "gaitgen/core/circle.hpp"

namespace gaitgen {
namespace {

constexpr double kTol = 1e-12;

TEST(GaitPattern, PhaseOffsetsOfTable1) {
  EXPECT_NEAR(PhaseOffset(Gait::kTripod), kPi, kTol);
  EXPECT_NEAR(PhaseOffset(Gait::kTransition), 2.0 * kPi / 3.0, kTol);
  EXPECT_NEAR(PhaseOffset(Gait::kWave), kPi / 3.0, kTol);
  EXPECT_NEAR(MakeGaitPattern(Gait::kWave).SwingFraction(), 1.0 / 6.0, kTol);
}

TEST(GaitPattern, RelationsOfSection41) {
  const GaitPattern g = MakeGaitPattern(Gait::kTransition);
  const double dphi = 2.0 * kPi / 3.0;
  // Paper numbering: Δ_{1,2} = Δ_{3,4} = Δ_{5,6} = π, reverse −π.
  EXPECT_EQ(g.delta(0, 1), kPi);
  EXPECT_EQ(g.delta(1, 0), -kPi);
  EXPECT_EQ(g.delta(2, 3), kPi);
  EXPECT_EQ(g.delta(3, 2), -kPi);
  EXPECT_EQ(g.delta(4, 5), kPi);
  EXPECT_EQ(g.delta(5, 4), -kPi);
  // Δ_{2,6} = Δ_{1,5} = Δφ, Δ_{4,6} = Δ_{3,5} = −Δφ.
  EXPECT_NEAR(g.delta(1, 5), dphi, kTol);
  EXPECT_NEAR(g.delta(0, 4), dphi, kTol);
  EXPECT_NEAR(g.delta(3, 5), -dphi, kTol);
  EXPECT_NEAR(g.delta(2, 4), -dphi, kTol);
  // Exactly those ten relations are on, with α = 1; the middle legs are driven only by each other.
  EXPECT_EQ(g.alpha.sum(), 10.0);
  EXPECT_EQ(g.alpha(4, 0), 0.0);
  EXPECT_EQ(g.alpha(5, 1), 0.0);
  EXPECT_EQ(g.alpha.row(4).sum(), 1.0);
}

TEST(GaitPattern, RelationListMirrorsTheMatrices) {
  GaitPattern g = MakeGaitPattern(Gait::kWave);
  ASSERT_EQ(g.relation_count, 10);
  for (int r = 0; r < g.relation_count; ++r) {
    const PhaseRelation& rel = g.relations[r];
    EXPECT_EQ(rel.alpha, g.alpha(rel.i, rel.j));
    EXPECT_EQ(rel.delta, g.delta(rel.i, rel.j));
    EXPECT_EQ(rel.sin_delta, std::sin(rel.delta));
    EXPECT_EQ(rel.cos_delta, std::cos(rel.delta));
  }
  // The dense weight columns hold α_ij sin Δ_ij and α_ij cos Δ_ij, zero off the relations and
  // in the padding.
  for (int j = 0; j < kLegs; ++j)
    for (int i = 0; i < kPaddedLegs; ++i) {
      const double a = i < kLegs ? g.alpha(i, j) : 0.0;
      const double d = i < kLegs ? g.delta(i, j) : 0.0;
      EXPECT_EQ(g.sin_weight[j][i], a * std::sin(d)) << i << "," << j;
      EXPECT_EQ(g.cos_weight[j][i], a * std::cos(d)) << i << "," << j;
    }
  // A leg removed by hand: after UpdateRelations the organizer no longer sees its relations.
  g.alpha.row(kFrontLeft).setZero();
  g.alpha.col(kFrontLeft).setZero();
  g.UpdateRelations();
  EXPECT_EQ(g.relation_count, 7);  // (1,2), (2,1) and (1,5) are gone
}

TEST(GaitPattern, OrderErrorIsZeroOnThePatternAndMeasuresTheWorstRelation) {
  for (Gait gait : {Gait::kTripod, Gait::kTransition, Gait::kWave}) {
    const GaitPattern g = MakeGaitPattern(gait);
    const double d = g.phase_offset;
    LegVector phi;
    phi[kMiddleLeft] = 1.0;
    phi[kMiddleRight] = 1.0 + kPi;
    phi[kFrontLeft] = phi[kMiddleLeft] + d;
    phi[kFrontRight] = phi[kMiddleRight] + d;
    phi[kHindLeft] = phi[kMiddleLeft] - d;
    phi[kHindRight] = phi[kMiddleRight] - d;
    for (int i = 0; i < kLegs; ++i) phi[i] = WrapTwoPi(phi[i]);
    EXPECT_NEAR(OrderError(g, phi), 0.0, 1e-9) << GaitName(gait);
    phi[kFrontLeft] = WrapTwoPi(phi[kFrontLeft] + 0.3);
    EXPECT_NEAR(OrderError(g, phi), 0.3, 1e-9) << GaitName(gait);
  }
}

TEST(GaitPattern, TripodGroupsTheAlternatingTripods) {
  // With φ_front = φ_middle + π and φ_hind = φ_middle − π, legs 1, 3, 6 share a phase, as do 2, 4, 5.
  const GaitPattern g = MakeGaitPattern(Gait::kTripod);
  LegVector phi;
  phi << kPi, 0.0, kPi, 0.0, 0.0, kPi;
  EXPECT_NEAR(OrderError(g, phi), 0.0, kTol);
}

TEST(GaitPattern, NamesRoundTripAndUnknownNamesAreRejected) {
  for (Gait gait : {Gait::kTripod, Gait::kTransition, Gait::kWave}) EXPECT_EQ(ParseGait(GaitName(gait)), gait);
  EXPECT_FALSE(ParseGait("gallop").has_value());
  EXPECT_FALSE(ParseGait("").has_value());
}

}  // namespace
}  // namespace gaitgen
