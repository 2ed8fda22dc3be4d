// Runs the robustness suite as a real Slurm job array (ci/slurm) when a single-node Slurm can be
// started here, and checks the merged shards equal the unsharded run.

#include <gtest/gtest.h>
#include <unistd.h>

#include "gaitgen/robustness/suite_runner.hpp"
#include "test_util.hpp"

namespace gaitgen::robustness {
namespace {

using namespace gaitgen::robustness::testing;

const char* kSuite = R"(suite: slurm
defaults: {cpg: matsuoka, duration: 150, thresholds: {min_converged_fraction: 0, min_reconverged_fraction: 0}}
scenarios:
  - {name: gait, seeds: [1, 2, 3], events: [{at: 80, gait: wave}]}
  - {name: vdp, cpg: vdp, seeds: [4, 5], events: [{at: 80, set: {zeta: 1}}]}
)";

TEST(Slurm, JobArrayShardsMergeToTheUnshardedRun) {
  if (geteuid() != 0) GTEST_SKIP() << "starting slurmctld/slurmd/munged needs root";
  if (FindOnPath("slurmctld").empty() || FindOnPath("sbatch").empty() || FindOnPath("munged").empty())
    GTEST_SKIP() << "slurm-wlm or munge is not installed";
  const fs::path d = FreshDir("slurm");
  const std::string src = GAITGEN_SOURCE_DIR;
  ProgramOptions start = ToLog(d / "start.log");
  start.env = {{"GAITGEN_SLURM_START_TIMEOUT", "90"}};
  const int up = RunProgram({"timeout", "120", src + "/ci/slurm/start-single-node.sh"}, start).exit_code;
  if (up != 0) GTEST_SKIP() << "a single-node Slurm could not be started here (exit " << up << "): " << ReadText(d / "start.log");

  WriteText(d / "suite.yaml", kSuite);
  ProgramOptions array = ToLog(d / "array.log");
  array.env = {{"GAITGEN", Gaitgen()},
               {"SUITE", (d / "suite.yaml").string()},
               {"OUT", (d / "array").string()},
               {"GAITGEN_SLURM_WAIT", "180"}};
  ASSERT_EQ(RunProgram({src + "/ci/slurm/run-array.sh"}, array).exit_code, 0) << ReadText(d / "array.log");
  for (int i = 0; i < 4; ++i) {
    const fs::path r = d / "array" / ("shard-" + std::to_string(i)) / "results.json";
    ASSERT_TRUE(fs::exists(r)) << r;
    const io::Json j = ReadJson(r);
    EXPECT_EQ(j["execution"]["shards"][0]["index"], i);
    EXPECT_EQ(j["execution"]["shards"][0]["count"], 4);
  }
  ASSERT_EQ(
      RunGaitgen({"robustness", "--quiet", "--suite", (d / "suite.yaml").string(), "--out", (d / "whole").string()}).exit_code,
      0);
  EXPECT_EQ(ComparableResults(ReadJson(d / "whole" / "results.json")),
            ComparableResults(ReadJson(d / "array" / "merged" / "results.json")));
}

}  // namespace
}  // namespace gaitgen::robustness
