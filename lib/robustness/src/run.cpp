#include "gaitgen/robustness/run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <memory>
#include <optional>
#include <stdexcept>
#include <thread>

#include "gaitgen/core/controller_variants.hpp"
#include "gaitgen/core/convergence.hpp"
#include "gaitgen/core/measures.hpp"
#include "gaitgen/core/random.hpp"
#include "gaitgen/core/reference_controller.hpp"
#include "gaitgen/io/files.hpp"
#include "gaitgen/robustness/checks.hpp"
#include "run_backend.hpp"

#ifdef GAITGEN_HAVE_WORLD
#include "gaitgen/world/walker.hpp"
#include "gaitgen/world/world_json.hpp"
#endif

namespace gaitgen::robustness {

namespace {

/// Virtual feet of a controller-only run (see run.hpp): the controller's own lift-off triggers
/// start swings; overlaps count once per pair and cycle, order is judged at each cycle end. The
/// pairs are the gait pattern's own (GaitPattern::contralateral_pairs, ipsilateral_pairs), the
/// same the order rule and the world's GaitMonitor judge.
class VirtualFeet {
 public:
  void Update(std::uint8_t triggers, const GaitPattern& pattern, double a, double time, double dt, IcrViolations& counts) {
    const double period = a > 0.0 ? 1.0 / a : 0.0;
    const double swing_fraction = pattern.SwingFraction();
    for (int i = 0; i < kLegs; ++i)
      if ((triggers & (1u << i)) != 0u) {
        swing_end_[static_cast<std::size_t>(i)] = time - dt + swing_fraction * period;
        last_lift_off_[static_cast<std::size_t>(i)] = time - dt;
      }
    auto overlap = [&](const auto& pairs, int n_pairs, std::size_t first, long& count) {
      for (int k = 0; k < n_pairs; ++k) {
        const auto& pair = pairs[static_cast<std::size_t>(k)];
        const std::size_t p = first + static_cast<std::size_t>(k);
        const bool both = InAir(pair[0], time) && InAir(pair[1], time);
        overlap_[p] = both ? overlap_[p] + dt : 0.0;
        if (both && !counted_[p] && period > 0.0 && overlap_[p] > kIcrOverlapFraction * period) {
          counted_[p] = true;
          ++count;
        }
      }
    };
    overlap(pattern.contralateral_pairs, pattern.contralateral_count, 0, counts.contralateral);
    overlap(pattern.ipsilateral_pairs, pattern.ipsilateral_count, pattern.contralateral_pairs.size(), counts.ipsilateral);
  }
  /// A gait cycle of `period` ended at `time`.
  void CycleEnd(const GaitPattern& pattern, double time, double period, IcrViolations& counts) {
    if (period > 0.0) counts.order += OrderViolations(pattern, last_lift_off_, time, period);
    counted_.fill(false);
  }

 private:
  bool InAir(int leg, double time) const { return leg < kLegs && swing_end_[static_cast<std::size_t>(leg)] > time; }
  static constexpr std::size_t kPairs =
      std::tuple_size_v<decltype(GaitPattern::contralateral_pairs)> + std::tuple_size_v<decltype(GaitPattern::ipsilateral_pairs)>;
  std::array<double, kLegs> swing_end_{-1, -1, -1, -1, -1, -1};
  std::array<double, kLegs> last_lift_off_{kNaN, kNaN, kNaN, kNaN, kNaN, kNaN};
  std::array<double, kPairs> overlap_{};
  std::array<bool, kPairs> counted_{};
};

io::Json IcrJson(const IcrTally& t) {
  const IcrViolations& c = t.violations;
  return {{"ipsilateral", c.ipsilateral}, {"contralateral", c.contralateral},     {"order", c.order}, {"total", c.Total()},
          {"cycles", t.cycles},           {"per_cycle", io::Number(t.PerCycle())}};
}

[[noreturn]] void Fault(const std::string& what) {
  // Default dispositions first, so the run dies by the signal even under a sanitizer's handler.
  if (what == "abort") {
    std::signal(SIGABRT, SIG_DFL);
    std::abort();
  }
  if (what == "segv") {
    std::signal(SIGSEGV, SIG_DFL);
    std::raise(SIGSEGV);
  }
  for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
}

CpgVector RandomUnit(Rng& rng, int dim) {
  CpgVector v = CpgVector::Zero();
  double norm = 0.0;
  while (norm < 1e-9) {
    norm = 0.0;
    for (int k = 0; k < dim; ++k) {
      v[k] = rng.Normal();
      norm += v[k] * v[k];
    }
    norm = std::sqrt(norm);
  }
  return v / norm;
}

#ifdef GAITGEN_INJECTED_RECOVERY_REGRESSION
/// Test builds only (tests/ci: gaitgen_recovery_regressed, the robustness gate's own test; never
/// the normal build): a controller that recovers worse. Every event also cuts the frequency
/// estimator's gains kappa and kappa_relative to a third and switches off period_jump and
/// period_drift (which would re-learn a jumped period from one pulse interval and hide the cut),
/// so after an event that changes the rhythm the learned frequency follows it about three times
/// slower, with the plain preset and the default alike; the start is unchanged.
void InjectRecoveryRegression(AnyController& c) {
  for (const char* gain : {"kappa", "kappa_relative"})
    if (const auto v = GetParameter(c, gain)) SetParameter(c, gain, *v / 3.0);
  for (const char* jump : {"period_jump", "period_drift"}) SetParameter(c, jump, 0.0);
}
#endif

/// Applies the controller part of an event (all kinds except world ones and faults).
void ApplyToController(const Event& e, AnyController& c, const ControllerConfig& config, Rng& rng, double& sigma) {
  switch (e.kind) {
    case EventKind::kSetParameter:
      for (const auto& [name, value] : e.parameters)
        if (!SetParameter(c, name, value))
          throw std::runtime_error(fmt::format("parameter '{}' does not exist for the {} CPG", name, CpgName(KindOf(c))));
      break;
    case EventKind::kScaleParameter:
      for (const auto& [name, factor] : e.parameters) {
        const auto old = GetParameter(c, name);
        if (!old) throw std::runtime_error(fmt::format("parameter '{}' does not exist for the {} CPG", name, CpgName(KindOf(c))));
        SetParameter(c, name, *old * factor);
      }
      break;
    case EventKind::kSwitchCpg:
      if (!SwitchCpg(c, e.cpg, config)) throw std::runtime_error(fmt::format("cannot switch to {}", CpgName(e.cpg)));
      break;
    case EventKind::kSetGait: SetGait(c, e.gait); break;
    case EventKind::kKick:
      KickCpg(c, e.random_magnitude > 0.0 ? CpgVector(e.random_magnitude * RandomUnit(rng, DimensionOf(c))) : e.kick);
      break;
    case EventKind::kNoise: sigma = e.sigma; break;
    case EventKind::kFault: Fault(e.fault);
    default: break;
  }
}

struct TraceWriter {
  std::string text;
  bool world = false;
  void Header() {
    text = "t,a,inv_period,epsilon,phi1,phi2,phi3,phi4,phi5,phi6,frequency_error,order_error,timing_error,triggers";
    // World runs: the body's path and feet for the plots, then its height, orientation and the
    // joint angles for the report's 3D replay (positions 0.01 mm, angles 0.1 mrad: enough to
    // draw, and a fifth of the row of full precision).
    if (world) {
      text += ",x,y,contacts,z,roll,pitch,yaw";
      for (int i = 1; i <= kLegs; ++i)
        for (const char* j : {"coxa", "femur", "tibia"}) text += fmt::format(",q{}_{}", i, j);
    }
    text += "\n";
  }
};

/// Where the ICR violations of the current stretch of a run go (see run.hpp).
struct IcrBook {
  /// Cumulative violations and cycles at the start of the current stretch.
  IcrTally mark;
  /// The run-level tally of the current stretch, and the event's (nullptr: none).
  IcrTally* run = nullptr;
  IcrTally* event = nullptr;
  /// Cumulative tallies at the last few convergence checks (a convergence is dated to the first
  /// check of its streak, hold_periods checks before it is known).
  std::vector<std::pair<double, IcrTally>> at_checks;
  std::size_t next_check = 0;

