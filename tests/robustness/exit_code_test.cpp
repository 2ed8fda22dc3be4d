// The exit codes of `gaitgen robustness`, `merge` and `compare` (exit_codes.hpp), --junit and
// GITHUB_STEP_SUMMARY, through the real binary.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "gaitgen/robustness/exit_codes.hpp"
#include "results_builder.hpp"
#include "test_util.hpp"

namespace gaitgen::robustness {
namespace {

using namespace gaitgen::robustness::testing;

/// Runs `gaitgen robustness ARGS` on `suite` (written to DIR/suite.yaml) with --out DIR/out;
/// stdout and stderr go to DIR/log.
int RunSuiteCli(const fs::path& d, const std::string& suite, const std::vector<std::string>& args = {},
                const std::vector<std::pair<std::string, std::string>>& env = {}) {
  WriteText(d / "suite.yaml", suite);
  std::vector<std::string> all = {"robustness", "--quiet",           "--jobs", "2", "--suite", (d / "suite.yaml").string(),
                                  "--out",      (d / "out").string()};
  all.insert(all.end(), args.begin(), args.end());
  ProgramOptions o = ToLog(d / "log");
  o.env = env;
  return RunGaitgen(all, o).exit_code;
}

// One short Matsuoka scenario whose gait switch re-converges in every run (checked below). Seeds 1
// and 5: under the detector that also requires one lift-off per leg per period, seed 2 no longer
// re-converges to wave within the 150 units left (a controller finding of issue 10, not an exit-code matter).
const char* kPassing = R"(suite: exit
defaults: {cpg: matsuoka, duration: 400, seeds: [1, 5], traced_seeds: 0}
scenarios:
  - name: switch
    events: [{at: 250, gait: wave, label: "to wave"}]
)";

TEST(ExitCode, ZeroWhenEveryCheckPassesWithJunitAndStepSummary) {
  const fs::path d = FreshDir("exit-pass");
  WriteText(d / "step-summary.md", "earlier step\n");
  ASSERT_EQ(RunSuiteCli(d, kPassing, {"--junit", (d / "checks.xml").string()},
                        {{"GITHUB_STEP_SUMMARY", (d / "step-summary.md").string()}}),
            kExitPassed)
      << ReadText(d / "log");
  const std::string xml = ReadText(d / "checks.xml");
  EXPECT_NE(xml.find("tests=\"4\" failures=\"0\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("<testcase classname=\"switch\" name=\"re-convergence after event 1 (to wave)\">"), std::string::npos)
      << xml;
  // Appended, not replaced: the earlier step's text stays, then summary.md.
  EXPECT_EQ(ReadText(d / "step-summary.md"), "earlier step\n" + ReadText(d / "out" / "summary.md") + "\n");
}

TEST(ExitCode, OneWhenACheckFails) {
  const fs::path d = FreshDir("exit-fail");
  std::string suite = kPassing;
  suite += "    thresholds: {max_reconvergence_periods: 0.001}\n";
  ASSERT_EQ(RunSuiteCli(d, suite, {"--junit", (d / "checks.xml").string()}), kExitFailed) << ReadText(d / "log");
  EXPECT_NE(ReadText(d / "checks.xml").find("<failure type=\"FAIL\""), std::string::npos);
  EXPECT_NE(ReadText(d / "out" / "summary.md").find("| switch | re-convergence after event 1 (to wave) | FAIL |"),
            std::string::npos);
}

TEST(ExitCode, XfailPassesAndXpassFails) {
  const fs::path d = FreshDir("exit-xfail");
  // Expected to fail and failing (an impossible limit): XFAIL, exit 0.
  const std::string xfail = std::string(kPassing).replace(std::string(kPassing).find("label: \"to wave\"}"), 17,
                                                          "label: \"to wave\", expect: fail, reason: \"known\"}") +
                            "    thresholds: {max_reconvergence_periods: 0.001}\n";
  ASSERT_EQ(RunSuiteCli(d, xfail, {"--junit", (d / "checks.xml").string()}), kExitPassed) << ReadText(d / "log");
  EXPECT_NE(ReadText(d / "checks.xml").find("<skipped message=\"XFAIL: "), std::string::npos);
  // Expected to fail but passing: XPASS, exit 1.
  const std::string xpass = std::string(kPassing).replace(std::string(kPassing).find("label: \"to wave\"}"), 17,
                                                          "label: \"to wave\", expect: fail, reason: \"known\"}");
  ASSERT_EQ(RunSuiteCli(d, xpass, {"--junit", (d / "checks.xml").string()}), kExitFailed) << ReadText(d / "log");
  EXPECT_NE(ReadText(d / "checks.xml").find("<failure type=\"XPASS\""), std::string::npos);
}

TEST(ExitCode, OneWhenARunCrashesOrDiverges) {
  const fs::path d = FreshDir("exit-crash");
  ASSERT_EQ(RunSuiteCli(d,
                        "suite: c\ndefaults: {cpg: matsuoka, duration: 60, seeds: [1], traced_seeds: 0,\n"
                        "  thresholds: {min_converged_fraction: 0, min_reconverged_fraction: 0}}\n"
                        "scenarios:\n  - {name: segv, events: [{at: 10, fault: segv}]}\n"),
            kExitFailed)
      << ReadText(d / "log");
  EXPECT_NE(ReadText(d / "out" / "summary.md").find("| segv | runs completed | FAIL |"), std::string::npos)
      << ReadText(d / "out" / "summary.md");
  // tau2 = 0.001 at dt = 0.01 makes explicit Euler blow up: diverged, not expected by default...
  const std::string diverging =
      "suite: d\ndefaults: {cpg: matsuoka, duration: 200, seeds: [1], traced_seeds: 0,\n"
      "  thresholds: {min_converged_fraction: 0, min_reconverged_fraction: 0}}\n"
      "scenarios:\n  - {name: blow, events: [{at: 100, set: {tau2: 0.001}}]}\n";
  ASSERT_EQ(RunSuiteCli(d, diverging), kExitFailed) << ReadText(d / "log");
  EXPECT_NE(ReadText(d / "out" / "summary.md").find("| blow | divergence | FAIL |"), std::string::npos);
  // ... and allowed with max_diverged_fraction.
  std::string allowed = diverging;
  allowed.replace(allowed.find("min_reconverged_fraction: 0}"), 28, "min_reconverged_fraction: 0, max_diverged_fraction: 1}");
  ASSERT_EQ(RunSuiteCli(d, allowed), kExitPassed) << ReadText(d / "log");
}

TEST(ExitCode, TwoOnBadInputWithNothingRun) {
  const fs::path d = FreshDir("exit-bad");
  EXPECT_EQ(RunSuiteCli(d, "suite: b\nscenarios:\n  - {name: a, cpg: hopf}\n"), kExitBadInput);
  EXPECT_NE(ReadText(d / "log").find("suite.yaml:3: scenarios[0](a).cpg: unknown CPG 'hopf'"), std::string::npos)
      << ReadText(d / "log");
  EXPECT_FALSE(fs::exists(d / "out"));
  fs::create_directories(d / "a-folder");
  EXPECT_EQ(RunSuiteCli(d, kPassing, {"--junit", (d / "a-folder").string()}), kExitBadInput);
  EXPECT_NE(ReadText(d / "log").find("--junit"), std::string::npos) << ReadText(d / "log");
  EXPECT_FALSE(fs::exists(d / "out"));
}

TEST(ExitCode, TwoOnAnUnknownControllerVariantWithNothingRun) {
  const fs::path d = FreshDir("exit-variant");
  EXPECT_EQ(RunSuiteCli(d, "suite: b\nscenarios:\n  - {name: a, cpg: vdp, variants: [plain, hopf]}\n"), kExitBadInput);
  EXPECT_NE(ReadText(d / "log").find(
                "suite.yaml:3: scenarios[0](a).variants[1]: unknown controller variant 'hopf' (expected one of: paper, "),
            std::string::npos)
      << ReadText(d / "log");
  EXPECT_FALSE(fs::exists(d / "out"));
}

TEST(ExitCode, MergeJudgesTheMergedResults) {
  const fs::path d = FreshDir("exit-merge");
  WriteText(d / "suite.yaml", kPassing);
  for (int i = 0; i < 2; ++i)
    ASSERT_EQ(RunGaitgen({"robustness", "--quiet", "--suite", (d / "suite.yaml").string(), "--out",
                          (d / fmt::format("s{}", i)).string(), "--shard", fmt::format("{}/2", i)})
                  .exit_code,
              kExitPassed);
  EXPECT_EQ(RunGaitgen({"robustness", "merge", (d / "s0").string(), (d / "s1").string(), "--out", (d / "m").string(), "--junit",
                        (d / "m.xml").string()})
                .exit_code,
            kExitPassed);
  EXPECT_NE(ReadText(d / "m.xml").find("tests=\"4\" failures=\"0\""), std::string::npos) << ReadText(d / "m.xml");
  // A shard's results hold half the runs: its fraction checks are pending, not judged.
  EXPECT_NE(ReadText(d / "s0" / "summary.md").find("PENDING"), std::string::npos);
  EXPECT_EQ(RunGaitgen({"robustness", "merge", (d / "nowhere").string(), "--out", (d / "m2").string()}).exit_code, kExitBadInput);
}

/// Writes a fake night's results.json into DIR/name and returns the folder.
fs::path Night(const fs::path& d, const std::string& name, int reconverged, double periods) {
  ResultsBuilder b("night");
  b.Scenario("tau", {"tau x 0.7"});
  b.Runs("tau", 20, reconverged, periods);
  fs::create_directories(d / name);
  WriteText(d / name / "results.json", b.Complete().dump());
  return d / name;
}

TEST(ExitCode, CompareExitsOneOnARegressionAndTwoOnBadInput) {
  const fs::path d = FreshDir("exit-compare");
  const fs::path old = Night(d, "old", 19, 20), same = Night(d, "same", 19, 20), worse = Night(d, "worse", 6, 20);
  // `gaitgen robustness compare ARGS...` with `o`; its exit code.
  const auto compare = [](std::vector<std::string> args, const ProgramOptions& o = {}) {
    args.insert(args.begin(), {"robustness", "compare"});
    return RunGaitgen(args, o).exit_code;
  };
  const ProgramOptions err_file = {.stderr_path = d / "err"};
  EXPECT_EQ(compare({old.string(), same.string()}, {.stdout_path = d / "same.md"}), kExitPassed);
  EXPECT_NE(ReadText(d / "same.md").find("**PASS: 0 regression(s)"), std::string::npos) << ReadText(d / "same.md");
  EXPECT_EQ(compare({old.string(), (worse / "results.json").string(), "--out", (d / "cmp").string()}), kExitFailed);
  EXPECT_NE(ReadText(d / "cmp" / "compare.md").find("| tau | event 1: tau x 0.7 | re-converged fraction |"), std::string::npos);
  EXPECT_NE(ReadText(d / "cmp" / "compare.html").find("class=\"regression\""), std::string::npos);
  // A threshold from the command line turns the verdict.
  EXPECT_EQ(compare({old.string(), worse.string(), "--fraction-drop", "0.9"}), kExitPassed);
  // Different suites: refused with a message, unless --allow-suite-change.
  ResultsBuilder other("night");
  other.Scenario("tau", {"tau x 0.7"}, 900);
  other.Runs("tau", 20, 19, 20);
  fs::create_directories(d / "other");
  WriteText(d / "other" / "results.json", other.Complete().dump());
  EXPECT_EQ(compare({old.string(), (d / "other").string()}, err_file), kExitBadInput);
  EXPECT_NE(ReadText(d / "err").find("different suites"), std::string::npos) << ReadText(d / "err");
  EXPECT_EQ(compare({old.string(), (d / "other").string(), "--allow-suite-change"}), kExitPassed);
  // Not a results file; a bad flag value.
  WriteText(d / "junk.json", "{\"format\": 1}");
  EXPECT_EQ(compare({old.string(), (d / "junk.json").string()}, err_file), kExitBadInput);
  EXPECT_NE(ReadText(d / "err").find("junk.json: format:"), std::string::npos) << ReadText(d / "err");
  EXPECT_EQ(compare({old.string(), same.string(), "--alpha", "-1"}), kExitBadInput);
  EXPECT_EQ(compare({old.string(), same.string(), "--alpha", "0"}, err_file), kExitBadInput);
  EXPECT_NE(ReadText(d / "err").find("--alpha 0: expected a significance level in (0, 1)"), std::string::npos)
      << ReadText(d / "err");
  // An output that cannot be written: the job summary on a full disk.
  EXPECT_EQ(compare({old.string(), same.string()}, {.env = {{"GITHUB_STEP_SUMMARY", "/dev/full"}}}), kExitFailed);
}

TEST(ExitCode, HelpDocumentsTheCodes) {
  const fs::path d = FreshDir("exit-help");
  for (const std::string sub : {"", "merge", "compare"}) {
    std::vector<std::string> args = {"robustness"};
    if (!sub.empty()) args.push_back(sub);
    args.push_back("--help");
    ASSERT_EQ(RunGaitgen(args, {.stdout_path = d / "help"}).exit_code, 0);
    const std::string help = ReadText(d / "help");
    EXPECT_NE(help.find("Exit codes"), std::string::npos) << sub;
    EXPECT_NE(help.find("130"), std::string::npos) << sub;
  }
}

TEST(ExitCode, InterruptedIsOneHundredTwentyEightPlusTheSignal) {
  EXPECT_EQ(InterruptedExitCode(2), 130);   // SIGINT
  EXPECT_EQ(InterruptedExitCode(15), 143);  // SIGTERM
}

}  // namespace
}  // namespace gaitgen::robustness
