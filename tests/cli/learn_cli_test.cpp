#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "spawn.hpp"

namespace gaitgen::testing {
namespace {

namespace fs = std::filesystem;

fs::path TempDir() {
  fs::path d = fs::temp_directory_path() / ("gaitgen-learn-" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

TEST(LearnCli, JsonHasTheDocumentedFieldsAndAConvergedResult) {
  const ProgramResult r = RunGaitgen({"learn", "--cpg", "matsuoka", "--gait", "transition", "--seed", "3", "--json", "-"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j["learned"]["a"].is_number());
  ASSERT_EQ(j["learned"]["phases"].size(), 6u);
  ASSERT_EQ(j["learned"]["centers"].size(), 6u);
  EXPECT_EQ(j["learned"]["centers"][0].size(), 4u);  // Matsuoka: D = 4
  EXPECT_EQ(j["learned"]["pivot"].size(), 4u);
  EXPECT_TRUE(j["learned"]["epsilon"].is_number());
  const double period = j["metrics"]["period_measured"];
  const double a = j["learned"]["a"];
  EXPECT_NEAR(a * period, 1.0, 0.01);
  EXPECT_LT(j["metrics"]["order_error"].get<double>(), 1e-3);
  EXPECT_LT(j["metrics"]["timing_error"].get<double>(), 0.25);
  EXPECT_GT(j["metrics"]["min_peak_activation"].get<double>(), 0.5);
  EXPECT_EQ(j["config"]["gait"], "transition");
  EXPECT_NE(r.err.find("learned a"), std::string::npos);  // the summary moved to stderr
}

TEST(LearnCli, ZetaReachesTheVanDerPolOscillator) {
  const ProgramResult r = RunGaitgen({"learn", "--cpg", "vdp", "--zeta", "1", "--json", "-"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["config"]["cpg_params"]["zeta"], 1.0);
  EXPECT_LT(j["metrics"]["period_measured"].get<double>(), 7.0);  // ζ = 1 is the faster rhythm
}

TEST(LearnCli, PaperPresetAndOrderingAreRecorded) {
  const ProgramResult r = RunGaitgen({"learn", "--preset", "paper", "--json", "-"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["config"]["ordering"], "paper");
  EXPECT_EQ(j["config"]["kappa"], 0.02);
  EXPECT_GT(j["metrics"]["order_error"].get<double>(), 0.1);  // eq. 3 as printed does not order
}

TEST(LearnCli, IsaIsRecordedAndEveryPathLearnsTheSameToRounding) {
  const ProgramResult generic = RunGaitgen({"learn", "--isa", "generic", "--seed", "5", "--json", "-"});
  ASSERT_EQ(generic.exit_code, 0) << generic.err;
  const auto g = nlohmann::json::parse(generic.out);
  EXPECT_EQ(g["isa"], "generic");
  for (const char* isa : {"best", "avx2", "avx512"}) {
    const ProgramResult r = RunGaitgen({"learn", "--isa", isa, "--seed", "5", "--json", "-"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_TRUE(j["isa"] == "generic" || j["isa"] == "avx2" || j["isa"] == "avx512") << j["isa"];
    EXPECT_NEAR(j["learned"]["a"].get<double>(), g["learned"]["a"].get<double>(), 1e-9) << isa;
    EXPECT_EQ(j["learned"]["pulses"], g["learned"]["pulses"]) << isa;
  }
}

TEST(LearnCli, TraceIsACsvWithOneRowPerStep) {
  const fs::path trace = TempDir() / "trace.csv";
  const ProgramResult r = RunGaitgen({"learn", "--iterations", "500", "--trace", trace.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(trace);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("step,t,a,s,epsilon,p_sig,phase_estimate,phi1", 0), 0u) << header;
  int rows = 0;
  for (std::string line; std::getline(in, line);) ++rows;
  EXPECT_EQ(rows, 500);
  fs::remove_all(trace.parent_path());
}

struct BadInput {
  std::string name;
  std::vector<std::string> args;
  std::string must_mention;  // the flag and the value
  friend void PrintTo(const BadInput& b, std::ostream* os) {
    *os << "learn";
    for (const std::string& a : b.args) *os << " " << a;
  }
};

class LearnCliBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(LearnCliBadInput, ExitsTwoNamingFlagAndValueAndWritesNothing) {
  const fs::path out = TempDir() / "never.json";
  std::vector<std::string> args = {"learn"};
  args.insert(args.end(), GetParam().args.begin(), GetParam().args.end());
  args.insert(args.end(), {"--json", out.string()});
  const ProgramResult r = RunGaitgen(args);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(GetParam().must_mention), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(out.parent_path());
}

INSTANTIATE_TEST_SUITE_P(Flags, LearnCliBadInput,
                         ::testing::Values(BadInput{"UnknownCpg", {"--cpg", "hopf"}, "--cpg 'hopf'"},
                                           BadInput{"UnknownGait", {"--gait", "gallop"}, "--gait 'gallop'"},
                                           BadInput{"UnknownOrdering", {"--ordering", "crooked"}, "--ordering 'crooked'"},
                                           BadInput{"ZeroDt", {"--dt", "0"}, "--dt: value '0'"},
                                           BadInput{"NanDt", {"--dt", "nan"}, "--dt: value 'nan'"},
                                           BadInput{"NegativeIterations", {"--iterations", "-5"}, "--iterations"},
                                           BadInput{"ZetaWithoutVdp", {"--zeta", "2"}, "--zeta 2"},
                                           BadInput{"SetWithoutValue", {"--set", "kappa"}, "--set 'kappa'"},
                                           BadInput{"SetUnknownName", {"--set", "nosuch=1"}, "unknown parameter 'nosuch'"},
                                           BadInput{"SetNonNumber", {"--set", "kappa=abc"}, "value 'abc'"},
                                           BadInput{"UnknownPreset", {"--preset", "fast"}, "--preset 'fast'"},
                                           BadInput{"UnknownIsa", {"--isa", "avx3"}, "--isa: avx3 not in"}),
                         [](const auto& test_info) { return test_info.param.name; });

TEST(LearnCli, UnwritableJsonPathFailsWithItsName) {
  const ProgramResult r = RunGaitgen({"learn", "--iterations", "10", "--json", "/nonexistent-dir/x.json"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("/nonexistent-dir/x.json"), std::string::npos) << r.err;
}

// One random start of the suite reproduces from the command line: the suite's run of a scenario
// with random_cpg_state and learn --random-cpg-state with the same seed and step count end with
// the same learned a, bit for bit; without the flag learn starts elsewhere.
TEST(LearnCli, RandomCpgStateReproducesTheSuitesRun) {
  const fs::path dir = TempDir() / "random-cpg-state";
  fs::create_directories(dir);
  const fs::path suite = dir / "suite.yaml";
  std::ofstream(suite) << "suite: one\nscenarios:\n  - name: one\n    cpg: matsuoka\n    gait: transition\n"
                          "    duration: 20\n    seeds: {first: 106, count: 1}\n    random_cpg_state: 0.5\n";
  const fs::path out = dir / "out";
  fs::remove_all(out);
  const ProgramResult suite_run = RunGaitgen({"robustness", "--suite", suite.string(), "--out", out.string()});
  ASSERT_NE(suite_run.exit_code, 2) << suite_run.err;  // the run's verdict does not matter here
  std::ifstream results(out / "results.json");
  const auto j = nlohmann::json::parse(results);
  const double suite_a = j["runs"][0]["final"]["a"];

  const std::vector<std::string> learn = {"learn", "--cpg",        "matsuoka", "--gait", "transition", "--seed",
                                          "106",   "--iterations", "2000",     "--json", "-"};
  std::vector<std::string> kicked_args = learn;
  kicked_args.insert(kicked_args.end(), {"--random-cpg-state", "0.5"});
  const ProgramResult kicked = RunGaitgen(kicked_args);
  ASSERT_EQ(kicked.exit_code, 0) << kicked.err;
  const auto k = nlohmann::json::parse(kicked.out);
  EXPECT_EQ(k["learned"]["a"].get<double>(), suite_a);
  EXPECT_EQ(k["random_cpg_state"], 0.5);
  EXPECT_NE(kicked.err.find("random CPG state"), std::string::npos) << kicked.err;
  const ProgramResult fixed = RunGaitgen(learn);
  ASSERT_EQ(fixed.exit_code, 0) << fixed.err;
  EXPECT_NE(nlohmann::json::parse(fixed.out)["learned"]["a"].get<double>(), suite_a);
  fs::remove_all(dir);
}

TEST(LearnCli, RandomCpgStateMustBeAFiniteNonNegativeNumber) {
  // 1e308 passed "finite >= 0" and started the CPG at infinity (DIVERGED, every output NaN): the
  // bound is io::kMaxRandomCpgState = 1e6, the one the suite and Python check too.
  for (const char* bad : {"-1", "nan", "inf", "x", "1e308", "1000001"}) {
    const ProgramResult r = RunGaitgen({"learn", "--random-cpg-state", bad});
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_NE(r.err.find("--random-cpg-state"), std::string::npos) << r.err;
  }
  EXPECT_EQ(RunGaitgen({"learn", "--random-cpg-state", "1e6", "--iterations", "10"}).exit_code, 0);
}

}  // namespace
}  // namespace gaitgen::testing
