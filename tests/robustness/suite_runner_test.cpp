#include "gaitgen/core/simd.hpp"
#include "gaitgen/robustness/suite_runner.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

#include "test_util.hpp"

namespace gaitgen::robustness {
namespace {

using namespace gaitgen::robustness::testing;

/// A small suite: three scenarios, 7 runs, two traced, with events of several kinds.
const char* kSmallSuite = R"(suite: small
defaults: {duration: 120, thresholds: {min_converged_fraction: 0, min_reconverged_fraction: 0}}
scenarios:
  - name: vdp
    cpg: vdp
    seeds: [1, 2, 3]
    events: [{at: 60, set: {zeta: 1}}]
  - name: switch
    cpg: matsuoka
    seeds: [4, 5]
    events: [{at: 50, switch_cpg: coupled-matsuoka}, {at: 90, kick: {magnitude: 0.4}}]
  - name: noise
    cpg: matsuoka
    gait: wave
    seeds: [6, 7]
    traced_seeds: 0
    events: [{at: 70, noise: {sigma: 0.05}}]
)";

TEST(ParseShard, AcceptsIOverNAndRejectsTheRest) {
  const Shard s = ParseShard("2/5");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 5);
  for (const char* bad : {"5/5", "1", "a/2", "-1/3", "1/0", "1/2/3", ""}) EXPECT_THROW(ParseShard(bad), std::invalid_argument) << bad;
}

class ShardEnvironment : public ::testing::Test {
 protected:
  void SetUp() override { Clear(); }
  void TearDown() override { Clear(); }
  static void Clear() {
    for (const char* v : {"SLURM_ARRAY_TASK_ID", "SLURM_ARRAY_TASK_COUNT", "SLURM_ARRAY_TASK_MIN", "JOB_COMPLETION_INDEX", "GAITGEN_SHARD_COUNT"})
      unsetenv(v);
  }
};

TEST_F(ShardEnvironment, NoneSetMeansNoShard) { EXPECT_FALSE(ShardFromEnvironment().has_value()); }

TEST_F(ShardEnvironment, SlurmArray) {
  setenv("SLURM_ARRAY_TASK_ID", "3", 1);
  setenv("SLURM_ARRAY_TASK_COUNT", "4", 1);
  const auto s = ShardFromEnvironment();
  ASSERT_TRUE(s);
  EXPECT_EQ(s->index, 3);
  EXPECT_EQ(s->count, 4);
  setenv("SLURM_ARRAY_TASK_MIN", "1", 1);  // an array 1-4 is shards 0..3
  EXPECT_EQ(ShardFromEnvironment()->index, 2);
  setenv("SLURM_ARRAY_TASK_ID", "9", 1);
  EXPECT_THROW(ShardFromEnvironment(), std::invalid_argument);
}

TEST_F(ShardEnvironment, KubernetesIndexedJobNeedsACount) {
  setenv("JOB_COMPLETION_INDEX", "1", 1);
  EXPECT_THROW(ShardFromEnvironment(), std::invalid_argument);
  setenv("GAITGEN_SHARD_COUNT", "3", 1);
  const auto s = ShardFromEnvironment();
  ASSERT_TRUE(s);
  EXPECT_EQ(s->index, 1);
  EXPECT_EQ(s->count, 3);
}

TEST(PlanRuns, IndexesScenarioThenSeedAndTracesTheFirstSeeds) {
  const Suite suite = ParseSuite(kSmallSuite, "small.yaml");
  const auto runs = PlanRuns(suite);
  ASSERT_EQ(runs.size(), 7u);
  for (std::size_t i = 0; i < runs.size(); ++i) EXPECT_EQ(runs[i].index, static_cast<int>(i));
  EXPECT_EQ(runs[3].scenario, 1);
  EXPECT_EQ(runs[3].seed, 4u);
  EXPECT_TRUE(runs[0].traced);
  EXPECT_FALSE(runs[1].traced);
  EXPECT_FALSE(runs[5].traced);
}

TEST(ShardedRun, MergedShardsEqualTheUnshardedRunExactly) {
  const fs::path d = FreshDir("sharded");
  WriteText(d / "small.yaml", kSmallSuite);
  const std::string g = Gaitgen();
  ASSERT_EQ(Shell(g + " robustness --quiet --suite " + (d / "small.yaml").string() + " --out " + (d / "whole").string() + " --jobs 2"), 0);
  // Three shards, each its own process, started together; then merged.
  std::string cmd;
  for (int i = 0; i < 3; ++i)
    cmd += g + " robustness --quiet --suite " + (d / "small.yaml").string() + " --out " + (d / ("s" + std::to_string(i))).string() +
           " --shard " + std::to_string(i) + "/3 & ";
  ASSERT_EQ(Shell(cmd + "wait"), 0);
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(fs::exists(d / ("s" + std::to_string(i)) / "results.json")) << i;
  ASSERT_EQ(Shell(g + " robustness merge " + (d / "s2").string() + " " + (d / "s0").string() + " " + (d / "s1").string() + " --out " +
                  (d / "merged").string() + " > /dev/null"),
            0);
  const io::Json whole = ReadJson(d / "whole" / "results.json");
  const io::Json merged = ReadJson(d / "merged" / "results.json");
  EXPECT_EQ(whole["runs"].size(), 7u);
  EXPECT_EQ(ComparableResults(whole), ComparableResults(merged));
  EXPECT_EQ(merged["execution"]["shards"].size(), 3u);
  EXPECT_EQ(merged["execution"]["isa"], whole["execution"]["isa"]);
  // The traces (and so the plots) agree too.
  for (const auto& r : whole["runs"]) {
    const std::string t = r["trace"];
    if (t.empty()) continue;
    EXPECT_EQ(ReadText(d / "whole" / t), ReadText(d / "merged" / t)) << t;
  }
  EXPECT_EQ(ReadText(d / "whole" / "summary.md").substr(0, 40), ReadText(d / "merged" / "summary.md").substr(0, 40));
}

