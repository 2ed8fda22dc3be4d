// gaitgen robustness: run a robustness suite (scenarios × seeds, events mid-run) and write
// results.json, summary.md and report.html; `robustness merge` joins shard folders;
// `robustness compare` tests two results against each other. Exit codes: exit_codes.hpp.

#include <fmt/core.h>
#include <fmt/ranges.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "gaitgen/io/files.hpp"
#include "gaitgen/robustness/checks.hpp"
#include "gaitgen/robustness/compare.hpp"
#include "gaitgen/robustness/exit_codes.hpp"
#include "gaitgen/robustness/history.hpp"
#include "gaitgen/robustness/junit.hpp"
#include "gaitgen/robustness/report.hpp"
#include "gaitgen/robustness/scenario.hpp"
#include "gaitgen/robustness/suite_runner.hpp"
#include "options.hpp"

namespace gaitgen::app {

namespace {

namespace fs = std::filesystem;
namespace rb = gaitgen::robustness;

constexpr const char* kExitCodesHelp =
    "Exit codes (robustness, merge, compare):\n"
    "  0    every check passed (XFAIL counts as a pass) and every run completed; compare: no regression\n"
    "  1    a check FAILed or XPASSed; a run crashed, timed out or diverged where the scenario does not allow it;\n"
    "       an output could not be written; compare: a significant regression, or a failed run in NEW\n"
    "  2    bad input (a flag, the suite file, a results file; compare: different suites), nothing run\n"
    "  130  interrupted by SIGINT, 143 by SIGTERM (128 + the signal)";

struct RobustnessOptions {
  std::string suite;
  std::string out;
  int jobs = 1;
  std::string shard;
  double time_limit = 0.0;
  bool quiet = false;
  std::string progress = "auto";
  std::vector<std::string> only;
  bool force = false;
  std::string junit;
};

struct MergeOptions {
  std::vector<std::string> dirs;
  std::string out;
  bool force = false;
  std::string junit;
};

struct CompareCommandOptions {
  std::string old_path, new_path;
  /// --out, when given (an empty value is refused, not taken as "no files").
  std::optional<std::string> out;
  bool allow_suite_change = false;
  rb::CompareOverrides overrides;
};

/// What a command ended with; `ExitCode` is the one mapping of outcomes to exit codes.
enum class Verdict { kPassed, kFailed };

/// Runs `body` and maps how it ended to the exit code (exit_codes.hpp): its verdict, an
/// interruption (128 + signal), bad input (2: thrown on as UsageError, which main reports) or any
/// other failure, such as an output that could not be written (1: main reports it).
int ExitCode(const std::function<Verdict()>& body) {
  try {
    return body() == Verdict::kPassed ? rb::kExitPassed : rb::kExitFailed;
  } catch (const rb::Interrupted& e) {
    fmt::print(stderr, "gaitgen: {}\n", e.what());
    return rb::InterruptedExitCode(e.signal);
  } catch (const rb::ScenarioError& e) {
    throw UsageError(e.what());
  } catch (const rb::ResultsError& e) {
    throw UsageError(e.what());
  } catch (const rb::SuiteMismatch& e) {
    throw UsageError(e.what());
  }
}

void RequireOut(const std::string& out) {
  if (out.empty()) throw UsageError("--out DIR is required (the folder for results.json, summary.md and report.html)");
  std::error_code ec;
  // A link to a folder is followed (the link stays); one to nothing could create a folder anywhere.
  if (fs::is_symlink(out, ec) && !fs::exists(out, ec))
    throw UsageError(fmt::format("--out '{}': is a symbolic link to something that does not exist (refused)", out));
  if (fs::exists(out, ec) && !fs::is_directory(out, ec))
    throw UsageError(fmt::format("--out '{}': exists and is not a folder", out));
}

/// An output file given by `flag`: checked before anything runs by the output rules (files.hpp),
/// a symbolic link refused, so the message names the flag and nothing is written.
void RequireOutputFile(const fs::path& path, const std::string& flag) {
  if (path.empty()) return;
  try {
    io::CheckOutputPath(path, flag, io::Links::kRefuse);
  } catch (const io::OutputError& e) {
    throw UsageError(e.what());
  }
}

/// Appends `markdown` to $GITHUB_STEP_SUMMARY when it is set (GitHub Actions' job summary).
void AppendStepSummary(const std::string& markdown) {
  const char* path = std::getenv("GITHUB_STEP_SUMMARY");
  if (path == nullptr || *path == '\0') return;
  std::ofstream out(path, std::ios::binary | std::ios::app);
  out << markdown << "\n";
  out.flush();
  if (!out) throw std::runtime_error(fmt::format("GITHUB_STEP_SUMMARY '{}': cannot append the summary", path));
}

/// The checks' verdict of a results document, with the JUnit file and the job summary written.
Verdict Judge(const io::Json& results, const std::string& out, const std::string& junit, bool quiet) {
  const rb::Evaluation ev = rb::EvaluateChecks(results, (fs::path(out) / "results.json").string());
  if (!junit.empty()) {
    // A part of the suite says so in the test-suite name too (as the console and the reports).
    std::string name = results["suite"]["name"].get<std::string>();
    if (const io::Json& suite = results["suite"]; suite.contains("only")) {
      std::string part;
      for (const io::Json& p : suite["only"]) part += fmt::format("{}--only '{}'", part.empty() ? "" : " ", p.get<std::string>());
      name += " (a part: " + part + ")";
    }
    io::WriteFileAtomically(junit, rb::JunitXml(ev, name), io::Links::kRefuse);
  }
  AppendStepSummary(rb::SummaryMarkdown(results));
  if (!quiet) {
    fmt::print("  {}\n", ev.Headline());
    for (const rb::Check& c : ev.checks)
      if (rb::Fails(c.outcome)) fmt::print("  {} {}: {}: {}\n", rb::OutcomeName(c.outcome), c.scenario, c.name, c.reason);
  }
  return ev.Passed() ? Verdict::kPassed : Verdict::kFailed;
}

Verdict RunRobustness(const RobustnessOptions& o) {
  RequireOut(o.out);
  RequireOutputFile(o.junit, "--junit");
  if (o.jobs < 1) throw UsageError(fmt::format("--jobs {}: expected an integer >= 1", o.jobs));
  const fs::path suite_path = o.suite.empty() ? rb::DefaultSuitePath() : fs::path(o.suite);
  rb::Suite suite = rb::LoadSuite(suite_path);
  rb::KeepScenarios(suite, o.only);
  rb::RunnerOptions r;
  r.out = o.out;
  r.jobs = o.jobs;
  r.time_limit_s = o.time_limit;
  try {
    if (!o.shard.empty()) r.shard = rb::ParseShard(o.shard);
    else if (auto env = rb::ShardFromEnvironment()) r.shard = *env;
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  r.force = o.force;
  if (o.quiet || o.progress == "none") r.progress = rb::ProgressStyle::kNone;
  else if (o.progress == "terminal" || (o.progress == "auto" && isatty(STDERR_FILENO) == 1))
    r.progress = rb::ProgressStyle::kTerminal;
  else r.progress = rb::ProgressStyle::kLines;
  try {
    rb::CheckOutFolder(r.out, r.force, r.shard);  // before anything runs
  } catch (const rb::OutFolderError& e) {
    throw UsageError(e.what());
  }
  const auto runs = rb::PlanRuns(suite);
  int mine = 0;
  for (const auto& p : runs) mine += p.index % r.shard.count == r.shard.index ? 1 : 0;
  if (!o.quiet) {
    // A part of the suite says so here too, as results.json and the reports do.
    std::string part;
    for (const std::string& p : suite.only) part += fmt::format("{} --only '{}'", part.empty() ? ", a part:" : "", p);
    fmt::print("gaitgen robustness: suite '{}' ({}){}, {} of {} runs (shard {}/{}), {} job(s)\n", suite.name, suite_path.string(),
               part, mine, runs.size(), r.shard.index, r.shard.count, r.jobs);
  }
  if (!suite.skipped_world_scenarios.empty())
    fmt::print(stderr, "gaitgen robustness: left out {} world scenario(s), this build has no Bullet world: {}\n",
               suite.skipped_world_scenarios.size(), fmt::join(suite.skipped_world_scenarios, ", "));
  const io::Json results = rb::RunSuite(suite, r);
  int failed = 0, diverged = 0;
  for (const auto& run : results["runs"]) {
    failed += run["status"] == "failed" ? 1 : 0;
    diverged += run["status"] == "diverged" ? 1 : 0;
  }
  if (!o.quiet)
    fmt::print("  {} runs: {} failed, {} diverged; wrote {}/results.json, summary.md, report.html\n", results["runs"].size(),
               failed, diverged, o.out);
  if (!o.quiet) fmt::print("  {}\n", rb::WallTimeText(results));
  return Judge(results, o.out, o.junit, o.quiet);
}

Verdict RunMerge(const MergeOptions& o) {
  RequireOut(o.out);
  RequireOutputFile(o.junit, "--junit");
  if (o.dirs.empty()) throw UsageError("merge: expected one or more shard folders (each with a results.json)");
  std::vector<fs::path> dirs;
  for (const auto& d : o.dirs) {
    if (!fs::exists(fs::path(d) / "results.json")) throw UsageError(fmt::format("merge: '{}' has no results.json", d));
    dirs.emplace_back(d);
  }
  io::Json merged;
  try {
    merged = rb::MergeResults(dirs, o.out, o.force);
  } catch (const std::invalid_argument& e) {  // a malformed input or an unusable --out: bad input
    throw UsageError(e.what());
  }
  fmt::print("gaitgen robustness merge: {} runs from {} folders; wrote {}/results.json, summary.md, report.html\n",
             merged["runs"].size(), dirs.size(), o.out);
  return Judge(merged, o.out, o.junit, false);
}

Verdict RunCompare(const CompareCommandOptions& o) {
  if (o.out) {
    if (o.out->empty()) throw UsageError("--out '': empty path (expected the folder for compare.md and compare.html)");
    RequireOut(*o.out);
    // Both files are checked now and written together below: never one new and one old.
    std::error_code ec;
    if (fs::is_directory(*o.out, ec))
      for (const char* f : {"compare.md", "compare.html"}) RequireOutputFile(fs::path(*o.out) / f, "--out");
  }
  if (const auto a = o.overrides.alpha; a && !(*a > 0.0 && *a < 1.0))
    throw UsageError(fmt::format("--alpha {}: expected a significance level in (0, 1)", *a));
  if (const auto f = o.overrides.fraction_drop; f && *f > 1.0)
    throw UsageError(fmt::format("--fraction-drop {}: expected a fraction in [0, 1]", *f));
  const io::Json old_results = rb::ReadResults(o.old_path);
  const io::Json new_results = rb::ReadResults(o.new_path);
  rb::CompareOptions options;
  options.overrides = o.overrides;
  options.allow_suite_change = o.allow_suite_change;
  const rb::Comparison c = rb::CompareResults(old_results, o.old_path, new_results, o.new_path, options);
  const std::string md = rb::CompareMarkdown(c);
  if (o.out) {
    fs::create_directories(*o.out);
    const std::string html = rb::CompareHtml(c);
    io::WriteFilesTogether({{fs::path(*o.out) / "compare.md", md}, {fs::path(*o.out) / "compare.html", html}},
                           io::Links::kRefuse);
  }
  AppendStepSummary(md);
  std::fwrite(md.data(), 1, md.size(), stdout);
  if (std::fflush(stdout) != 0 || std::ferror(stdout) != 0) throw std::runtime_error("standard output: write failed");
  return c.Passed() ? Verdict::kPassed : Verdict::kFailed;
}

/// A threshold flag of compare: an optional number in [lo, hi].
void AddThreshold(CLI::App* app, const std::string& flag, std::optional<double>& target, const std::string& help) {
  app->add_option_function<double>(
         flag, [&target](double v) { target = v; }, help)
      ->check(FiniteNumber())
      ->check(CLI::NonNegativeNumber);
}

}  // namespace

std::vector<Command> AddRobustnessCommands(CLI::App& root) {
  auto o = std::make_shared<RobustnessOptions>();
  CLI::App* app =
      root.add_subcommand("robustness", "Run a robustness suite: perturb the controller mid-run, measure re-convergence");
  app->add_option("--suite", o->suite, "Suite file (YAML); default: robustness/suites/default.yaml");
  app->add_option("--out", o->out, "Output folder for results.json, summary.md, report.html (required)");
  app->add_option("--jobs", o->jobs, "Runs in parallel on this machine (child processes, >= 1)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app->add_option("--shard", o->shard,
                  "Run shard I of N (I/N, 0-based); default from SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT or "
                  "JOB_COMPLETION_INDEX/GAITGEN_SHARD_COUNT, else 0/1");
  app->add_option("--only", o->only,
                  "Run only the scenarios whose name matches PATTERN (shell-style: * ? [..]; repeatable; a "
                  "scenario with variants is NAME.VARIANT). Results record the patterns; compare and merge "
                  "treat a part as a different suite");
  app->add_option("--time-limit", o->time_limit, "Per-run wall-clock limit, s (default: the suite's time_limit_s)")
      ->check(PositiveFinite());
  app->add_option("--junit", o->junit, "Also write the checks as JUnit XML to FILE (one testcase per check)");
  app->add_flag("--quiet", o->quiet, "No progress or summary output");
  app->add_option("--progress", o->progress,
                  "Progress on stderr: auto (one line rewritten on a terminal, else whole lines every tenth of "
                  "the runs or 30 s, for logs), terminal, lines or none")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "terminal", "lines", "none"}));
  app->add_flag("--force", o->force, "Replace --out even when it is neither empty nor a gaitgen report");
  app->footer(std::string(kExitCodesHelp) +
              "\nWith GITHUB_STEP_SUMMARY set, summary.md (compare: the comparison) is appended to that file.");
  app->require_subcommand(0, 1);

  auto m = std::make_shared<MergeOptions>();
  CLI::App* merge = app->add_subcommand("merge", "Merge the results of shard folders into one report");
  merge->add_option("dirs", m->dirs, "Shard output folders")->required();
  merge->add_option("--out", m->out, "Output folder (required; not one of the inputs)");
  merge->add_flag("--force", m->force, "Replace --out even when it is neither empty nor a gaitgen report");
  merge->add_option("--junit", m->junit, "Also write the checks as JUnit XML to FILE");
  merge->footer(kExitCodesHelp);

  auto c = std::make_shared<CompareCommandOptions>();
  const rb::CompareThresholds d;
  CLI::App* compare = app->add_subcommand("compare",
                                          "Compare two results of one suite (OLD, NEW): fractions by Fisher's exact test, "
                                          "periods, distance lost and gait cycles lost by Mann-Whitney U; exit 1 on a "
                                          "regression");
  compare->add_option("old", c->old_path, "OLD results: a results folder or its results.json")->required();
  compare->add_option("new", c->new_path, "NEW results: a results folder or its results.json")->required();
  compare->add_option("--out", c->out, "Also write compare.md and compare.html into this folder");
  compare->add_flag("--allow-suite-change", c->allow_suite_change,
                    "Compare the scenarios both results have with the same definition, instead of refusing different suites");
  AddThreshold(compare, "--alpha", c->overrides.alpha, fmt::format("Significance level of every test (default {:g})", d.alpha));
  AddThreshold(compare, "--fraction-drop", c->overrides.fraction_drop,
               fmt::format("Drop of a converged / re-converged fraction that is a regression (default {:g})", d.fraction_drop));
  AddThreshold(
      compare, "--periods-increase-pct", c->overrides.periods_increase_pct,
      fmt::format("Rise of the median periods, % of OLD's, that is a regression (default {:g})", d.periods_increase_pct));
  AddThreshold(compare, "--periods-increase", c->overrides.periods_increase,
               fmt::format("... and in periods (default {:g})", d.periods_increase));
  AddThreshold(
      compare, "--distance-increase-pct", c->overrides.distance_increase_pct,
      fmt::format("Rise of the median distance lost, % of OLD's, that is a regression (default {:g})", d.distance_increase_pct));
  AddThreshold(compare, "--distance-increase-m", c->overrides.distance_increase_m,
               fmt::format("... and in metres (default {:g})", d.distance_increase_m));
  AddThreshold(compare, "--cycles-increase-pct", c->overrides.cycles_increase_pct,
               fmt::format("Rise of the median gait cycles lost against the target walk, % of OLD's, that is a regression "
                           "(default {:g})",
                           d.cycles_increase_pct));
  AddThreshold(compare, "--cycles-increase", c->overrides.cycles_increase,
               fmt::format("... and in gait cycles (default {:g})", d.cycles_increase));
  compare->footer(std::string(kExitCodesHelp) +
                  "\nThresholds: the defaults above, then the NEW suite's `compare:` mapping, then these flags.");

  // `robustness history DIR... --out DIR`: results of several nights side by side (history.hpp).
  auto h = std::make_shared<MergeOptions>();
  CLI::App* history =
      app->add_subcommand("history", "Trend page over the results folders of several nights or commits, in order");
  history->add_option("dirs", h->dirs, "Results folders (each with a results.json), oldest first")->required();
  history->add_option("--out", h->out, "Output folder for index.html (required)");
  history->footer(kExitCodesHelp);
  auto run_history = [h]() -> Verdict {
    RequireOut(h->out);
    if (std::error_code ec; fs::is_directory(h->out, ec)) RequireOutputFile(fs::path(h->out) / "index.html", "--out");
    std::vector<fs::path> dirs(h->dirs.begin(), h->dirs.end());
    std::vector<rb::NightTrend> nights;
    try {
      nights = rb::LoadHistory(dirs);
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
    rb::WriteHistory(nights, h->out);
    fmt::print("gaitgen robustness history: {} nights; wrote {}/index.html\n", nights.size(), h->out);
    return Verdict::kPassed;
  };
  return {Command{app, [o] { return ExitCode([&] { return RunRobustness(*o); }); }},
          Command{merge, [m] { return ExitCode([&] { return RunMerge(*m); }); }},
          Command{compare, [c] { return ExitCode([&] { return RunCompare(*c); }); }},
          Command{history, [run_history] { return ExitCode(run_history); }}};
}

}  // namespace gaitgen::app
