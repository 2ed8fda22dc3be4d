// ci/robustness-gate end to end on a small suite run by real builds: a baseline taken from the
// unchanged gaitgen, the gate run again with the same build (must pass) and with
// gaitgen_recovery_regressed, the same program with a recovery regression compiled in (every
// event also cuts kappa and kappa_relative to a third and switches off period_jump and period_drift;
// tests/ci/CMakeLists.txt), which must fail.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "gaitgen/io/json.hpp"
#include "spawn.hpp"
#include "test_files.hpp"

namespace {

namespace fs = std::filesystem;

struct Result {
  int exit_code = -1;
  std::string output;
};

using gaitgen::testing::ReadText;

class RobustnessGate : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("gaitgen-robustness-gate-test-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  /// Runs the gate with `binary`, the test suite, a temporary baseline and then `args` (each one
  /// argument, no shell); its standard output and error go to DIR/gate.log.
  static Result Gate(const std::string& binary, const std::vector<std::string>& args) {
    const fs::path log = dir_ / "gate.log";
    std::vector<std::string> argv = {GAITGEN_ROBUSTNESS_GATE,
                                     "--gaitgen",
                                     binary,
                                     "--suite",
                                     std::string(GAITGEN_SOURCE_DIR) + "/tests/ci/data/robustness-gate-suite.yaml",
                                     "--baseline",
                                     (dir_ / "baseline.json").string(),
                                     "--out",
                                     (dir_ / "out").string(),
                                     "--jobs",
                                     "2"};
    argv.insert(argv.end(), args.begin(), args.end());
    const int code = gaitgen::testing::RunProgram(argv, {.stdout_path = log, .stderr_to_stdout = true}).exit_code;
    return {code, ReadText(log)};
  }
  /// The baseline from the unchanged build, once per process.
  static const Result& Update() {
    static const Result r = Gate(GAITGEN_BINARY, {"--update"});
    return r;
  }
  static inline fs::path dir_;
};

TEST_F(RobustnessGate, UpdateWritesTheComparablePartOfTheResults) {
  ASSERT_EQ(Update().exit_code, 0) << Update().output;
  const gaitgen::io::Json b = gaitgen::io::Json::parse(ReadText(dir_ / "baseline.json"));
  EXPECT_EQ(b["suite"]["name"], "gate-test");
  EXPECT_EQ(b["runs"].size(), 40u);
  EXPECT_FALSE(b.contains("execution"));  // jobs, wall times: not comparable
}

TEST_F(RobustnessGate, PassesOnTheUnchangedBuild) {
  ASSERT_EQ(Update().exit_code, 0) << Update().output;
  const Result r = Gate(GAITGEN_BINARY, {});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("**PASS: 0 regression(s)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("robustness-gate: PASS"), std::string::npos) << r.output;
}

TEST_F(RobustnessGate, FailsOnABuildThatRecoversWorse) {
  ASSERT_EQ(Update().exit_code, 0) << Update().output;
  const Result r = Gate(GAITGEN_REGRESSED_BINARY, {});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  // The rhythm-changing event re-converges much later; the gait switch (same rhythm) and the
  // start (before any event) are unchanged, so those are not flagged.
  EXPECT_NE(r.output.find("| matsuoka-tau-scaled | event 1: tau x 0.7 | re-convergence periods |"), std::string::npos)
      << r.output;
  EXPECT_EQ(
      r.output.find(
          "| matsuoka-tau-scaled | convergence | converged fraction | 20/20 (100%) | 20/20 (100%) | +0 pp | Δp = +0.00 | 1 | "
          "Fisher exact | REGRESSION"),
      std::string::npos);
  const std::string regressions =
      r.output.substr(r.output.find("## Regressions"), r.output.find("## Every measure") - r.output.find("## Regressions"));
  EXPECT_EQ(regressions.find("matsuoka-gait-switch"), std::string::npos) << regressions;
  EXPECT_NE(r.output.find("robustness-gate: FAILED: a regression against the baseline"), std::string::npos) << r.output;
  // The report of the comparison is kept for the CI artefacts.
  EXPECT_TRUE(fs::exists(dir_ / "out" / "compare" / "compare.html"));
}

TEST_F(RobustnessGate, ThresholdsAfterTheSeparatorGoToCompare) {
  ASSERT_EQ(Update().exit_code, 0) << Update().output;
  // A periods threshold above the regression (+195% measured): the verdict follows the threshold.
  const Result r = Gate(GAITGEN_REGRESSED_BINARY, {"--", "--periods-increase-pct", "1000"});
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

TEST_F(RobustnessGate, MissingBaselineOrBinaryIsASetupError) {
  Result r = Gate(GAITGEN_BINARY, {"--baseline", (dir_ / "none.json").string()});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--update"), std::string::npos) << r.output;
  r = Gate((dir_ / "no-gaitgen").string(), {});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--gaitgen"), std::string::npos) << r.output;
}

}  // namespace