  static IcrTally Minus(const IcrTally& a, const IcrTally& b) { return {a.violations - b.violations, a.cycles - b.cycles}; }
  /// Closes the current stretch at cumulative `now` and starts the next one there.
  void Close(const IcrTally& now, IcrTally* next_run, IcrTally* next_event) {
    const IcrTally d = Minus(now, mark);
    if (run) *run += d;
    if (event) *event += d;
    mark = now;
    run = next_run;
    event = next_event;
  }
  void Check(double time, const IcrTally& now) {
    if (at_checks.empty()) return;
    at_checks[next_check] = {time, now};
    next_check = (next_check + 1) % at_checks.size();
  }
  /// The cumulative tally at the check made at `time` (`fallback` if it is no longer kept).
  IcrTally AtCheck(double time, const IcrTally& fallback) const {
    for (const auto& [t, tally] : at_checks)
      if (t == time) return tally;
    return fallback;
  }
};

/// An event's result before the run reaches it.
EventResult NewEventResult(const Event& ev) {
  EventResult e;
  e.time = ev.time;
  e.label = ev.label;
  e.kind = std::string(EventKindName(ev.kind));
  return e;
}

/// The events of a run in time order: which is due next and which is in force.
struct EventSchedule {
  const std::vector<Event>& events;
  /// Index of the next event to apply.
  std::size_t next = 0;
  /// Index of the last applied event, −1 before the first.
  int current = -1;
  /// Controller time at which each event was applied (NaN until then), CPG time units.
  std::vector<double> controller_time;

  explicit EventSchedule(const std::vector<Event>& list) : events(list), controller_time(list.size(), kNaN) {}
  /// The next event if its time has come by loop time `t`, else nullptr.
  const Event* Due(double t) const { return next < events.size() && events[next].time <= t + 1e-9 ? &events[next] : nullptr; }
};

/// Gaussian noise on the state the learner observes (the `noise` event), drawn from the events'
/// stream: σ = 0 (the start) draws nothing.
struct ObservationNoise {
  double sigma = 0.0;
  CpgVector Draw(Rng& rng, int dim) const {
    CpgVector offset = CpgVector::Zero();
    if (sigma > 0.0)
      for (int i = 0; i < dim; ++i) offset[i] = sigma * rng.Normal();
    return offset;
  }
};

/// The world measures of the current event's window (EventResult, run.hpp): distance and speed
/// since the previous event, the stability margin, the load mask's first change, and the speed of
/// the event's first speed_cycles gait cycles and of the next speed_cycles against the control walk.
/// A target walk that covers less than this per gait cycle does not walk its setting (the
/// slowest gait the controller walks, the wave, covers about 0.07 m per cycle), so the gait cycles
/// of its travel measure nothing: such an event has no cycles-lost figure.
constexpr double kMinTargetStrideM = 0.02;

struct WorldEventWindow {
  double distance_at_event = 0.0, time_at_event = 0.0, control_at_event = 0.0;
  long cycles_at_event = 0;
  /// The first speed_cycles cycles are under way; then the next speed_cycles (`settled`).
  bool speed_pending = false, settled = false;
  double distance_at_cycles = 0.0, control_at_cycles = 0.0;
  /// The event in force (index into the scenario's events) and its target walk at its start.
  std::size_t event = 0;
  WalkMark target_at_event;
  /// The load mask just before the event's world part was applied.
  int mask_at_event = 63;

