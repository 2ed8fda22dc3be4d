#include "gaitgen/robustness/compare.hpp"

#include <gtest/gtest.h>

#include "gaitgen/robustness/checks.hpp"
#include "results_builder.hpp"

namespace gaitgen::robustness {
namespace {

using testing::FakeRun;
using testing::ResultsBuilder;

/// A results document of one scenario with one event: `n` runs, `reconverged` of them re-converge
/// after `periods` (+ 0.1 per run, so the samples have no ties).
io::Json Night(int n, int reconverged, double periods, const std::string& text = "suite: fake\n") {
  ResultsBuilder b;
  b.Scenario("tau", {"tau x 0.7"});
  b.Runs("tau", n, reconverged, periods);
  b.doc()["suite"]["text"] = text;
  return b.doc();
}

const CompareRow& Row(const Comparison& c, const std::string& measure) {
  for (const CompareRow& r : c.rows)
    if (r.measure == measure) return r;
  throw std::runtime_error("no row " + measure);
}

TEST(Compare, SameResultsShowNoChange) {
  const Comparison c = CompareResults(Night(20, 18, 20), "old", Night(20, 18, 20), "new", {});
  EXPECT_TRUE(c.Passed());
  EXPECT_EQ(c.Count(Change::kRegression), 0);
  EXPECT_EQ(c.Count(Change::kImprovement), 0);
  // convergence fraction and periods; the event's re-converged fraction and periods.
  ASSERT_EQ(c.rows.size(), 4u);
  EXPECT_NEAR(Row(c, "re-converged fraction").p, 1.0, 1e-9);
  EXPECT_EQ(Row(c, "re-convergence periods").effect, "δ = +0.00");
}

TEST(Compare, FractionDropIsARegression) {
  // 18/20 against 8/20: Fisher p = 0.0022 (< 0.01), drop 0.5.
  const Comparison c = CompareResults(Night(20, 18, 20), "old", Night(20, 8, 20), "new", {});
  const CompareRow& r = Row(c, "re-converged fraction");
  EXPECT_EQ(r.verdict, Change::kRegression);
  EXPECT_EQ(r.change, "-50 pp");
  EXPECT_NEAR(r.p, 0.0022, 0.0001);
  EXPECT_FALSE(c.Passed());
  // The other way it is an improvement, listed, and passes.
  const Comparison back = CompareResults(Night(20, 8, 20), "old", Night(20, 18, 20), "new", {});
  EXPECT_EQ(Row(back, "re-converged fraction").verdict, Change::kImprovement);
  EXPECT_TRUE(back.Passed());
}

TEST(Compare, SignificantButSmallChangeIsNotARegression) {
  // Periods 20 -> 23 (+15%): significant (complete separation) but below the 25% threshold.
  const Comparison c = CompareResults(Night(20, 20, 20), "old", Night(20, 20, 23), "new", {});
  const CompareRow& r = Row(c, "re-convergence periods");
  EXPECT_LT(r.p, 1e-6);
  EXPECT_EQ(r.verdict, Change::kNone);
  // The same with a 10% threshold from the command line is one.
  CompareOptions o;
  o.overrides.periods_increase_pct = 10.0;
  EXPECT_EQ(Row(CompareResults(Night(20, 20, 20), "old", Night(20, 20, 23), "new", o), "re-convergence periods").verdict,
            Change::kRegression);
}

TEST(Compare, PeriodsUpIsARegression) {
  const Comparison c = CompareResults(Night(20, 20, 20), "old", Night(20, 20, 60), "new", {});
  const CompareRow& r = Row(c, "re-convergence periods");
  EXPECT_EQ(r.verdict, Change::kRegression);
  EXPECT_EQ(r.effect, "δ = +1.00");
  EXPECT_EQ(r.test, "Mann-Whitney U, exact");
  EXPECT_NE(CompareMarkdown(c).find("## Regressions"), std::string::npos);
}

TEST(Compare, RowsThatTooFewRunsCannotTestSayNotTested) {
  // 3 runs against 3, all re-converging in OLD and none in NEW, periods tripled: neither test can
  // reach p < 0.01 (the default alpha) at this size (0.1 at best), so the rows are "not tested", never "no change".
  const Comparison c = CompareResults(Night(3, 3, 20), "old", Night(3, 0, 60), "new", {});
  const CompareRow& r = Row(c, "re-converged fraction");
  EXPECT_EQ(r.verdict, Change::kUntested);
  EXPECT_NE(r.note.find("with n = 3 and 3 no outcome reaches p < 0.01 (at best p = 0.1)"), std::string::npos) << r.note;
  EXPECT_EQ(Row(c, "convergence periods").verdict, Change::kUntested);
  EXPECT_TRUE(c.Passed());  // an untested row is no regression ...
  EXPECT_NE(CompareMarkdown(c).find("4 measures compared (4 of them not tested)"), std::string::npos);  // ... but says so
  // At 5 against 5 (0.0079 at best) the same collapse is a regression.
  const Comparison five = CompareResults(Night(5, 5, 20), "old", Night(5, 0, 60), "new", {});
  EXPECT_EQ(Row(five, "re-converged fraction").verdict, Change::kRegression);
}

/// Whether a row is testable depends on the sample sizes only, the same for Fisher's and
/// Mann-Whitney's rows (review: at alpha 0.1, 3/3 against 0/3 has exact p = 2/20 = 0.1, not below
/// 0.1, but lgamma put it a few ulps under and called it a REGRESSION while the Mann-Whitney rows
/// of the same sizes said "not tested, at best p = 0.1").
TEST(Compare, APValueOfExactlyAlphaIsNotBelowItForEitherTest) {
  CompareOptions o;
  o.overrides.alpha = 0.1;
  const Comparison c = CompareResults(Night(3, 3, 20), "old", Night(3, 0, 60), "new", o);
  EXPECT_EQ(Row(c, "re-converged fraction").verdict, Change::kUntested) << Row(c, "re-converged fraction").note;
  EXPECT_EQ(Row(c, "convergence periods").verdict, Change::kUntested);
  EXPECT_TRUE(c.Passed());
  // Just above 0.1, both are tested: 3/3 against 0/3 is then a regression.
  o.overrides.alpha = 0.1001;
  EXPECT_EQ(Row(CompareResults(Night(3, 3, 20), "old", Night(3, 0, 60), "new", o), "re-converged fraction").verdict,
            Change::kRegression);
}

TEST(Compare, ATinyOldMedianGivesNoInfinitePercentage) {
  io::Json o = Night(5, 5, 20), n = Night(5, 5, 20);
  for (io::Json& r : o["runs"]) r["initial_convergence_periods"] = 5e-324;
  const std::string change = Row(CompareResults(o, "old", n, "new", {}), "convergence periods").change;
  EXPECT_EQ(change.find("inf"), std::string::npos) << change;
}

/// `Night` with every run's event losing `cycles` (+ 0.01 per run) gait cycles against its target walk.
io::Json NightLosing(double cycles) {
  io::Json j = Night(20, 20, 20);
  j["suite"]["scenarios"][0]["mode"] = "world";  // only a walk loses gait cycles
  int k = 0;
  for (io::Json& r : j["runs"]) r["events"][0]["cycles_lost"] = cycles + 0.01 * k++;
  return j;
}

TEST(Compare, CyclesLostUpIsARegressionPastBothThresholds) {
  // 0.8 -> 2.0 cycles: significant, +150% and +1.2 cycles (thresholds 25% and 0.5).
  const Comparison c = CompareResults(NightLosing(0.8), "old", NightLosing(2.0), "new", {});
  EXPECT_EQ(Row(c, "cycles lost").verdict, Change::kRegression);
  EXPECT_FALSE(c.Passed());
  // 0.8 -> 1.2: +50% but only +0.4 cycles: no regression; with --cycles-increase 0.3 it is one.
  EXPECT_EQ(Row(CompareResults(NightLosing(0.8), "old", NightLosing(1.2), "new", {}), "cycles lost").verdict, Change::kNone);
  CompareOptions o;
  o.overrides.cycles_increase = 0.3;
  EXPECT_EQ(Row(CompareResults(NightLosing(0.8), "old", NightLosing(1.2), "new", o), "cycles lost").verdict, Change::kRegression);
  // Runs without a figure count as unbounded: both medians infinite show no difference, not "nan".
  io::Json no_figure = Night(20, 20, 20);
  no_figure["suite"]["scenarios"][0]["mode"] = "world";
  for (io::Json& r : no_figure["runs"]) r["events"][0]["cycles_lost"] = nullptr;
  const Comparison none = CompareResults(no_figure, "old", no_figure, "new", {});
  EXPECT_EQ(Row(none, "cycles lost").change, "—");
  EXPECT_EQ(CompareMarkdown(none).find("nan"), std::string::npos);
  // A controller-only scenario writes cycles_lost: null for every run (it never walks): no row
  // and not counted as compared (review: 50 such rows in the baseline compared with itself).
  io::Json controller = no_figure;
  controller["suite"]["scenarios"][0]["mode"] = "controller";
  const Comparison ctl = CompareResults(controller, "old", controller, "new", {});
  EXPECT_THROW(Row(ctl, "cycles lost"), std::runtime_error);
  EXPECT_EQ(ctl.rows.size(), none.rows.size() - 1);
  // Results without the figure (written before it) have no such row.
  EXPECT_THROW(Row(CompareResults(Night(20, 20, 20), "old", Night(20, 20, 20), "new", {}), "cycles lost"), std::runtime_error);
}

TEST(Compare, ThresholdsComeFromTheNewSuite) {
  // The NEW suite's `compare:` raises alpha's bar so far that the drop is not significant.
  const Comparison c =
      CompareResults(Night(20, 18, 20), "old", Night(20, 8, 20, "suite: fake\ncompare: {alpha: 0.001}\n"), "new", {});
  EXPECT_EQ(c.thresholds.alpha, 0.001);
  EXPECT_EQ(c.thresholds_from, "the NEW suite's compare:");
  EXPECT_EQ(Row(c, "re-converged fraction").verdict, Change::kNone);
  // The command line wins over the suite.
  CompareOptions o;
  o.overrides.alpha = 0.05;
  const Comparison d =
      CompareResults(Night(20, 18, 20), "old", Night(20, 8, 20, "suite: fake\ncompare: {alpha: 0.001}\n"), "new", o);
  EXPECT_EQ(d.thresholds.alpha, 0.05);
  EXPECT_EQ(Row(d, "re-converged fraction").verdict, Change::kRegression);
  // A bad `compare:` names the field.
  EXPECT_THROW(CompareResults(Night(5, 5, 20), "old", Night(5, 5, 20, "suite: fake\ncompare: {alpha: 2}\n"), "new", {}),
               ResultsError);
}

TEST(Compare, DifferentSuitesAreRefusedUnlessAllowed) {
  io::Json old = Night(10, 10, 20), changed = Night(10, 10, 20);
  changed["suite"]["scenarios"][0]["duration"] = 900;
  try {
    CompareResults(old, "old", changed, "new", {});
    FAIL() << "compared different suites";
  } catch (const SuiteMismatch& e) {
    EXPECT_NE(std::string(e.what()).find("scenario tau: duration differs"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--allow-suite-change"), std::string::npos) << e.what();
  }
  // With --allow-suite-change the changed scenario is listed and skipped; another both share is compared.
  ResultsBuilder a, b;
  for (ResultsBuilder* x : {&a, &b}) {
    x->Scenario("same", {"e"});
    x->Runs("same", 10, 10);
  }
  b.Scenario("added", {});
  b.Runs("added", 3, 3, 20.0, 0);
  EXPECT_THROW(CompareResults(a.doc(), "old", b.doc(), "new", {}), SuiteMismatch);
  CompareOptions allow;
  allow.allow_suite_change = true;
  const Comparison c = CompareResults(a.doc(), "old", b.doc(), "new", allow);
  ASSERT_EQ(c.skipped.size(), 1u);
  EXPECT_EQ(c.skipped[0], "scenario added is only in NEW");
  for (const CompareRow& r : c.rows) EXPECT_EQ(r.scenario, "same");
  // Labels, descriptions and thresholds do not make a different suite.
  io::Json relabelled = Night(10, 10, 20);
  relabelled["suite"]["scenarios"][0]["events"][0]["label"] = "renamed";
  relabelled["suite"]["scenarios"][0]["thresholds"]["min_converged_fraction"] = 0.5;
  EXPECT_NO_THROW(CompareResults(old, "old", relabelled, "new", {}));
}

TEST(Compare, FailedRunsInNewFailTheComparison) {
  io::Json n = Night(10, 10, 20);
  ResultsBuilder b;
  b.Scenario("tau", {"tau x 0.7"});
  b.Runs("tau", 9, 9, 20.0);
  b.Run("tau", FakeRun{"failed", false, 0.0, {{false, 0.0}}});
  const Comparison c = CompareResults(Night(10, 10, 20), "old", b.doc(), "new", {});
  ASSERT_EQ(c.new_failed_runs.size(), 1u);
  EXPECT_FALSE(c.Passed());
}

TEST(Compare, ShardResultsAndMalformedDocumentsAreRefused) {
  io::Json shard = Night(10, 10, 20);
  shard["total_runs"] = 20;
  EXPECT_THROW(CompareResults(Night(10, 10, 20), "old", shard, "new", {}), ResultsError);
  io::Json bad = Night(10, 10, 20);
  bad["suite"].erase("scenarios");
  try {
    CompareResults(Night(10, 10, 20), "old", bad, "new.json", {});
    FAIL();
  } catch (const ResultsError& e) {
    EXPECT_STREQ(e.what(), "new.json: suite.scenarios: missing");
  }
}

TEST(Compare, OutputsEscapeNames) {
  io::Json o = Night(10, 10, 20), n = Night(10, 10, 20);
  for (io::Json* j : {&o, &n}) (*j)["suite"]["scenarios"][0]["events"][0]["label"] = "a|b <script>";
  const Comparison c = CompareResults(o, "old", n, "new", {});
  EXPECT_EQ(CompareMarkdown(c).find("a|b"), std::string::npos);
  EXPECT_NE(CompareMarkdown(c).find("a\\|b"), std::string::npos);
  const std::string html = CompareHtml(c);
  EXPECT_EQ(html.find("<script>"), std::string::npos);
  EXPECT_NE(html.find("&lt;script&gt;"), std::string::npos);
  EXPECT_EQ(html.find("http"), std::string::npos);  // self-contained
}

/// compare.md escapes as summary.md does, one function (review: a commit or a reason holding
/// `x](http://evil.example) **bold**` reached compare.md and the CI job summary as live markup).
TEST(Compare, MarkdownEscapesLinksAndEmphasisAsTheSummaryDoes) {
  io::Json o = Night(10, 10, 20), n = Night(10, 10, 20);
  o["commit"] = "x](http://evil.example) **bold**";
  n["runs"][0]["status"] = "failed";
  n["runs"][0]["reason"] = "[click](http://evil.example) # not a heading";
  const std::string md = CompareMarkdown(CompareResults(o, "old", n, "new", {}));
  // Every ']' before '(http' is escaped, so no link forms; no '**' opens emphasis.
  for (std::size_t at = md.find("](http"); at != std::string::npos; at = md.find("](http", at + 1))
    EXPECT_EQ(md[at - 1], '\\') << md;
  EXPECT_EQ(md.find("**bold**"), std::string::npos) << md;
  EXPECT_NE(md.find("x\\](http://evil.example) \\*\\*bold\\*\\*"), std::string::npos) << md;
  EXPECT_NE(md.find("\\[click\\]"), std::string::npos) << md;
}

}  // namespace
}  // namespace gaitgen::robustness
