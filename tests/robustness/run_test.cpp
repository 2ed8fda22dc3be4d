#include "gaitgen/robustness/run.hpp"

#include <fmt/format.h>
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
  const Scenario sc =
      Parse("suite: t\nscenarios:\n  - {name: a, cpg: matsuoka, duration: 300, events: [{at: 150, kick: {magnitude: 0.3}}]}\n");
  const io::Json a = ToJson(RunScenario(sc, 7, 0, "", ""));
  const io::Json b = ToJson(RunScenario(sc, 7, 0, "", ""));
  EXPECT_EQ(a, b);
  const io::Json c = ToJson(RunScenario(sc, 8, 0, "", ""));
  EXPECT_NE(a["events"], c["events"]);
}

TEST(RunScenario, LearnedMatsuokaConvergesThenReconvergesAfterAGaitSwitch) {
  const Scenario sc =
      Parse("suite: t\nscenarios:\n  - {name: a, cpg: matsuoka, duration: 600, events: [{at: 300, gait: wave}]}\n");
  // Seed 3: one of the seeds that keeps the wave (seed 1 does not; see the next test).
  const RunResult r = RunScenario(sc, 3, 0, "", "");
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

/// A failure of the plain preset, shown by the one lift-off rule: at seed 1 the switch to the wave
/// re-converges, then one leg's output grows a side peak that reaches the trigger threshold first,
/// so the leg lifts off ≈ 1.47 rad from its slot from then on. The detector drops the convergence
/// and the virtual feet count the violations after re-convergence. The default (robust) keeps the
/// wave at the same seed, as the test above expects.
TEST(RunScenario, ASidePeakMovesALiftOffAfterAGaitSwitchWithThePlainPresetButNotWithTheDefault) {
  const Scenario plain = Parse(
      "suite: t\nscenarios:\n  - {name: a, cpg: matsuoka, preset: plain, duration: 600, events: [{at: 300, gait: wave}]}\n");
  const RunResult r = RunScenario(plain, 1, 0, "", "");
  ASSERT_EQ(r.status, "ok") << r.reason;
  const EventResult& e = r.events[0];
  ASSERT_TRUE(e.reconverged);
  EXPECT_FALSE(r.converged_at_end);
  EXPECT_LT(e.order_error_after, 1e-9);  // the learned phases are right ...
  EXPECT_GT(e.timing_error_after, 1.0);  // ... but a leg lifts off elsewhere
  EXPECT_GT(e.icr_reconverged.PerCycle(), 1.0);

  const Scenario robust =
      Parse("suite: t\nscenarios:\n  - {name: a, cpg: matsuoka, duration: 600, events: [{at: 300, gait: wave}]}\n");
  const RunResult d = RunScenario(robust, 1, 0, "", "");
  ASSERT_EQ(d.status, "ok") << d.reason;
  ASSERT_TRUE(d.events[0].reconverged);
  EXPECT_TRUE(d.converged_at_end);
  EXPECT_LE(d.events[0].timing_error_after, robust.tolerances.timing);
  EXPECT_EQ(d.events[0].icr_reconverged.PerCycle(), 0.0);
}

TEST(RunScenario, ScalingTimeConstantsScalesTheMeasuredPeriod) {
  const Scenario sc = Parse(
      "suite: t\nscenarios:\n  - {name: a, cpg: matsuoka, duration: 400, events: [{at: 200, scale: {tau1: 0.7, tau2: 0.7}}]}\n");
  const RunResult r = RunScenario(sc, 2, 0, "", "");
  ASSERT_EQ(r.status, "ok") << r.reason;
  EXPECT_NEAR(r.events[0].period_after / r.events[0].period_before, 0.7, kPeriodRatioTol);
}

TEST(RunScenario, VanDerPolZetaThreeToOneShortensThePeriod) {
  const Scenario sc = Parse(
      "suite: t\nscenarios:\n  - {name: a, cpg: vdp, duration: 600, set: {zeta: 3}, events: [{at: 300, set: {zeta: 1}}]}\n");
  const RunResult r = RunScenario(sc, 1, 0, "", "");
  ASSERT_EQ(r.status, "ok") << r.reason;
  // T(ζ = 3) ≈ 8.86 and T(ζ = 1) ≈ 6.66 for the Van der Pol limit cycle.
  EXPECT_LT(r.events[0].period_after, 0.85 * r.events[0].period_before);
}

TEST(RunScenario, WindowTooShortIsReportedAsNever) {
  // hold_periods far beyond the 10 time units before the end: re-convergence cannot be confirmed.
  const Scenario sc = Parse(
      "suite: t\nscenarios:\n  - {name: a, cpg: matsuoka, duration: 310, tolerances: {hold_periods: 20}, events: [{at: 300, "
      "gait: wave}]}\n");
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
      "suite: t\nscenarios:\n  - {name: a, cpg: matsuoka, duration: 200, events: [{at: 50, set: {tau2: 0.001}}, {at: 150, gait: "
      "wave}]}\n");
  const RunResult r = RunScenario(sc, 1, 0, "", "");
  EXPECT_EQ(r.status, "diverged");
  EXPECT_GE(r.diverged_at, 50.0);
  EXPECT_LT(r.diverged_at, 150.0);
  EXPECT_TRUE(r.events[0].reached);
  EXPECT_FALSE(r.events[1].reached);
}

