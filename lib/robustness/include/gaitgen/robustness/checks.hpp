#pragma once
/// \file checks.hpp
/// The checks of a results document as first-class results. One evaluation, `EvaluateChecks`, is
/// what summary.md, report.html, JUnit XML and the exit code of `gaitgen robustness` (and `merge`)
/// all read, so a verdict means the same everywhere.
///
/// Per scenario:
///  - `runs completed`: no run failed (crashed, killed at the time limit, threw). Cannot be marked
///    as expected to fail: a broken run is never a finding.
///  - `divergence`: at most `max_diverged_fraction` of the runs diverged (default 0: the scenario
///    does not expect divergence; a scenario that probes a blow-up raises it).
///  - `convergence`: at least `min_converged_fraction` of the runs converged from their start
///    before the first event.
///  - per event, `re-convergence after event K (LABEL)`: in at least `min_reconverged_fraction` of
///    the runs the event re-converged within `max_reconvergence_periods` periods.
///  - per world event with a `speed_target`, `speed after event K (LABEL)`: in every run that
///    reached it, speed_fraction ≥ the target's fraction (a run whose window ended before the
///    target's cycles misses it); with `no_fall`, `no fall after event K (LABEL)`: no run fell in
///    the event's window; with `cycles_lost`, `cycles lost after event K (LABEL)`: the median of
///    the runs' cycles lost against the event's target walk is at most the target's max. Each
///    with its own expectation.
///
/// Outcomes, as pytest's xfail(strict=True): a check expected to pass is PASS or FAIL; one marked
/// `expect: fail` (with a reason) is XFAIL while it fails and XPASS once it passes. FAIL and XPASS
/// fail the run. In a shard's partial results the fraction checks are PENDING (decided when the
/// shards are merged); the run checks are decided per shard.

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "gaitgen/io/json.hpp"
#include "gaitgen/robustness/results_schema.hpp"  // ResultsError: "FILE: FIELD: problem"
#include "gaitgen/robustness/scenario.hpp"

namespace gaitgen::robustness {

enum class Outcome { kPass, kFail, kXfail, kXpass, kPending };

/// "PASS", "FAIL", "XFAIL", "XPASS", "PENDING".
std::string_view OutcomeName(Outcome o);

/// Whether `o` fails the run: FAIL and XPASS.
bool Fails(Outcome o);

/// One scenario × event of a results document, over its runs.
struct EventSample {
  std::string label;
  double at = 0.0;
  Expectation expect;
  /// Runs with this event, runs that reached it, re-converged at all, and within the limit.
  int runs = 0, reached = 0, reconverged = 0, within = 0;
  /// Re-convergence periods of the runs that re-converged.
  std::vector<double> periods;
  /// World runs: distance lost against the run's control, m (`distance_lost_m`, when present).
  std::vector<double> distance_lost;
  /// The event's targets (world events; scenario.hpp) and what they measured: speed fractions of
  /// the runs that reached the event (NaN when the window ended before its cycles), falls.
  SpeedTarget speed_target;
  FallTarget no_fall;
  std::vector<double> speed_fractions;
  int fell = 0;
  /// Cycles lost against the target walk of every run that reached the event and has the field
  /// (NaN: no figure; every run when the event has a cycles_lost target).
  CyclesLostTarget cycles_lost_target;
  std::vector<double> cycles_lost;
};

/// One scenario of a results document: its thresholds and what its runs measured.
// clang-tidy 14 reads the io::Json member's noexcept move constructor as throwing (it calls
// nlohmann's assert_invariant); nothing here throws.
// NOLINTNEXTLINE(bugprone-exception-escape)
struct ScenarioSample {
  std::string name, mode;
  Thresholds thresholds;
  int runs = 0, ok = 0, diverged = 0, failed = 0, converged = 0;
  /// Periods to converge from the start, of the runs that converged.
  std::vector<double> convergence_periods;
  /// "seed N: reason" of every failed run (crash, timeout, exception) and every diverged run.
  std::vector<std::string> failed_runs, diverged_runs;
  std::vector<EventSample> events;
  /// The fields that define the scenario's runs (what two results must share to be compared):
  /// everything of its configuration except the description, thresholds, plots and labels.
  io::Json definition;
};

/// The scenarios of `results`, in suite order. `source` names the document in messages. Throws
/// ResultsError (naming the field) for a document that does not have gaitgen's form.
std::vector<ScenarioSample> ReadSamples(const io::Json& results, const std::string& source);

/// Whether `results` holds fewer runs than its suite has (one shard's results).
bool IsPartial(const io::Json& results);

/// One check's result.
struct Check {
  /// The scenario (JUnit classname) and the check's name (JUnit name).
  std::string scenario, name;
  /// Index of the event for a re-convergence check, else -1.
  int event = -1;
  Outcome outcome = Outcome::kPass;
  /// What was measured against what was required, and for XFAIL/XPASS the expectation's reason.
  std::string reason;
};

/// Every check of a results document.
struct Evaluation {
  std::vector<Check> checks;
  /// One shard's results: fraction checks are PENDING.
  bool partial = false;
  int Count(Outcome o) const;
  /// No check FAILs or XPASSes (XFAIL and PENDING count as passing).
  bool Passed() const;
  /// The check of `scenario` called `name`, or nullptr.
  const Check* Find(const std::string& scenario, const std::string& name) const;
  /// "N of M checks pass (P PASS, X XFAIL); F FAIL, Y XPASS" for the report's headline.
  std::string Headline() const;
};

/// Check names, shared by the evaluation, the report and JUnit.
inline constexpr std::string_view kRunsCompletedCheck = "runs completed";
inline constexpr std::string_view kDivergenceCheck = "divergence";
inline constexpr std::string_view kConvergenceCheck = "convergence";
/// "re-convergence after event K (LABEL)", K 1-based.
std::string ReconvergenceCheckName(int event_index, const std::string& label);
/// "speed after event K (LABEL)" and "no fall after event K (LABEL)", K 1-based.
std::string SpeedCheckName(int event_index, const std::string& label);
std::string FallCheckName(int event_index, const std::string& label);
/// "cycles lost after event K (LABEL)", K 1-based.
std::string CyclesLostCheckName(int event_index, const std::string& label);

/// Evaluates every check of `results` (a document gaitgen wrote; throws ResultsError otherwise).
Evaluation EvaluateChecks(const io::Json& results, const std::string& source = "results.json");

/// JSON forms kept in results.json (scenario configuration): thresholds with the convergence
/// check's expectation, and an expectation alone ({} when it expects a pass, else expect/reason).
io::Json ToJson(const Thresholds& t);
io::Json ToJson(const Expectation& e);

}  // namespace gaitgen::robustness
