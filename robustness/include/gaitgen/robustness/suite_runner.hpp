#pragma once
/// \file suite_runner.hpp
/// Runs a suite: every (scenario, seed) pair is one run with a global index; a shard I/N owns the
/// runs whose index ≡ I (mod N). Each run executes in its own child process (fork) under a
/// wall-clock limit, up to `jobs` at once, so a crash or hang becomes that run's failed result.
/// Results depend only on the suite: never on jobs, shards or timing.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "gaitgen/io/json.hpp"
#include "gaitgen/robustness/scenario.hpp"

namespace gaitgen::robustness {

/// One planned run.
struct PlannedRun {
  /// Global index in the suite, 0-based, in scenario then seed order.
  int index = 0;
  /// Index of its scenario in Suite::scenarios.
  int scenario = 0;
  std::uint64_t seed = 0;
  /// Whether it writes a trace for the report's plots (the scenario's first `traced_seeds` seeds).
  bool traced = false;
};

/// Every run of `suite`, in index order.
std::vector<PlannedRun> PlanRuns(const Suite& suite);

/// Shard I of N (0 ≤ I < N).
struct Shard {
  int index = 0;
  int count = 1;
};

/// Parses "I/N" (throws std::invalid_argument naming the value and what was expected).
Shard ParseShard(const std::string& text);

/// The shard from the environment: SLURM_ARRAY_TASK_ID with SLURM_ARRAY_TASK_COUNT, or
/// JOB_COMPLETION_INDEX (Kubernetes Indexed Job) with GAITGEN_SHARD_COUNT. std::nullopt when
/// neither is set; throws std::invalid_argument for malformed or inconsistent values.
std::optional<Shard> ShardFromEnvironment();

/// How to run.
struct RunnerOptions {
  /// Output folder (created); results.json, summary.md, report.html and traces/ go there.
  std::filesystem::path out;
  /// Child processes at once, ≥ 1.
  int jobs = 1;
  Shard shard{};
  /// Per-run wall-clock limit, s; ≤ 0 uses the suite's time_limit_s.
  double time_limit_s = 0.0;
  /// Progress on stderr (runs done, failing, time left); the caller decides (TTY, --quiet).
  bool progress = false;
};

/// Runs this shard's runs of `suite` and returns the results document (also written to
/// out/results.json together with the report). Throws std::runtime_error for I/O failures.
io::Json RunSuite(const Suite& suite, const RunnerOptions& options);

/// The results document's parts that must agree between any two executions of the same suite
/// (everything except "execution", which records jobs, shards and wall times).
io::Json ComparableResults(const io::Json& results);

/// Merges the results.json of shard folders `dirs` into `out` (results, traces, report).
/// Throws std::runtime_error when they come from different suites or versions, overlap, or
/// leave runs missing.
io::Json MergeResults(const std::vector<std::filesystem::path>& dirs, const std::filesystem::path& out);

}  // namespace gaitgen::robustness
