#include "gaitgen/robustness/checks.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "results_builder.hpp"

namespace gaitgen::robustness {
namespace {

using testing::FakeRun;
using testing::ResultsBuilder;

const Check& Get(const Evaluation& ev, const std::string& scenario, const std::string& name) {
  const Check* c = ev.Find(scenario, name);
  if (!c) throw std::runtime_error("no check " + scenario + " / " + name);
  return *c;
}

TEST(Checks, EveryScenarioHasRunAndConvergenceChecksAndOnePerEvent) {
  ResultsBuilder b;
  b.Scenario("s", {"gait → wave", "gait → tripod"});
  b.Runs("s", 10, 10, 20.0, 2);
  const Evaluation ev = EvaluateChecks(b.doc());
  ASSERT_EQ(ev.checks.size(), 5u);
  EXPECT_EQ(ev.checks[0].name, "runs completed");
  EXPECT_EQ(ev.checks[1].name, "divergence");
  EXPECT_EQ(ev.checks[2].name, "convergence");
  EXPECT_EQ(ev.checks[3].name, "re-convergence after event 1 (gait → wave)");
  EXPECT_EQ(ev.checks[4].event, 1);
  EXPECT_EQ(ev.Count(Outcome::kPass), 5);
  EXPECT_TRUE(ev.Passed());
  EXPECT_EQ(ev.Headline(), "5 of 5 checks pass (5 PASS, 0 XFAIL); 0 FAIL, 0 XPASS.");
}

TEST(Checks, FractionsAgainstTheThresholdAtTheBoundary) {
  ResultsBuilder b;
  b.Scenario("at", {"e"});
  b.Runs("at", 10, 8);  // 8/10 = 0.8: meets min_reconverged_fraction 0.8
  b.Scenario("below", {"e"});
  b.Runs("below", 10, 7);
  const Evaluation ev = EvaluateChecks(b.doc());
  EXPECT_EQ(Get(ev, "at", ReconvergenceCheckName(0, "e")).outcome, Outcome::kPass);
  const Check& below = Get(ev, "below", ReconvergenceCheckName(0, "e"));
  EXPECT_EQ(below.outcome, Outcome::kFail);
  EXPECT_EQ(below.reason, "7/10 (70%) re-converged within 100 periods; required: 80%");
  EXPECT_FALSE(ev.Passed());
}

TEST(Checks, ReconvergenceBeyondTheLimitDoesNotCount) {
  ResultsBuilder b;
  b.Scenario("slow", {"e"})["thresholds"]["max_reconvergence_periods"] = 10.0;
  b.Runs("slow", 10, 10, 20.0);  // every run re-converges, after 20 periods: none within 10
  EXPECT_EQ(Get(EvaluateChecks(b.doc()), "slow", ReconvergenceCheckName(0, "e")).outcome, Outcome::kFail);
}

TEST(Checks, ExpectedFailureIsXfailWhileItFailsAndXpassOnceItPasses) {
  for (const int good : {2, 9}) {
    ResultsBuilder b;
    io::Json& sc = b.Scenario("vdp", {"zeta 3 -> 1"});
    sc["events"][0]["expect"] = "fail";
    sc["events"][0]["reason"] = "re-converges in 4 of 20 runs";
    b.Runs("vdp", 10, good);
    const Evaluation ev = EvaluateChecks(b.doc());
    const Check& c = Get(ev, "vdp", ReconvergenceCheckName(0, "zeta 3 -> 1"));
    if (good == 2) {
      EXPECT_EQ(c.outcome, Outcome::kXfail);
      EXPECT_NE(c.reason.find("expected to fail: re-converges in 4 of 20 runs"), std::string::npos) << c.reason;
      EXPECT_TRUE(ev.Passed());
      EXPECT_EQ(ev.Headline(), "4 of 4 checks pass (3 PASS, 1 XFAIL); 0 FAIL, 0 XPASS.");
    } else {
      EXPECT_EQ(c.outcome, Outcome::kXpass);
      EXPECT_NE(c.reason.find("remove the mark"), std::string::npos) << c.reason;
      EXPECT_FALSE(ev.Passed());
    }
  }
}

/// A world scenario with one leg-loss event carrying a speed target of 60% over 5 cycles and a
/// no-fall target, and one run per entry of `fractions` (NaN: the window ended before the
/// target's cycles) of which the first `falls` fell after the event.
ResultsBuilder LegLossResults(const std::vector<double>& fractions, int falls, bool speed_expected_to_fail = false) {
  ResultsBuilder b;
  io::Json& sc = b.Scenario("loss", {"middle-left leg limp"});
  sc["mode"] = "world";
  io::Json& ev = sc["events"][0];
  ev["kind"] = "disable_leg";
  ev["speed_target"] = {{"fraction", 0.6}, {"cycles", 5}};
  if (speed_expected_to_fail) {
    ev["speed_target"]["expect"] = "fail";
    ev["speed_target"]["reason"] = "measured: 0/2 kept at least 60%";
  }
  ev["no_fall"] = io::Json::object();
  for (std::size_t i = 0; i < fractions.size(); ++i) {
    FakeRun r;
    r.converged = true;
    r.events.emplace_back(true, 3.0);
    b.Run("loss", r);
    io::Json& e = b.doc()["runs"].back()["events"][0];
    e["speed_fraction"] = std::isnan(fractions[i]) ? io::Json(nullptr) : io::Json(fractions[i]);
    e["fell_after"] = static_cast<int>(i) < falls;
  }
  return b;
}

TEST(Checks, SpeedTargetNeedsEveryRunAtTheFractionAndAShortWindowMissesIt) {
  const std::string speed = SpeedCheckName(0, "middle-left leg limp");
  // 0.6 exactly meets the target (>=), as the README's "at least 60%".
  EXPECT_EQ(Get(EvaluateChecks(LegLossResults({0.6, 1.01, 0.95}, 0).doc()), "loss", speed).outcome, Outcome::kPass);
  const Evaluation slow_ev = EvaluateChecks(LegLossResults({0.59, 1.01, 0.95}, 0).doc());
  const Check& slow = Get(slow_ev, "loss", speed);
  EXPECT_EQ(slow.outcome, Outcome::kFail);
  EXPECT_EQ(slow.reason,
            "2/3 (67%) kept at least 60% of the control's speed after 5 gait cycles (lowest 59%); required: every run");
  // A run whose window ended before 2 × 5 cycles has no speed fraction: it misses the target.
  EXPECT_EQ(Get(EvaluateChecks(LegLossResults({1.0, std::nan("")}, 0).doc()), "loss", speed).outcome, Outcome::kFail);
}

TEST(Checks, NoFallFailsOnOneFallAndTheSpeedMarkTurnsXpassWhenMet) {
  const std::string fall = FallCheckName(0, "middle-left leg limp"), speed = SpeedCheckName(0, "middle-left leg limp");
  const Evaluation none = EvaluateChecks(LegLossResults({1.0, 1.0, 1.0}, 0).doc());
  EXPECT_EQ(Get(none, "loss", fall).outcome, Outcome::kPass);
  const Evaluation one_ev = EvaluateChecks(LegLossResults({1.0, 1.0, 1.0}, 1).doc());
  const Check& one = Get(one_ev, "loss", fall);
  EXPECT_EQ(one.outcome, Outcome::kFail);
  EXPECT_EQ(one.reason, "1/3 (33%) fell after the event; required: none");
  // The speed target's own expect mark: XFAIL while it misses, XPASS (a failing suite) once met.
  EXPECT_EQ(Get(EvaluateChecks(LegLossResults({0.4, 0.5}, 0, true).doc()), "loss", speed).outcome, Outcome::kXfail);
  const Evaluation met = EvaluateChecks(LegLossResults({0.9, 1.0}, 0, true).doc());
  EXPECT_EQ(Get(met, "loss", speed).outcome, Outcome::kXpass);
  EXPECT_FALSE(met.Passed());
}

ResultsBuilder CyclesLostResults(const std::vector<double>& cycles_lost, bool expected_to_fail = false) {
  ResultsBuilder b;
  io::Json& sc = b.Scenario("switch", {"tripod -> wave"});
  sc["mode"] = "world";
  io::Json& ev = sc["events"][0];
  ev["kind"] = "gait";
  ev["cycles_lost"] = {{"max", 1.0}};
  if (expected_to_fail) {
    ev["cycles_lost"]["expect"] = "fail";
    ev["cycles_lost"]["reason"] = "measured: median 3 cycles";
  }
  for (double c : cycles_lost) {
    FakeRun r;
    r.converged = true;
    r.events.emplace_back(true, 3.0);
    b.Run("switch", r);
    b.doc()["runs"].back()["events"][0]["cycles_lost"] = std::isnan(c) ? io::Json(nullptr) : io::Json(c);
  }
  return b;
}

TEST(Checks, CyclesLostIsJudgedOnTheMedianAndARunWithoutAFigureCountsAsUnbounded) {
  const std::string name = CyclesLostCheckName(0, "tripod -> wave");
  EXPECT_EQ(name, "cycles lost after event 1 (tripod -> wave)");
  // The median of 0.2, 1.0, 7 is 1.0: at most 1 passes, whatever the worst run lost.
  const Evaluation met = EvaluateChecks(CyclesLostResults({0.2, 7.0, 1.0}).doc());
  const Check& c = Get(met, "switch", name);
  EXPECT_EQ(c.outcome, Outcome::kPass);
  EXPECT_EQ(c.reason,
            "median 1.00 gait cycles lost against the target walk over 3 runs (range 0.20 to 7.00); required: at most 1");
  EXPECT_EQ(Get(EvaluateChecks(CyclesLostResults({1.2, 1.1, 0.5}).doc()), "switch", name).outcome, Outcome::kFail);
  // Two runs without a figure (their target walk did not walk, or ended no cycle) push the median
  // past the limit; the range is of the figures there are.
  const Evaluation missing = EvaluateChecks(CyclesLostResults({0.5, std::nan(""), std::nan("")}).doc());
  const Check& m = Get(missing, "switch", name);
  EXPECT_EQ(m.outcome, Outcome::kFail);
  EXPECT_EQ(m.reason,
            "median n/a gait cycles lost against the target walk over 3 runs, 2 without a figure (range 0.50 to 0.50); "
            "required: at most 1");
  // Its own mark: XFAIL while it misses, XPASS once met.
  EXPECT_EQ(Get(EvaluateChecks(CyclesLostResults({3.0, 2.0}, true).doc()), "switch", name).outcome, Outcome::kXfail);
  EXPECT_EQ(Get(EvaluateChecks(CyclesLostResults({0.3, 0.2}, true).doc()), "switch", name).outcome, Outcome::kXpass);
}

TEST(Checks, ConvergenceExpectationLivesOnTheThresholds) {
  ResultsBuilder b;
  io::Json& sc = b.Scenario("reach", {});
  sc["thresholds"]["expect"] = "fail";
  sc["thresholds"]["reason"] = "half the starts end twisted";
  for (int i = 0; i < 10; ++i) b.Run("reach", FakeRun{"ok", i < 5, 30.0, {}});
  EXPECT_EQ(Get(EvaluateChecks(b.doc()), "reach", "convergence").outcome, Outcome::kXfail);
}

TEST(Checks, FailedRunsFailAndCannotBeExpected) {
  ResultsBuilder b;
  io::Json& sc = b.Scenario("crash", {"e"});
  sc["events"][0]["expect"] = "fail";
  sc["events"][0]["reason"] = "known";
  b.Runs("crash", 9, 0);
  b.Run("crash", FakeRun{"failed", false, 0.0, {{false, 0.0}}});
  const Evaluation ev = EvaluateChecks(b.doc());
  const Check& c = Get(ev, "crash", "runs completed");
  EXPECT_EQ(c.outcome, Outcome::kFail);
  EXPECT_EQ(c.reason, "1 of 10 runs failed: seed 10: crashed: signal 11");
  EXPECT_FALSE(ev.Passed());
}

TEST(Checks, DivergenceFailsUnlessTheScenarioAllowsIt) {
  for (const double allowed : {0.0, 0.2}) {
    ResultsBuilder b;
    b.Scenario("blow", {})["thresholds"]["max_diverged_fraction"] = allowed;
    for (int i = 0; i < 10; ++i) b.Run("blow", FakeRun{i < 2 ? "diverged" : "ok", true, 30.0, {}});
    const Evaluation ev = EvaluateChecks(b.doc());
    const Check& c = Get(ev, "blow", "divergence");
    EXPECT_EQ(c.outcome, allowed > 0 ? Outcome::kPass : Outcome::kFail) << allowed;
    EXPECT_NE(c.reason.find("2/10 (20%) diverged"), std::string::npos) << c.reason;
  }
}

TEST(Checks, OneShardsResultsLeaveTheFractionsPending) {
  ResultsBuilder b;
  b.Scenario("s", {"e"});
  b.Runs("s", 4, 0);
  b.doc()["total_runs"] = 8;  // the other shard holds the rest
  const Evaluation ev = EvaluateChecks(b.doc());
  EXPECT_TRUE(ev.partial);
  EXPECT_EQ(Get(ev, "s", "runs completed").outcome, Outcome::kPass);
  EXPECT_EQ(Get(ev, "s", "convergence").outcome, Outcome::kPending);
  EXPECT_EQ(Get(ev, "s", ReconvergenceCheckName(0, "e")).outcome, Outcome::kPending);
  EXPECT_TRUE(ev.Passed());
}

TEST(Checks, MalformedResultsNameTheField) {
  ResultsBuilder b;
  b.Scenario("s", {"e"});
  b.Runs("s", 2, 2);
  b.doc()["runs"][1]["events"][0]["reconverged"] = "yes";
  try {
    EvaluateChecks(b.doc(), "night.json");
    FAIL() << "accepted a string for a boolean";
  } catch (const ResultsError& e) {
    EXPECT_STREQ(e.what(), "night.json: runs[1].events[0].reconverged: expected true or false, got string");
  }
  b.doc()["runs"][1]["scenario"] = "other";
  EXPECT_THROW(EvaluateChecks(b.doc()), ResultsError);
}

}  // namespace
}  // namespace gaitgen::robustness
