#pragma once
/// \file compare.hpp
/// Night against night: `gaitgen robustness compare OLD NEW`. Per scenario, the convergence row
/// (runs from their start) and one row per event; per row, the converged / re-converged fraction
/// (Fisher's exact test, effect: difference of proportions NEW − OLD), the (re-)convergence periods
/// and, in world runs with a control, the distance lost (Mann-Whitney U, effect: Cliff's delta,
/// positive when NEW is larger). A change is a regression when it is significant (p < alpha) and
/// at least as large as the suite's (or the command line's) minimum effect; improvements the same
/// the other way.

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "gaitgen/io/json.hpp"
#include "gaitgen/robustness/scenario.hpp"

namespace gaitgen::robustness {

/// OLD and NEW come from different suites (and --allow-suite-change was not given).
struct SuiteMismatch : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Command-line overrides of the compare thresholds (unset: the NEW suite's `compare:`, else the
/// defaults of CompareThresholds).
struct CompareOverrides {
  std::optional<double> alpha, fraction_drop, periods_increase_pct, periods_increase, distance_increase_pct, distance_increase_m,
      cycles_increase_pct, cycles_increase;
};

struct CompareOptions {
  CompareOverrides overrides;
  /// Compare the scenarios both results have with the same definition, instead of refusing.
  bool allow_suite_change = false;
};

enum class Change { kNone, kRegression, kImprovement, kUntested };

/// One measure of one row.
struct CompareRow {
  std::string scenario;
  /// "convergence" or "event K: LABEL".
  std::string row;
  /// "converged fraction", "re-converged fraction", "convergence periods", "re-convergence periods",
  /// "distance lost (m)".
  std::string measure;
  /// Shown values: "17/20 (85%)" or "median 12.3 (n = 20)".
  std::string old_value, new_value;
  /// NEW − OLD: difference of proportions, or of medians (with % of OLD's).
  std::string change;
  /// "Δp = −0.15" or "δ = 0.42".
  std::string effect;
  double p = 1.0;
  /// "exact" or "normal approximation" for U.
  std::string test;
  Change verdict = Change::kNone;
  /// Why untested, or what the verdict rests on.
  std::string note;
};

struct Comparison {
  std::string old_source, new_source, suite, old_commit, new_commit;
  CompareThresholds thresholds;
  /// Where the thresholds came from: "defaults", "suite", "suite and command line", ...
  std::string thresholds_from;
  std::vector<CompareRow> rows;
  /// The part of the suite NEW ran ("--only 'P' ..."), empty for the whole suite.
  std::string part;
  /// Scenarios not compared and why (only with allow_suite_change).
  std::vector<std::string> skipped;
  /// NEW's runs that failed (crashed, timed out) in the compared scenarios: "scenario seed N: reason".
  std::vector<std::string> new_failed_runs;
  int Count(Change c) const;
  /// No regression and no failed run in NEW.
  bool Passed() const;
};

/// Compares two results documents (`*_source` name them in messages). Throws ResultsError for a
/// malformed document and SuiteMismatch for different suites without allow_suite_change.
Comparison CompareResults(const io::Json& old_results, const std::string& old_source, const io::Json& new_results,
                          const std::string& new_source, const CompareOptions& options);

/// Reads a results document: a results.json file or a folder holding one. Throws ResultsError.
io::Json ReadResults(const std::string& path);

/// The comparison as Markdown (stdout, compare.md, a CI job summary) and as a self-contained page.
std::string CompareMarkdown(const Comparison& c);
std::string CompareHtml(const Comparison& c);

}  // namespace gaitgen::robustness
