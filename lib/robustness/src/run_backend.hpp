#pragma once
/// \file run_backend.hpp
/// What a robustness run drives: the written interface between the run loop (run.cpp: events,
/// noise, convergence, ICR, trace) and the thing that takes one step at a time. A backend is a
/// concept, not a base class: the loop is a template over it, so a step costs no virtual call and
/// nothing in it allocates (the loop runs 60000 steps per controller-only run of the default suite).
///
/// Three backends exist (run.cpp): the learning controller alone, the hand-set reference alone,
/// and the Bullet hexapod with its controller inside (plus a paired control walk). Controller-only
/// backends model RunBackend; the world backend models WorldRunBackend, and the loop reads the
/// world's measures only when `kWorld` says they exist (if constexpr), so a controller-only backend
/// carries no stubs for them.

#include <concepts>
#include <cstdint>
#include <string>

#include "gaitgen/core/controller.hpp"
#include "gaitgen/core/convergence.hpp"
#include "gaitgen/core/icr.hpp"
#include "gaitgen/robustness/run.hpp"
#include "gaitgen/robustness/scenario.hpp"

namespace gaitgen::robustness {

/// A backend the run loop can step. Every member the loop calls, with what it must mean:
/// - `B::kWorld` (static constexpr bool): whether it is a world run (then it models
///   WorldRunBackend too).
/// - `StepTime()`: the time one loop step advances, in the scenario's unit (dt for a controller,
///   the physics step in seconds for the world). Constant over the run.
/// - `Step(offset)`: takes one loop step, `offset` added to the state the learner observes
///   (observation noise; a backend may ignore it). Returns the controller steps it took (1 for a
///   controller, 0 or more per physics step in the world). Must not allocate.
/// - `ControllerTime()`: controller steps taken times dt, CPG time units.
/// - `Controller()`: the controller events act on (SetParameter, KickCpg, ...) and that the loop
///   snapshots after every step.
/// - `Triggers()`: the lift-off bits of the last loop step (in the world the OR over its controller
///   steps, so none is missed).
/// - `Cycles(detector)`: gait cycles so far, as ICR tallies count them (icr.hpp).
/// - `Icr(virtual_feet)`: the cumulative ICR violations; controller-only backends return the
///   loop's virtual-feet counts, the world its real contacts' counts.
/// - `Diverged()`: the backend's own blow-up check (the loop checks the controller itself).
/// - `AfterEvent()`: called after each event is applied (the reference told of events recalibrates).
/// - `Finish(result)`: fills what only the backend knows at the end (the world's measures).
template <class B>
concept RunBackend = requires(B& b, const B& cb, const CpgVector& offset, const ConvergenceDetector& d,
                              const IcrViolations& virtual_feet, RunResult& r) {
  { B::kWorld } -> std::convertible_to<bool>;
  { cb.StepTime() } -> std::same_as<double>;
  { b.Step(offset) } -> std::same_as<long>;
  { cb.ControllerTime() } -> std::same_as<double>;
  { b.Controller() } -> std::same_as<AnyController&>;
  { cb.Triggers() } -> std::same_as<std::uint8_t>;
  { cb.Cycles(d) } -> std::same_as<long>;
  { cb.Icr(virtual_feet) } -> std::same_as<IcrViolations>;
  { cb.Diverged() } -> std::same_as<bool>;
  b.AfterEvent();
  cb.Finish(r);
};

/// A backend that walks a robot: the world's side of events and the per-event world measures
/// (EventResult's distances, speeds, margins and load mask; run.hpp says what each means).
/// - `ApplyWorld(event)`: the world part of an event (push, leg, friction, terrain); other kinds
///   are ignored.
/// - `Distance()`: forward distance walked so far, m. `HasControl()`: whether a paired control walk
///   (same start, no events) runs in lockstep; `ControlDistance()`: its distance, m.
/// - `FellSince(t)`: whether the robot fell at or after walking time t, s.
/// - `MarginMin()`, `MarginPositive()`: the stability margin's smallest value (m) and the fraction
///   of steps it was positive since `StartMarginWindow()`.
/// - `LoadMask()`: the legs the controller is told carry load (bit i = leg i).
/// - `Target(k)`: event k's target walk so far (run.hpp, EventResult::target_distance_m), the
///   control's when the event keeps the run's setting; `RetireTarget(k)` once k's window closed.
/// - `TraceWorld(row)`: appends the world's columns of a trace row (run.cpp's header).
/// A walk's distance so far (m), its gait cycles ended so far, and whether it is a walk to judge
/// against: false once it fell or diverged, and for an event whose target walk is not defined
/// (at or after a leg's loss or return).
struct WalkMark {
  double distance_m = 0.0;
  long cycles = 0;
  bool usable = true;
};

template <class B>
concept WorldRunBackend = RunBackend<B> && B::kWorld && requires(B& b, const B& cb, const Event& e, double t, std::string& row) {
  b.ApplyWorld(e);
  { cb.Distance() } -> std::same_as<double>;
  { cb.HasControl() } -> std::same_as<bool>;
  { cb.ControlDistance() } -> std::same_as<double>;
  { cb.FellSince(t) } -> std::same_as<bool>;
  { cb.MarginMin() } -> std::same_as<double>;
  { cb.MarginPositive() } -> std::same_as<double>;
  b.StartMarginWindow();
  { cb.LoadMask() } -> std::same_as<int>;
  { cb.Target(std::size_t{0}) } -> std::same_as<WalkMark>;
  b.RetireTarget(std::size_t{0});
  cb.TraceWorld(row);
};

}  // namespace gaitgen::robustness
