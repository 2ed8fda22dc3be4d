#include "gaitgen/robustness/suite_runner.hpp"
#include "gaitgen/core/simd.hpp"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <functional>
#include <thread>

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
  for (const char* bad : {"5/5", "1", "a/2", "-1/3", "1/0", "1/2/3", ""})
    EXPECT_THROW(ParseShard(bad), std::invalid_argument) << bad;
}

class ShardEnvironment : public ::testing::Test {
 protected:
  void SetUp() override { Clear(); }
  void TearDown() override { Clear(); }
  static void Clear() {
    for (const char* v :
         {"SLURM_ARRAY_TASK_ID", "SLURM_ARRAY_TASK_COUNT", "SLURM_ARRAY_TASK_MIN", "JOB_COMPLETION_INDEX", "GAITGEN_SHARD_COUNT"})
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
  ASSERT_EQ(RunGaitgen(
                {"robustness", "--quiet", "--suite", (d / "small.yaml").string(), "--out", (d / "whole").string(), "--jobs", "2"})
                .exit_code,
            0);
  // Three shards, each its own process, started together; then merged.
  std::vector<Process> shards;
  for (int i = 0; i < 3; ++i)
    shards.push_back(StartGaitgen({"robustness", "--quiet", "--suite", (d / "small.yaml").string(), "--out",
                                   (d / ("s" + std::to_string(i))).string(), "--shard", std::to_string(i) + "/3"}));
  for (int i = 0; i < 3; ++i) ASSERT_EQ(shards[i].Wait().exit_code, 0) << i;
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(fs::exists(d / ("s" + std::to_string(i)) / "results.json")) << i;
  ASSERT_EQ(RunGaitgen({"robustness", "merge", (d / "s2").string(), (d / "s0").string(), (d / "s1").string(), "--out",
                        (d / "merged").string()})
                .exit_code,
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
  for (int i = 0; i < 2; ++i) {
    std::vector<std::string> args = {"robustness", "--quiet",
                                     "--suite",    (d / "small.yaml").string(),
                                     "--out",      (d / ("s" + std::to_string(i))).string(),
                                     "--shard",    std::to_string(i) + "/2"};
    if (i == 0) args.insert(args.end(), {"--isa", "generic"});
    ASSERT_EQ(RunGaitgen(args).exit_code, 0);
  }
  EXPECT_EQ(ReadJson(d / "s0" / "results.json")["execution"]["isa"], "generic");
  ASSERT_EQ(RunGaitgen({"robustness", "merge", (d / "s0").string(), (d / "s1").string(), "--out", (d / "m").string()}).exit_code,
            0);
  const bool one_isa = BestSimdIsa() == SimdIsa::kGeneric;
  EXPECT_EQ(ReadJson(d / "m" / "results.json")["execution"]["isa"], one_isa ? "generic" : "mixed");
}

TEST(ShardedRun, ShardComesFromTheSlurmEnvironment) {
  const fs::path d = FreshDir("slurm-env");
  WriteText(d / "small.yaml", kSmallSuite);
  ASSERT_EQ(RunGaitgen({"robustness", "--quiet", "--suite", (d / "small.yaml").string(), "--out", (d / "o").string()},
                       {.env = {{"SLURM_ARRAY_TASK_ID", "1"}, {"SLURM_ARRAY_TASK_COUNT", "2"}}})
                .exit_code,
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
  ASSERT_EQ(RunGaitgen(
                {"robustness", "--quiet", "--suite", (d / "small.yaml").string(), "--out", (d / "s0").string(), "--shard", "0/2"})
                .exit_code,
            0);
  EXPECT_NE(
      RunGaitgen({"robustness", "merge", (d / "s0").string(), "--out", (d / "m").string()}, {.stderr_path = d / "err"}).exit_code,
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
  WriteText(
      d / "bad.yaml",
      "suite: x\nscenarios:\n  - name: a\n    cpg: vdp\n    duration: 100\n    events:\n      - {at: 700, set: {zeta: 1}}\n");
  const int rc =
      RunGaitgen({"robustness", "--suite", (d / "bad.yaml").string(), "--out", (d / "out").string()}, {.stderr_path = d / "err"})
          .exit_code;
  EXPECT_EQ(rc, 2);
  const std::string err = ReadText(d / "err");
  EXPECT_NE(err.find("bad.yaml:7: scenarios[0](a).events[0].at: 700 is outside the run"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(d / "out"));
}

TEST(ShardedRun, MergeRefusesShardsOfDifferentSuites) {
  const fs::path d = FreshDir("merge-different");
  WriteText(d / "a.yaml", "suite: a\nscenarios:\n  - {name: x, cpg: vdp, duration: 30, seeds: [1, 2]}\n");
  WriteText(d / "b.yaml", "suite: a\nscenarios:\n  - {name: x, cpg: vdp, duration: 31, seeds: [1, 2]}\n");
  ASSERT_EQ(
      RunGaitgen({"robustness", "--quiet", "--suite", (d / "a.yaml").string(), "--out", (d / "s0").string(), "--shard", "0/2"})
          .exit_code,
      0);
  ASSERT_EQ(
      RunGaitgen({"robustness", "--quiet", "--suite", (d / "b.yaml").string(), "--out", (d / "s1").string(), "--shard", "1/2"})
          .exit_code,
      0);
  EXPECT_EQ(RunGaitgen({"robustness", "merge", (d / "s0").string(), (d / "s1").string(), "--out", (d / "m").string()},
                       {.stderr_path = d / "err"})
                .exit_code,
            2);  // bad input
  // The message names the field and both values.
  EXPECT_NE(ReadText(d / "err").find("comes from a different suite: suite.scenarios 'x': duration is 31.0 here, 30.0 in"),
            std::string::npos)
      << ReadText(d / "err");
  EXPECT_FALSE(fs::exists(d / "m" / "results.json"));
}

/// The same suite is the same scenarios, however they were chosen (review: merge refused shards
/// of `--only 'g.*'` and `--only g.a --only g.b`, and a suite file that differed by a comment).
TEST(ShardedRun, ShardsOfTheSameScenariosMergeWhateverPatternsChoseThem) {
  const fs::path d = FreshDir("merge-same-part");
  const std::string scenarios =
      "defaults: {thresholds: {min_converged_fraction: 0}}\nscenarios:\n  - {name: g, cpg: vdp, duration: 30, seeds: [1, 2], "
      "traced_seeds: 0, variants: [plain, paper]}\n"
      "  - {name: other, cpg: vdp, duration: 30, seeds: [1]}\n";
  WriteText(d / "a.yaml", "suite: a\n" + scenarios);
  WriteText(d / "b.yaml", "suite: a\n# a comment moves every line\n" + scenarios);
  ASSERT_EQ(RunGaitgen({"robustness", "--quiet", "--suite", (d / "a.yaml").string(), "--out", (d / "s0").string(), "--shard",
                        "0/2", "--only", "g.*"})
                .exit_code,
            0);
  ASSERT_EQ(RunGaitgen({"robustness", "--quiet", "--suite", (d / "b.yaml").string(), "--out", (d / "s1").string(), "--shard",
                        "1/2", "--only", "g.paper", "--only", "g.plain"})
                .exit_code,
            0);
  const gaitgen::testing::ProgramResult merged =
      RunGaitgen({"robustness", "merge", (d / "s0").string(), (d / "s1").string(), "--out", (d / "m").string()});
  EXPECT_EQ(merged.exit_code, 0) << merged.err;
  EXPECT_EQ(ReadJson(d / "m" / "results.json")["runs"].size(), 4u);
  // A part against the whole suite: the message says which scenarios and which --only.
  ASSERT_EQ(
      RunGaitgen({"robustness", "--quiet", "--suite", (d / "a.yaml").string(), "--out", (d / "w1").string(), "--shard", "1/2"})
          .exit_code,
      0);
  const gaitgen::testing::ProgramResult mixed =
      RunGaitgen({"robustness", "merge", (d / "s0").string(), (d / "w1").string(), "--out", (d / "m2").string()});
  EXPECT_EQ(mixed.exit_code, 2);
  EXPECT_NE(mixed.err.find("suite.scenarios: 'other' is here (the whole suite) but not in"), std::string::npos) << mixed.err;
  EXPECT_NE(mixed.err.find("(--only \"g.*\")"), std::string::npos) << mixed.err;
  // compare: the same scenarios compare whatever patterns chose them; a part against the whole
  // names the --only of each side.
  EXPECT_EQ(RunGaitgen({"robustness", "compare", (d / "m").string(), (d / "m").string()}).exit_code, 0);
  ASSERT_EQ(RunGaitgen({"robustness", "--quiet", "--suite", (d / "a.yaml").string(), "--out", (d / "w").string()}).exit_code, 0);
  const gaitgen::testing::ProgramResult part = RunGaitgen({"robustness", "compare", (d / "m").string(), (d / "w").string()});
  EXPECT_EQ(part.exit_code, 2);
  EXPECT_NE(part.err.find("(OLD ran --only \"g.*\", NEW the whole suite)"), std::string::npos) << part.err;
}

TEST(Cli, ProgressRewritesOneLineOnATerminalAndWritesWholeLinesToALog) {
  const fs::path d = FreshDir("progress");
  WriteText(d / "s.yaml",
            "suite: p\nscenarios:\n  - {name: x, cpg: matsuoka, duration: 30, seeds: [1, 2, 3], thresholds: "
            "{min_converged_fraction: 0}}\n");
  const std::vector<std::string> run = {"robustness", "--suite", (d / "s.yaml").string(), "--out", (d / "o").string()};
  // Not a terminal (a CI log): whole lines, never a carriage return, the last one saying 3/3.
  ASSERT_EQ(RunGaitgen(run, {.stderr_path = d / "plain.err"}).exit_code, 0);
  const std::string plain = ReadText(d / "plain.err");
  EXPECT_NE(plain.find("robustness: 0/3 runs done"), std::string::npos) << plain;
  EXPECT_NE(plain.find("robustness: 3/3 runs done, 0 failing"), std::string::npos) << plain;
  EXPECT_EQ(plain.find('\r'), std::string::npos) << plain;
  // On a pseudo-terminal: one line rewritten in place with runs done, failing and time left.
  const gaitgen::testing::ProgramResult tty = RunGaitgen(run, {.terminal = true});
  ASSERT_EQ(tty.exit_code, 0) << tty.out;
  EXPECT_NE(tty.out.find("\rrobustness: 3/3 runs done, 0 failing"), std::string::npos) << tty.out;
  EXPECT_NE(tty.out.find("s left"), std::string::npos) << tty.out;
  // --quiet and --progress none silence it, on a terminal too.
  for (const std::vector<std::string>& silence : {std::vector<std::string>{"--quiet"}, {"--progress", "none"}}) {
    std::vector<std::string> quiet = run;
    quiet.insert(quiet.end(), silence.begin(), silence.end());
    const gaitgen::testing::ProgramResult quiet_tty = RunGaitgen(quiet, {.terminal = true});
    ASSERT_EQ(quiet_tty.exit_code, 0) << quiet_tty.out;
    EXPECT_EQ(quiet_tty.out.find("runs done"), std::string::npos) << silence.back() << ": " << quiet_tty.out;
  }
  // An unknown style is a usage error naming the flag.
  std::vector<std::string> bad = run;
  bad.insert(bad.end(), {"--progress", "loud"});
  EXPECT_EQ(RunGaitgen(bad, {.stderr_path = d / "bad.err"}).exit_code, 2);
  EXPECT_NE(ReadText(d / "bad.err").find("--progress"), std::string::npos) << ReadText(d / "bad.err");
}

/// Standard error of this process goes to `fd` until the object ends (then back where it was).
class StderrTo {
 public:
  explicit StderrTo(int fd) : saved_(dup(STDERR_FILENO)) {
    std::fflush(stderr);
    dup2(fd, STDERR_FILENO);
  }
  ~StderrTo() {
    std::fflush(stderr);
    std::clearerr(stderr);
    dup2(saved_, STDERR_FILENO);
    close(saved_);
  }
  StderrTo(const StderrTo&) = delete;
  StderrTo& operator=(const StderrTo&) = delete;

 private:
  int saved_;
};

const char* kTwoRunSuite =
    "suite: p\nscenarios:\n  - {name: x, cpg: matsuoka, duration: 30, seeds: [1, 2], "
    "traced_seeds: 0, thresholds: {min_converged_fraction: 0}}\n";

/// Progress is a diagnostic (review: `--progress lines 2>&1 | head -1` died of SIGPIPE and left
/// the staging folder behind; 2>/dev/full lost the suite): a stderr that is a closed pipe or a
/// full device stops the progress, and the suite is written whole, no staging folder left.
TEST(RunSuite, AProgressStreamThatCannotBeWrittenDoesNotLoseTheSuite) {
  for (const bool pipe_closed : {true, false}) {
    const fs::path d = FreshDir(pipe_closed ? "progress-pipe" : "progress-full");
    int fd = -1;
    if (pipe_closed) {
      int ends[2];
      ASSERT_EQ(pipe(ends), 0);
      close(ends[0]);  // nobody reads: every write is EPIPE (and SIGPIPE)
      fd = ends[1];
    } else {
      fd = open("/dev/full", O_WRONLY);  // every write is ENOSPC
      ASSERT_GE(fd, 0);
    }
    RunnerOptions o;
    o.out = d / "o";
    o.progress = ProgressStyle::kLines;
    io::Json j;
    {
      const StderrTo redirect(fd);
      EXPECT_NO_THROW(j = RunSuite(ParseSuite(kTwoRunSuite, "p.yaml"), o));
    }
    close(fd);
    EXPECT_EQ(j["runs"].size(), 2u);
    EXPECT_TRUE(fs::is_regular_file(d / "o" / "results.json"));
    for (const auto& e : fs::directory_iterator(d))
      EXPECT_EQ(e.path().filename().string().find(".o.staging"), std::string::npos) << e.path();
  }
}

/// kLines prints while a run is still going, not only when one finishes (review: 75 s without a
/// line while a run hung). The interval is shortened to 0.25 s; a run that hangs until the 2.5 s
/// limit then gives a line about every 0.25 s: at least 3 while 0 runs are done is a loose floor.
TEST(RunSuite, LinesProgressIsTimerDrivenWhileARunGoesOn) {
  const fs::path d = FreshDir("progress-timer");
  const fs::path log = d / "err.log";
  const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  ASSERT_GE(fd, 0);
  RunnerOptions o;
  o.out = d / "o";
  o.progress = ProgressStyle::kLines;
  o.progress_every_s = 0.25;
  o.time_limit_s = 2.5;
  {
    const StderrTo redirect(fd);
    RunSuite(ParseSuite("suite: h\nscenarios:\n  - {name: hang, cpg: matsuoka, duration: 60, seeds: [1], traced_seeds: 0, "
                        "events: [{at: 10, fault: hang}]}\n",
                        "h.yaml"),
             o);
  }
  close(fd);
  const std::string text = ReadText(log);
  int waiting = 0;
  for (std::size_t at = text.find("0/1 runs done"); at != std::string::npos; at = text.find("0/1 runs done", at + 1)) ++waiting;
  EXPECT_GE(waiting, 3) << text;
  // No estimate of the time left before any run finished.
  EXPECT_EQ(text.find("0/1 runs done, 0 failing, 0 s elapsed, ~"), std::string::npos) << text;
}

/// On a narrow terminal the rewritten line fits one row (review: a 66-character line on 40
/// columns wrapped, and "\r" went back only to its last row, leaving stale rows). $COLUMNS gives
/// the width here.
TEST(Cli, TerminalProgressFitsANarrowTerminal) {
  const fs::path d = FreshDir("progress-narrow");
  WriteText(d / "s.yaml", kTwoRunSuite);
  const gaitgen::testing::ProgramResult tty =
      RunGaitgen({"robustness", "--suite", (d / "s.yaml").string(), "--out", (d / "o").string()},
                 {.env = {{"COLUMNS", "40"}}, .terminal = true});
  ASSERT_EQ(tty.exit_code, 0) << tty.out;
  int progress_rows = 0;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= tty.out.size(); ++i)
    if (i == tty.out.size() || tty.out[i] == '\r' || tty.out[i] == '\n') {
      std::string row = tty.out.substr(start, i - start);
      if (const auto esc = row.find("\x1b[K"); esc != std::string::npos) row.erase(esc);
      if (row.find("failing") != std::string::npos) {
        ++progress_rows;
        EXPECT_LE(row.size(), 39u) << row;
      }
      start = i + 1;
    }
  EXPECT_GE(progress_rows, 2) << tty.out;
  EXPECT_NE(tty.out.find("2/2 runs, 0 failing"), std::string::npos) << tty.out;
}

TEST(Cli, OnlyRunsAPartOfTheSuiteThatSaysSoAndDoesNotCompareWithTheWhole) {
  const fs::path d = FreshDir("only");
  WriteText(d / "small.yaml", kSmallSuite);
  const std::string suite = (d / "small.yaml").string();
  ASSERT_EQ(
      RunGaitgen({"robustness", "--quiet", "--suite", suite, "--out", (d / "part").string(), "--only", "s*", "--only", "noise"})
          .exit_code,
      0);
  const io::Json part = ReadJson(d / "part" / "results.json");
  ASSERT_EQ(part["suite"]["scenarios"].size(), 2u);  // switch and noise, not vdp
  EXPECT_EQ(part["suite"]["only"], io::Json::array({"s*", "noise"}));
  for (const io::Json& run : part["runs"]) EXPECT_NE(run["scenario"], "vdp");
  // Markdown: the star is escaped.
  EXPECT_NE(ReadText(d / "part" / "summary.md").find("Part of the suite: the scenarios matching s\\*, noise (--only)."),
            std::string::npos);
  // The same part compares with itself; against the whole suite it is a different suite (exit 2).
  ASSERT_EQ(RunGaitgen({"robustness", "--quiet", "--suite", suite, "--out", (d / "whole").string()}).exit_code, 0);
  const gaitgen::testing::ProgramResult same =
      RunGaitgen({"robustness", "compare", (d / "part").string(), (d / "part").string()});
  EXPECT_EQ(same.exit_code, 0);
  // compare.md and the console header say which part (review F12).
  EXPECT_NE(same.out.find("A part of the suite: --only \"s\\*\" --only \"noise\"."), std::string::npos) << same.out;
  const gaitgen::testing::ProgramResult header =
      RunGaitgen({"robustness", "--suite", suite, "--out", (d / "part2").string(), "--only", "noise", "--progress", "none",
                  "--junit", (d / "part2.xml").string()});
  EXPECT_NE(header.out.find("a part: --only 'noise', 2 of 2 runs"), std::string::npos) << header.out;
  EXPECT_NE(ReadText(d / "part2.xml").find("small (a part: --only &apos;noise&apos;)"), std::string::npos)
      << ReadText(d / "part2.xml");
  EXPECT_EQ(RunGaitgen({"robustness", "compare", (d / "whole").string(), (d / "part").string()}, {.stderr_path = d / "cmp.err"})
                .exit_code,
            2);
  EXPECT_NE(ReadText(d / "cmp.err").find("scenario vdp is only in OLD"), std::string::npos) << ReadText(d / "cmp.err");
  // A pattern that matches nothing runs nothing and writes nothing.
  EXPECT_EQ(RunGaitgen({"robustness", "--suite", suite, "--out", (d / "none").string(), "--only", "vpd"},
                       {.stderr_path = d / "none.err"})
                .exit_code,
            2);
  EXPECT_NE(ReadText(d / "none.err").find("--only 'vpd': matches none of the 3 scenarios"), std::string::npos)
      << ReadText(d / "none.err");
  EXPECT_FALSE(fs::exists(d / "none"));
}

TEST(Cli, BadShardFlagIsAUsageError) {
  const fs::path d = FreshDir("bad-shard");
  EXPECT_EQ(RunGaitgen({"robustness", "--shard", "4/4", "--out", (d / "o").string()}, {.stderr_path = d / "err"}).exit_code, 2);
  EXPECT_NE(ReadText(d / "err").find("--shard"), std::string::npos);
  EXPECT_FALSE(fs::exists(d / "o"));
}

TEST_F(ShardEnvironment, SlurmIdBelowTheArraysMinimumIsAnError) {
  setenv("SLURM_ARRAY_TASK_ID", "0", 1);
  setenv("SLURM_ARRAY_TASK_COUNT", "2", 1);
  setenv("SLURM_ARRAY_TASK_MIN", "1", 1);  // would be shard -1
  try {
    ShardFromEnvironment();
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("SLURM_ARRAY_TASK_ID 0 is below SLURM_ARRAY_TASK_MIN 1"), std::string::npos) << e.what();
  }
}

// --out: staged beside, moved into place whole; what may be replaced.

const char* kTinySuite =
    "suite: tiny\nscenarios:\n  - {name: a, cpg: matsuoka, duration: 40, thresholds: {min_converged_fraction: 0, "
    "min_reconverged_fraction: 0}, seeds: [1, 2], events: [{at: 20, gait: wave}]}\n";

/// Runs the tiny suite into `out` with extra flags; the exit code, stderr in `err`.
int RunTiny(const fs::path& d, const fs::path& out, const std::vector<std::string>& flags = {}) {
  if (!fs::exists(d / "tiny.yaml")) WriteText(d / "tiny.yaml", kTinySuite);
  std::vector<std::string> args = {"robustness", "--quiet", "--suite", (d / "tiny.yaml").string(), "--out", out.string()};
  args.insert(args.end(), flags.begin(), flags.end());
  return RunGaitgen(args, {.stderr_path = d / "err"}).exit_code;
}

/// Names in `dir` that start with `prefix` (staging folders left behind).
int CountStartingWith(const fs::path& dir, const std::string& prefix) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.path().filename().string().rfind(prefix, 0) == 0 ? 1 : 0;
  return n;
}

TEST(OutFolder, AFolderThatIsNeitherEmptyNorAReportIsRefusedUnlessForced) {
  const fs::path d = FreshDir("out-foreign");
  fs::create_directories(d / "photos");
  WriteText(d / "photos" / "cat.jpg", "meow");
  EXPECT_EQ(RunTiny(d, d / "photos"), 2);
  EXPECT_NE(ReadText(d / "err").find("--out '" + (d / "photos").string() + "': is neither empty nor a gaitgen report"),
            std::string::npos)
      << ReadText(d / "err");
  EXPECT_EQ(ReadText(d / "photos" / "cat.jpg"), "meow");
  EXPECT_FALSE(fs::exists(d / "photos" / "results.json"));
  ASSERT_EQ(RunTiny(d, d / "photos", {"--force"}), 0) << ReadText(d / "err");
  EXPECT_TRUE(fs::exists(d / "photos" / "results.json"));
  EXPECT_FALSE(fs::exists(d / "photos" / "cat.jpg"));  // replaced whole
  EXPECT_EQ(CountStartingWith(d, ".photos.staging"), 0);
}

TEST(OutFolder, AnExistingReportIsReplacedWholeWithNoStaleTrace) {
  const fs::path d = FreshDir("out-replace");
  ASSERT_EQ(RunTiny(d, d / "o"), 0) << ReadText(d / "err");
  WriteText(d / "o" / "traces" / "stale-seed9.csv", "old");
  ASSERT_EQ(RunTiny(d, d / "o"), 0) << ReadText(d / "err");
  EXPECT_FALSE(fs::exists(d / "o" / "traces" / "stale-seed9.csv"));
  EXPECT_TRUE(fs::exists(d / "o" / "traces" / "a-seed1.csv"));
  EXPECT_EQ(CountStartingWith(d, ".o.staging"), 0);
}

TEST(OutFolder, ASymlinkToAFolderIsFollowedAndStaysALink) {
  const fs::path d = FreshDir("out-link");
  fs::create_directories(d / "real");
  fs::create_directory_symlink(d / "real", d / "link");
  ASSERT_EQ(RunTiny(d, d / "link"), 0) << ReadText(d / "err");
  EXPECT_TRUE(fs::is_symlink(d / "link"));
  EXPECT_TRUE(fs::exists(d / "real" / "results.json"));
}

TEST(OutFolder, AnOutThatIsAFileIsRefusedBeforeAnythingRuns) {
  const fs::path d = FreshDir("out-file");
  WriteText(d / "f", "x");
  EXPECT_EQ(RunTiny(d, d / "f"), 2);
  EXPECT_NE(ReadText(d / "err").find("--out"), std::string::npos);
  EXPECT_EQ(ReadText(d / "f"), "x");
  EXPECT_EQ(RunTiny(d, d / "missing" / "o"), 2);
  EXPECT_NE(ReadText(d / "err").find("does not exist"), std::string::npos) << ReadText(d / "err");
}

TEST(OutFolder, TwoShardsInOneFolderAreRefused) {
  const fs::path d = FreshDir("out-shards");
  ASSERT_EQ(RunTiny(d, d / "o", {"--shard", "0/2"}), 0) << ReadText(d / "err");
  const std::string first = ReadText(d / "o" / "results.json");
  EXPECT_EQ(RunTiny(d, d / "o", {"--shard", "1/2"}), 2);
  EXPECT_NE(ReadText(d / "err").find("holds shard 0/2"), std::string::npos) << ReadText(d / "err");
  EXPECT_EQ(ReadText(d / "o" / "results.json"), first);
  EXPECT_EQ(RunTiny(d, d / "o", {"--shard", "0/2"}), 0);  // the same shard again replaces it
}

TEST(Merge, AFailedMergeLeavesOutUntouchedAndOutMayNotBeAnInput) {
  const fs::path d = FreshDir("merge-untouched");
  ASSERT_EQ(RunTiny(d, d / "s0", {"--shard", "0/2"}), 0);
  ASSERT_EQ(RunTiny(d, d / "s1", {"--shard", "1/2"}), 0);
  ASSERT_EQ(RunGaitgen({"robustness", "merge", (d / "s0").string(), (d / "s1").string(), "--out", (d / "m").string()}).exit_code,
            0);
  const std::string before = ReadText(d / "m" / "results.json");
  // s1 alone leaves runs missing: refused, m as it was.
  EXPECT_EQ(
      RunGaitgen({"robustness", "merge", (d / "s1").string(), "--out", (d / "m").string()}, {.stderr_path = d / "err"}).exit_code,
      2);
  EXPECT_EQ(ReadText(d / "m" / "results.json"), before);
  EXPECT_EQ(CountStartingWith(d, ".m.staging"), 0);
  // --out equal to an input, or holding one.
  EXPECT_EQ(RunGaitgen({"robustness", "merge", (d / "s0").string(), (d / "s1").string(), "--out", (d / "s0").string()},
                       {.stderr_path = d / "err"})
                .exit_code,
            2);
  EXPECT_NE(ReadText(d / "err").find("is the input folder"), std::string::npos) << ReadText(d / "err");
  EXPECT_EQ(RunGaitgen({"robustness", "merge", (d / "s0").string(), (d / "s1").string(), "--out", d.string(), "--force"},
                       {.stderr_path = d / "err"})
                .exit_code,
            2);
  EXPECT_TRUE(fs::exists(d / "s0" / "results.json"));
}

/// A shard folder whose results.json has had `edit` applied.
fs::path Tampered(const fs::path& d, const std::string& name, const std::function<void(io::Json&)>& edit) {
  const fs::path dir = d / name;
  fs::create_directories(dir);
  fs::copy(d / "s0", dir, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  io::Json j = ReadJson(dir / "results.json");
  edit(j);
  WriteText(dir / "results.json", j.dump());
  return dir;
}

TEST(Merge, TracePathsMustStayInsideTheShardsTracesFolder) {
  const fs::path d = FreshDir("merge-traces");
  ASSERT_EQ(RunTiny(d, d / "s0", {"--shard", "0/2"}), 0);
  ASSERT_EQ(RunTiny(d, d / "s1", {"--shard", "1/2"}), 0);
  WriteText(d / "secret.txt", "secret");
  for (const std::string bad : {"../secret.txt", "traces/../../secret.txt", "/etc/passwd", "traces/sub/x.csv", "traces/"}) {
    const fs::path dir = Tampered(d, "bad", [&](io::Json& j) { j["runs"][0]["trace"] = bad; });
    fs::remove_all(d / "m");
    EXPECT_EQ(RunGaitgen({"robustness", "merge", dir.string(), (d / "s1").string(), "--out", (d / "m").string()},
                         {.stderr_path = d / "err"})
                  .exit_code,
              2)
        << bad;
    const std::string err = ReadText(d / "err");
    EXPECT_NE(err.find((dir / "results.json").string() + ": runs[0].trace:"), std::string::npos) << err;
    EXPECT_FALSE(fs::exists(d / "m")) << bad;
    fs::remove_all(dir);
  }
  // A trace that is a symbolic link (to a file outside) is refused too.
  const fs::path dir = Tampered(d, "link", [](io::Json&) {});
  fs::remove(dir / "traces" / "a-seed1.csv");
  fs::create_symlink(d / "secret.txt", dir / "traces" / "a-seed1.csv");
  EXPECT_EQ(RunGaitgen({"robustness", "merge", dir.string(), (d / "s1").string(), "--out", (d / "m").string()},
                       {.stderr_path = d / "err"})
                .exit_code,
            2);
  EXPECT_NE(ReadText(d / "err").find("is not a regular file"), std::string::npos) << ReadText(d / "err");
  EXPECT_FALSE(fs::exists(d / "m"));
}

TEST(Merge, MalformedFilesNameTheFileAndTheField) {
  const fs::path d = FreshDir("merge-malformed");
  ASSERT_EQ(RunTiny(d, d / "s0", {"--shard", "0/2"}), 0);
  ASSERT_EQ(RunTiny(d, d / "s1", {"--shard", "1/2"}), 0);
  struct Case {
    std::function<void(io::Json&)> edit;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {[](io::Json& j) { j["runs"] = 5; }, "runs: expected a list, got 5"},
      {[](io::Json& j) { j["runs"][0]["index"] = "zero"; }, "runs[0].index: expected an integer"},
      {[](io::Json& j) { j["runs"][0]["events"][0].erase("reached"); }, "runs[0].events[0].reached: missing"},
      {[](io::Json& j) { j["suite"]["scenarios"][0]["time_unit"] = "CPG time units\nsystem 'touch PWNED'"; },
       "suite.scenarios[0].time_unit: expected one of"},
      {[](io::Json& j) { j["execution"]["shards"][0]["index"] = -1; }, "execution.shards[0].index: expected an integer in"},
      {[](io::Json& j) { j["format"] = "other/1"; }, "format: expected 'gaitgen-robustness/1'"},
  };
  for (const Case& c : cases) {
    const fs::path dir = Tampered(d, "bad", c.edit);
    EXPECT_EQ(
        RunGaitgenArgs({"robustness", "merge", dir.string(), (d / "s1").string(), "--out", (d / "m").string()}, d, d / "err"), 2)
        << c.expected;
    const std::string err = ReadText(d / "err");
    EXPECT_NE(err.find((dir / "results.json").string() + ": " + c.expected), std::string::npos) << err;
    EXPECT_EQ(err.find("json.exception"), std::string::npos) << err;
    EXPECT_FALSE(fs::exists(d / "m"));
    EXPECT_FALSE(fs::exists(d / "PWNED"));
    fs::remove_all(dir);
  }
  WriteText(d / "s1" / "results.json", "{\"format\": ");
  EXPECT_EQ(RunGaitgenArgs({"robustness", "merge", (d / "s0").string(), (d / "s1").string(), "--out", (d / "m").string()}, d,
                           d / "err"),
            2);
  EXPECT_NE(ReadText(d / "err").find((d / "s1" / "results.json").string() + ": (syntax): not valid JSON"), std::string::npos)
      << ReadText(d / "err");
}

// Signals: every child stopped within a second, --out as it was, exit 128 + signal.

const char* kHangSuite =
    "suite: hang\ntime_limit_s: 120\nscenarios:\n  - {name: h, cpg: matsuoka, duration: 60, seeds: [1, 2, 3], "
    "traced_seeds: 0, events: [{at: 1, fault: hang}]}\n";

/// Starts the hang suite into `out` with two jobs and waits until both children run.
Process StartHanging(const fs::path& d, const fs::path& out, std::vector<pid_t>& children) {
  WriteText(d / "hang.yaml", kHangSuite);
  Process p = StartGaitgen({"robustness", "--quiet", "--suite", (d / "hang.yaml").string(), "--out", out.string(), "--jobs", "2"},
                           ToLog(d / "log", d));
  for (int i = 0; i < 1000 && children.size() < 2; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    children = ChildrenOf(p.pid());
  }
  return p;
}

bool AllDeadWithin(const std::vector<pid_t>& pids, std::chrono::milliseconds limit) {
  const auto until = std::chrono::steady_clock::now() + limit;
  for (;;) {
    bool all = true;
    for (pid_t p : pids) all = all && Dead(p);
    if (all) return true;
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

class Signals : public ::testing::TestWithParam<int> {};

TEST_P(Signals, StopEveryChildAndLeaveOutAsItWas) {
  const int sig = GetParam();
  const fs::path d = FreshDir("signal-" + std::to_string(sig));
  ASSERT_EQ(RunTiny(d, d / "o"), 0);
  const std::string before = ReadText(d / "o" / "results.json");
  std::vector<pid_t> children;
  Process p = StartHanging(d, d / "o", children);
  ASSERT_EQ(children.size(), 2u) << ReadText(d / "log");
  ASSERT_EQ(kill(p.pid(), sig), 0);
  EXPECT_TRUE(AllDeadWithin(children, std::chrono::milliseconds(1000)));
  EXPECT_EQ(p.Wait().exit_code, 128 + sig) << ReadText(d / "log");
  EXPECT_NE(ReadText(d / "log").find("interrupted by"), std::string::npos) << ReadText(d / "log");
  EXPECT_EQ(ReadText(d / "o" / "results.json"), before);
  EXPECT_EQ(CountStartingWith(d, ".o.staging"), 0);
}

INSTANTIATE_TEST_SUITE_P(IntAndTerm, Signals, ::testing::Values(SIGINT, SIGTERM), [](const ::testing::TestParamInfo<int>& i) {
  return std::string(i.param == SIGINT ? "SIGINT" : "SIGTERM");
});

TEST(SignalsKill, AHangingChildDiesWithItsParentEvenUnderSigkill) {
  const fs::path d = FreshDir("signal-kill");
  std::vector<pid_t> children;
  Process p = StartHanging(d, d / "o", children);
  ASSERT_EQ(children.size(), 2u) << ReadText(d / "log");
  ASSERT_EQ(kill(p.pid(), SIGKILL), 0);
  EXPECT_EQ(p.Wait().exit_code, 128 + SIGKILL);
  EXPECT_TRUE(AllDeadWithin(children, std::chrono::milliseconds(1000)));
  EXPECT_FALSE(fs::exists(d / "o"));  // never committed
}

TEST(RunSuite, ATimedOutChildsWholeProcessGroupIsKilled) {
  const fs::path d = FreshDir("timeout-group");
  WriteText(d / "hang.yaml", kHangSuite);
  Process p = StartGaitgen({"robustness", "--quiet", "--suite", (d / "hang.yaml").string(), "--out", (d / "o").string(), "--jobs",
                            "1", "--time-limit", "1"},
                           ToLog(d / "log", d));
  const pid_t pid = p.pid();
  std::vector<pid_t> children;
  for (int i = 0; i < 500 && children.empty(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    children = ChildrenOf(pid);
  }
  ASSERT_EQ(children.size(), 1u);
  EXPECT_EQ(getpgid(children[0]), children[0]);  // its own process group
  EXPECT_TRUE(AllDeadWithin(children, std::chrono::milliseconds(3000)));
  EXPECT_LT(p.Wait().exit_code, 128) << ReadText(d / "log");  // timeouts are failed runs; the parent ends normally
}

}  // namespace
}  // namespace gaitgen::robustness