  /// Before event `ev` (result `e`) is applied at loop time `t`, `cycles` gait cycles into the run:
  /// closes the stretch before it and starts its window.
  template <WorldRunBackend B>
  void Open(B& b, std::size_t index, const Event& ev, EventResult& e, double t, long cycles) {
    event = index;
    target_at_event = b.Target(index);
    e.distance_before_m = b.Distance() - distance_at_event;
    if (t > time_at_event) e.speed_before_mps = e.distance_before_m / (t - time_at_event);
    distance_at_event = b.Distance();
    if (b.HasControl()) control_at_event = b.ControlDistance();
    e.margin_min_before_m = b.MarginMin();
    e.margin_positive_before = b.MarginPositive();
    b.StartMarginWindow();
    cycles_at_event = cycles;
    e.speed_cycles = ev.speed_target.set ? ev.speed_target.cycles : 5;
    speed_pending = b.HasControl();
    time_at_event = t;
  }
  /// Applies the world part of `ev` and notes whether it changed the load mask at once.
  template <WorldRunBackend B>
  void Apply(B& b, const Event& ev, EventResult& e) {
    mask_at_event = b.LoadMask();
    b.ApplyWorld(ev);
    if (b.LoadMask() != mask_at_event) e.load_change_delay_s = 0.0;
  }
  /// After the loop step that ended at time `t`, `cycles` gait cycles into the run.
  template <WorldRunBackend B>
  void Update(const B& b, EventResult& e, double t, long cycles) {
    if (std::isnan(e.load_change_delay_s) && b.LoadMask() != mask_at_event) e.load_change_delay_s = t - e.time;
    if (speed_pending && cycles - cycles_at_event >= e.speed_cycles) {
      speed_pending = false;
      e.cycles_time_s = t - time_at_event;
      e.cycles_distance_m = b.Distance() - distance_at_event;
      e.cycles_control_distance_m = b.ControlDistance() - control_at_event;
      if (std::abs(e.cycles_control_distance_m) > 0.0)
        e.transition_speed_fraction = e.cycles_distance_m / e.cycles_control_distance_m;
      distance_at_cycles = b.Distance();
      control_at_cycles = b.ControlDistance();
      settled = true;
    }
    if (settled && cycles - cycles_at_event >= 2L * e.speed_cycles) {
      settled = false;
      e.settled_distance_m = b.Distance() - distance_at_cycles;
      e.settled_control_distance_m = b.ControlDistance() - control_at_cycles;
      if (std::abs(e.settled_control_distance_m) > 0.0) e.speed_fraction = e.settled_distance_m / e.settled_control_distance_m;
    }
  }
  /// The window of event `e` ends at `end_time`.
  template <WorldRunBackend B>
  void Close(B& b, EventResult& e, double end_time) {
    e.distance_after_m = b.Distance() - distance_at_event;
    if (end_time > e.time) e.speed_after_mps = e.distance_after_m / (end_time - e.time);
    e.fell_after = b.FellSince(e.time);
    e.margin_min_after_m = b.MarginMin();
    e.margin_positive_after = b.MarginPositive();
    e.load_mask_after = b.LoadMask();
    speed_pending = false;
    settled = false;
    if (b.HasControl()) {
      e.control_distance_m = b.ControlDistance() - control_at_event;
      e.distance_lost_m = e.control_distance_m - e.distance_after_m;
      if (std::abs(e.control_distance_m) > 0.0) e.distance_lost_percent = 100.0 * e.distance_lost_m / e.control_distance_m;
      const WalkMark target = b.Target(event);
      e.target_distance_m = target.distance_m - target_at_event.distance_m;
      // The target walks its setting from the start, so its rhythm is its mean one: cycles over
      // the window = the window's length × its cycles per second so far (whole cycle ends counted
      // in the window alone would be off by up to one cycle).
      if (end_time > 0.0) e.target_cycles = (end_time - time_at_event) * static_cast<double>(target.cycles) / end_time;
      if (target.usable && target_at_event.usable && e.target_cycles >= 1.0 &&
          e.target_distance_m >= kMinTargetStrideM * e.target_cycles)
        e.cycles_lost = (e.target_distance_m - e.distance_after_m) / (e.target_distance_m / e.target_cycles);
      b.RetireTarget(event);
    }
  }
};

/// One run's loop: one backend step at a time, and around each step the run's jobs, each a
/// member below: the events whose time has come (ApplyDueEvents), observation noise
/// (ObservationNoise), divergence (Diverged), the convergence detector, the virtual feet and the
/// ICR book (Observe), initial and re-convergence (RecordConvergence), the world's per-event
/// measures (WorldEventWindow) and the trace (TraceRow). Nothing in a step allocates.
template <RunBackend Backend>
class RunLoop {
 public:
  static constexpr bool kWorld = Backend::kWorld;

  RunLoop(const Scenario& sc, std::uint64_t seed, Backend& b, const ControllerConfig& config, RunResult& r, TraceWriter* trace)
      : sc_(sc),
        b_(b),
        config_(config),
        r_(r),
        trace_(trace),
        rng_(seed ^ 0x9E3779B97F4A7C15ull),  // events' own stream, distinct from the initialisation's
        detector_(sc.tolerances),
        schedule_(sc.events),
        start_ct_(b.ControllerTime()),
        last_ct_(start_ct_) {
    book_.at_checks.assign(static_cast<std::size_t>(sc.tolerances.hold_periods) + 2, {kNaN, IcrTally{}});
    book_.run = &r.icr_transient;
    for (const Event& ev : sc.events) r.events.push_back(NewEventResult(ev));
  }

  void Run() {
    const double step_time = b_.StepTime();
    const long steps = static_cast<long>(std::llround(sc_.duration / step_time));
    const int trace_every = static_cast<int>(std::max<long>(1, steps / 2000));
    for (long k = 1; k <= steps; ++k) {
      ApplyDueEvents(static_cast<double>(k - 1) * step_time);
      const long controller_steps = b_.Step(noise_.Draw(rng_, DimensionOf(b_.Controller())));
      const double t = static_cast<double>(k) * step_time;
      if constexpr (kWorld)
        if (schedule_.current >= 0) window_.Update(b_, CurrentEvent(), t, b_.Cycles(detector_));
      const ControllerSnapshot s = Snapshot(b_.Controller());
      if (Diverged(s, t)) return;
      if (controller_steps > 0) Observe(s);
      RecordConvergence();
      if (trace_ != nullptr && k % trace_every == 0) TraceRow(t, s);
    }
    Finish(static_cast<double>(steps) * step_time);
  }

 private:
  EventResult& CurrentEvent() { return r_.events[static_cast<std::size_t>(schedule_.current)]; }
  IcrTally Tally() const { return {b_.Icr(icr_), b_.Cycles(detector_)}; }

