#pragma once
/// \file run.hpp
/// One robustness run: a scenario at one seed, its timeline applied between steps, measured by
/// the core ConvergenceDetector. Deterministic for (scenario, seed): everything random is drawn
/// from one Rng seeded by the run's seed.

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "gaitgen/io/json.hpp"
#include "gaitgen/robustness/scenario.hpp"

namespace gaitgen::robustness {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Inter-leg coordination rule violations (ICR, paper §3): (i) two consecutive ipsilateral legs in the
/// air at once, (iii) a contralateral pair in the air at once, (ii) lift-offs out of order.
/// Controller-only runs count them on virtual feet: each lift-off trigger starts a swing lasting
/// Δφ/2π of the estimated period 1/a; an overlap counts once when it lasts longer than
/// kIcrOverlapFraction of the period. Order violations are counted in world runs only.
struct IcrCounts {
  long ipsilateral = 0;
  long contralateral = 0;
  long order = 0;
  long Total() const { return ipsilateral + contralateral + order; }
};

/// Overlap of two swings that counts as a violation, fraction of the period, in (0, 1).
inline constexpr double kIcrOverlapFraction = 0.05;

/// What one event did to one run.
struct EventResult {
  /// Event time, scenario time unit.
  double time = 0.0;
  std::string label;
  std::string kind;
  /// False when the run ended (diverged) before the event.
  bool reached = false;
  /// Whether the detector held convergence just before the event.
  bool converged_before = false;
  /// Re-converged before the next event / the end of the run.
  bool reconverged = false;
  /// From the event to the start of the re-converged streak: CPG time units, CPG periods, seconds.
  /// NaN when it never re-converged within its window.
  double reconvergence_time = kNaN;
  double reconvergence_periods = kNaN;
  double reconvergence_s = kNaN;
  /// The end of this event's window (next event or end of run), scenario time unit.
  double window_end = 0.0;
  /// Measured CPG period before the event and at the end of its window, CPG time units.
  double period_before = kNaN;
  double period_after = kNaN;
  /// Errors of the last convergence check of the window.
  double frequency_error_after = kNaN, order_error_after = kNaN, timing_error_after = kNaN;
  /// ICR violations from the previous event (for the first event: from the initial convergence,
  /// or the start if it never converged) to this one, and in this event's window.
  IcrCounts icr_before, icr_after;
  /// World runs: forward distance walked before and in the window (m), falls in the window.
  double distance_before_m = kNaN, distance_after_m = kNaN;
  bool fell_after = false;
};

/// One run's result. `status`: "ok", "diverged" (NaN/blow-up detected: a result) or "failed"
/// (crash, hang past the time limit, exception: `reason` says which).
struct RunResult {
  int index = 0;
  std::string scenario;
  std::uint64_t seed = 0;
  std::string status = "ok";
  std::string reason;
  /// Time the divergence was detected, scenario time unit (NaN if none).
  double diverged_at = kNaN;
  /// Converged from the random start before the first event (or the end).
  bool converged_initially = false;
  double initial_convergence_time = kNaN;
  double initial_convergence_periods = kNaN;
  double initial_convergence_s = kNaN;
  /// Final state.
  bool converged_at_end = false;
  double final_a = kNaN, final_period = kNaN;
  double final_frequency_error = kNaN, final_order_error = kNaN, final_timing_error = kNaN;
  IcrCounts icr_total;
  /// World runs: the walker's measures at the end (JSON as the world writes them).
  io::Json world = nullptr;
  std::vector<EventResult> events;
  /// Relative path of the trace CSV in the output folder ("" if not traced).
  std::string trace;
};

/// Runs `scenario` at `seed`. `trace_path` (empty: no trace) receives a CSV of the learning
/// variables; `trace_name` is what the result records. Never throws for numeric trouble
/// (divergence is the result); throws std::runtime_error for an impossible configuration.
RunResult RunScenario(const Scenario& scenario, std::uint64_t seed, int index, const std::string& trace_path,
                      const std::string& trace_name);

/// A failed-run result (crash, timeout) for `scenario` at `seed`.
RunResult FailedRun(const Scenario& scenario, std::uint64_t seed, int index, const std::string& reason);

/// The one JSON form of a run (results.json, merge and the report read it).
io::Json ToJson(const RunResult& r);

/// The scenario as JSON (every field that reproduces its runs, including the controller
/// configuration the seed starts from).
io::Json ToJson(const Scenario& s);

}  // namespace gaitgen::robustness
