// Numbers on the command line: seeds, --set values against the controller's range table, walk
// durations. Each bad value exits 2 before anything runs, naming the flag, the value and the range.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "spawn.hpp"

namespace gaitgen::testing {
namespace {

struct BadNumber {
  std::string name;
  std::vector<std::string> args;
  std::string must_mention;
};

class NumbersCli : public ::testing::TestWithParam<BadNumber> {};

TEST_P(NumbersCli, ExitsTwoNamingFlagValueAndRange) {
  if (!GAITGEN_CLI_HAS_WALK && GetParam().args.front() == "walk") GTEST_SKIP() << "this build has no world, so no walk";
  const ProgramResult r = RunGaitgen(GetParam().args);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(GetParam().must_mention), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("stod"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;  // nothing ran
}

INSTANTIATE_TEST_SUITE_P(
    Flags, NumbersCli,
    ::testing::Values(
        BadNumber{"SeedNegative", {"learn", "--seed", "-1"}, "--seed '-1': expected an integer in [0, 18446744073709551615]"},
        BadNumber{"SeedPaddedNegative", {"learn", "--seed", " -1"}, "--seed ' -1': expected an integer"},
        BadNumber{"SeedOverflow", {"learn", "--seed", "18446744073709551616"}, "--seed '18446744073709551616'"},
        BadNumber{"WalkSeedNegative", {"walk", "--seed", "-1"}, "--seed '-1'"},
        BadNumber{"ZetaZero",
                  {"learn", "--cpg", "vdp", "--set", "zeta=0"},
                  "--set zeta=0: 0 is out of range (expected zeta in (0, inf))"},
        BadNumber{"Tau1Negative",
                  {"learn", "--set", "tau1=-1"},
                  "--set tau1=-1: -1 is out of range (expected tau1 in (0, inf) time units)"},
        BadNumber{"PsiZero", {"learn", "--set", "psi=0"}, "expected psi in (0, inf)"},
        BadNumber{"WalkKappaSubnormal",
                  {"walk", "--set", "kappa=1e-320"},
                  "--set kappa=1e-320: value '1e-320' is too small or too large for a double; expected kappa in (0, inf)"},
        BadNumber{
            "WalkKappaOverflow", {"walk", "--set", "kappa=1e400"}, "--set kappa=1e400: value '1e400' is too small or too large"},
        BadNumber{"WalkZetaZero", {"walk", "--cpg", "vdp", "--set", "zeta=0"}, "expected zeta in (0, inf)"},
        BadNumber{
            "WalkDurationZeroSteps", {"walk", "--duration", "0.001"}, "--duration 0.001: expected a walking time in [0.005"},
        BadNumber{"WalkDurationOverflow", {"walk", "--duration", "1e300"}, "--duration 1e+300: expected a walking time"},
        BadNumber{
            "WalkDurationSubnormal", {"walk", "--duration", "1e-320"}, "--duration: value '1e-320' is too small or too large"}),
    [](const auto& test_info) { return test_info.param.name; });

TEST(NumbersCli, SlurmIndexBelowTheArraysMinimumIsBadInput) {
  const std::filesystem::path out = std::filesystem::temp_directory_path() / ("gaitgen-slurm-" + std::to_string(::getpid()));
  ProgramOptions options;
  options.env = {{"SLURM_ARRAY_TASK_ID", "0"}, {"SLURM_ARRAY_TASK_COUNT", "2"}, {"SLURM_ARRAY_TASK_MIN", "1"}};
  const ProgramResult r = RunGaitgen({"robustness", "--quiet", "--out", out.string()}, options);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("SLURM_ARRAY_TASK_ID 0 is below SLURM_ARRAY_TASK_MIN 1"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace gaitgen::testing
