#include "gaitgen/core/gait_pattern.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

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

namespace gaitgen {
namespace {

// Phases of the legs of one side, front to back, and their partner on the other side.
struct Chains {
  std::vector<int> left, right;
};
Chains ChainsOf(int n) {
  Chains c;
  for (int p = 0; p < n / 2; ++p) {
    c.left.push_back(LegAt(n, true, p));
    c.right.push_back(LegAt(n, false, p));
  }
  return c;
}

TEST(GaitPatternN, LayoutGeneralisesTheSixLegNumbering) {
  // Six legs: front 0/1, middle 4/5, hind 2/3 (the paper's Fig. 1 as docs/choices.md reads it).
  EXPECT_EQ(ChainsOf(6).left, (std::vector<int>{kFrontLeft, kMiddleLeft, kHindLeft}));
  EXPECT_EQ(ChainsOf(6).right, (std::vector<int>{kFrontRight, kMiddleRight, kHindRight}));
  EXPECT_EQ(ChainsOf(4).left, (std::vector<int>{0, 2}));
  EXPECT_EQ(ChainsOf(8).left, (std::vector<int>{0, 4, 6, 2}));
  for (int n : {4, 6, 8})
    for (int leg = 0; leg < n; ++leg) EXPECT_EQ(LegAt(n, IsLeftLeg(leg), ChainPosition(n, leg)), leg) << n << " " << leg;
  EXPECT_FALSE(ValidLegCount(2));
  EXPECT_FALSE(ValidLegCount(5));
  EXPECT_FALSE(ValidLegCount(10));
}

TEST(GaitPatternN, SixLegsFromTheDutyFactorAreTodaysThreePatternsExactly) {
  // Today's relations written out (the ten of §4.1), against the N-leg construction.
  for (Gait gait : {Gait::kTripod, Gait::kTransition, Gait::kWave}) {
    const double d = PhaseOffset(gait);
    LegMatrix delta = LegMatrix::Zero(), alpha = LegMatrix::Zero();
    auto relate = [&](int i, int j, double v) {
      delta(i, j) = v;
      alpha(i, j) = 1.0;
    };
    for (int left : {kFrontLeft, kHindLeft, kMiddleLeft}) {
      relate(left, left + 1, kPi);
      relate(left + 1, left, -kPi);
    }
    relate(kFrontLeft, kMiddleLeft, d);
    relate(kFrontRight, kMiddleRight, d);
    relate(kHindLeft, kMiddleLeft, -d);
    relate(kHindRight, kMiddleRight, -d);
    const GaitPattern g = MakeGaitPattern(6, *NamedDutyFactor(gait, 6), gait);
    EXPECT_EQ(g.delta, delta) << GaitName(gait);
    EXPECT_EQ(g.alpha, alpha) << GaitName(gait);
    EXPECT_EQ(g.phase_offset, d) << GaitName(gait);
    EXPECT_EQ(MakeGaitPattern(gait).delta, delta);
    // The duty factors of Table 1: 1/2, 2/3, 5/6.
    EXPECT_NEAR(g.DutyFactor(), gait == Gait::kTripod ? 0.5 : gait == Gait::kTransition ? 2.0 / 3.0 : 5.0 / 6.0, 1e-15);
    // The ICR pairs are the seven of icr.hpp.
    EXPECT_EQ(g.contralateral_count, 3);
    EXPECT_EQ(g.ipsilateral_count, 4);
  }
}

TEST(GaitPatternN, ContralateralAntiphaseAndIpsilateralOffsetForEveryLegCountAndDuty) {
  for (int n : {4, 6, 8})
    for (double beta : {0.5, 0.6, 2.0 / 3.0, 0.75, 5.0 / 6.0, 0.875, 0.9}) {
      const GaitPattern g = MakeGaitPattern(n, beta);
      const double dphi = kTwoPi * (1.0 - beta);
      EXPECT_NEAR(g.phase_offset, dphi, 1e-12);
      const LegVector th = TargetPhases(g);
      EXPECT_NEAR(OrderError(g, th), 0.0, 1e-9) << n << " " << beta;
      const Chains c = ChainsOf(n);
      for (int p = 0; p < n / 2; ++p) {
        EXPECT_NEAR(std::abs(WrapPi(th[c.left[p]] - th[c.right[p]])), kPi, 1e-9) << n << " " << beta;
        if (p + 1 < n / 2) {
          EXPECT_NEAR(WrapPi(th[c.left[p]] - th[c.left[p + 1]] - dphi), 0.0, 1e-9) << n << " " << beta << " " << p;
          EXPECT_NEAR(WrapPi(th[c.right[p]] - th[c.right[p + 1]] - dphi), 0.0, 1e-9) << n << " " << beta << " " << p;
        }
      }
      // Relations: n contralateral (both directions) + one per non-reference leg of each side.
      EXPECT_EQ(g.relation_count, n + 2 * (n / 2 - 1)) << n;
      EXPECT_EQ(g.contralateral_count, n / 2);
      EXPECT_EQ(g.ipsilateral_count, 2 * (n / 2 - 1));
    }
}

TEST(GaitPatternN, FourLeggedTrotAndWalk) {
  ASSERT_TRUE(MakeNamedGaitPattern(4, Gait::kTrot).has_value());
  const GaitPattern trot = *MakeNamedGaitPattern(4, Gait::kTrot);
  const LegVector t = TargetPhases(trot);
  // Diagonal pairs together: front left with hind right, front right with hind left.
  EXPECT_NEAR(WrapPi(t[0] - t[3]), 0.0, 1e-12);
  EXPECT_NEAR(WrapPi(t[1] - t[2]), 0.0, 1e-12);
  EXPECT_NEAR(std::abs(WrapPi(t[0] - t[1])), kPi, 1e-12);
  EXPECT_EQ(trot.min_feet_down, 2);
  // Walk, β = 3/4: one leg at a time, a quarter cycle apart, in the lateral sequence
  // hind left → front left → hind right → front right.
  const GaitPattern walk = *MakeNamedGaitPattern(4, Gait::kWalk);
  EXPECT_EQ(walk.DutyFactor(), 0.75);
  const LegVector w = TargetPhases(walk);
  const int order[4] = {2, 0, 3, 1};
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(WrapTwoPi(w[order[(k + 1) % 4]] - w[order[k]]), kPi / 2.0, 1e-12) << k;
  EXPECT_EQ(walk.min_feet_down, 3);
  EXPECT_FALSE(MakeNamedGaitPattern(4, Gait::kTripod).has_value());
  EXPECT_FALSE(MakeNamedGaitPattern(6, Gait::kTrot).has_value());
  EXPECT_EQ(*NamedDutyFactor(Gait::kWave, 8), 7.0 / 8.0);
}

TEST(GaitPatternN, WaveLiftsOneLegAtATimeForEveryLegCount) {
  for (int n : {4, 6, 8}) {
    const GaitPattern g = *MakeNamedGaitPattern(n, Gait::kWave);
    EXPECT_EQ(g.min_feet_down, n - 1) << n;
    const Support s = SupportOf(g);
    EXPECT_TRUE(s.both_sides);
    // All n phases distinct, 2π/n apart.
    LegVector th = TargetPhases(g);
    std::vector<double> v(th.data(), th.data() + n);
    std::sort(v.begin(), v.end());
    for (int k = 0; k + 1 < n; ++k) EXPECT_NEAR(v[k + 1] - v[k], kTwoPi / n, 1e-9) << n;
  }
  // The six-leg tripod keeps exactly three feet down.
  EXPECT_EQ(MakeGaitPattern(Gait::kTripod).min_feet_down, 3);
}

// Every active leg is reached from every other through the relations (no free subgroup).
bool Connected(const GaitPattern& g) {
  std::array<bool, kMaxLegs> seen{};
  int first = -1;
  for (int i = 0; i < g.n_legs; ++i)
    if (HasLeg(g.active, i) && first < 0) first = i;
  if (first < 0) return true;
  seen[first] = true;
  for (bool grew = true; grew;) {
    grew = false;
    for (int r = 0; r < g.relation_count; ++r) {
      const auto& rel = g.relations[r];
      if (seen[rel.i] != seen[rel.j]) {
        seen[rel.i] = seen[rel.j] = true;
        grew = true;
      }
    }
  }
  for (int i = 0; i < g.n_legs; ++i)
    if (HasLeg(g.active, i) && !seen[i]) return false;
  return true;
}

TEST(GaitPatternMask, EveryMaskOfEveryRobotHasConsistentConnectedRelationsOnItsLegsOnly) {
  for (int n : {4, 6, 8})
    for (double beta : {0.5, 2.0 / 3.0, 0.75, 1.0 - 1.0 / n}) {
      const GaitPattern intact = MakeGaitPattern(n, beta);
      for (unsigned m = 1; m < (1u << n); ++m) {
        const auto mask = static_cast<LegMask>(m);
        const GaitPattern g = MaskGaitPattern(intact, mask);
        EXPECT_EQ(g.active, mask);
        EXPECT_EQ(g.n_legs, n);
        EXPECT_EQ(g.intact_duty_factor, beta);
        EXPECT_GE(g.DutyFactor(), beta - 1e-12);
        for (int r = 0; r < g.relation_count; ++r) {
          EXPECT_TRUE(HasLeg(mask, g.relations[r].i));
          EXPECT_TRUE(HasLeg(mask, g.relations[r].j));
        }
        EXPECT_TRUE(Connected(g)) << n << " mask " << m;
        EXPECT_NEAR(OrderError(g, TargetPhases(g)), 0.0, 1e-9) << n << " mask " << m;
        EXPECT_EQ(SupportOf(g).min_feet_down, g.min_feet_down);
        // Statically stable whenever it can be: with two or more legs on each side the
        // restricted wave (one leg in the air at a time) keeps three feet down and one per side,
        // so the ladder always ends at a stable pattern. (One leg on a side must swing some time.)
        int left = 0, right = 0;
        for (int i = 0; i < n; ++i)
          if (HasLeg(mask, i)) ++(IsLeftLeg(i) ? left : right);
        if (left >= 2 && right >= 2 && mask != AllLegs(n)) {
          EXPECT_GE(g.min_feet_down, 3) << n << " mask " << m;
          EXPECT_TRUE(SupportOf(g).both_sides) << n << " mask " << m;
        }
      }
      // The whole robot gives back the intact pattern.
      const GaitPattern back = MaskGaitPattern(MaskGaitPattern(intact, 0b1), AllLegs(n));
      EXPECT_EQ(back.delta, intact.delta);
      EXPECT_EQ(back.alpha, intact.alpha);
      EXPECT_EQ(back.phase_offset, intact.phase_offset);
    }
}

TEST(GaitPatternMask, AHexapodOnFiveLegsWalksTheRestrictedTransitionWithThreeFeetDown) {
  for (Gait start : {Gait::kTripod, Gait::kTransition}) {
    const GaitPattern intact = MakeGaitPattern(start);
    for (int lost = 0; lost < 6; ++lost) {
      const GaitPattern g = MaskGaitPattern(intact, static_cast<LegMask>(AllLegs(6) & ~(1u << lost)));
      EXPECT_NEAR(g.DutyFactor(), 2.0 / 3.0, 1e-15) << lost;
      EXPECT_EQ(g.min_feet_down, 3) << lost;
      EXPECT_TRUE(SupportOf(g).both_sides);
      // Restricted: the target phases of the remaining legs are the transition gait's.
      const GaitPattern transition = MakeGaitPattern(Gait::kTransition);
      const LegVector th = TargetPhases(g), full = TargetPhases(transition);
      for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j)
          if (i != lost && j != lost) {
            EXPECT_NEAR(WrapPi(th[i] - th[j] - (full[i] - full[j])), 0.0, 1e-9);
          }
      EXPECT_EQ(g.ipsilateral_count, 3);  // the lost leg's side keeps one (bridged) pair
    }
  }
  // From the wave (five down already) the duty factor does not change.
  const GaitPattern wave = MaskGaitPattern(MakeGaitPattern(Gait::kWave), 0b101111);
  EXPECT_NEAR(wave.DutyFactor(), 5.0 / 6.0, 1e-15);
  EXPECT_EQ(wave.min_feet_down, 4);
}

TEST(GaitPatternMask, AHexapodWithoutItsMiddleLegsWalksAsAFourLeggedWalk) {
  const GaitPattern g = MaskGaitPattern(MakeGaitPattern(Gait::kTripod), 0b001111);
  EXPECT_EQ(g.DutyFactor(), 0.75);
  EXPECT_EQ(g.min_feet_down, 3);
  // The same phases as the four-legged walk on legs 0..3.
  const LegVector th = TargetPhases(g), walk = TargetPhases(*MakeNamedGaitPattern(4, Gait::kWalk));
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) EXPECT_NEAR(WrapPi(th[i] - th[j] - (walk[i] - walk[j])), 0.0, 1e-9);
}

TEST(GaitPatternMask, ThreeLegsCannotKeepThreeFeetDownAndSaySo) {
  const GaitPattern g = MaskGaitPattern(MakeGaitPattern(Gait::kTripod), 0b000111);
  EXPECT_LT(g.min_feet_down, 3);
  EXPECT_TRUE(Connected(g));
}

}  // namespace
}  // namespace gaitgen