TEST(RunScenario, ObservationNoiseDegradesTheLearnedGait) {
  const std::string base =
      "suite: t\nscenarios:\n  - {name: a, cpg: matsuoka, duration: 500, events: [{at: 300, noise: {sigma: SIGMA}}]}\n";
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
  EXPECT_GT(noisy.icr_total.violations.Total(), quiet.icr_total.violations.Total());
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

/// The three stretches of a run (learning transient, recovery, converged gait) add up to the
/// whole run, violations and gait cycles alike; per event, recovery and after re-convergence
/// add up to the event's share.
void ExpectStretchesAddUp(const RunResult& r) {
  IcrTally sum = r.icr_transient;
  sum += r.icr_recovery;
  sum += r.icr_converged;
  EXPECT_EQ(sum.cycles, r.icr_total.cycles);
  EXPECT_EQ(sum.violations.Total(), r.icr_total.violations.Total());
  IcrTally events, recovery;
  for (const EventResult& e : r.events) {
    recovery += e.icr_recovery;
    events += e.icr_recovery;
    events += e.icr_reconverged;
  }
  EXPECT_EQ(recovery.cycles, r.icr_recovery.cycles);
  EXPECT_EQ(recovery.violations.Total(), r.icr_recovery.violations.Total());
  EXPECT_LE(events.cycles, r.icr_recovery.cycles + r.icr_converged.cycles);
}

TEST(RunScenario, IcrViolationsAreSplitIntoTransientRecoveryAndConvergedGait) {
  const Scenario sc =
      Parse("suite: t\nscenarios:\n  - {name: a, cpg: matsuoka, duration: 600, events: [{at: 300, gait: wave}]}\n");
  const RunResult r = RunScenario(sc, 3, 0, "", "");
  ASSERT_EQ(r.status, "ok");
  ASSERT_TRUE(r.events[0].reconverged);
  ExpectStretchesAddUp(r);
  // 600 units of a ≈ 2.2-unit rhythm: ≈ 270 gait cycles, most of them in a converged gait.
  EXPECT_NEAR(static_cast<double>(r.icr_total.cycles), 600.0 / 2.2, 10.0);
  EXPECT_GT(r.icr_transient.cycles, 0);
  EXPECT_GT(r.events[0].icr_recovery.cycles, 0);
  EXPECT_GT(r.icr_converged.cycles, r.icr_total.cycles / 2);
  // The learning transient breaks the rules in most cycles; the re-learned wave keeps them.
  EXPECT_GT(r.icr_transient.PerCycle(), 1.0);
  EXPECT_EQ(r.events[0].icr_reconverged.violations.Total(), 0);
  const io::Json j = ToJson(r);
  EXPECT_EQ(j["icr_converged"]["cycles"].get<long>(), r.icr_converged.cycles);
  EXPECT_TRUE(j["events"][0]["icr_recovery"].contains("per_cycle"));
}

// World runs (skipped in a build without the world; HaveWorld() is the library's, since the
// library's own GAITGEN_HAVE_WORLD definition is private to it).
/// A world run with events is paired with a control run: the same seed and learned start, no
/// events. An event that changes nothing (κ set to its own value) loses exactly nothing.
TEST(RunScenario, WorldRunsArePairedWithAControlRunOfTheSameStart) {
  if (!HaveWorld()) GTEST_SKIP() << "built without the world";
  const double kappa = MakeConfig(CpgKind::kMatsuoka, Gait::kTripod, Preset::kPlain).learner.frequency.kappa;
  const Scenario sc =
      Parse(fmt::format("suite: t\nscenarios:\n  - {{name: a, cpg: matsuoka, mode: world, duration: 20, "
                        "events: [{{at: 10, set: {{kappa: {}}}}}]}}\n",
                        kappa));
  const RunResult r = RunScenario(sc, 2, 0, "", "");
  ASSERT_EQ(r.status, "ok") << r.reason;
  ASSERT_FALSE(r.control.is_null());
  EXPECT_EQ(r.control["distance_m"], r.world["distance_m"]);
  const EventResult& e = r.events[0];
  EXPECT_GT(e.control_distance_m, 0.5);
  EXPECT_EQ(e.distance_lost_m, 0.0);
  EXPECT_EQ(e.distance_lost_percent, 0.0);
  // κ set to its own value keeps the setting: the event's target walk is the control itself.
  EXPECT_EQ(e.target_distance_m, e.control_distance_m);
  EXPECT_EQ(e.cycles_lost, 0.0);
  EXPECT_GT(e.speed_before_mps, 0.05);
  EXPECT_NEAR(e.speed_after_mps, e.distance_after_m / 10.0, 1e-9);
  EXPECT_FALSE(e.fell_after);
  ExpectStretchesAddUp(r);
  // Cycles come from the walker's meter: 20 s of a ≈ 1.1 s gait period.
  EXPECT_NEAR(static_cast<double>(r.icr_total.cycles), 20.0 / 1.1, 2.0);
}

/// The detector of a world run sees every lift-off although Van der Pol takes 8 controller steps
/// per physics step (it reads the OR of the controller's trigger bits over each physics step): the
/// learned walk converges, with every leg's lift-off timed (a missed leg makes the timing NaN).
TEST(RunScenario, WorldDetectorSeesEveryLiftOffWithSeveralControllerStepsPerPhysicsStep) {
  if (!HaveWorld()) GTEST_SKIP() << "built without the world";
  const Scenario sc = Parse("suite: t\nscenarios:\n  - {name: a, cpg: vdp, mode: world, duration: 15}\n");
  const RunResult r = RunScenario(sc, 1, 0, "", "");
  ASSERT_EQ(r.status, "ok") << r.reason;
  EXPECT_TRUE(r.converged_initially);
  EXPECT_TRUE(r.converged_at_end);
  EXPECT_LT(r.final_timing_error, sc.tolerances.timing);
  EXPECT_TRUE(r.control.is_null());  // no events, no control run
}

/// A CPG event in the world reaches the walking robot: τ × 0.7 mid-walk speeds the rhythm up, the
/// controller re-converges on it, and the run walks a different distance from its control.
TEST(RunScenario, WorldCpgEventIsMeasuredAgainstTheControl) {
  if (!HaveWorld()) GTEST_SKIP() << "built without the world";
  const Scenario sc = Parse(
      "suite: t\nscenarios:\n  - {name: a, cpg: matsuoka, mode: world, duration: 40, "
      "events: [{at: 15, scale: {tau1: 0.7, tau2: 0.7}}]}\n");
  const RunResult r = RunScenario(sc, 1, 0, "", "");
  ASSERT_EQ(r.status, "ok") << r.reason;
  const EventResult& e = r.events[0];
  ASSERT_TRUE(e.reconverged);
  EXPECT_NEAR(e.period_after / e.period_before, 0.7, 0.05);
  EXPECT_GT(e.reconvergence_periods, 0.0);
  EXPECT_NE(e.distance_lost_m, 0.0);
  EXPECT_NEAR(e.distance_lost_m, e.control_distance_m - e.distance_after_m, 1e-12);
  EXPECT_NEAR(e.distance_lost_percent, 100.0 * e.distance_lost_m / e.control_distance_m, 1e-9);
  ExpectStretchesAddUp(r);
}

/// An event that changes the setting is judged against a walk that learned the new setting:
/// after tripod → wave the target walk is a wave walk, slower than the control's tripod (about
/// 1.3 m against 2.1 m in 20 s, measured), so the new gait's own pace is not counted as lost; the
/// switch back restores the run's own setting, so its target walk is the control. With τ × 0.7
/// and back (1/0.7 is not exactly its inverse in doubles) the second target is the control too.
TEST(RunScenario, WorldSettingEventsAreJudgedAgainstAWalkOfTheNewSetting) {
  if (!HaveWorld()) GTEST_SKIP() << "built without the world";
  const Suite s = ParseSuite(R"(suite: t
scenarios:
  - name: gait
    cpg: matsuoka
    mode: world
    duration: 45
    events: [{at: 15, gait: wave}, {at: 30, gait: tripod}]
  - name: tau
    cpg: matsuoka
    mode: world
    duration: 45
    events: [{at: 15, scale: {tau1: 0.7, tau2: 0.7}}, {at: 30, scale: {tau1: 1.4285714285714286, tau2: 1.4285714285714286}}]
  - name: push-after-tau
    cpg: matsuoka
    mode: world
    duration: 30
    events: [{at: 10, scale: {tau1: 0.7, tau2: 0.7}}, {at: 20, push: {force: [0, 10, 0], duration: 0.2}}]
)",
                             "t.yaml");
  const RunResult g = RunScenario(s.scenarios[0], 1, 0, "", "");
  ASSERT_EQ(g.status, "ok") << g.reason;
  const EventResult& wave = g.events[0];
  EXPECT_LT(wave.target_distance_m, 0.8 * wave.control_distance_m);
  EXPECT_GT(wave.target_cycles, 10.0);
  EXPECT_NEAR(wave.cycles_lost, (wave.target_distance_m - wave.distance_after_m) / (wave.target_distance_m / wave.target_cycles),
              1e-12);
  EXPECT_EQ(g.events[1].target_distance_m, g.events[1].control_distance_m);
  const RunResult t = RunScenario(s.scenarios[1], 1, 0, "", "");
  ASSERT_EQ(t.status, "ok") << t.reason;
  // τ × 0.7: a faster rhythm, 1/0.7 as many gait cycles in the window as the control walks.
  const EventResult& fast = t.events[0];
  EXPECT_GT(fast.target_distance_m, 1.2 * fast.control_distance_m);
  EXPECT_NEAR(fast.target_cycles, 15.0 / (0.7 * 1.1), 2.0);
  EXPECT_EQ(t.events[1].target_distance_m, t.events[1].control_distance_m);
  // A push keeps the setting: it is judged against the walk of the setting in force, τ × 0.7.
  const RunResult p = RunScenario(s.scenarios[2], 1, 0, "", "");
  ASSERT_EQ(p.status, "ok") << p.reason;
  EXPECT_GT(p.events[1].target_distance_m, 1.2 * p.events[1].control_distance_m);
  EXPECT_TRUE(std::isfinite(p.events[1].cycles_lost));
}

