#pragma once
/// \file suite_runner.hpp
/// Runs a suite: every (scenario, seed) pair is one run with a global index; a shard I/N owns the
/// runs whose index ≡ I (mod N). Each run executes in its own child process (fork) under a
/// wall-clock limit, up to `jobs` at once, so a crash or hang becomes that run's failed result.
/// Results depend only on the suite: never on jobs, shards or timing.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "gaitgen/io/json.hpp"
#include "gaitgen/robustness/results_schema.hpp"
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

/// The run was stopped by SIGINT or SIGTERM: every child was killed, the staging folder removed,
/// and the output folder left as it was. Exit code 128 + signal.
struct Interrupted : std::runtime_error {
  explicit Interrupted(int sig);
  int signal;
};

/// An output folder that must not be written (bad input; the message names the flag and why).
struct OutFolderError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

/// Checks an output folder before anything runs. It may be missing (its parent must be a
/// writable folder), an empty folder, or a gaitgen report (a results.json whose `format` is
/// kResultsFormat), which is then replaced whole; anything else is refused unless `force`. A
/// report that holds one shard of a sharded run is refused when `shard` is another shard (two
/// shards never share a folder). A symbolic link to a folder is followed. Throws OutFolderError
/// "FLAG 'PATH': problem".
void CheckOutFolder(const std::filesystem::path& out, bool force, const std::optional<Shard>& shard,
                    const std::string& flag = "--out");

/// How progress is shown on stderr while runs go on.
enum class ProgressStyle {
  kNone,
  /// One line rewritten in place after every run and once a second (for a terminal).
  kTerminal,
  /// Whole lines for a log file or a CI console: one when a tenth more of the runs is done or 30 s
  /// have passed since the last (also while a run is still going), and one at the end.
  kLines,
};

/// How to run.
struct RunnerOptions {
  /// Output folder: the report is assembled in a staging folder beside it and moved into place
  /// when complete (CheckOutFolder says what may be replaced).
  std::filesystem::path out;
  /// Replace `out` even when it is neither empty nor a gaitgen report.
  bool force = false;
  /// Child processes at once, ≥ 1.
  int jobs = 1;
  Shard shard{};
  /// Per-run wall-clock limit, s; ≤ 0 uses the suite's time_limit_s.
  double time_limit_s = 0.0;
  /// Progress on stderr (runs done, failing, time left); the caller decides (TTY, --quiet).
  ProgressStyle progress = ProgressStyle::kNone;
  /// kLines: a line at least this often, s, finished runs or not (the tests shorten it).
  double progress_every_s = 30.0;
};

/// Runs this shard's runs of `suite` and returns the results document (also written to
/// out/results.json together with the report). Each child runs in its own process group, dies
/// with the parent (PR_SET_PDEATHSIG) and has its group killed at the time limit. SIGINT and
/// SIGTERM kill every child and throw Interrupted, leaving `out` as it was. Throws
/// OutFolderError before running anything for an unusable `out`, std::runtime_error for I/O
/// failures.
io::Json RunSuite(const Suite& suite, const RunnerOptions& options);

/// The results document's parts that must agree between any two executions of the same suite
/// (everything except "execution", which records jobs, shards and wall times).
io::Json ComparableResults(const io::Json& results);

/// Merges the results.json of shard folders `dirs` into `out` (results, traces, report), assembled
/// in a staging folder and moved into place only when complete: a failed merge leaves `out` as it
/// was. Every input is validated first (ReadResultsFolder). Throws ResultsError (an
/// std::invalid_argument) "FILE: FIELD: problem" for a malformed file, files from different
/// suites or versions, overlapping or missing runs; OutFolderError for an unusable `out`,
/// including one that is or contains an input.
io::Json MergeResults(const std::vector<std::filesystem::path>& dirs, const std::filesystem::path& out, bool force = false);

}  // namespace gaitgen::robustness
