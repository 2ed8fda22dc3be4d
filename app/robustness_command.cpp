// gaitgen robustness: run a robustness suite (scenarios × seeds, events mid-run) and write
// results.json, summary.md and report.html; `robustness merge` joins shard folders.

#include <fmt/core.h>
#include <unistd.h>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "gaitgen/robustness/history.hpp"
#include "gaitgen/robustness/report.hpp"
#include "gaitgen/robustness/scenario.hpp"
#include "gaitgen/robustness/suite_runner.hpp"
#include "options.hpp"

namespace gaitgen::app {

namespace {

namespace fs = std::filesystem;
namespace rb = gaitgen::robustness;

struct RobustnessOptions {
  std::string suite;
  std::string out;
  int jobs = 1;
  std::string shard;
  double time_limit = 0.0;
  bool quiet = false;
  bool force = false;
};

struct MergeOptions {
  std::vector<std::string> dirs;
  std::string out;
  bool force = false;
};

void RequireOut(const std::string& out) {
  if (out.empty()) throw UsageError("--out DIR is required (the folder for results.json, summary.md and report.html)");
  if (fs::exists(out) && !fs::is_directory(out)) throw UsageError(fmt::format("--out '{}': exists and is not a folder", out));
}

int RunRobustness(const RobustnessOptions& o) {
  RequireOut(o.out);
  if (o.jobs < 1) throw UsageError(fmt::format("--jobs {}: expected an integer >= 1", o.jobs));
  const fs::path suite_path = o.suite.empty() ? rb::DefaultSuitePath() : fs::path(o.suite);
  rb::Suite suite;
  try {
    suite = rb::LoadSuite(suite_path);
  } catch (const rb::ScenarioError& e) {
    throw UsageError(e.what());
  }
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
  r.progress = !o.quiet && isatty(STDERR_FILENO);
  try {
    rb::CheckOutFolder(r.out, r.force, r.shard);  // before anything runs
  } catch (const rb::OutFolderError& e) {
    throw UsageError(e.what());
  }
  const auto runs = rb::PlanRuns(suite);
  int mine = 0;
  for (const auto& p : runs) mine += p.index % r.shard.count == r.shard.index;
  if (!o.quiet)
    fmt::print("gaitgen robustness: suite '{}' ({}), {} of {} runs (shard {}/{}), {} job(s)\n", suite.name, suite_path.string(), mine,
               runs.size(), r.shard.index, r.shard.count, r.jobs);
  io::Json results;
  try {
    results = rb::RunSuite(suite, r);
  } catch (const rb::Interrupted& e) {
    fmt::print(stderr, "gaitgen: {}\n", e.what());
    return 128 + e.signal;
  }
  int failed = 0, diverged = 0;
  for (const auto& run : results["runs"]) {
    failed += run["status"] == "failed";
    diverged += run["status"] == "diverged";
  }
  if (!o.quiet)
    fmt::print("  {} runs: {} failed, {} diverged; wrote {}/results.json, summary.md, report.html\n", results["runs"].size(), failed,
               diverged, o.out);
  return 0;
}

int RunMerge(const MergeOptions& o) {
  RequireOut(o.out);
  if (o.dirs.empty()) throw UsageError("merge: expected one or more shard folders (each with a results.json)");
  std::vector<fs::path> dirs;
  for (const auto& d : o.dirs) {
    if (!fs::exists(fs::path(d) / "results.json")) throw UsageError(fmt::format("merge: '{}' has no results.json", d));
    dirs.emplace_back(d);
  }
  io::Json merged;
  try {
    merged = rb::MergeResults(dirs, o.out, o.force);
  } catch (const rb::Interrupted& e) {
    fmt::print(stderr, "gaitgen: {}\n", e.what());
    return 128 + e.signal;
  } catch (const std::invalid_argument& e) {  // a malformed input or an unusable --out: bad input
    throw UsageError(e.what());
  }
  fmt::print("gaitgen robustness merge: {} runs from {} folders; wrote {}/results.json, summary.md, report.html\n",
             merged["runs"].size(), dirs.size(), o.out);
  return 0;
}

}  // namespace

std::vector<Command> AddRobustnessCommands(CLI::App& root) {
  auto o = std::make_shared<RobustnessOptions>();
  CLI::App* app = root.add_subcommand("robustness", "Run a robustness suite: perturb the controller mid-run, measure re-convergence");
  app->add_option("--suite", o->suite, "Suite file (YAML); default: robustness/suites/default.yaml");
  app->add_option("--out", o->out, "Output folder for results.json, summary.md, report.html (required)");
  app->add_option("--jobs", o->jobs, "Runs in parallel on this machine (child processes, >= 1)")->capture_default_str()->check(CLI::PositiveNumber);
  app->add_option("--shard", o->shard,
                  "Run shard I of N (I/N, 0-based); default from SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT or "
                  "JOB_COMPLETION_INDEX/GAITGEN_SHARD_COUNT, else 0/1");
  app->add_option("--time-limit", o->time_limit, "Per-run wall-clock limit, s (default: the suite's time_limit_s)")->check(PositiveFinite());
  app->add_flag("--quiet", o->quiet, "No progress or summary output");
  app->add_flag("--force", o->force, "Replace --out even when it is neither empty nor a gaitgen report");
  app->require_subcommand(0, 1);

  auto m = std::make_shared<MergeOptions>();
  CLI::App* merge = app->add_subcommand("merge", "Merge the results of shard folders into one report");
  merge->add_option("dirs", m->dirs, "Shard output folders")->required();
  merge->add_option("--out", m->out, "Output folder (required; not one of the inputs)");
  merge->add_flag("--force", m->force, "Replace --out even when it is neither empty nor a gaitgen report");
  // `robustness history DIR... --out DIR`: results of several nights side by side (history.hpp).
  auto h = std::make_shared<MergeOptions>();
  CLI::App* history = app->add_subcommand("history", "Trend page over the results folders of several nights or commits, in order");
  history->add_option("dirs", h->dirs, "Results folders (each with a results.json), oldest first")->required();
  history->add_option("--out", h->out, "Output folder for index.html (required)");
  auto run_history = [h] {
    RequireOut(h->out);
    std::vector<fs::path> dirs(h->dirs.begin(), h->dirs.end());
    std::vector<rb::NightTrend> nights;
    try {
      nights = rb::LoadHistory(dirs);
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
    rb::WriteHistory(nights, h->out);
    fmt::print("gaitgen robustness history: {} nights; wrote {}/index.html\n", nights.size(), h->out);
    return 0;
  };
  return {Command{app, [o] { return RunRobustness(*o); }}, Command{merge, [m] { return RunMerge(*m); }},
          Command{history, run_history}};
}

}  // namespace gaitgen::app