/// No cycles-lost figure when the target walk does not walk its setting (a plain controller that
/// never learns covers about 1 mm in 20 s, measured; robust's learning_rate_relative keeps
/// learning at learning_rate 0), nor at or after a leg's loss, where no walk of a
/// setting stands for the run.
TEST(RunScenario, WorldTargetWalkThatDoesNotWalkOrALostLegGivesNoCyclesLost) {
  if (!HaveWorld()) GTEST_SKIP() << "built without the world";
  const Suite s = ParseSuite(R"(suite: t
scenarios:
  - name: still
    cpg: matsuoka
    preset: plain
    mode: world
    duration: 30
    events: [{at: 10, set: {learning_rate: 0}}]
  - name: legs
    cpg: matsuoka
    mode: world
    duration: 30
    events: [{at: 10, disable_leg: 4}, {at: 20, gait: wave}]
)",
                             "t.yaml");
  const RunResult still = RunScenario(s.scenarios[0], 1, 0, "", "");
  ASSERT_EQ(still.status, "ok") << still.reason;
  EXPECT_LT(still.events[0].target_distance_m, 0.02 * still.events[0].target_cycles);
  EXPECT_TRUE(std::isnan(still.events[0].cycles_lost));
  const RunResult legs = RunScenario(s.scenarios[1], 1, 0, "", "");
  ASSERT_EQ(legs.status, "ok") << legs.reason;
  for (const EventResult& e : legs.events) {
    EXPECT_TRUE(std::isnan(e.target_distance_m));
    EXPECT_TRUE(std::isnan(e.cycles_lost));
    EXPECT_TRUE(std::isfinite(e.distance_lost_m));  // the control is still there
  }
}

}  // namespace
}  // namespace gaitgen::robustness

