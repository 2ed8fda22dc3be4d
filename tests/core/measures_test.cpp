#include "gaitgen/core/measures.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace gaitgen {
namespace {

constexpr double kDt = 0.01;

TEST(PeriodMeter, MeasuresASineExactly) {
  PeriodMeter m;
  const double period = 2.37;
  for (int k = 0; k < 2000; ++k) m.Update(std::sin(kTwoPi * k * kDt / period) + 0.3, k * kDt);
  EXPECT_NEAR(m.period, period, 1e-4);  // linear interpolation between samples
  EXPECT_GT(m.crossings, 5);
}

TEST(PeriodMeter, RipplesNearTheLevelDoNotCountAsCycles) {
  PeriodMeter m;
  const double period = 3.0;
  for (int k = 0; k < 3000; ++k) {
    const double t = k * kDt;
    m.Update(std::sin(kTwoPi * t / period) + 0.02 * std::sin(kTwoPi * t / 0.05), t);
  }
  EXPECT_NEAR(m.period, period, 0.02);
}

TEST(PeriodMeter, RecoversWhenItsFirstLevelLiesOutsideTheSettledCycle) {
  // A large transient first (the signal starts far above the cycle it settles on): the first
  // level comes from the transient's turnaround and is never crossed again, until the stall rule
  // takes the level afresh.
  PeriodMeter m;
  const double period = 2.0;
  for (int k = 0; k < 10000; ++k) {
    const double t = k * kDt;
    const double transient = t < 1.0 ? 5.0 * std::sin(kPi * t) : 0.0;
    m.Update(transient + 0.4 * std::sin(kTwoPi * t / period), t);
  }
  EXPECT_GE(m.relevels, 1);
  EXPECT_NEAR(m.period, period, 1e-3);
}

TEST(PeriodMeter, NoOscillationGivesNoPeriod) {
  PeriodMeter m;
  for (int k = 0; k < 1000; ++k) m.Update(1.0 - std::exp(-k * kDt), k * kDt);
  EXPECT_TRUE(std::isnan(m.period));
}

TEST(PeakTracker, RecordsThePeakOneStepBeforeTheTrigger) {
  PeakTracker t;
  EXPECT_FALSE(t.Complete());
  t.Update(0b000101, 1.0, kDt);
  EXPECT_NEAR(t.last_peak[0], 1.0 - kDt, 1e-12);
  EXPECT_NEAR(t.last_peak[2], 1.0 - kDt, 1e-12);
  EXPECT_TRUE(std::isnan(t.last_peak[1]));
  t.Update(0b111010, 2.0, kDt);
  EXPECT_TRUE(t.Complete());
  EXPECT_NEAR(t.PeakPhases(4.0)[1], kTwoPi * (2.0 - kDt) / 4.0, 1e-12);
}

TEST(Measures, DivergenceIsDetected) {
  ControllerSnapshot s;
  s.dim = 2;
  EXPECT_TRUE(IsFiniteSnapshot(s));
  s.a = std::nan("");
  EXPECT_FALSE(IsFiniteSnapshot(s));
  s.a = 0.1;
  s.y[1] = 1e9;
  EXPECT_FALSE(IsFiniteSnapshot(s));
}

}  // namespace
}  // namespace gaitgen
