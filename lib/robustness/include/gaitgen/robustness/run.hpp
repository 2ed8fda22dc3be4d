#pragma once
/// \file run.hpp
/// One robustness run: a scenario at one seed, its timeline applied between steps, measured by
/// the core ConvergenceDetector. Deterministic for (scenario, seed): everything random is drawn
/// from one Rng seeded by the run's seed.

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "gaitgen/core/icr.hpp"
#include "gaitgen/io/json.hpp"
#include "gaitgen/robustness/scenario.hpp"

namespace gaitgen::robustness {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// ICR violations are gaitgen::IcrViolations (gaitgen/core/icr.hpp), tallied with the gait cycles
/// (measured CPG periods) of the stretch they were counted in, so that every figure can be given
/// per gait cycle. World runs count them from the feet's real contacts (world::GaitMonitor, from the
/// first step of walking); controller-only runs on virtual feet: each of the controller's lift-off
/// triggers starts a swing lasting Δφ/2π of the estimated period 1/a; an overlap of a pair counts
/// once per cycle when it lasts longer than kIcrOverlapFraction of the period, and order is judged
/// at each cycle end with gaitgen::OrderViolations on the triggers' times.
/// A run's time splits into three stretches: the learning transient (start to the first
/// convergence, or to the first event when it never converged), recovery (each event to its
/// re-convergence, or to the end of its window when it never re-converged) and the converged gait
/// (the first convergence to the first event, and each re-convergence to the end of its window).
using gaitgen::IcrTally;
using gaitgen::IcrViolations;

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
  /// ICR violations and gait cycles from the event to its re-convergence (the whole window when it
  /// never re-converged), and from the re-convergence to the end of the window.
  IcrTally icr_recovery, icr_reconverged;
  /// World runs: forward distance walked before the event (from the previous event or the start
  /// of walking) and in the window (m); mean speeds over the same stretches (m/s); whether the
  /// robot fell in the window.
  double distance_before_m = kNaN, distance_after_m = kNaN;
  double speed_before_mps = kNaN, speed_after_mps = kNaN;
  bool fell_after = false;
  /// World runs with a paired control (the same seed and learned start, no events): distance the
  /// control walked over the same window (m), and what the run lost against it: control − run, m
  /// and % of the control's (negative: the run walked further).
  double control_distance_m = kNaN, distance_lost_m = kNaN, distance_lost_percent = kNaN;
  /// World runs with a control: the walk this event is judged against, the event's target walk:
  /// a walk with the same seed that learned the controller setting in force after the event
  /// (the set, scale, switch_cpg and gait parts of events 1..k) before it started walking, and
  /// walks it from the start in lockstep, no events. When that setting is the run's own (no
  /// earlier event changed it, or one brought it back) it is the paired control. Its distance over
  /// the window (m), its gait cycles over the window (the window's length × its cycles per second
  /// so far), and what the run lost against it in its gait cycles: `cycles_lost` = (target
  /// distance − run distance) / (target distance / target cycles). NaN when the target walk fell,
  /// diverged, walked less than 2 cm per cycle (it does not walk its setting) or less than one
  /// cycle, and at or after a disable_leg / enable_leg (no target: target_distance_m is NaN too).
  /// A control that keeps the old setting charges an event for the new gait's own pace; the
  /// target walk does not.
  double target_distance_m = kNaN, target_cycles = kNaN, cycles_lost = kNaN;
  /// World runs with a control: the event's first `speed_cycles` gait cycles (its speed_target
  /// cycles, else 5): from the event to the speed_cycles-th end of a gait cycle (measured CPG
  /// period) after it, the time (s), the distance walked and the control's over the same time (m),
  /// and their ratio `transition_speed_fraction`. Then `speed_fraction`: the distance walked over
  /// the next speed_cycles gait cycles over the control's in the same time (the speed the run has
  /// settled to within speed_cycles cycles, against the intact gait). NaN when the window ended
  /// first.
  int speed_cycles = 5;
  double cycles_time_s = kNaN, cycles_distance_m = kNaN, cycles_control_distance_m = kNaN, transition_speed_fraction = kNaN;
  double settled_distance_m = kNaN, settled_control_distance_m = kNaN, speed_fraction = kNaN;
  /// World runs: static stability margin (gaitgen/world/leg_loss.hpp) at every physics step from
  /// the previous event (or the start) to this one and over this event's window: smallest (m) and
  /// the fraction of steps it was positive.
  double margin_min_before_m = kNaN, margin_positive_before = kNaN;
  double margin_min_after_m = kNaN, margin_positive_after = kNaN;
  /// World runs: the legs the controller was told carry load at the end of the window (bit i =
  /// leg i; 63 = all six), and the time from the event to the first change of that mask in the
  /// window, s (0 when told at once; NaN when it never changed).
  int load_mask_after = 63;
  double load_change_delay_s = kNaN;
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
  /// ICR violations over the whole run and split into the three stretches (see IcrTally above).
  IcrTally icr_total, icr_transient, icr_recovery, icr_converged;
  /// World runs: the walker's measures at the end (JSON as the world writes them).
  io::Json world = nullptr;
  /// World runs with events: the paired control run's measures at the end (same form), else null.
  io::Json control = nullptr;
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