namespace gaitgen::robustness {
namespace {

// One scenario, three controllers: the hand-set reference reaches the gait first, keeps its
// zeta = 3 period after zeta 3 -> 1 and never re-converges, and re-converges when told.
TEST(RunScenario, VariantsRunTheirOwnControllerOnOneTimeline) {
  const Suite s = ParseSuite(R"(suite: t
scenarios:
  - name: z
    cpg: vdp
    set: {zeta: 3}
    duration: 600
    variants: [plain, reference, reference-told]
    events: [{at: 300, set: {zeta: 1}}]
)",
                             "t.yaml");
  ASSERT_EQ(s.scenarios.size(), 3u);
  const RunResult learned = RunScenario(s.scenarios[0], 1, 0, "", "");
  const RunResult reference = RunScenario(s.scenarios[1], 1, 1, "", "");
  const RunResult told = RunScenario(s.scenarios[2], 1, 2, "", "");
  for (const RunResult* r : {&learned, &reference, &told}) {
    ASSERT_EQ(r->status, "ok") << r->scenario << ": " << r->reason;
    ASSERT_TRUE(r->converged_initially) << r->scenario;
  }
  EXPECT_EQ(reference.scenario, "z.reference");
  // No learning: a gait after the first measured periods (the default learns for about 9).
  EXPECT_LT(reference.initial_convergence_periods, 6.0);
  EXPECT_GT(learned.initial_convergence_periods, reference.initial_convergence_periods);
  EXPECT_FALSE(reference.events[0].reconverged);
  EXPECT_GT(reference.events[0].frequency_error_after, 0.2);  // a is still 1/T of zeta = 3
  ASSERT_TRUE(told.events[0].reconverged);
  EXPECT_LT(told.events[0].reconvergence_periods, 6.0);
  // The scenario's JSON says which variant it ran.
  const io::Json j = ToJson(s.scenarios[1]);
  EXPECT_EQ(j["variant"]["name"], "reference");
  EXPECT_EQ(j["variant"]["group"], "z");
  EXPECT_EQ(j["variant"]["method"], "hand-set");
  EXPECT_FALSE(ToJson(ParseSuite("suite: t\nscenarios:\n  - {name: a, cpg: vdp}\n", "t.yaml").scenarios[0]).contains("variant"));
}

}  // namespace
}  // namespace gaitgen::robustness
