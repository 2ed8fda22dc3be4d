#include "gaitgen/world/gait_monitor.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "gaitgen/core/circle.hpp"

namespace gaitgen::world {
namespace {

constexpr double kPeriod = 1.0;  // s
constexpr double kH = 0.002;     // s
constexpr double kDuration = 30.0;
/// Duty factors of a synthetic schedule are exact up to a sample or two per cycle.
constexpr double kDutyTol = 2.0 * kH / kPeriod + 1e-9;

/// Lift-off phases that meet `pattern` exactly: middle-left at 0, the right side π later.
LegVector IdealPhases(const GaitPattern& pattern) {
  const double d = pattern.phase_offset;
  LegVector phi;
  phi[kMiddleLeft] = 0.0;
  phi[kFrontLeft] = d;
  phi[kHindLeft] = -d;
  for (int left : {kFrontLeft, kHindLeft, kMiddleLeft}) phi[left + 1] = phi[left] + kPi;
  return phi;
}

/// Runs a synthetic contact schedule: leg i lifts off at phase φ_i and stays in the air for
/// `air` of the cycle; optional `chatter` adds a 4 ms touch in the middle of every swing.
GaitMonitor Schedule(const GaitPattern& pattern, const LegVector& phi, double air, bool chatter = false,
                     const GaitMonitorParams& params = {}) {
  GaitMonitor mon(params);
  long cycle = 0;
  for (long k = 1; static_cast<double>(k) * kH <= kDuration + 1e-12; ++k) {
    const double t = static_cast<double>(k) * kH;
    std::uint8_t contacts = 0;
    for (int i = 0; i < kLegs; ++i) {
      double u = t / kPeriod - phi[i] / kTwoPi;
      u -= std::floor(u);
      bool in_air = u < air;
      if (chatter && std::abs(u - 0.5 * air) * kPeriod < 0.002) in_air = false;
      if (!in_air) contacts = static_cast<std::uint8_t>(contacts | (1u << i));
    }
    const long now = static_cast<long>(std::floor(t / kPeriod + 1e-9));
    const bool cycle_end = now != cycle;
    cycle = now;
    mon.Update(t, kH, contacts, cycle_end, pattern);
  }
  return mon;
}

TEST(GaitMonitor, IdealSchedulesOfEveryGaitHaveNoViolations) {
  for (Gait g : {Gait::kTripod, Gait::kTransition, Gait::kWave}) {
    const GaitPattern p = MakeGaitPattern(g);
    const double air = 0.92 * p.SwingFraction();
    const GaitMonitor mon = Schedule(p, IdealPhases(p), air);
    EXPECT_EQ(mon.violations().Total(), 0) << GaitName(g);
    EXPECT_NEAR(static_cast<double>(mon.cycles()), (kDuration - GaitMonitorParams{}.transient_s) / kPeriod, 1.0) << GaitName(g);
    for (int i = 0; i < kLegs; ++i) EXPECT_NEAR(mon.DutyFactor(i), 1.0 - air, kDutyTol) << GaitName(g) << " leg " << i;
  }
}

TEST(GaitMonitor, ContralateralPairInTheAirTogetherIsCountedOncePerCycle) {
  const GaitPattern p = MakeGaitPattern(Gait::kTripod);
  LegVector phi = IdealPhases(p);
  phi[kFrontRight] = phi[kFrontLeft];  // front pair lifts together
  const GaitMonitor mon = Schedule(p, phi, 0.45);
  EXPECT_NEAR(static_cast<double>(mon.violations().contralateral), static_cast<double>(mon.cycles()), 1.0);
  EXPECT_GT(mon.violations().order, 0);  // Δ_12 = π is broken too
}

TEST(GaitMonitor, ConsecutiveIpsilateralLegsInTheAirTogetherAreCounted) {
  // The wave gait's slots are 1/6 cycle apart: swings of half a cycle overlap the next leg's.
  const GaitPattern p = MakeGaitPattern(Gait::kWave);
  const GaitMonitor mon = Schedule(p, IdealPhases(p), 0.3);
  EXPECT_GE(mon.violations().ipsilateral, 4 * (mon.cycles() - 1));
  EXPECT_EQ(mon.violations().contralateral, 0);
  EXPECT_EQ(mon.violations().order, 0);  // the lift-offs are still in order
}

TEST(GaitMonitor, OverlapsWithinTheContactTimingToleranceAreNotCounted) {
  const GaitPattern p = MakeGaitPattern(Gait::kTripod);
  const GaitMonitorParams params;
  const double within = 0.5 + 0.5 * params.overlap_tolerance_s / kPeriod;
  const double beyond = 0.5 + 2.0 * params.overlap_tolerance_s / kPeriod;
  EXPECT_EQ(Schedule(p, IdealPhases(p), within).violations().Total(), 0);
  const GaitMonitor late = Schedule(p, IdealPhases(p), beyond);
  // In the tripod both neighbours of a leg (ipsilateral and contralateral) are π away.
  EXPECT_GE(late.violations().ipsilateral, 4 * (late.cycles() - 1));
  EXPECT_GE(late.violations().contralateral, 3 * (late.cycles() - 1));
}

TEST(GaitMonitor, LiftOffsOutOfTheGaitsOrderAreCounted) {
  // Swap the front and middle legs of the left side: every leg still has its own slot (no two in
  // the air together), but the left side now lifts hind → front → middle.
  const GaitPattern p = MakeGaitPattern(Gait::kWave);
  LegVector phi = IdealPhases(p);
  std::swap(phi[kFrontLeft], phi[kMiddleLeft]);
  const GaitMonitor mon = Schedule(p, phi, 0.92 * p.SwingFraction());
  EXPECT_EQ(mon.violations().contralateral, 0);
  EXPECT_EQ(mon.violations().ipsilateral, 0);
  EXPECT_GE(mon.violations().order, 2 * (mon.cycles() - 1));
}

TEST(GaitMonitor, ContactChatterIsDebounced) {
  const GaitPattern p = MakeGaitPattern(Gait::kTripod);
  const GaitMonitor mon = Schedule(p, IdealPhases(p), 0.46, /*chatter=*/true);
  EXPECT_EQ(mon.violations().Total(), 0);
  for (int i = 0; i < kLegs; ++i) EXPECT_NEAR(static_cast<double>(mon.lift_offs(i)), kDuration / kPeriod, 1.0) << i;
}

TEST(GaitMonitor, NothingIsCountedDuringTheTransient) {
  const GaitPattern p = MakeGaitPattern(Gait::kTripod);
  GaitMonitorParams params;
  params.transient_s = kDuration + 1.0;
  LegVector phi = LegVector::Zero();  // everything wrong
  const GaitMonitor mon = Schedule(p, phi, 0.5, false, params);
  EXPECT_EQ(mon.violations().Total(), 0);
  EXPECT_EQ(mon.cycles(), 0);
  EXPECT_TRUE(std::isnan(mon.DutyFactor(0)));
}

TEST(GaitMonitor, ALegThatStopsSteppingBreaksItsRelations) {
  const GaitPattern p = MakeGaitPattern(Gait::kTripod);
  GaitMonitor mon;
  const LegVector phi = IdealPhases(p);
  long cycle = 0;
  for (long k = 1; static_cast<double>(k) * kH <= kDuration; ++k) {
    const double t = static_cast<double>(k) * kH;
    std::uint8_t contacts = 1u << kHindRight;  // hind-right never lifts
    for (int i = 0; i < kLegs; ++i) {
      double u = t / kPeriod - phi[i] / kTwoPi;
      u -= std::floor(u);
      if (u >= 0.46) contacts = static_cast<std::uint8_t>(contacts | (1u << i));
    }
    const long now = static_cast<long>(std::floor(t / kPeriod + 1e-9));
    mon.Update(t, kH, contacts, now != cycle, p);
    cycle = now;
  }
  // Hind-right is in two relations (contralateral with hind-left, ipsilateral with middle-right).
  EXPECT_NEAR(static_cast<double>(mon.violations().order), 2.0 * static_cast<double>(mon.cycles()), 2.0);
  EXPECT_EQ(mon.lift_offs(kHindRight), 0);
}

}  // namespace
}  // namespace gaitgen::world
