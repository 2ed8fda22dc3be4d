// gaitgen walk: one walk of the simulated hexapod on the learned rhythm, its summary and JSON.

#include <fmt/core.h>
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "commands.hpp"
#include "gaitgen/core/simd.hpp"
#include "gaitgen/io/files.hpp"
#include "gaitgen/world/replay.hpp"
#include "gaitgen/world/trace_csv.hpp"
#include "gaitgen/world/walker.hpp"
#include "gaitgen/world/world_json.hpp"
#include "options.hpp"

namespace gaitgen::app {

namespace {

/// Longest walk, physics steps (1e9 steps of 0.01 s is about 116 days of robot time).
constexpr double kMaxWalkSteps = 1e9;

/// Sends each trace row to both sinks (the CSV trace and the replay), either of which may be absent.
struct BothSinks : world::TraceSink {
  world::TraceSink* first = nullptr;
  world::TraceSink* second = nullptr;
  void Write(const world::TraceRow& row) override {
    if (first) first->Write(row);
    if (second) second->Write(row);
  }
};

struct WalkOptions {
  std::string cpg = "matsuoka";
  std::string gait = "tripod";
  std::optional<std::string> ordering;  // default: the preset's (sine; paper preset: paper)
  std::string preset{PresetName(kDefaultPreset)};
  std::string mode = "learn-first";
  double duration = 60.0;
  std::string seed = "1";
  int learn_iterations = 20000;
  std::optional<double> cpg_time_per_second;
  std::optional<double> friction;
  std::string urdf;
  std::string json;
  std::string trace;
  std::string replay;
  double trace_period = 0.01;
  std::vector<std::string> set;
  std::string adapt = "off";
  std::optional<std::string> legs_lost;  // legs that go limp at lost_at (the suite's disable_leg)
  double lost_at = 10.0;
  bool lost_at_given = false;
  std::optional<double> restored_at;  // the lost legs come back (the suite's enable_leg)
};

/// The legs of `--legs-lost` as a bit set (bit i = leg i), by the parser `gaitgen learn` uses.
std::uint8_t LostLegs(const std::optional<std::string>& legs_lost) {
  if (!legs_lost) return 0;
  const LegMask active = ParseGaitPatternFlags(kLegs, std::nullopt, std::nullopt, legs_lost).active;
  return static_cast<std::uint8_t>(world::kAllLegs & ~active);
}

/// What the command line asks for: the walk's configuration, the legs it loses and its steps.
struct WalkPlan {
  world::WalkConfig config;
  std::uint64_t seed = 0;
  std::uint8_t lost = 0;  ///< bit i: leg i is lost at --lost-at
  double steps_exact = 0.0;
};

/// Reads and checks the options (bad ones are a UsageError naming the flag, value and expectation).
WalkPlan PlanWalk(const WalkOptions& o) {
  const CpgKind kind = ParseCpgFlag(o.cpg);
  const Gait gait = ParseGaitFlag(o.gait);
  const auto mode = world::ParseWalkMode(o.mode);
  if (!mode) throw UsageError(fmt::format("--mode '{}': expected learn-first or online", o.mode));
  const std::uint64_t seed = ParseSeedFlag(o.seed);
  world::WalkConfig config = world::MakeWalkConfig(kind, gait, seed);
  config.controller = world::WalkControllerConfig(kind, gait, ParsePresetFlag(o.preset));
  if (o.ordering) config.controller.learner.ordering.form = ParseOrderingFlag(*o.ordering);
  config.mode = *mode;
  config.duration_s = o.duration;
  config.learn_iterations = o.learn_iterations;
  if (o.cpg_time_per_second) config.cpg_time_per_second = *o.cpg_time_per_second;
  if (o.friction) config.world.ground_friction = *o.friction;
  if (!o.urdf.empty()) config.urdf = o.urdf;
  if (config.urdf.empty()) {
    config.urdf = world::DefaultUrdfPath();
    // The default robot comes from GAITGEN_MODELS_DIR when it is set: a wrong one is named.
    const char* dir = std::getenv("GAITGEN_MODELS_DIR");
    std::error_code ec;
    if (dir != nullptr && *dir != '\0' && !std::filesystem::is_regular_file(config.urdf, ec))
      throw UsageError(
          fmt::format("GAITGEN_MODELS_DIR '{}': the default robot '{}' is not there; expected a folder holding "
                      "phantomx/phantomx.urdf (or give --urdf)",
                      dir, config.urdf.string()));
  }
  // The model is read before the walk; no output may replace it.
  CheckOutputFlags({{"--json", o.json}, {"--trace", o.trace}, {"--replay", o.replay}}, {{"--urdf", config.urdf}});
  for (auto& p : ParseSetFlags(kind, o.set)) config.parameters.push_back(std::move(p));
  const auto adapt = world::ParseLegAdapt(o.adapt);
  if (!adapt) throw UsageError(fmt::format("--adapt '{}': expected off, told or detect", o.adapt));
  config.adapt = *adapt;
  const std::uint8_t lost = LostLegs(o.legs_lost);
  if (!o.legs_lost && o.restored_at) throw UsageError("--restored-at: needs --legs-lost (which legs come back)");
  if (!o.legs_lost && o.lost_at_given)
    throw UsageError(fmt::format("--lost-at {}: needs --legs-lost (which legs are lost)", o.lost_at));
  if (o.legs_lost && !(o.lost_at < o.duration))
    throw UsageError(
        fmt::format("--lost-at {}: expected a time within the walk, in [0, --duration {}) s", o.lost_at, o.duration));
  if (o.restored_at && !(*o.restored_at > o.lost_at && *o.restored_at < o.duration))
    throw UsageError(fmt::format("--restored-at {}: expected a time after --lost-at {} s and within the walk (< --duration {} s)",
                                 *o.restored_at, o.lost_at, o.duration));
  // The trace is sampled at physics steps: a shorter period would silently be the step.
  if (o.trace_period < config.world.physics_step_s * (1.0 - 1e-9))
    throw UsageError(
        fmt::format("--trace-period {}: expected at least the physics step, {} s", o.trace_period, config.world.physics_step_s));
  // The walk takes round(duration / physics step) steps: at least one, and a count a long holds.
  const double step_s = config.world.physics_step_s;
  const double steps_exact = o.duration / step_s;
  if (!(steps_exact >= 0.5) || steps_exact > kMaxWalkSteps)
    throw UsageError(fmt::format("--duration {}: expected a walking time in [{}, {}] s (1 to {:.0f} physics steps of {} s)",
                                 o.duration, 0.5 * step_s, kMaxWalkSteps * step_s, kMaxWalkSteps, step_s));
  return WalkPlan{std::move(config), seed, lost, steps_exact};
}

/// Walks the planned steps, losing and restoring the legs of --legs-lost on the first physics
/// step at or after their times; stops early when the walk diverges.
void WalkPlannedSteps(const WalkOptions& o, const WalkPlan& plan, world::Walker& walker) {
  const double step_s = plan.config.world.physics_step_s;
  const long steps = std::lround(plan.steps_exact);
  const long lose_step = plan.lost != 0 ? std::lround(std::ceil(o.lost_at / step_s)) : -1;
  const long restore_step = o.restored_at ? std::lround(std::ceil(*o.restored_at / step_s)) : -1;
  for (long k = 0; k < steps && !walker.diverged(); ++k) {
    for (int i = 0; i < kLegs; ++i)
      if (((plan.lost >> i) & 1u) != 0) {
        if (k == lose_step) walker.SetLegEnabled(i, false);
        if (k == restore_step) walker.SetLegEnabled(i, true);
      }
    walker.Step();
  }
}

/// The human-readable summary of a walk.
void PrintWalkSummary(std::FILE* out, const WalkOptions& o, const WalkPlan& plan, const world::WalkResult& r) {
  const world::WalkConfig& config = plan.config;
  const world::WalkMeasures& m = r.measures;
  const std::uint64_t seed = plan.seed;
  const std::uint8_t lost = plan.lost;
  fmt::print(out, "gaitgen walk: {} CPG, {} gait, mode {}, seed {}, {} s walking\n", o.cpg, o.gait, o.mode, seed, o.duration);
  if (config.mode == world::WalkMode::kLearnFirst)
    fmt::print(out,
               "  learned first    {} iterations = {:.1f} s robot time ({:.3f} s wall); frequency error {:.2f}%, order error "
               "{:.3f} rad\n",
               config.learn_iterations, m.learn_time_s, m.learn_wall_time_s, 100.0 * r.learning.frequency_error,
               r.learning.order_error);
  if (m.diverged) fmt::print(out, "  DIVERGED after {:.2f} s of walking\n", m.sim_time_s);
  fmt::print(out, "  distance         {:.3f} m  (mean speed {:.4f} m/s)\n", m.distance_m, m.mean_speed_mps);
  fmt::print(out, "  lateral drift    {:.3f} m, heading change {:.3f} rad\n", m.lateral_drift_m, m.heading_change_rad);
  fmt::print(out, "  fell             {}{}\n", m.fell ? "yes" : "no", m.fell ? fmt::format(" (at {:.2f} s)", m.fall_time_s) : "");
  fmt::print(out, "  body height      {:.4f} m, max roll {:.3f} rad, max pitch {:.3f} rad\n", m.body_height_m, m.max_roll_rad,
             m.max_pitch_rad);
  fmt::print(out, "  duty factor      {:.3f}\n", fmt::join(m.duty_factor, " "));
  fmt::print(out, "  ICR violations   contralateral {}, ipsilateral {}, order {} over {} cycles after {} s\n",
             m.icr_violations.contralateral, m.icr_violations.ipsilateral, m.icr_violations.order, m.cycles_counted,
             m.transient_s);
  fmt::print(out, "  triggers         {}\n", m.triggers);
  if (lost != 0 || config.adapt != world::LegAdapt::kOff) {
    // The margin is measured after the transient, as the other gait measures: a shorter walk has none.
    const std::string margin =
        std::isnan(m.stability_margin_min_m)
            ? fmt::format("stability margin not measured (the walk ended within the {:.1f} s transient)", m.transient_s)
            : fmt::format("stability margin min {:.3f} m, positive {:.1f}% of the steps", m.stability_margin_min_m,
                          100.0 * m.stability_positive_fraction);
    fmt::print(out, "  legs             adapt {}, load mask {:#04x} at the end, {} dropped ({} false); {}\n", o.adapt,
               m.load_mask, m.legs_dropped, m.false_drops, margin);
  }
  fmt::print(out, "  cost of transport {:.3f} ({:.2f} J)\n", m.cost_of_transport, m.energy_J);
  fmt::print(out, "  simulated {:.2f} s in {:.3f} s wall ({:.0f}x real time)\n", m.sim_time_s, m.wall_time_s,
             m.wall_time_s > 0.0 ? m.sim_time_s / m.wall_time_s : 0.0);
}

/// The files the walk was asked for: --json, --trace and --replay.
void WriteWalkOutputs(const WalkOptions& o, const WalkPlan& plan, const world::WalkResult& r,
                      const std::optional<world::CsvTraceSink>& trace, std::optional<world::ReplayRecorder>& replay,
                      const io::Json& robot) {
  const world::WalkConfig& config = plan.config;
  const world::WalkMeasures& m = r.measures;
  const std::uint64_t seed = plan.seed;
  const std::uint8_t lost = plan.lost;
  std::vector<std::pair<std::filesystem::path, std::string_view>> outputs;
  std::string json_text, replay_text;
  if (!o.json.empty()) {
    io::Json j{{"command", "walk"}, {"version", GAITGEN_VERSION}, {"isa", SimdIsaName(ControllerIsa())}};
    j.update(world::WalkResultJson(config, r));
    if (lost != 0) {
      io::Json legs = io::Json::array();
      for (int i = 0; i < kLegs; ++i)
        if (((lost >> i) & 1u) != 0) legs.push_back(i);
      j["legs_lost"] = {{"legs", legs}, {"at_s", o.lost_at}};
      if (o.restored_at) j["legs_lost"]["restored_at_s"] = *o.restored_at;
    }
    json_text = j.dump(2) + "\n";
    outputs.emplace_back(o.json, json_text);
  }
  if (trace) outputs.emplace_back(o.trace, trace->text());
  if (replay) {
    world::Replay& rp = replay->replay();
    rp.title = fmt::format("{} CPG, {} gait, seed {}", o.cpg, o.gait, seed);
    if (m.transient_s < m.sim_time_s) rp.events.push_back({m.transient_s, "end of the transient: the gait measures start"});
    if (m.fell) rp.events.push_back({m.fall_time_s, "the robot fell"});
    const std::string note = fmt::format(
        "gaitgen {} walk: {} CPG, {} gait, mode {}, seed {}, {:.2f} s walked, {:.3f} m forward{}. Feet turn orange while they "
        "touch "
        "the ground. The ground is drawn flat.",
        GAITGEN_VERSION, o.cpg, o.gait, o.mode, seed, m.sim_time_s, m.distance_m, m.fell ? ", fell" : "");
    replay_text = world::ReplayPage(rp, robot, "gaitgen walk replay: " + rp.title, note);
    outputs.emplace_back(o.replay, replay_text);
  }
  // All or none: a failing one (a full disk, /dev/full) leaves none of the files behind.
  io::WriteFilesTogether(outputs);
}

int RunWalkCommand(const WalkOptions& o) {
  const WalkPlan plan = PlanWalk(o);
  std::optional<world::CsvTraceSink> trace;
  if (!o.trace.empty()) trace.emplace();
  std::optional<world::ReplayRecorder> replay;
  io::Json robot;
  if (!o.replay.empty()) {
    replay.emplace();
    try {
      robot = world::ReplayRobotJson(world::LoadRobotModel(plan.config.urdf));
    } catch (const std::runtime_error& e) {
      throw UsageError(fmt::format("--replay: {}", e.what()));
    }
  }
  BothSinks sinks;
  if (trace) sinks.first = &*trace;
  if (replay) sinks.second = &*replay;
  // A bad model file or configuration value is bad input (exit 2), reported with its file/field.
  std::unique_ptr<world::Walker> made;
  try {
    made = std::make_unique<world::Walker>(plan.config);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  } catch (const std::runtime_error& e) {
    throw UsageError(e.what());
  }
  world::Walker& walker = *made;
  if (trace || replay) walker.SetTraceSink(&sinks, o.trace_period);
  WalkPlannedSteps(o, plan, walker);
  world::WalkResult r;
  r.measures = walker.Measures();
  r.controller = Snapshot(walker.controller());
  r.learning = walker.learning_at_start();

  // When an output (--json -, --trace -, --replay -) owns standard output, the summary goes to
  // standard error.
  const bool stdout_taken = IsStandardOutput(o.json) || IsStandardOutput(o.trace) || IsStandardOutput(o.replay);
  PrintWalkSummary(stdout_taken ? stderr : stdout, o, plan, r);
  WriteWalkOutputs(o, plan, r, trace, replay, robot);
  return r.measures.diverged ? 3 : 0;
}

}  // namespace

Command AddWalkCommand(CLI::App& root) {
  auto o = std::make_shared<WalkOptions>();
  CLI::App* app = root.add_subcommand("walk", "Walk the simulated hexapod on the learned rhythm and measure the walk");
  app->add_option("--cpg", o->cpg, "CPG: matsuoka | vdp | coupled-matsuoka")->capture_default_str();
  app->add_option("--gait", o->gait, "Gait: tripod | transition | wave")->capture_default_str();
  app->add_option("--duration", o->duration, "Walking time, s (> 0; learning before it is not counted)")
      ->capture_default_str()
      ->check(PositiveFinite());
  app->add_option("--seed", o->seed, "Seed of the controller's random initialisation, an integer in [0, 2^64 - 1]")
      ->capture_default_str();
  app->add_option("--mode", o->mode, "learn-first (learn standing, then walk) | online (learn while walking)")
      ->capture_default_str();
  app->add_option("--learn-iterations", o->learn_iterations, "learn-first: controller steps before walking (> 0)")
      ->capture_default_str()
      ->check(IntegerInRange(1, 2147483647));
  app->add_option("--cpg-time-per-second", o->cpg_time_per_second,
                  "CPG time units per second of robot time (in [0.01, 1000]; default per CPG: matsuoka 2, vdp 8, "
                  "coupled-matsuoka 2.8)")
      ->check(FiniteInRange(world::kMinCpgTimePerSecond, world::kMaxCpgTimePerSecond));
  app->add_option("--friction", o->friction, "Ground friction coefficient μ (in (0, 10]; default 0.9)")
      ->check(FiniteInRange(0.0, world::kMaxGroundFriction, true));
  app->add_option("--ordering", o->ordering, "Phase organizer form: paper | wrapped | sine (default: the preset's)");
  app->add_option("--preset", o->preset, PresetHelp())->capture_default_str();
  app->add_option("--urdf", o->urdf, "Robot URDF (default models/phantomx/phantomx.urdf)")->check(NonEmptyPath());
  app->add_option("--json", o->json, "Write the measures as JSON to FILE (- for standard output)")->check(NonEmptyPath());
  app->add_option("--trace", o->trace,
                  "Write a CSV of body pose, joint angles, contacts and triggers to FILE (- for standard output)")
      ->check(NonEmptyPath());
  app->add_option(
         "--replay", o->replay,
         "Write a self-contained HTML page with a 3D replay of the walk to FILE (frames at least 0.04 s apart, from the trace "
         "sampling; - for standard output)")
      ->check(NonEmptyPath());
  app->add_option("--trace-period", o->trace_period,
                  "Trace sample period, s (at least the physics step 0.01; also the replay's when above 0.04)")
      ->capture_default_str()
      ->check(PositiveFinite());
  app->add_option("--set", o->set, SetFlagHelp() + "\nApplied before learning.");
  app->add_option("--adapt", o->adapt,
                  "How the controller learns which legs carry load: off (never) | told (by the event) | detect (from the "
                  "joint tracking errors)")
      ->capture_default_str();
  app->add_option("--legs-lost", o->legs_lost,
                  "Legs that go limp at --lost-at, I,J,... (indices 0..5 as the suite's disable_leg)");
  app->add_option("--lost-at", o->lost_at, "Walking time at which the --legs-lost go limp, s (>= 0, < --duration)")
      ->capture_default_str()
      ->check(NonNegativeFinite())
      ->each([o](const std::string&) { o->lost_at_given = true; });
  app->add_option("--restored-at", o->restored_at,
                  "Walking time at which the --legs-lost hold again, s (> --lost-at, < --duration)")
      ->check(PositiveFinite());
  return Command{app, [o] { return RunWalkCommand(*o); }};
}

}  // namespace gaitgen::app
