// ci/perf-gate end to end: baselines written from the unchanged workload binary, then the gate run
// against the same binary (must pass) and against one with a regression compiled in (must fail).
// Only the learn-matsuoka workload, to keep the test fast (valgrind runs it in about a second).

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "spawn.hpp"

namespace {

namespace fs = std::filesystem;
using Args = std::vector<std::string>;

/// The workload every test runs.
constexpr const char* kWorkload = "learn-matsuoka";

struct RunResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

/// Runs ci/perf-gate with `args` (each one argument, no shell); its exit code and combined output.
RunResult RunGate(const Args& args) {
  Args argv = {GAITGEN_PERF_GATE};
  argv.insert(argv.end(), args.begin(), args.end());
  const gaitgen::testing::ProgramResult r = gaitgen::testing::RunProgram(argv, {.stderr_to_stdout = true});
  return {r.exit_code, r.out};
}

/// `a` followed by `b`.
Args operator+(Args a, const Args& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

bool HaveValgrind() {
  return gaitgen::testing::RunProgram({"valgrind", "--version"}, {.stdout_path = "/dev/null", .stderr_to_stdout = true})
             .exit_code == 0;
}

class PerfGateTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("gaitgen-perf-gate-test-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    baselines_ = (dir_ / "baselines.json").string();
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  void SetUp() override {
    if (!HaveValgrind()) GTEST_SKIP() << "valgrind not installed (Debian package valgrind)";
  }
  /// Flags every run shares: this build, a temporary baseline file, one workload, no benchmarks.
  static Args Common() {
    return {"--build-dir", GAITGEN_BUILD_DIR,
            "--baselines", baselines_,
            "--workloads", kWorkload,
            "--no-bench",  "--allow-non-release",
            "--history",   (dir_ / "history").string(),
            "--out",       (dir_ / "gate").string(),
            "--json",      (dir_ / "gate.json").string()};
  }
  static inline fs::path dir_;
  static inline std::string baselines_;
  /// Writes the baselines from the unchanged binary, once per process, for the tests that need them.
  static const RunResult& Update() {
    static const RunResult r = RunGate(Common() + Args{"--workload-binary", GAITGEN_PERF_WORKLOAD, "--update"});
    return r;
  }
};

TEST_F(PerfGateTest, UpdateWritesTheBaseline) {
  ASSERT_EQ(Update().exit_code, 0) << Update().output;
  std::ifstream in(baselines_);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find(std::string("\"") + kWorkload + "\""), std::string::npos) << text;
  EXPECT_NE(text.find("\"instructions\""), std::string::npos) << text;
}

TEST_F(PerfGateTest, PassesOnTheUnchangedBuild) {
  ASSERT_EQ(Update().exit_code, 0) << Update().output;
  const RunResult r = RunGate(Common() + Args{"--workload-binary", GAITGEN_PERF_WORKLOAD});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("perf-gate: PASS"), std::string::npos) << r.output;
  // The table: header, then the workload with a zero change (instruction counts are exact).
  EXPECT_NE(r.output.find("workload"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("baseline"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("+0.00%"), std::string::npos) << r.output;
}

TEST_F(PerfGateTest, FailsOnAnInjectedSlowdown) {
  ASSERT_EQ(Update().exit_code, 0) << Update().output;
  const RunResult r = RunGate(Common() + Args{"--workload-binary", GAITGEN_PERF_WORKLOAD_SLOWED});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("perf-gate: FAIL " + std::string(kWorkload)), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("perf-gate: FAILED"), std::string::npos) << r.output;
}

std::string ReadAll(const fs::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST_F(PerfGateTest, AFailureKeepsTheProfilesAndNamesTheFunctionsThatGrew) {
  ASSERT_EQ(Update().exit_code, 0) << Update().output;
  const RunResult r =
      RunGate(Common() + Args{"--workload-binary", GAITGEN_PERF_WORKLOAD_SLOWED, "--reference-binary", GAITGEN_PERF_WORKLOAD});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("functions whose counts grew most"), std::string::npos) << r.output;
  // The injected regression is a full Snapshot of the controller per step: that function grew.
  const auto table = r.output.find("functions whose counts grew most");
  EXPECT_NE(r.output.find("Snapshot", table), std::string::npos) << r.output;
  const fs::path profiles = dir_ / "gate" / "callgrind";
  EXPECT_TRUE(fs::exists(profiles / (std::string(kWorkload) + ".now.callgrind.out")));
  EXPECT_TRUE(fs::exists(profiles / (std::string(kWorkload) + ".reference.callgrind.out")));
  // The table as JSON: the verdict, the workload's counts and the grown functions.
  const std::string json = ReadAll(dir_ / "gate.json");
  EXPECT_NE(json.find("\"verdict\": \"fail\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"workload\": \"" + std::string(kWorkload) + "\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"grown_functions\""), std::string::npos) << json;
}

TEST_F(PerfGateTest, APassWritesTheJsonTableAndKeepsTheProfileAsTheNextReference) {
  ASSERT_EQ(Update().exit_code, 0) << Update().output;
  const RunResult r = RunGate(Common() + Args{"--workload-binary", GAITGEN_PERF_WORKLOAD});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string json = ReadAll(dir_ / "gate.json");
  EXPECT_NE(json.find("\"verdict\": \"pass\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"change_pct\": 0.0"), std::string::npos) << json;
  EXPECT_TRUE(fs::exists(dir_ / "history" / "callgrind" / (std::string(kWorkload) + ".callgrind.out")));
}

TEST_F(PerfGateTest, AThresholdAboveTheSlowdownPasses) {
  // The same regression measured against a threshold larger than it: the verdict follows the
  // threshold, so the failure above is the comparison's, not an error of running.
  ASSERT_EQ(Update().exit_code, 0) << Update().output;
  const RunResult r = RunGate(Common() + Args{"--threshold", "99.9", "--workload-binary", GAITGEN_PERF_WORKLOAD_SLOWED});
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

TEST_F(PerfGateTest, BadInputIsAUsageError) {
  RunResult r = RunGate(Common() + Args{"--threshold", "-1"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--threshold -1"), std::string::npos) << r.output;

  r = RunGate({"--build-dir", (dir_ / "no-such-build").string(), "--no-bench"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--build-dir"), std::string::npos) << r.output;

  r = RunGate(
      {"--build-dir", GAITGEN_BUILD_DIR, "--allow-non-release", "--no-bench", "--baselines", (dir_ / "missing.json").string()});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--update"), std::string::npos) << r.output;

  r = RunGate(Common() + Args{"--workloads", "no-such-workload"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("no-such-workload"), std::string::npos) << r.output;
}

}  // namespace