  /// Applies, between two steps, every event due by loop time `t`: closes the window of the one in
  /// force, measures what the new one's result needs from before it, acts on the controller (and
  /// the world), and restarts the convergence detector at the event.
  void ApplyDueEvents(double t) {
    while (const Event* ev = schedule_.Due(t)) {
      CloseEvent(t);
      EventResult& e = r_.events[schedule_.next];
      e.reached = true;
      e.converged_before = detector_.converged;
      e.period_before = detector_.meter.period;
      book_.run = &r_.icr_recovery;
      book_.event = &e.icr_recovery;
      if constexpr (kWorld) window_.Open(b_, schedule_.next, *ev, e, t, b_.Cycles(detector_));
      ApplyToController(*ev, b_.Controller(), config_, rng_, noise_.sigma);
#ifdef GAITGEN_INJECTED_RECOVERY_REGRESSION
      InjectRecoveryRegression(b_.Controller());
#endif
      if constexpr (kWorld) window_.Apply(b_, *ev, e);
      b_.AfterEvent();
      const double ct = b_.ControllerTime();
      schedule_.controller_time[schedule_.next] = ct;
      detector_.Restart(ct);
      schedule_.current = static_cast<int>(schedule_.next);
      ++schedule_.next;
    }
  }

  /// Ends the current stretch of ICR counts and, if an event is in force, its window at `end_time`.
  void CloseEvent(double end_time) {
    book_.Close(Tally(), nullptr, nullptr);
    if (schedule_.current < 0) return;
    EventResult& e = CurrentEvent();
    e.window_end = end_time;
    e.period_after = detector_.meter.period;
    e.frequency_error_after = detector_.last.frequency_error;
    e.order_error_after = detector_.last.order_error;
    e.timing_error_after = detector_.last.timing_error;
    if constexpr (kWorld) window_.Close(b_, e, end_time);
  }

  /// A non-finite or blown-up controller, or the backend's own check, ends the run as "diverged"
  /// at time `t` (a result).
  bool Diverged(const ControllerSnapshot& s, double t) {
    if (IsFiniteSnapshot(s) && !b_.Diverged()) return false;
    r_.status = "diverged";
    r_.reason = fmt::format("NaN or blow-up detected at t = {:.4g}", t);
    r_.diverged_at = t;
    CloseEvent(t);
    r_.icr_total = Tally();
    return true;
  }

  /// After a loop step with controller steps: the detector, the virtual feet (controller-only)
  /// and the ICR book read the controller's own lift-offs (in the world the OR of its trigger bits
  /// over the physics step, so none is missed).
  void Observe(const ControllerSnapshot& s) {
    ControllerSnapshot seen = s;
    seen.triggers = b_.Triggers();
    const double ct = b_.ControllerTime();
    const double step = ct - last_ct_;
    last_ct_ = ct;
    const GaitPattern& gait = LearnerParamsOf(b_.Controller()).gait;
    const bool checked = detector_.Update(seen, gait, ct, step);
    if constexpr (!kWorld) {
      feet_.Update(seen.triggers, gait, s.a, ct, step, icr_);
      if (detector_.meter.crossings != last_crossings_)
        feet_.CycleEnd(gait, detector_.meter.last_crossing, detector_.meter.period, icr_);
    }
    last_crossings_ = detector_.meter.crossings;
    if (checked) book_.Check(detector_.last.time, Tally());
    trace_triggers_ |= seen.triggers;
  }

  /// Initial convergence (before any event) and re-convergence after the event in force, each
  /// dated to the start of its streak; the ICR book's stretch changes there.
  void RecordConvergence() {
    if (!detector_.converged) return;
    const double since = detector_.converged_since;  // CPG time
    if (schedule_.current < 0 && !r_.converged_initially) {
      r_.converged_initially = true;
      r_.initial_convergence_time = since - start_ct_;
      r_.initial_convergence_periods = r_.initial_convergence_time / detector_.meter.period;
      r_.initial_convergence_s = r_.initial_convergence_time / sc_.cpg_time_per_second;
      // The learning transient ends where the converged streak began.
      book_.Close(book_.AtCheck(since, Tally()), &r_.icr_converged, nullptr);
    } else if (schedule_.current >= 0) {
      EventResult& e = CurrentEvent();
      if (e.reconverged) return;
      e.reconverged = true;
      e.reconvergence_time = since - schedule_.controller_time[static_cast<std::size_t>(schedule_.current)];
      e.reconvergence_periods = e.reconvergence_time / detector_.meter.period;
      e.reconvergence_s = e.reconvergence_time / sc_.cpg_time_per_second;
      book_.Close(book_.AtCheck(since, Tally()), &r_.icr_converged, &e.icr_reconverged);
    }
  }

  /// One trace row at time `t` (columns: TraceWriter::Header); the triggers are those since the
  /// last row.
  void TraceRow(double t, const ControllerSnapshot& s) {
    std::string& out = trace_->text;
    const ConvergenceDetector& d = detector_;
    fmt::format_to(std::back_inserter(out), "{:.5g},{:.6g},{:.6g},{:.6g}", t, s.a,
                   d.meter.period > 0 ? 1.0 / d.meter.period : kNaN, s.epsilon);
    for (int i = 0; i < kLegs; ++i) fmt::format_to(std::back_inserter(out), ",{:.4f}", s.phases[i]);
    fmt::format_to(std::back_inserter(out), ",{:.5g},{:.5g},{:.5g},{}", d.last.frequency_error, d.last.order_error,
                   d.last.timing_error, trace_triggers_);
    if constexpr (kWorld) b_.TraceWorld(out);
    out += '\n';
    trace_triggers_ = 0;
  }

  /// The run reached its end at `end_time`.
  void Finish(double end_time) {
    CloseEvent(end_time);
    const ControllerSnapshot s = Snapshot(b_.Controller());
    r_.converged_at_end = detector_.converged;
    r_.final_a = s.a;
    r_.final_period = detector_.meter.period;
    r_.final_frequency_error = detector_.last.frequency_error;
    r_.final_order_error = detector_.last.order_error;
    r_.final_timing_error = detector_.last.timing_error;
    r_.icr_total = Tally();
    b_.Finish(r_);
  }

