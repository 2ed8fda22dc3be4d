// gaitgen learn: one learning run of the CPG-RBF controller, its summary and JSON.

#include <fmt/core.h>
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "commands.hpp"
#include "gaitgen/core/measures.hpp"
#include "gaitgen/io/files.hpp"
#include "gaitgen/io/input_limits.hpp"
#include "gaitgen/io/json.hpp"
#include "options.hpp"

namespace gaitgen::app {

namespace {

struct LearnOptions {
  std::string cpg = "matsuoka";
  int legs = kLegs;
  std::optional<std::string> gait;  // default: β = 1/2 (tripod on six legs, trot on four)
  std::optional<double> duty;
  std::optional<std::string> legs_lost;
  std::optional<std::string> ordering;  // default: the preset's
  std::string preset{PresetName(kDefaultPreset)};
  std::optional<double> zeta;
  std::optional<double> a0;
  double random_cpg_state = 0.0;
  int iterations = 20000;
  double dt = 0.01;
  std::string seed = "1";
  std::string json;
  std::string trace;
  int trace_every = 1;
  std::vector<std::string> set;
};

std::string TraceHeader(int dim, int n_legs) {
  std::string h = "step,t,a,s,epsilon,p_sig,phase_estimate";
  for (int i = 1; i <= n_legs; ++i) h += fmt::format(",phi{}", i);
  for (int i = 1; i <= n_legs; ++i) h += fmt::format(",out{}", i);
  for (int i = 1; i <= n_legs; ++i) h += fmt::format(",trigger{}", i);
  for (int k = 1; k <= dim; ++k) h += fmt::format(",y{}", k);
  return h + "\n";
}

void AppendTraceRow(std::string& out, const ControllerSnapshot& s, double dt) {
  fmt::format_to(std::back_inserter(out), "{},{:.4f},{:.8g},{:.8g},{:.8g},{:.6g},{:.6g}", s.steps,
                 static_cast<double>(s.steps) * dt, s.a, s.s, s.epsilon, s.pivot_activation, s.phase_estimate);
  for (int i = 0; i < s.n_legs; ++i) fmt::format_to(std::back_inserter(out), ",{:.6g}", s.phases[i]);
  for (int i = 0; i < s.n_legs; ++i) fmt::format_to(std::back_inserter(out), ",{:.6g}", s.outputs[i]);
  for (int i = 0; i < s.n_legs; ++i) fmt::format_to(std::back_inserter(out), ",{}", (s.triggers >> i) & 1);
  for (int k = 0; k < s.dim; ++k) fmt::format_to(std::back_inserter(out), ",{:.8g}", s.y[k]);
  out += '\n';
}

int RunLearn(const LearnOptions& o) {
  const CpgKind kind = ParseCpgFlag(o.cpg);
  const GaitPattern pattern = ParseGaitPatternFlags(o.legs, o.gait, o.duty, o.legs_lost);
  const Preset preset = ParsePresetFlag(o.preset);
  const std::uint64_t seed = ParseSeedFlag(o.seed);
  CheckOutputFlags({{"--json", o.json}, {"--trace", o.trace}});
  ControllerConfig config = MakeConfig(kind, pattern, preset);
  if (o.ordering) config.learner.ordering.form = ParseOrderingFlag(*o.ordering);
  if (o.zeta) {
    if (kind != CpgKind::kVanDerPol)
      throw UsageError(fmt::format("--zeta {} is a Van der Pol parameter; --cpg is '{}'", *o.zeta, o.cpg));
    config.vdp.zeta = *o.zeta;
  }
  if (o.a0) config.init.a = *o.a0;
  // Into the configuration, not only the controller: the JSON's `config` records them.
  ApplySetFlags(config, kind, o.set);
  AnyController c = MakeController(kind, config, seed);
  RandomizeCpgState(c, o.random_cpg_state, seed);

  std::string trace;
  if (!o.trace.empty()) trace = TraceHeader(DimensionOf(c), pattern.n_legs);
  std::function<void(const AnyController&, int)> tracer;
  if (!o.trace.empty())
    tracer = [&](const AnyController& now, int k) {
      if (k % o.trace_every == 0) AppendTraceRow(trace, Snapshot(now), o.dt);
    };
  const io::LearningRun run = io::RunLearning(c, o.iterations, o.dt, tracer);
  const bool diverged = run.diverged;
  const long diverged_at = run.diverged_at;
  const double wall = run.wall_time_s;
  const ControllerSnapshot& s = run.learned;
  const LearningEvaluation& e = run.evaluation;

  // The summary goes to stdout, or to stderr when stdout carries the JSON or the trace.
  std::FILE* summary = IsStandardOutput(o.json) || IsStandardOutput(o.trace) ? stderr : stdout;
  std::string lost;
  for (int i = 0; i < pattern.n_legs; ++i)
    if (!HasLeg(pattern.active, i)) lost += fmt::format("{}{}", lost.empty() ? "" : ",", i);
  fmt::print(summary, "gaitgen learn: {} CPG, {} gait, {} ordering, preset {}, seed {}{}\n", o.cpg, GaitName(pattern.gait),
             OrderingName(config.learner.ordering.form), o.preset, seed,
             o.random_cpg_state > 0.0 ? fmt::format(", random CPG state ±{}", o.random_cpg_state) : std::string());
  fmt::print(summary, "  {} legs{}, duty factor {:.4f}, at least {} feet down\n", pattern.n_legs,
             lost.empty() ? std::string() : fmt::format(" ({} lost)", lost), pattern.DutyFactor(), pattern.min_feet_down);
  if (diverged && diverged_at > 0)
    fmt::print(summary, "  {} of {} iterations of dt {} ({:.3f} s wall)\n", diverged_at, o.iterations, o.dt, wall);
  else fmt::print(summary, "  {} iterations of dt {} ({:.3f} s wall)\n", o.iterations, o.dt, wall);
  if (diverged) {
    fmt::print(summary, "  DIVERGED: the state left the finite range at step {}\n", diverged_at);
  } else {
    fmt::print(summary, "  learned a        {:.6f}   (1/T measured {:.6f}, error {:.3f}%)\n", s.a, 1.0 / e.period_measured,
               100.0 * e.frequency_error);
    fmt::print(summary, "  period measured  {:.4f} time units ({:.1f} steps)\n", e.period_measured, e.period_measured / o.dt);
    fmt::print(summary, "  phases (rad)     {:.3f}\n", fmt::join(s.phases.data(), s.phases.data() + s.n_legs, " "));
    fmt::print(summary, "  order error      {:.4f} rad\n", e.order_error);
    fmt::print(summary, "  timing error     {:.4f} rad (phases of the leg outputs' peaks)\n", e.timing_error);
    fmt::print(summary, "  min peak         {:.3f} (trigger threshold {})\n", e.min_peak_activation,
               config.learner.trigger_threshold);
    // A lost leg has no figure (NaN; null in the JSON, None in Python): "—", not "nan".
    std::string per_leg;
    for (int i = 0; i < e.n_legs; ++i) {
      const double v = e.lift_offs_per_period.data()[i];
      per_leg += (i > 0 ? " " : "") + (std::isfinite(v) ? fmt::format("{:.2f}", v) : std::string("—"));
    }
    fmt::print(summary, "  lift-offs/period {}\n", per_leg);
    fmt::print(summary, "  pivot ε          {:.5f}, {} pulses\n", s.epsilon, s.pulses);
  }
  // All or none: a failing output leaves none of the files behind.
  std::vector<std::pair<std::filesystem::path, std::string_view>> outputs;
  std::string json_text;
  if (!o.json.empty()) {
    json_text =
        io::LearnJson(run, config, kind, seed, o.iterations, o.dt, o.preset, o.random_cpg_state, GAITGEN_VERSION).dump(2) + "\n";
    outputs.emplace_back(o.json, json_text);
  }
  if (!o.trace.empty()) outputs.emplace_back(o.trace, trace);
  io::WriteFilesTogether(outputs);
  return diverged ? 3 : 0;
}

}  // namespace

Command AddLearnCommand(CLI::App& root) {
  auto o = std::make_shared<LearnOptions>();
  CLI::App* app = root.add_subcommand("learn", "Run the self-organizing learning and report what it learned");
  app->add_option("--cpg", o->cpg, "CPG: matsuoka | vdp | coupled-matsuoka")->capture_default_str();
  app->add_option("--legs", o->legs, "Number of legs: even, 4..8")
      ->capture_default_str()
      ->check(IntegerInRange(4, kMaxLegs, fmt::format("an even number of legs from 4 to {}", kMaxLegs)));
  app->add_option("--gait", o->gait,
                  "Gait: tripod | transition | wave (six legs), trot | walk (four), wave (any); default β = 1/2");
  app->add_option("--duty", o->duty, "Duty factor β in [0.5, 1) instead of a named gait (Δφ = 2π(1 − β))");
  app->add_option("--legs-lost", o->legs_lost, "Legs that carry no load, I,J,... (indices 0..N−1 as the suite's disable_leg)");
  app->add_option(
      "--ordering", o->ordering,
      "Phase organizer (eq. 3) form: paper (as printed) | wrapped | sine (robust and plain presets: sine; paper preset: paper)");
  app->add_option("--preset", o->preset, PresetHelp())->capture_default_str();
  app->add_option("--zeta", o->zeta, "Van der Pol damping ζ (> 0; default 3)")->check(PositiveFinite());
  app->add_option("--a0", o->a0, "Initial learned frequency a (default −0.4, the paper's)")->check(FiniteNumber());
  app->add_option("--random-cpg-state", o->random_cpg_state,
                  fmt::format("Start the CPG at a random state: add an offset uniform in [-R, R] to each component, drawn "
                              "from --seed as the robustness suite's random_cpg_state draws it (R in [0, {:g}]; default "
                              "0, the fixed start)",
                              io::kMaxRandomCpgState))
      ->capture_default_str()
      ->check(FiniteInRange(0.0, io::kMaxRandomCpgState));
  app->add_option("--iterations", o->iterations, "Euler steps of learning (> 0)")
      ->capture_default_str()
      ->check(IntegerInRange(1, 2147483647));
  // Below 1e-4 the evaluation after learning (up to 1000 time units of steps) takes minutes, and
  // far below it the learned figures are all NaN.
  app->add_option("--dt", o->dt, "Euler step, time units (in [0.0001, 1])")
      ->capture_default_str()
      ->check(FiniteInRange(1e-4, 1.0));
  app->add_option("--seed", o->seed, "Seed of the random initialisation, an integer in [0, 2^64 - 1]")->capture_default_str();
  app->add_option("--json", o->json, "Write the result as JSON to FILE (- for standard output)")->check(NonEmptyPath());
  app->add_option("--trace", o->trace, "Write a CSV of the learning variables over time to FILE (- for standard output)")
      ->check(NonEmptyPath());
  app->add_option("--trace-every", o->trace_every, "Write every Nth step to the trace")
      ->capture_default_str()
      ->check(IntegerInRange(1, 2147483647));
  app->add_option("--set", o->set, SetFlagHelp());
  return Command{app, [o] { return RunLearn(*o); }};
}

}  // namespace gaitgen::app