TEST(ShardedRun, MergedShardsSayWhetherTheyRanOnOneInstructionSet) {
  const fs::path d = FreshDir("isa");
  WriteText(d / "small.yaml", kSmallSuite);
  const std::string g = Gaitgen();
  for (int i = 0; i < 2; ++i)
    ASSERT_EQ(Shell(g + " robustness --quiet --suite " + (d / "small.yaml").string() + " --out " +
                    (d / ("s" + std::to_string(i))).string() + " --shard " + std::to_string(i) + "/2" +
                    (i == 0 ? " --isa generic" : "")),
              0);
  EXPECT_EQ(ReadJson(d / "s0" / "results.json")["execution"]["isa"], "generic");
  ASSERT_EQ(Shell(g + " robustness merge " + (d / "s0").string() + " " + (d / "s1").string() + " --out " + (d / "m").string() +
                  " > /dev/null"),
            0);
  const bool one_isa = BestSimdIsa() == SimdIsa::kGeneric;
  EXPECT_EQ(ReadJson(d / "m" / "results.json")["execution"]["isa"], one_isa ? "generic" : "mixed");
}

TEST(ShardedRun, ShardComesFromTheSlurmEnvironment) {
  const fs::path d = FreshDir("slurm-env");
  WriteText(d / "small.yaml", kSmallSuite);
  ASSERT_EQ(Shell("SLURM_ARRAY_TASK_ID=1 SLURM_ARRAY_TASK_COUNT=2 " + Gaitgen() + " robustness --quiet --suite " +
                  (d / "small.yaml").string() + " --out " + (d / "o").string()),
            0);
  const io::Json j = ReadJson(d / "o" / "results.json");
  EXPECT_EQ(j["execution"]["shards"][0]["index"], 1);
  EXPECT_EQ(j["execution"]["shards"][0]["count"], 2);
  ASSERT_EQ(j["runs"].size(), 3u);  // runs 1, 3, 5
  for (const auto& r : j["runs"]) EXPECT_EQ(r["index"].get<int>() % 2, 1);
}

TEST(ShardedRun, MergeRefusesMissingRuns) {
  const fs::path d = FreshDir("merge-missing");
  WriteText(d / "small.yaml", kSmallSuite);
  ASSERT_EQ(Shell(Gaitgen() + " robustness --quiet --suite " + (d / "small.yaml").string() + " --out " + (d / "s0").string() +
                  " --shard 0/2"),
            0);
  EXPECT_NE(Shell(Gaitgen() + " robustness merge " + (d / "s0").string() + " --out " + (d / "m").string() + " 2> " +
                  (d / "err").string()),
            0);
  EXPECT_NE(ReadText(d / "err").find("runs are missing"), std::string::npos) << ReadText(d / "err");
  EXPECT_FALSE(fs::exists(d / "m" / "results.json"));
}

TEST(RunSuite, CrashesAndHangsBecomeFailedRunsAndTheSuiteGoesOn) {
  const fs::path d = FreshDir("faults");
  const Suite suite = ParseSuite(R"(suite: faults
defaults: {cpg: matsuoka, duration: 60, traced_seeds: 0}
scenarios:
  - {name: segv, events: [{at: 10, fault: segv}]}
  - {name: abort, events: [{at: 10, fault: abort}]}
  - {name: hang, events: [{at: 10, fault: hang}]}
  - {name: fine, seeds: [1, 2]}
)",
                                 "faults.yaml");
  RunnerOptions o;
  o.out = d;
  o.jobs = 2;
  o.time_limit_s = 3.0;
  const io::Json j = RunSuite(suite, o);
  ASSERT_EQ(j["runs"].size(), 5u);
  EXPECT_EQ(j["runs"][0]["status"], "failed");
  EXPECT_NE(j["runs"][0]["reason"].get<std::string>().find("signal 11"), std::string::npos) << j["runs"][0]["reason"];
  EXPECT_NE(j["runs"][1]["reason"].get<std::string>().find("signal 6"), std::string::npos) << j["runs"][1]["reason"];
  EXPECT_NE(j["runs"][2]["reason"].get<std::string>().find("timeout"), std::string::npos) << j["runs"][2]["reason"];
  EXPECT_EQ(j["runs"][3]["status"], "ok");
  EXPECT_EQ(j["runs"][4]["status"], "ok");
  EXPECT_TRUE(fs::exists(d / "report.html"));
  EXPECT_NE(ReadText(d / "summary.md").find("timeout"), std::string::npos);
}