  const Scenario& sc_;
  Backend& b_;
  const ControllerConfig& config_;
  RunResult& r_;
  TraceWriter* trace_;
  Rng rng_;
  ConvergenceDetector detector_;
  EventSchedule schedule_;
  ObservationNoise noise_;
  VirtualFeet feet_;
  IcrViolations icr_;  // virtual feet (controller-only runs)
  IcrBook book_;
  WorldEventWindow window_;
  const double start_ct_;
  double last_ct_;
  long last_crossings_ = 0;
  std::uint8_t trace_triggers_ = 0;
};

/// What the controller-only backends measure alike: no world of their own, so the ICR violations
/// are the virtual feet's, nothing of theirs diverges and there is nothing to add at the end.
struct ControllerOnlyMeasures {
  /// Gait cycles: the periods the detector's meter measured.
  static long Cycles(const ConvergenceDetector& d) { return d.meter.crossings; }
  static IcrViolations Icr(const IcrViolations& virtual_feet) { return virtual_feet; }
  static bool Diverged() { return false; }
  static void Finish(RunResult& /*result*/) {}
};

/// Controller-only backend of the learning controller: one loop step = one controller step of dt.
struct AloneBackend : ControllerOnlyMeasures {
  static constexpr bool kWorld = false;
  AnyController c;
  double dt;
  long steps = 0;
  double StepTime() const { return dt; }
  long Step(const CpgVector& offset) {
    gaitgen::StepController(c, dt, offset);
    ++steps;
    return 1;
  }
  double ControllerTime() const { return static_cast<double>(steps) * dt; }
  AnyController& Controller() { return c; }
  /// The controller's own trigger bits of its last step.
  std::uint8_t Triggers() const { return Snapshot(c).triggers; }
  void AfterEvent() {}
};
static_assert(RunBackend<AloneBackend>);

/// Controller-only backend of the hand-set reference (reference_controller.hpp): the same loop,
/// events and measures; its step is the reference's rule. A variant told of events measures and
/// places again after each one.
struct ReferenceBackend : ControllerOnlyMeasures {
  static constexpr bool kWorld = false;
  ReferenceController r;
  double dt;
  bool told = false;
  long steps = 0;
  double StepTime() const { return dt; }
  long Step(const CpgVector& offset) {
    StepReference(r, dt, offset);
    ++steps;
    return 1;
  }
  double ControllerTime() const { return static_cast<double>(steps) * dt; }
  AnyController& Controller() { return r.controller; }
  std::uint8_t Triggers() const { return Snapshot(r.controller).triggers; }
  void AfterEvent() {
    if (told) Recalibrate(r);
  }
};
static_assert(RunBackend<ReferenceBackend>);

AnyController MakeStartController(const Scenario& sc, std::uint64_t seed, ControllerConfig& config) {
  config = ScenarioConfig(sc);
  AnyController c = MakeController(sc.cpg, config, seed);
  for (const auto& [name, value] : sc.initial_parameters)
    if (!SetParameter(c, name, value))
      throw std::runtime_error(fmt::format("parameter '{}' does not exist for the {} CPG", name, CpgName(sc.cpg)));
  RandomizeCpgState(c, sc.random_cpg_state, seed);
  return c;
}

#ifdef GAITGEN_HAVE_WORLD
/// World backend: one loop step = one physics step; the controller steps inside the walker.
struct WorldBackend {
  static constexpr bool kWorld = true;
  world::Walker& w;
  double dt;
  /// The paired control run (the same configuration, so the same learned start; no events),
  /// stepped in lockstep; nullptr when the scenario has no events.
  world::Walker* control = nullptr;
  /// Per event, its target walk (EventResult::target_distance_m) when that is not the control:
  /// a walk of the setting in force after the event, stepped in lockstep until the event's window
  /// closes (several events may share one); nullptr = the control.
  struct TargetWalk {
    world::Walker* walker = nullptr;
    bool active = true;
    /// At or after a leg's loss or return, no walk of a setting stands for the run (the robot
    /// changed, and with adapt told/detect the controller's leg mask did too): no target.
    bool defined = true;
  };
  std::vector<TargetWalk> targets;
  double StepTime() const { return w.config().world.physics_step_s; }
  long Step(const CpgVector& /*offset: a world run perturbs the CPG through events only*/) {
    const long before = Snapshot(w.controller()).steps;
    w.Step();
    if (control) control->Step();
    StepTargets();
    return Snapshot(w.controller()).steps - before;
  }
  /// Steps each target walk still needed, once even when events share it.
  void StepTargets() {
    for (std::size_t k = 0; k < targets.size(); ++k) {
      world::Walker* x = targets[k].walker;
      if (x == nullptr) continue;
      bool needed = false, first = true;
      for (std::size_t j = 0; j < targets.size(); ++j)
        if (targets[j].walker == x) {
          needed = needed || targets[j].active;
          first = first && j >= k;
        }
      if (needed && first) x->Step();
    }
  }
  /// Event `k`'s target walk so far: its distance (m) and gait cycles.
  WalkMark Target(std::size_t k) const {
    if (k < targets.size() && !targets[k].defined) return {kNaN, 0, false};
    const world::Walker* x = k < targets.size() && targets[k].walker ? targets[k].walker : control;
    if (x == nullptr) return {kNaN, 0, false};
    const world::WalkMeasures m = x->Measures();
    return {m.distance_m, x->cycles(), !m.fell && !x->diverged()};
  }
  /// Event `k`'s window has closed: its target walk need not be stepped for it any more.
  void RetireTarget(std::size_t k) {
    if (k < targets.size()) targets[k].active = false;
  }
  /// The OR of the controller's trigger bits over the controller steps of the last physics step.
  std::uint8_t Triggers() const { return w.triggers(); }
  /// Gait cycles: the periods the walker's own meter measured (the cycles its GaitMonitor judges).
  long Cycles(const ConvergenceDetector& /*detector*/) const { return w.cycles(); }
  bool HasControl() const { return control != nullptr; }
  double ControlDistance() const { return control ? control->Measures().distance_m : kNaN; }
  double ControllerTime() const { return static_cast<double>(Snapshot(w.controller()).steps) * dt; }
  AnyController& Controller() { return w.controller(); }
  bool Diverged() const { return w.diverged(); }
  void AfterEvent() {}
  void ApplyWorld(const Event& e) {
    switch (e.kind) {
      case EventKind::kPush: w.Push(Eigen::Vector3d(e.force[0], e.force[1], e.force[2]), e.duration); break;
      case EventKind::kDisableLeg: w.SetLegEnabled(e.leg, false); break;
      case EventKind::kEnableLeg: w.SetLegEnabled(e.leg, true); break;
      case EventKind::kFriction: w.SetGroundFriction(e.value); break;
      case EventKind::kTerrain: w.SetTerrain(e.value, e.seed); break;
      default: break;
    }
  }
  IcrViolations Icr(const IcrViolations& /*virtual_feet*/) const { return w.Measures().icr_violations; }
  double MarginMin() const { return w.stability_window().Min(); }
  double MarginPositive() const { return w.stability_window().PositiveFraction(); }
  void StartMarginWindow() { w.StartStabilityWindow(); }
  int LoadMask() const { return w.load_mask(); }
  double Distance() const { return w.Measures().distance_m; }
  /// Whether the robot fell at or after walking time `t`, s.
  bool FellSince(double t) const {
    const world::WalkMeasures m = w.Measures();
    return m.fell && m.fall_time_s >= t - 1e-9;
  }
  void TraceWorld(std::string& out) const {
    const world::BodyState b = w.body();
    fmt::format_to(std::back_inserter(out), ",{:.5f},{:.5f},{},{:.5f},{:.4f},{:.4f},{:.4f}", b.position.x(), b.position.y(),
                   w.contacts(), b.position.z(), b.roll, b.pitch, b.yaw);
    for (double q : w.joint_angles()) fmt::format_to(std::back_inserter(out), ",{:.4f}", q);
  }
  static io::Json MeasuresJson(const world::Walker& x) {
    io::Json m = world::WalkMeasuresJson(x.Measures());
    // Wall times are not deterministic; results must depend only on the suite.
    m.erase("wall_time_s");
    m.erase("learn_wall_time_s");
    return m;
  }
  void Finish(RunResult& r) const {
    r.world = MeasuresJson(w);
    if (control) r.control = MeasuresJson(*control);
  }
};

static_assert(WorldRunBackend<WorldBackend>);

/// Copies the parameters of `c` (after SetParameter calls) back into `config`.
void ParamsToConfig(const AnyController& c, ControllerConfig& config) {
  std::visit(
      [&](const auto& x) {
        using C = typename std::decay_t<decltype(x)>::CpgType;
        config.learner = x.params.learner;
        if constexpr (std::is_same_v<C, Matsuoka>) config.matsuoka = x.params.cpg;
        else if constexpr (std::is_same_v<C, VanDerPol>) config.vdp = x.params.cpg;
        else config.coupled = x.params.cpg;
      },
      c);
}

/// Whether two JSON documents are equal, numbers within a relative 1e-12 (a time constant scaled
/// by 0.7 and then by 1/0.7 is the same setting, although not the same double).
bool SameJson(const io::Json& a, const io::Json& b) {
  if (a.is_number() && b.is_number()) {
    const double x = a.get<double>(), y = b.get<double>();
    return std::abs(x - y) <= 1e-12 * std::max({1.0, std::abs(x), std::abs(y)});
  }
  if (a.type() != b.type() || a.size() != b.size()) return false;
  if (a.is_object()) {
    for (auto it = a.begin(); it != a.end(); ++it)
      if (!b.contains(it.key()) || !SameJson(it.value(), b.at(it.key()))) return false;
    return true;
  }
  if (a.is_array()) {
    for (std::size_t k = 0; k < a.size(); ++k)
      if (!SameJson(a[k], b[k])) return false;
    return true;
  }
  return a == b;
}

/// The target walks of a world run's events (EventResult::target_distance_m): for event k, the
/// controller setting in force after events 1..k (their set, scale, switch_cpg and gait parts,
/// applied to the run's start controller `start`), walked from the start by a walker of its own
/// that learned it standing, as the run did its own. The run's configuration is the control's;
/// a setting seen before shares that walker. Walkers are owned by `owned`.
std::vector<WorldBackend::TargetWalk> MakeTargetWalks(const Scenario& sc, const AnyController& start, const world::WalkConfig& wc,
                                                      std::vector<std::unique_ptr<world::Walker>>& owned) {
  std::vector<WorldBackend::TargetWalk> targets(sc.events.size());
  std::vector<io::Json> settings{io::ConfigJson(wc.controller, wc.cpg)};
  std::vector<world::Walker*> walkers{nullptr};  // index 0: the run's own setting, the control
  AnyController setting = start;
  Rng unused(0);
  double sigma = 0.0;
  bool legs_changed = false;
  for (std::size_t k = 0; k < sc.events.size(); ++k) {
    const Event& ev = sc.events[k];
    legs_changed = legs_changed || ev.kind == EventKind::kDisableLeg || ev.kind == EventKind::kEnableLeg;
    if (legs_changed) {
      targets[k].defined = false;
      continue;
    }
    const bool changes_setting = ev.kind == EventKind::kSetParameter || ev.kind == EventKind::kScaleParameter ||
                                 ev.kind == EventKind::kSwitchCpg || ev.kind == EventKind::kSetGait;
    if (changes_setting) ApplyToController(ev, setting, wc.controller, unused, sigma);
    world::WalkConfig t = wc;
    t.cpg = KindOf(setting);
    ParamsToConfig(setting, t.controller);
    const io::Json json = io::ConfigJson(t.controller, t.cpg);
    std::size_t same = 0;
    while (same < settings.size() && !SameJson(settings[same], json)) ++same;
    if (same == settings.size()) {
      owned.push_back(std::make_unique<world::Walker>(t));
      settings.push_back(json);
      walkers.push_back(owned.back().get());
    }
    targets[k].walker = walkers[same];
  }
  return targets;
}

void RunWorld(const Scenario& sc, std::uint64_t seed, AnyController c,
              const ControllerConfig& /*config: the walker makes its own*/, RunResult& r, TraceWriter* trace) {
  world::WalkConfig wc = world::MakeWalkConfig(sc.cpg, sc.gait, seed);
  if (sc.variant.empty()) {
    wc.controller = world::WalkControllerConfig(sc.cpg, sc.gait, sc.preset);
    wc.controller.init = sc.init;
  } else {
    // A self-organising variant (the parser refuses hand-set variants in the world).
    wc.controller = ScenarioConfig(sc);
  }
  ParamsToConfig(c, wc.controller);
  wc.duration_s = sc.duration;
  wc.learn_iterations = sc.learn_iterations;
  wc.controller_dt = sc.dt;
  wc.cpg_time_per_second = sc.cpg_time_per_second;
  // ICR violations count from the first step of walking: the run splits them into the learning
  // transient, recovery and the converged gait itself (run.hpp).
  wc.world.monitor.transient_s = 0.0;
  wc.adapt = world::ParseLegAdapt(sc.adapt).value_or(world::LegAdapt::kOff);
  world::Walker w(wc);
  WorldBackend b{w, sc.dt, nullptr, {}};
  // Every world run with events is paired with a control run in the same process: the same
  // configuration and seed give the same learned start (walks are deterministic), and the
  // control simply gets no events. So the pairing never depends on jobs or shards.
  std::optional<world::Walker> control;
  std::vector<std::unique_ptr<world::Walker>> targets;
  if (!sc.events.empty()) {
    control.emplace(wc);
    b.control = &*control;
    b.targets = MakeTargetWalks(sc, c, wc, targets);
  }
  RunLoop(sc, seed, b, wc.controller, r, trace).Run();
}
#else
void RunWorld(const Scenario& sc, std::uint64_t /*seed*/, AnyController /*c*/, const ControllerConfig& /*config*/,
              RunResult& /*r*/, TraceWriter* /*trace*/) {
  // ParseSuite rejects world scenarios in a build without the world; this is only reached by a
  // Scenario built by hand.
  throw std::runtime_error(fmt::format("scenario '{}' runs in the world, which this build does not have", sc.name));
}
#endif

}  // namespace

RunResult FailedRun(const Scenario& scenario, std::uint64_t seed, int index, const std::string& reason) {
  RunResult r;
  r.index = index;
  r.scenario = scenario.name;
  r.seed = seed;
  r.status = "failed";
  r.reason = reason;
  for (const Event& ev : scenario.events) r.events.push_back(NewEventResult(ev));
  return r;
}

RunResult RunScenario(const Scenario& sc, std::uint64_t seed, int index, const std::string& trace_path,
                      const std::string& trace_name) {
  RunResult r;
  r.index = index;
  r.scenario = sc.name;
  r.seed = seed;
  ControllerConfig config;
  AnyController c = MakeStartController(sc, seed, config);
  TraceWriter trace;
  trace.world = sc.world;
  trace.Header();
  TraceWriter* tp = trace_path.empty() ? nullptr : &trace;
  const ControllerVariant* variant = sc.variant.empty() ? nullptr : FindControllerVariant(sc.variant);
  if (!sc.variant.empty() && variant == nullptr)
    throw std::runtime_error(fmt::format("unknown controller variant '{}'", sc.variant));
  if (sc.world) {
    if (variant != nullptr && variant->method != ControllerMethod::kSelfOrganizing)
      throw std::runtime_error(fmt::format("variant '{}' runs controller-only", sc.variant));
    RunWorld(sc, seed, std::move(c), config, r, tp);
  } else if (variant != nullptr && variant->method == ControllerMethod::kHandSet) {
    // The same start as a learning run of this seed (CPG state, parameters set by name), with the
    // learner replaced by the reference's rule.
    ReferenceBackend b{{}, AdoptAsReference(std::move(c)), sc.dt, variant->told_of_events};
    RunLoop(sc, seed, b, config, r, tp).Run();
  } else {
    AloneBackend b{{}, std::move(c), sc.dt};
    RunLoop(sc, seed, b, config, r, tp).Run();
  }
  if (tp) {
    io::WriteFileAtomically(trace_path, trace.text);
    r.trace = trace_name;
  }
  return r;
}

io::Json ToJson(const RunResult& r) {
  using io::Number;
  io::Json events = io::Json::array();
  for (const EventResult& e : r.events) {
    events.push_back({{"time", e.time},
                      {"label", e.label},
                      {"kind", e.kind},
                      {"reached", e.reached},
                      {"converged_before", e.converged_before},
                      {"reconverged", e.reconverged},
                      {"reconvergence_time", Number(e.reconvergence_time)},
                      {"reconvergence_periods", Number(e.reconvergence_periods)},
                      {"reconvergence_s", Number(e.reconvergence_s)},
                      {"window_end", e.window_end},
                      {"period_before", Number(e.period_before)},
                      {"period_after", Number(e.period_after)},
                      {"frequency_error_after", Number(e.frequency_error_after)},
                      {"order_error_after", Number(e.order_error_after)},
                      {"timing_error_after", Number(e.timing_error_after)},
                      {"icr_recovery", IcrJson(e.icr_recovery)},
                      {"icr_reconverged", IcrJson(e.icr_reconverged)},
                      {"distance_before_m", Number(e.distance_before_m)},
                      {"distance_after_m", Number(e.distance_after_m)},
                      {"speed_before_mps", Number(e.speed_before_mps)},
                      {"speed_after_mps", Number(e.speed_after_mps)},
                      {"control_distance_m", Number(e.control_distance_m)},
                      {"distance_lost_m", Number(e.distance_lost_m)},
                      {"distance_lost_percent", Number(e.distance_lost_percent)},
                      {"target_distance_m", Number(e.target_distance_m)},
                      {"target_cycles", Number(e.target_cycles)},
                      {"cycles_lost", Number(e.cycles_lost)},
                      {"fell_after", e.fell_after},
                      {"speed_cycles", e.speed_cycles},
                      {"cycles_distance_m", Number(e.cycles_distance_m)},
                      {"cycles_time_s", Number(e.cycles_time_s)},
                      {"cycles_control_distance_m", Number(e.cycles_control_distance_m)},
                      {"transition_speed_fraction", Number(e.transition_speed_fraction)},
                      {"settled_distance_m", Number(e.settled_distance_m)},
                      {"settled_control_distance_m", Number(e.settled_control_distance_m)},
                      {"speed_fraction", Number(e.speed_fraction)},
                      {"margin_min_before_m", Number(e.margin_min_before_m)},
                      {"margin_positive_before", Number(e.margin_positive_before)},
                      {"margin_min_after_m", Number(e.margin_min_after_m)},
                      {"margin_positive_after", Number(e.margin_positive_after)},
                      {"load_mask_after", e.load_mask_after},
                      {"load_change_delay_s", Number(e.load_change_delay_s)}});
  }
  return {{"index", r.index},
          {"scenario", r.scenario},
          {"seed", r.seed},
          {"status", r.status},
          {"reason", r.reason},
          {"diverged_at", Number(r.diverged_at)},
          {"converged_initially", r.converged_initially},
          {"initial_convergence_time", Number(r.initial_convergence_time)},
          {"initial_convergence_periods", Number(r.initial_convergence_periods)},
          {"initial_convergence_s", Number(r.initial_convergence_s)},
          {"converged_at_end", r.converged_at_end},
          {"final",
           {{"a", Number(r.final_a)},
            {"period", Number(r.final_period)},
            {"frequency_error", Number(r.final_frequency_error)},
            {"order_error", Number(r.final_order_error)},
            {"timing_error", Number(r.final_timing_error)}}},
          {"icr_total", IcrJson(r.icr_total)},
          {"icr_transient", IcrJson(r.icr_transient)},
          {"icr_recovery", IcrJson(r.icr_recovery)},
          {"icr_converged", IcrJson(r.icr_converged)},
          {"world", r.world},
          {"control", r.control},
          {"events", events},
          {"trace", r.trace}};
}

io::Json ToJson(const Scenario& s) {
  auto params = [](const std::vector<std::pair<std::string, double>>& p) {
    io::Json j = io::Json::object();
    for (const auto& [name, value] : p) j[name] = value;
    return j;
  };
  io::Json events = io::Json::array();
  for (const Event& e : s.events) {
    io::Json j{{"at", e.time}, {"kind", std::string(EventKindName(e.kind))}, {"label", e.label}, {"line", e.line}};
    switch (e.kind) {
      case EventKind::kSetParameter:
      case EventKind::kScaleParameter: j["parameters"] = params(e.parameters); break;
      case EventKind::kSwitchCpg: j["cpg"] = std::string(CpgName(e.cpg)); break;
      case EventKind::kSetGait: j["gait"] = std::string(GaitName(e.gait)); break;
      case EventKind::kKick:
        if (e.random_magnitude > 0) j["random_magnitude"] = e.random_magnitude;
        else j["delta"] = {e.kick[0], e.kick[1], e.kick[2], e.kick[3]};
        break;
      case EventKind::kNoise: j["sigma"] = e.sigma; break;
      case EventKind::kPush:
        j["force_N"] = {e.force[0], e.force[1], e.force[2]};
        j["duration_s"] = e.duration;
        break;
      case EventKind::kDisableLeg:
      case EventKind::kEnableLeg: j["leg"] = e.leg; break;
      case EventKind::kFriction: j["mu"] = e.value; break;
      case EventKind::kTerrain:
        j["roughness_m"] = e.value;
        j["seed"] = e.seed;
        break;
      case EventKind::kFault: j["fault"] = e.fault; break;
    }
    j.update(ToJson(e.expect));  // expect/reason of an expected failure, nothing otherwise
    if (e.speed_target.set) {
      io::Json t{{"fraction", e.speed_target.fraction}, {"cycles", e.speed_target.cycles}};
      t.update(ToJson(e.speed_target.expect));
      j["speed_target"] = t;
    }
    if (e.no_fall.set) j["no_fall"] = ToJson(e.no_fall.expect);
    if (e.cycles_lost.set) {
      io::Json t{{"max", e.cycles_lost.max}};
      t.update(ToJson(e.cycles_lost.expect));
      j["cycles_lost"] = t;
    }
    events.push_back(j);
  }
  const ControllerConfig config = ScenarioConfig(s);
  io::Json variant = nullptr;
  if (const ControllerVariant* v = s.variant.empty() ? nullptr : FindControllerVariant(s.variant))
    variant = {{"name", s.variant},
               {"group", s.group},
               {"method", std::string(ControllerMethodName(v->method))},
               {"told_of_events", v->told_of_events},
               {"description", std::string(v->description)},
               {"departures", std::string(v->departures)}};
  io::Json j = {{"name", s.name},
                {"description", s.description},
                {"line", s.line},
                {"cpg", std::string(CpgName(s.cpg))},
                {"gait", std::string(GaitName(s.gait))},
                // A variant brings its own configuration (`variant`), so its scenario has no preset: null,
                // not the default preset's name that it did not run.
                {"preset", variant.is_null() ? io::Json(std::string(PresetName(s.preset))) : io::Json(nullptr)},
                {"mode", s.world ? "world" : "controller"},
                {"adapt", s.adapt},
                {"time_unit", s.world ? "s" : "CPG time units"},
                {"duration", s.duration},
                {"dt", s.dt},
                {"cpg_time_per_second", s.cpg_time_per_second},
                {"learn_iterations", s.learn_iterations},
                {"seeds", s.seeds},
                {"set", params(s.initial_parameters)},
                {"random_cpg_state", s.random_cpg_state},
                {"tolerances",
                 {{"frequency", s.tolerances.frequency},
                  {"order", s.tolerances.order},
                  {"timing", s.tolerances.timing},
                  {"hold_periods", s.tolerances.hold_periods}}},
                {"thresholds", ToJson(s.thresholds)},
                {"traced_seeds", s.traced_seeds},
                {"plot_window", {s.plot_before, s.plot_after}},
                {"events", events},
                {"controller", io::ConfigJson(config, s.cpg)}};
  // Only scenarios made from `variants:` have one (results of suites without variants keep their form).
  if (!variant.is_null()) j["variant"] = variant;
  return j;
}

}  // namespace gaitgen::robustness
