#pragma once
/// \file scenario.hpp
/// Robustness scenarios as data (docs/robustness.md): a suite file lists scenarios; each names a CPG, a gait,
/// controller-only or world mode, a duration, the seeds it sweeps and a timeline of events. The
/// one loader is `LoadSuite`/`ParseSuite`; every error names the file, the line and the field.
///
/// Time: controller-only runs count CPG time units (one controller step = dt of them); world runs
/// count seconds of walking. `cpg_time_per_second` maps one onto the other for reporting.

#include <array>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "gaitgen/core/controller.hpp"
#include "gaitgen/core/convergence.hpp"

namespace gaitgen::robustness {

/// A malformed suite file: the message is "FILE:LINE: FIELD: problem (got VALUE, expected ...)".
struct ScenarioError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// What an event changes.
enum class EventKind {
  kSetParameter,    ///< `set: {name: value, ...}` — SetParameter on the controller.
  kScaleParameter,  ///< `scale: {name: factor, ...}` — multiply parameters (e.g. tau1, tau2).
  kSwitchCpg,       ///< `switch_cpg: coupled-matsuoka` — SwitchCpg, keeping what was learned.
  kSetGait,         ///< `gait: wave` — SetGait (Δφ switch).
  kKick,            ///< `kick: [dy...]` or `kick: {magnitude: m}` (random direction) — KickCpg.
  kNoise,           ///< `noise: {sigma: s}` — Gaussian noise on the observed state from now on.
  kPush,            ///< `push: {force: [x, y, z], duration: s}` — world only, N and s.
  kDisableLeg,      ///< `disable_leg: i` — world only, leg index 0..5 (paper leg i+1).
  kEnableLeg,       ///< `enable_leg: i` — world only.
  kFriction,        ///< `friction: mu` — world only, Coulomb μ > 0.
  kTerrain,         ///< `terrain: {roughness: m, seed: n}` — world only, metres ≥ 0.
  kFault,           ///< `fault: abort | segv | hang` — deliberately breaks the run (tests the runner).
};

/// "set", "scale", "switch_cpg", ... (the YAML key).
std::string_view EventKindName(EventKind kind);

/// What a suite file expects of one check, as pytest's xfail(strict=True): by default a check is
/// expected to pass; `expect: fail` with a `reason` marks a known finding. The check is then
/// reported XFAIL while it fails (the run still passes) and XPASS once it passes (the run fails, so
/// the fix is noticed and the mark removed). See checks.hpp.
struct Expectation {
  /// `expect: fail` (false: `expect: pass`, the default).
  bool fail = false;
  /// Why it is expected to fail (required with `expect: fail`), e.g. the measured figure.
  std::string reason;
};

/// A walking-speed target of a world event (`speed_target: {fraction: F, cycles: K}`): within K
/// gait cycles (measured CPG periods) of the event the run settles to at least F of the speed of
/// its paired control run (no events: the gait walked before, intact): from the K-th to the
/// 2K-th gait-cycle end after the event it walks at least F of the control's distance over the
/// same time (run.hpp, speed_fraction). One check per event, over every run ("speed after
/// event N").
struct SpeedTarget {
  bool set = false;
  /// Fraction of the control's distance, in (0, 10].
  double fraction = 0.6;
  /// Gait cycles after the event, 1..1000.
  int cycles = 5;
  Expectation expect;
};

/// `no_fall: true` (or `no_fall: {expect: fail, reason: ...}`) on a world event: no run falls
/// from the event to the end of its window ("no fall after event N").
struct FallTarget {
  bool set = false;
  Expectation expect;
};

/// `cycles_lost: {max: M}` on a world event (M = 1 when not given): the median over the runs that
/// reached it of the gait cycles the run lost against the event's target walk (run.hpp,
/// EventResult::cycles_lost: a walk that learned the setting in force after the event) is at most
/// M ("cycles lost after event N"). A run without a figure (run.hpp says when) counts as an
/// unbounded loss. Refused at or after a disable_leg / enable_leg event.
struct CyclesLostTarget {
  bool set = false;
  /// Gait cycles of the target walk's travel, in [0, 1000].
  double max = 1.0;
  Expectation expect;
};

/// One timeline entry.
struct Event {
  /// When, in the scenario's time unit (CPG time units or seconds), in (0, duration).
  double time = 0.0;
  EventKind kind = EventKind::kSetParameter;
  /// Human-readable label (default: generated from the action).
  std::string label;
  /// set / scale: (parameter name, value or factor).
  std::vector<std::pair<std::string, double>> parameters;
  /// switch_cpg target.
  CpgKind cpg = CpgKind::kMatsuoka;
  /// gait target.
  Gait gait = Gait::kTripod;
  /// kick: explicit Δy (first D entries used) when `random_magnitude` is 0.
  CpgVector kick = CpgVector::Zero();
  /// kick: norm of a random-direction kick drawn from the run's random engine; 0 = use `kick`.
  double random_magnitude = 0.0;
  /// noise: standard deviation of the observation noise, state units, ≥ 0.
  double sigma = 0.0;
  /// push: force on the body, world frame, N; and how long it acts, s.
  std::array<double, 3> force{0.0, 0.0, 0.0};
  double duration = 0.0;
  /// disable_leg / enable_leg: leg index 0..kLegs−1.
  int leg = 0;
  /// friction: μ; terrain: roughness in metres.
  double value = 0.0;
  /// terrain seed.
  std::uint64_t seed = 1;
  /// fault: "abort", "segv" or "hang".
  std::string fault;
  /// The re-convergence check of this event: `expect: fail` and `reason` on the event.
  Expectation expect;
  /// World events: targets checked over the runs (checks.hpp).
  SpeedTarget speed_target;
  FallTarget no_fall;
  CyclesLostTarget cycles_lost;
  /// Line of the event in its file (1-based), for messages.
  int line = 0;
};

/// Pass/fail thresholds of a scenario (the report's verdicts; checks.hpp evaluates them).
struct Thresholds {
  /// Fraction of runs that must converge from their random start before the first event, [0, 1].
  double min_converged_fraction = 0.8;
  /// An event passes in a run when it re-converges within this many CPG periods, > 0.
  double max_reconvergence_periods = 100.0;
  /// Fraction of runs in which each event must pass, [0, 1].
  double min_reconverged_fraction = 0.8;
  /// Fraction of runs allowed to end as diverged (NaN or blow-up), [0, 1]. 0, the default, says the
  /// scenario does not expect divergence; a scenario that probes a blow-up says how often it may.
  double max_diverged_fraction = 0.0;
  /// The convergence check's expectation (`thresholds: {expect: fail, reason: ...}`).
  Expectation convergence;
};

/// Thresholds of the comparison of two results of one suite (`gaitgen robustness compare`): a
/// change is a regression when it is significant (p < alpha) and larger than the minimum effect.
/// A suite states them in its top-level `compare:` mapping; the command line overrides them.
struct CompareThresholds {
  /// Significance level of every test (Fisher's exact test, Mann-Whitney U), (0, 1).
  double alpha = 0.01;
  /// Drop of a converged / re-converged fraction that counts, [0, 1].
  double fraction_drop = 0.1;
  /// Rise of the median (re-)convergence periods that counts: both relative (%) and absolute.
  double periods_increase_pct = 25.0;
  double periods_increase = 2.0;
  /// Rise of the median distance lost against the control run (world runs): % and metres.
  double distance_increase_pct = 25.0;
  double distance_increase_m = 0.1;
  /// Rise of the median gait cycles lost against the target walk (world runs): % and cycles.
  double cycles_increase_pct = 25.0;
  double cycles_increase = 0.5;
};

/// One scenario: a configuration swept over seeds, with a timeline.
struct Scenario {
  std::string name;
  std::string description;
  CpgKind cpg = CpgKind::kMatsuoka;
  Gait gait = Gait::kTripod;
  Preset preset = kDefaultPreset;
  /// The controller variant (controller_variants.hpp) this scenario runs, "" for none: then the
  /// controller is the self-organising one with `preset`. A suite scenario with
  /// `variants: [a, b, ...]` becomes one scenario per variant, named `NAME.VARIANT`, each with its
  /// variant here and `NAME` in `group`.
  std::string variant;
  /// The suite scenario this one was made from (its name; = `name` without variants). The report
  /// shows the scenarios of one group side by side.
  std::string group;
  /// Runs in the Bullet world (true) or the controller alone (false).
  bool world = false;
  /// World runs: how the controller learns which legs carry load: "off", "told" or "detect"
  /// (gaitgen::world::LegAdapt).
  std::string adapt = "off";
  /// Length of each run, scenario time unit, > 0.
  double duration = 600.0;
  /// Controller step, CPG time units, > 0 (paper: 0.01).
  double dt = 0.01;
  /// CPG time units per second of walking: maps controller time to seconds, > 0
  /// (default: DefaultCpgTimePerSecond(cpg)).
  double cpg_time_per_second = 1.0;
  /// World runs: controller steps of learning before walking starts (robot standing), ≥ 0.
  int learn_iterations = 20000;
  /// Seeds swept; each seeds the controller's random initialisation and the run's events.
  std::vector<std::uint64_t> seeds{1};
  /// Parameters set before the run starts (SetParameter names).
  std::vector<std::pair<std::string, double>> initial_parameters;
  /// Learner initialisation overrides.
  LearnerInit init{};
  /// Also start the CPG from a random state (uniform box of this half-width added), state units ≥ 0.
  double random_cpg_state = 0.0;
  /// Re-convergence tolerances.
  ConvergenceTolerances tolerances{};
  Thresholds thresholds{};
  /// How many of the first seeds keep a trace for the report's plots, ≥ 0.
  int traced_seeds = 1;
  /// Plot window before and after each event, scenario time unit, > 0.
  double plot_before = 40.0;
  double plot_after = 160.0;
  /// The timeline, sorted by time.
  std::vector<Event> events;
  /// Line of the scenario in its file.
  int line = 0;
};

/// A suite file.
struct Suite {
  std::string name;
  std::string description;
  /// Where it was read from and its full text (kept in results for reproduction).
  std::string source;
  std::string text;
  /// Per-run wall-clock limit, s, > 0: a run taking longer is killed and recorded as failed.
  double time_limit_s = 120.0;
  /// The `compare:` mapping (thresholds of `gaitgen robustness compare`).
  CompareThresholds compare;
  std::vector<Scenario> scenarios;
  /// The name patterns the scenarios were chosen by (KeepScenarios); empty: all of them.
  std::vector<std::string> only;
  /// Names of the world scenarios left out because this build has no Bullet world (their fields
  /// were still checked). Empty in a build with the world.
  std::vector<std::string> skipped_world_scenarios;
};

/// The controller configuration a run of `sc` starts from: its variant's (ControllerVariant::config)
/// or, without a variant, MakeConfig(cpg, gait, preset); with the scenario's `init`.
ControllerConfig ScenarioConfig(const Scenario& sc);

/// Keeps the scenarios whose name matches one of `patterns` (shell-style: `*`, `?`, `[...]`;
/// matched with fnmatch, no shell) and records the patterns in `only`. A scenario made from
/// `variants` is matched by its full name (`NAME.VARIANT`). Throws ScenarioError, naming the
/// pattern, when one is empty or matches no scenario (so a typo never runs an empty suite).
void KeepScenarios(Suite& suite, const std::vector<std::string>& patterns);

/// Parses a suite from `text`; `source` names it in messages. Throws ScenarioError.
Suite ParseSuite(const std::string& text, const std::string& source);

/// The `compare:` mapping of a suite's text (defaults when it has none); `source` names it in
/// messages. Reads nothing else of the suite, so it works on the text kept in any results.json.
/// Throws ScenarioError.
CompareThresholds ParseCompareThresholds(const std::string& text, const std::string& source);

/// Reads and parses the suite file at `path`. Throws ScenarioError (also for an unreadable file).
Suite LoadSuite(const std::filesystem::path& path);

/// CPG time units per second used when a scenario does not say: the world's map for `cpg`
/// (gaitgen::world::DefaultCpgTimePerSecond, a gait period of about 1.1 s) when the world is
/// built, else 1.
double DefaultCpgTimePerSecond(CpgKind cpg);

/// Whether this build has the Bullet world (world scenarios are rejected otherwise).
bool HaveWorld();

/// The suite `gaitgen robustness` runs without --suite: $GAITGEN_SUITES_DIR/default.yaml, else
/// suites/default.yaml of the data folder next to the running program (io::DataDir:
/// <prefix>/share/gaitgen, which the build tree mirrors).
std::filesystem::path DefaultSuitePath();

}  // namespace gaitgen::robustness