TEST(RunSuite, ResultsDoNotDependOnJobs) {
  const Suite suite = ParseSuite(kSmallSuite, "small.yaml");
  RunnerOptions one;
  one.out = FreshDir("jobs1");
  RunnerOptions two = one;
  two.out = FreshDir("jobs2");
  two.jobs = 2;
  EXPECT_EQ(ComparableResults(RunSuite(suite, one)), ComparableResults(RunSuite(suite, two)));
}

TEST(Cli, BadSuiteFileExitsNonZeroNamingLineAndFieldAndWritesNothing) {
  const fs::path d = FreshDir("bad-cli");
  WriteText(d / "bad.yaml", "suite: x\nscenarios:\n  - name: a\n    cpg: vdp\n    duration: 100\n    events:\n      - {at: 700, set: {zeta: 1}}\n");
  const int rc = Shell(Gaitgen() + " robustness --suite " + (d / "bad.yaml").string() + " --out " + (d / "out").string() + " 2> " +
                       (d / "err").string());
  EXPECT_EQ(rc, 2);
  const std::string err = ReadText(d / "err");
  EXPECT_NE(err.find("bad.yaml:7: scenarios[0](a).events[0].at: 700 is outside the run"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(d / "out"));
}

TEST(ShardedRun, MergeRefusesShardsOfDifferentSuites) {
  const fs::path d = FreshDir("merge-different");
  WriteText(d / "a.yaml", "suite: a\nscenarios:\n  - {name: x, cpg: vdp, duration: 30, seeds: [1, 2]}\n");
  WriteText(d / "b.yaml", "suite: a\nscenarios:\n  - {name: x, cpg: vdp, duration: 31, seeds: [1, 2]}\n");
  const std::string g = Gaitgen() + " robustness --quiet --suite ";
  ASSERT_EQ(Shell(g + (d / "a.yaml").string() + " --out " + (d / "s0").string() + " --shard 0/2"), 0);
  ASSERT_EQ(Shell(g + (d / "b.yaml").string() + " --out " + (d / "s1").string() + " --shard 1/2"), 0);
  EXPECT_EQ(Shell(Gaitgen() + " robustness merge " + (d / "s0").string() + " " + (d / "s1").string() + " --out " + (d / "m").string() +
                  " 2> " + (d / "err").string()),
            1);
  EXPECT_NE(ReadText(d / "err").find("different suite"), std::string::npos) << ReadText(d / "err");
  EXPECT_FALSE(fs::exists(d / "m" / "results.json"));
}

TEST(Cli, ProgressOnlyOnATerminal) {
  const fs::path d = FreshDir("progress");
  WriteText(d / "s.yaml", "suite: p\nscenarios:\n  - {name: x, cpg: matsuoka, duration: 30, seeds: [1, 2, 3], thresholds: {min_converged_fraction: 0}}\n");
  const std::string run = Gaitgen() + " robustness --suite " + (d / "s.yaml").string() + " --out " + (d / "o").string();
  // Not a terminal: no progress lines on stderr.
  ASSERT_EQ(Shell(run + " > /dev/null 2> " + (d / "plain.err").string()), 0);
  EXPECT_EQ(ReadText(d / "plain.err").find("runs done"), std::string::npos) << ReadText(d / "plain.err");
  if (Shell("command -v script > /dev/null") != 0) GTEST_SKIP() << "util-linux 'script' (a pseudo-terminal) is not installed";
  // On a pseudo-terminal: runs done, failing and time left; --quiet silences it.
  ASSERT_EQ(Shell("script -qec '" + run + "' /dev/null > " + (d / "tty.out").string()), 0);
  const std::string tty = ReadText(d / "tty.out");
  EXPECT_NE(tty.find("3/3 runs done, 0 failing"), std::string::npos) << tty;
  EXPECT_NE(tty.find("s left"), std::string::npos) << tty;
  ASSERT_EQ(Shell("script -qec '" + run + " --quiet' /dev/null > " + (d / "quiet.out").string()), 0);
  EXPECT_EQ(ReadText(d / "quiet.out").find("runs done"), std::string::npos);
}

TEST(Cli, BadShardFlagIsAUsageError) {
  const fs::path d = FreshDir("bad-shard");
  EXPECT_EQ(Shell(Gaitgen() + " robustness --shard 4/4 --out " + (d / "o").string() + " 2> " + (d / "err").string()), 2);
  EXPECT_NE(ReadText(d / "err").find("--shard"), std::string::npos);
  EXPECT_FALSE(fs::exists(d / "o"));
}

}  // namespace
}  // namespace gaitgen::robustness
