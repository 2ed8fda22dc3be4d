#include "gaitgen/robustness/run.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace gaitgen::robustness {
namespace {

/// Matsuoka's period scales with its time constants; the measured ratio may differ by this much.
constexpr double kPeriodRatioTol = 0.02;

Scenario Parse(const std::string& text) { return ParseSuite(text, "test.yaml").scenarios.at(0); }

TEST(RunScenario, SameSeedGivesIdenticalResults) {
  const Scenario sc = Parse("suite: t\nscenarios:\n  - {name: a, cpg: matsuoka, duration: 300, events: [{at: 150, kick: {magnitude: 0.3}}]}\n");
  const io::Json a = ToJson(RunScenario(sc, 7, 0, "", ""));
  const io::Json b = ToJson(RunScenario(sc, 7, 0, "", ""));
  EXPECT_EQ(a, b);
  const io::Json c = ToJson(RunScenario(sc, 8, 0, "", ""));
  EXPECT_NE(a["events"], c["events"]);
}

TEST(RunScenario, LearnedMatsuokaConvergesThenReconvergesAfterAGaitSwitch) {
  const Scenario sc = Parse("suite: t\nscenarios:\n  - {name: a, cpg: matsuoka, duration: 600, events: [{at: 300, gait: wave}]}\n");
  const RunResult r = RunScenario(sc, 1, 0, "", "");
  ASSERT_EQ(r.status, "ok") << r.reason;
  ASSERT_TRUE(r.converged_initially);
  EXPECT_GT(r.initial_convergence_time, 0.0);
  EXPECT_LT(r.initial_convergence_time, 300.0);
  ASSERT_EQ(r.events.size(), 1u);
  const EventResult& e = r.events[0];
  EXPECT_TRUE(e.reached);
  EXPECT_TRUE(e.converged_before);
  ASSERT_TRUE(e.reconverged);
  EXPECT_GT(e.reconvergence_time, 0.0);
  EXPECT_NEAR(e.reconvergence_periods, e.reconvergence_time / e.period_after, 0.05 * e.reconvergence_periods);
  EXPECT_DOUBLE_EQ(e.reconvergence_s, e.reconvergence_time / sc.cpg_time_per_second);
  EXPECT_LE(e.order_error_after, sc.tolerances.order);
  EXPECT_TRUE(r.converged_at_end);
}

TEST(RunScenario, ScalingTimeConstantsScalesTheMeasuredPeriod) {
  const Scenario sc = Parse("suite: t\nscenarios:\n  - {name: a, cpg: matsuoka, duration: 400, events: [{at: 200, scale: {tau1: 0.7, tau2: 0.7}}]}\n");
  const RunResult r = RunScenario(sc, 2, 0, "", "");
  ASSERT_EQ(r.status, "ok") << r.reason;
  EXPECT_NEAR(r.events[0].period_after / r.events[0].period_before, 0.7, kPeriodRatioTol);
}

TEST(RunScenario, VanDerPolZetaThreeToOneShortensThePeriod) {
  const Scenario sc = Parse("suite: t\nscenarios:\n  - {name: a, cpg: vdp, duration: 600, set: {zeta: 3}, events: [{at: 300, set: {zeta: 1}}]}\n");
  const RunResult r = RunScenario(sc, 1, 0, "", "");
  ASSERT_EQ(r.status, "ok") << r.reason;
  // T(ζ = 3) ≈ 8.86 and T(ζ = 1) ≈ 6.66 for the Van der Pol limit cycle.
  EXPECT_LT(r.events[0].period_after, 0.85 * r.events[0].period_before);
}

TEST(RunScenario, WindowTooShortIsReportedAsNever) {
  // hold_periods far beyond the 10 time units before the end: re-convergence cannot be confirmed.
  const Scenario sc = Parse(
      "suite: t\nscenarios:\n  - {name: a, cpg: matsuoka, duration: 310, tolerances: {hold_periods: 20}, events: [{at: 300, gait: wave}]}\n");
  const RunResult r = RunScenario(sc, 1, 0, "", "");
  ASSERT_EQ(r.status, "ok");
  EXPECT_TRUE(r.events[0].reached);
  EXPECT_FALSE(r.events[0].reconverged);
  EXPECT_TRUE(std::isnan(r.events[0].reconvergence_time));
  EXPECT_TRUE(ToJson(r)["events"][0]["reconvergence_time"].is_null());
}

TEST(RunScenario, BlowUpIsDetectedAndReportedAsDiverged) {
  // τ2 = 0.001 with dt = 0.01 makes explicit Euler unstable.
  const Scenario sc = Parse(
      "suite: t\nscenarios:\n  - {name: a, cpg: matsuoka, duration: 200, events: [{at: 50, set: {tau2: 0.001}}, {at: 150, gait: wave}]}\n");
  const RunResult r = RunScenario(sc, 1, 0, "", "");
  EXPECT_EQ(r.status, "diverged");
  EXPECT_GE(r.diverged_at, 50.0);
  EXPECT_LT(r.diverged_at, 150.0);
  EXPECT_TRUE(r.events[0].reached);
  EXPECT_FALSE(r.events[1].reached);
}

TEST(RunScenario, ObservationNoiseDegradesTheLearnedGait) {
  const std::string base = "suite: t\nscenarios:\n  - {name: a, cpg: matsuoka, duration: 500, events: [{at: 300, noise: {sigma: SIGMA}}]}\n";
  auto with = [&](const char* sigma) {
    std::string t = base;
    t.replace(t.find("SIGMA"), 5, sigma);
    return RunScenario(Parse(t), 1, 0, "", "");
  };
  const RunResult quiet = with("0");
  const RunResult noisy = with("0.2");
  ASSERT_EQ(quiet.status, "ok");
  ASSERT_EQ(noisy.status, "ok");
  EXPECT_TRUE(quiet.events[0].reconverged);
  EXPECT_GT(noisy.icr_total.Total(), quiet.icr_total.Total());
}

TEST(RunScenario, TraceHasOneColumnPerHeaderField) {
  const Scenario sc = Parse("suite: t\nscenarios:\n  - {name: a, cpg: vdp, duration: 50}\n");
  const std::string path = ::testing::TempDir() + "/trace.csv";
  const RunResult r = RunScenario(sc, 1, 0, path, "trace.csv");
  EXPECT_EQ(r.trace, "trace.csv");
  FILE* f = std::fopen(path.c_str(), "r");
  ASSERT_NE(f, nullptr);
  char line[4096];
  int rows = 0;
  long header_commas = -1;
  while (std::fgets(line, sizeof line, f)) {
    const long commas = std::count(line, line + std::strlen(line), ',');
    if (header_commas < 0) header_commas = commas;
    else EXPECT_EQ(commas, header_commas);
    ++rows;
  }
  std::fclose(f);
  EXPECT_GT(rows, 100);
}

}  // namespace
}  // namespace gaitgen::robustness
