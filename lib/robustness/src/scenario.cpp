#include "gaitgen/robustness/scenario.hpp"

#ifdef GAITGEN_HAVE_WORLD
#include "gaitgen/world/walker.hpp"
#endif

#include <fmt/format.h>
#include <fnmatch.h>
#include <unistd.h>

#include <yaml-cpp/yaml.h>
#include "gaitgen/core/controller_variants.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "gaitgen/io/data_dir.hpp"
#include "gaitgen/io/input_limits.hpp"

namespace gaitgen::robustness {

std::string_view EventKindName(EventKind kind) {
  switch (kind) {
    case EventKind::kSetParameter: return "set";
    case EventKind::kScaleParameter: return "scale";
    case EventKind::kSwitchCpg: return "switch_cpg";
    case EventKind::kSetGait: return "gait";
    case EventKind::kKick: return "kick";
    case EventKind::kNoise: return "noise";
    case EventKind::kPush: return "push";
    case EventKind::kDisableLeg: return "disable_leg";
    case EventKind::kEnableLeg: return "enable_leg";
    case EventKind::kFriction: return "friction";
    case EventKind::kTerrain: return "terrain";
    case EventKind::kFault: return "fault";
  }
  return "?";
}

double DefaultCpgTimePerSecond(CpgKind cpg) {
#ifdef GAITGEN_HAVE_WORLD
  return world::DefaultCpgTimePerSecond(cpg);
#else
  (void)cpg;
  return 1.0;
#endif
}

bool HaveWorld() {
#ifdef GAITGEN_HAVE_WORLD
  return true;
#else
  return false;
#endif
}

namespace {

constexpr std::array kEventKinds = {EventKind::kSetParameter, EventKind::kScaleParameter, EventKind::kSwitchCpg,
                                    EventKind::kSetGait,      EventKind::kKick,           EventKind::kNoise,
                                    EventKind::kPush,         EventKind::kDisableLeg,     EventKind::kEnableLeg,
                                    EventKind::kFriction,     EventKind::kTerrain,        EventKind::kFault};

// Limits of the world's events, checked before anything runs. Roughness: what
// world::Walker::SetTerrain accepts (heights up to half a metre, about four times the robot's
// standing height). Friction: no ground material has a Coulomb coefficient near 10. Push: ten
// thousand newtons on a 1.94 kg robot is already far beyond anything it can recover from.
constexpr double kMaxRoughnessM = 0.5;
constexpr double kMaxFriction = 10.0;  // world::kMaxGroundFriction, which a build without the world lacks
constexpr double kMaxPushForceN = 1e4;

bool IsWorldEvent(EventKind k) {
  return k == EventKind::kPush || k == EventKind::kDisableLeg || k == EventKind::kEnableLeg || k == EventKind::kFriction ||
         k == EventKind::kTerrain;
}

/// Parses one node with messages "source:line: field: ...".
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void Fail(const YAML::Node& n, const std::string& field, const std::string& what) const {
    const int line = n.IsDefined() && n.Mark().line >= 0 ? n.Mark().line + 1 : 0;
    Fail(line, field, what);
  }
  [[noreturn]] void Fail(int line, const std::string& field, const std::string& what) const {
    throw ScenarioError(fmt::format("{}:{}: {}: {}", source_, line, field, what));
  }

  static std::string Show(const YAML::Node& n) {
    if (n.IsScalar()) return fmt::format("'{}'", n.Scalar());
    if (n.IsSequence()) return "a list";
    if (n.IsMap()) return "a mapping";
    return "nothing";
  }

  void RequireMap(const YAML::Node& n, const std::string& field) const {
    if (!n.IsMap()) Fail(n, field, fmt::format("expected a mapping, got {}", Show(n)));
  }

  void AllowKeys(const YAML::Node& n, const std::string& field, const std::vector<std::string_view>& keys) const {
    std::set<std::string> seen;
    for (const auto& kv : n) {
      const std::string key = kv.first.Scalar();
      if (!seen.insert(key).second)
        Fail(kv.first, field.empty() ? key : field + "." + key, "given twice (YAML keys must be unique)");
      if (std::find(keys.begin(), keys.end(), key) == keys.end()) {
        std::string list;
        for (auto k : keys) list += fmt::format("{}{}", list.empty() ? "" : ", ", k);
        Fail(kv.first, field.empty() ? key : field + "." + key, fmt::format("unknown field (expected one of: {})", list));
      }
    }
  }

  double Number(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar()) Fail(n, field, fmt::format("expected a number, got {}", Show(n)));
    const std::string& s = n.Scalar();
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(v))
      Fail(n, field, fmt::format("expected a finite number, got '{}'", s));
    return v;
  }
  double Positive(const YAML::Node& n, const std::string& field) const {
    const double v = Number(n, field);
    if (!(v > 0.0)) Fail(n, field, fmt::format("expected a number > 0, got {}", v));
    return v;
  }
  double NonNegative(const YAML::Node& n, const std::string& field) const {
    const double v = Number(n, field);
    if (!(v >= 0.0)) Fail(n, field, fmt::format("expected a number >= 0, got {}", v));
    return v;
  }
  double Fraction(const YAML::Node& n, const std::string& field) const {
    const double v = Number(n, field);
    if (!(v >= 0.0 && v <= 1.0)) Fail(n, field, fmt::format("expected a fraction in [0, 1], got {}", v));
    return v;
  }
  long Integer(const YAML::Node& n, const std::string& field, long lo, long hi) const {
    if (!n.IsScalar()) Fail(n, field, fmt::format("expected an integer, got {}", Show(n)));
    const std::string& s = n.Scalar();
    char* end = nullptr;
    errno = 0;
    const long long v = std::strtoll(s.c_str(), &end, 10);
    if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE)
      Fail(n, field, fmt::format("expected an integer, got '{}'", s));
    if (v < lo || v > hi) Fail(n, field, fmt::format("expected an integer in [{}, {}], got {}", lo, hi, v));
    return static_cast<long>(v);
  }
  std::uint64_t Seed(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar()) Fail(n, field, fmt::format("expected a seed (integer >= 0), got {}", Show(n)));
    const std::string& s = n.Scalar();
    char* end = nullptr;
    errno = 0;
    const unsigned long long v = std::strtoull(s.c_str(), &end, 10);
    // Digits only: strtoull skips spaces and wraps " -1" to 2^64 - 1.
    if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos || end != s.c_str() + s.size() || errno == ERANGE)
      Fail(n, field, fmt::format("expected a seed (integer in [0, 18446744073709551615]), got '{}'", s));
    return v;
  }
  std::string String(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar()) Fail(n, field, fmt::format("expected a string, got {}", Show(n)));
    return n.Scalar();
  }
  bool Bool(const YAML::Node& n, const std::string& field) const {
    const std::string s = String(n, field);
    if (s == "true" || s == "yes") return true;
    if (s == "false" || s == "no") return false;
    Fail(n, field, fmt::format("expected true or false, got '{}'", s));
  }
  CpgKind Cpg(const YAML::Node& n, const std::string& field) const {
    const std::string s = String(n, field);
    if (auto k = ParseCpg(s)) return *k;
    Fail(n, field, fmt::format("unknown CPG '{}' (expected matsuoka, vdp or coupled-matsuoka)", s));
  }
  Gait GaitOf(const YAML::Node& n, const std::string& field) const {
    const std::string s = String(n, field);
    // The suite's robots have six legs: the names of Table 1 (trot and walk are four-legged).
    if (auto g = ParseGait(s); g && NamedDutyFactor(*g, kLegs)) return *g;
    Fail(n, field, fmt::format("unknown gait '{}' (expected tripod, transition or wave)", s));
  }

  /// `expect: pass | fail` and `reason` of a check, from the mapping `n` (an event or thresholds).
  Expectation Expect(const YAML::Node& n, const std::string& field) const {
    Expectation x;
    if (const YAML::Node v = n["expect"]) {
      const std::string s = String(v, field + ".expect");
      if (s == "fail") x.fail = true;
      else if (s != "pass") Fail(v, field + ".expect", fmt::format("expected pass or fail, got '{}'", s));
    }
    if (const YAML::Node v = n["reason"]) {
      x.reason = String(v, field + ".reason");
      if (x.reason.find_first_not_of(" \t\r\n") == std::string::npos)
        Fail(v, field + ".reason", "is empty (say why the check is expected to fail, with the measured figure)");
      if (!x.fail) Fail(v, field + ".reason", "given without 'expect: fail' (a reason explains an expected failure)");
    } else if (x.fail) {
      Fail(n["expect"], field + ".reason", "missing: 'expect: fail' needs a reason (why it fails, with the measured figure)");
    }
    return x;
  }

  /// A {name: value} mapping of controller parameters valid for `kind`.
  std::vector<std::pair<std::string, double>> Parameters(const YAML::Node& n, const std::string& field, CpgKind kind,
                                                         bool factors) const {
    RequireMap(n, field);
    if (n.size() == 0) Fail(n, field, "expected at least one parameter");
    std::vector<std::pair<std::string, double>> out;
    std::set<std::string> seen;
    for (const auto& kv : n) {
      const std::string name = kv.first.Scalar();
      const std::string f = field + "." + name;
      if (!seen.insert(name).second) Fail(kv.first, f, "given twice (YAML keys must be unique)");
      // The registry's names, ranges and messages, as SetParameter and `--set` (parameters.hpp).
      if (CheckParameter(kind, name, 1.0) == ParameterCheck::kUnknownName) Fail(kv.first, f, UnknownParameterMessage(kind, name));
      if (factors) {
        out.emplace_back(name, Positive(kv.second, f));
        continue;
      }
      const double value = Number(kv.second, f);
      if (const std::string problem = ParameterProblem(kind, name, value); !problem.empty()) Fail(kv.second, f, problem);
      out.emplace_back(name, value);
    }
    return out;
  }

 private:
  std::string source_;
};

/// A field of the scenario, falling back to the suite's `defaults`.
YAML::Node Field(const YAML::Node& scenario, const YAML::Node& defaults, const char* key) {
  if (scenario[key]) return scenario[key];
  if (defaults.IsDefined() && defaults.IsMap() && defaults[key]) return defaults[key];
  return YAML::Node(YAML::NodeType::Undefined);
}

const std::vector<std::string_view> kScenarioKeys = {"name",
                                                     "description",
                                                     "cpg",
                                                     "gait",
                                                     "preset",
                                                     "mode",
                                                     "duration",
                                                     "dt",
                                                     "cpg_time_per_second",
                                                     "learn_iterations",
                                                     "seeds",
                                                     "set",
                                                     "init",
                                                     "random_cpg_state",
                                                     "tolerances",
                                                     "thresholds",
                                                     "traced_seeds",
                                                     "plot_window",
                                                     "events",
                                                     "variants",
                                                     "variant_expect",
                                                     "adapt"};

const std::vector<std::string_view> kThresholdKeys = {"min_converged_fraction",
                                                      "max_reconvergence_periods",
                                                      "min_reconverged_fraction",
                                                      "max_diverged_fraction",
                                                      "expect",
                                                      "reason"};

const std::vector<std::string_view> kCompareKeys = {"alpha",
                                                    "fraction_drop",
                                                    "periods_increase_pct",
                                                    "periods_increase",
                                                    "distance_increase_pct",
                                                    "distance_increase_m",
                                                    "cycles_increase_pct",
                                                    "cycles_increase"};

CompareThresholds ParseCompare(const Reader& r, const YAML::Node& v) {
  CompareThresholds c;
  r.RequireMap(v, "compare");
  r.AllowKeys(v, "compare", kCompareKeys);
  if (v["alpha"]) {
    c.alpha = r.Number(v["alpha"], "compare.alpha");
    if (!(c.alpha > 0.0 && c.alpha < 1.0))
      r.Fail(v["alpha"], "compare.alpha", fmt::format("expected a level in (0, 1), got {}", c.alpha));
  }
  if (v["fraction_drop"]) c.fraction_drop = r.Fraction(v["fraction_drop"], "compare.fraction_drop");
  if (v["periods_increase_pct"])
    c.periods_increase_pct = r.NonNegative(v["periods_increase_pct"], "compare.periods_increase_pct");
  if (v["periods_increase"]) c.periods_increase = r.NonNegative(v["periods_increase"], "compare.periods_increase");
  if (v["distance_increase_pct"])
    c.distance_increase_pct = r.NonNegative(v["distance_increase_pct"], "compare.distance_increase_pct");
  if (v["distance_increase_m"]) c.distance_increase_m = r.NonNegative(v["distance_increase_m"], "compare.distance_increase_m");
  if (v["cycles_increase_pct"]) c.cycles_increase_pct = r.NonNegative(v["cycles_increase_pct"], "compare.cycles_increase_pct");
  if (v["cycles_increase"]) c.cycles_increase = r.NonNegative(v["cycles_increase"], "compare.cycles_increase");
  return c;
}

/// `switch_cpg`: only between the two Matsuoka kinds (the state dimensions must agree); `kind` is
/// the CPG in force before the event and becomes the new one.
void ParseSwitchCpg(const Reader& r, const YAML::Node& v, const std::string& f, CpgKind& kind, Event& e) {
  e.cpg = r.Cpg(v, f);
  if (e.cpg == kind) r.Fail(v, f, fmt::format("the CPG is already {} at this time", CpgName(kind)));
  const bool matsuoka_pair = (e.cpg == CpgKind::kVanDerPol) == (kind == CpgKind::kVanDerPol);
  if (!matsuoka_pair)
    r.Fail(v, f,
           fmt::format("cannot switch {} to {} (state dimensions differ; only matsuoka <-> coupled-matsuoka)", CpgName(kind),
                       CpgName(e.cpg)));
  kind = e.cpg;
}

/// `kick`: an explicit Δy (a list, at most the state dimension of `kind`) or {magnitude: M}.
void ParseKick(const Reader& r, const YAML::Node& v, const std::string& f, CpgKind kind, Event& e) {
  if (v.IsSequence()) {
    const int dim = kind == CpgKind::kVanDerPol ? 2 : 4;
    if (v.size() == 0 || static_cast<int>(v.size()) > dim)
      r.Fail(v, f, fmt::format("expected 1 to {} numbers (the {} CPG's state), got {}", dim, CpgName(kind), v.size()));
    for (std::size_t i = 0; i < v.size(); ++i) e.kick[static_cast<int>(i)] = r.Number(v[i], fmt::format("{}[{}]", f, i));
    return;
  }
  r.RequireMap(v, f);
  r.AllowKeys(v, f, {"magnitude"});
  if (!v["magnitude"]) r.Fail(v, f + ".magnitude", "missing (or give the kick as a list)");
  e.random_magnitude = r.Positive(v["magnitude"], f + ".magnitude");
}

/// `push`: {force: [x, y, z] N, duration: s}, shorter than the run.
void ParsePush(const Reader& r, const YAML::Node& v, const std::string& f, const Scenario& sc, Event& e) {
  r.RequireMap(v, f);
  r.AllowKeys(v, f, {"force", "duration"});
  const YAML::Node force = v["force"];
  if (!force || !force.IsSequence() || force.size() != 3) r.Fail(force ? force : v, f + ".force", "expected [x, y, z] in N");
  for (std::size_t i = 0; i < 3; ++i) {
    e.force[i] = r.Number(force[i], fmt::format("{}.force[{}]", f, i));
    if (std::abs(e.force[i]) > kMaxPushForceN)
      r.Fail(force[i], fmt::format("{}.force[{}]", f, i),
             fmt::format("{} N is out of range (expected [-{}, {}] N)", e.force[i], kMaxPushForceN, kMaxPushForceN));
  }
  if (!v["duration"]) r.Fail(v, f + ".duration", "missing (s)");
  e.duration = r.Positive(v["duration"], f + ".duration");
  if (e.duration >= sc.duration)
    r.Fail(v["duration"], f + ".duration",
           fmt::format("{} s is out of range (expected (0, {}) s, shorter than the run)", e.duration, sc.duration));
}

/// `terrain`: {roughness: m, seed: N}.
void ParseTerrain(const Reader& r, const YAML::Node& v, const std::string& f, Event& e) {
  r.RequireMap(v, f);
  r.AllowKeys(v, f, {"roughness", "seed"});
  if (!v["roughness"]) r.Fail(v, f + ".roughness", "missing (m)");
  e.value = r.NonNegative(v["roughness"], f + ".roughness");
  if (e.value > kMaxRoughnessM)
    r.Fail(v["roughness"], f + ".roughness", fmt::format("{} m is out of range (expected [0, {}] m)", e.value, kMaxRoughnessM));
  if (v["seed"]) e.seed = r.Seed(v["seed"], f + ".seed");
}

/// The action `v` of kind `k` (YAML key `f`) into `e`; `kind` is the CPG in force at the event.
void ParseAction(const Reader& r, EventKind k, const YAML::Node& v, const std::string& f, const Scenario& sc, CpgKind& kind,
                 Event& e) {
  if (k == EventKind::kNoise && sc.world)
    r.Fail(v, f, "observation noise applies to controller-only runs (the walker has no observation input)");
  if (IsWorldEvent(k) && !sc.world) r.Fail(v, f, "is a world event; this scenario runs the controller alone (set mode: world)");
  switch (k) {
    case EventKind::kSetParameter: e.parameters = r.Parameters(v, f, kind, false); break;
    case EventKind::kScaleParameter: e.parameters = r.Parameters(v, f, kind, true); break;
    case EventKind::kSwitchCpg: ParseSwitchCpg(r, v, f, kind, e); break;
    case EventKind::kSetGait: e.gait = r.GaitOf(v, f); break;
    case EventKind::kKick: ParseKick(r, v, f, kind, e); break;
    case EventKind::kNoise:
      r.RequireMap(v, f);
      r.AllowKeys(v, f, {"sigma"});
      if (!v["sigma"]) r.Fail(v, f + ".sigma", "missing");
      e.sigma = r.NonNegative(v["sigma"], f + ".sigma");
      break;
    case EventKind::kPush: ParsePush(r, v, f, sc, e); break;
    case EventKind::kDisableLeg:
    case EventKind::kEnableLeg: e.leg = static_cast<int>(r.Integer(v, f, 0, kLegs - 1)); break;
    case EventKind::kFriction:
      e.value = r.Positive(v, f);
      if (e.value > kMaxFriction)
        r.Fail(v, f, fmt::format("{} is out of range (expected a friction coefficient in (0, {}])", e.value, kMaxFriction));
      break;
    case EventKind::kTerrain: ParseTerrain(r, v, f, e); break;
    case EventKind::kFault:
      e.fault = r.String(v, f);
      if (e.fault != "abort" && e.fault != "segv" && e.fault != "hang")
        r.Fail(v, f, fmt::format("unknown fault '{}' (expected abort, segv or hang)", e.fault));
      break;
  }
}

/// A world event's own checks: `speed_target: {fraction, cycles}`, `no_fall` and
/// `cycles_lost: {max}`, each with its own expect/reason.
void ParseWorldTargets(const Reader& r, const YAML::Node& n, const std::string& field, const Scenario& sc, Event& e) {
  if (const YAML::Node v = n["speed_target"]) {
    const std::string f = field + ".speed_target";
    if (!sc.world) r.Fail(v, f, "is a world target; this scenario runs the controller alone (set mode: world)");
    r.RequireMap(v, f);
    r.AllowKeys(v, f, {"fraction", "cycles", "expect", "reason"});
    e.speed_target.set = true;
    if (v["fraction"]) {
      e.speed_target.fraction = r.Positive(v["fraction"], f + ".fraction");
      if (e.speed_target.fraction > 10.0)
        r.Fail(v["fraction"], f + ".fraction",
               fmt::format("{} is out of range (expected a fraction of the control's distance in (0, 10])",
                           e.speed_target.fraction));
    }
    if (v["cycles"]) e.speed_target.cycles = static_cast<int>(r.Integer(v["cycles"], f + ".cycles", 1, 1000));
    e.speed_target.expect = r.Expect(v, f);
  }
  if (const YAML::Node v = n["cycles_lost"]) {
    const std::string f = field + ".cycles_lost";
    if (!sc.world) r.Fail(v, f, "is a world target; this scenario runs the controller alone (set mode: world)");
    r.RequireMap(v, f);
    r.AllowKeys(v, f, {"max", "expect", "reason"});
    e.cycles_lost.set = true;
    if (v["max"]) {
      e.cycles_lost.max = r.Number(v["max"], f + ".max");
      if (!(e.cycles_lost.max >= 0.0 && e.cycles_lost.max <= 1000.0))
        r.Fail(v["max"], f + ".max",
               fmt::format("{} is out of range (expected gait cycles of the target walk in [0, 1000])", e.cycles_lost.max));
    }
    e.cycles_lost.expect = r.Expect(v, f);
  }
  if (const YAML::Node v = n["no_fall"]) {
    const std::string f = field + ".no_fall";
    if (!sc.world) r.Fail(v, f, "is a world target; this scenario runs the controller alone (set mode: world)");
    if (v.IsMap()) {
      r.AllowKeys(v, f, {"expect", "reason"});
      e.no_fall.set = true;
      e.no_fall.expect = r.Expect(v, f);
    } else if (r.Bool(v, f)) {
      e.no_fall.set = true;
    }
  }
}

/// The label of an event without one: its kind and what it sets ("set zeta=1", "switch_cpg →
/// coupled-matsuoka").
std::string DefaultLabel(const Event& e) {
  std::ostringstream os;
  os << EventKindName(e.kind);
  for (const auto& [name, value] : e.parameters) os << ' ' << name << (e.kind == EventKind::kScaleParameter ? "×" : "=") << value;
  if (e.kind == EventKind::kSwitchCpg) os << " → " << CpgName(e.cpg);
  if (e.kind == EventKind::kSetGait) os << " → " << GaitName(e.gait);
  return os.str();
}

Event ParseEvent(const Reader& r, const YAML::Node& n, const std::string& field, const Scenario& sc, CpgKind& kind) {
  r.RequireMap(n, field);
  r.AllowKeys(n, field,
              {"at", "label", "set", "scale", "switch_cpg", "gait", "kick", "noise", "push", "disable_leg", "enable_leg",
               "friction", "terrain", "fault", "expect", "reason", "speed_target", "no_fall", "cycles_lost"});
  Event e;
  e.line = n.Mark().line + 1;
  if (!n["at"]) r.Fail(n, field + ".at", "missing (the event's time)");
  e.time = r.Number(n["at"], field + ".at");
  const char* unit = sc.world ? "s" : "CPG time units";
  if (!(e.time > 0.0 && e.time < sc.duration))
    r.Fail(n["at"], field + ".at",
           fmt::format("{} is outside the run (expected 0 < at < duration = {} {})", e.time, sc.duration, unit));
  int actions = 0;
  for (EventKind k : kEventKinds) {
    const std::string key(EventKindName(k));
    if (!n[key]) continue;
    ++actions;
    e.kind = k;
    ParseAction(r, k, n[key], field + "." + key, sc, kind, e);
  }
  if (actions != 1)
    r.Fail(n, field,
           fmt::format("expected exactly one action (set, scale, switch_cpg, gait, kick, noise, push, "
                       "disable_leg, enable_leg, friction, terrain, fault), got {}",
                       actions));
  e.expect = r.Expect(n, field);
  ParseWorldTargets(r, n, field, sc, e);
  e.label = n["label"] ? r.String(n["label"], field + ".label") : DefaultLabel(e);
  return e;
}

/// The configuration of `sc`'s variant, or without one of its preset (before `init:`).
ControllerConfig BaseConfig(const Scenario& sc) {
  const ControllerVariant* v = sc.variant.empty() ? nullptr : FindControllerVariant(sc.variant);
  return v != nullptr ? v->config(sc.cpg, sc.gait) : MakeConfig(sc.cpg, sc.gait, sc.preset);
}

/// A scenario's field `key`, its own or the suite's default (Field), with the field's name for
/// messages.
struct ScenarioFields {
  const YAML::Node& n;
  const YAML::Node& defaults;
  /// "scenarios[i](name)": the prefix of every message about this scenario.
  std::string f;
  YAML::Node operator()(const char* key) const { return Field(n, defaults, key); }
};

/// `preset`, `mode` and `adapt`, and whether `variant` may run in that mode.
void ParseMode(const Reader& r, const ScenarioFields& get, const std::string& variant, Scenario& sc) {
  const std::string& f = get.f;
  if (auto v = get("preset")) {
    if (!variant.empty())
      r.Fail(v, f + ".preset",
             "cannot be combined with 'variants' (each variant has its own configuration; list 'robust', 'plain' or 'paper' "
             "among the "
             "variants)");
    const std::string s = r.String(v, f + ".preset");
    auto p = ParsePreset(s);
    if (!p)
      r.Fail(v, f + ".preset", fmt::format("unknown preset '{}' (expected one of {}{})", s, PresetNames(), PresetRenameHint(s)));
    sc.preset = *p;
  }
  if (auto v = get("mode")) {
    const std::string s = r.String(v, f + ".mode");
    if (s == "world") sc.world = true;
    else if (s != "controller") r.Fail(v, f + ".mode", fmt::format("unknown mode '{}' (expected controller or world)", s));
  }
  if (auto v = get("adapt"); v && (sc.world || get.n["adapt"])) {  // a suite-wide default applies to world scenarios
    sc.adapt = r.String(v, f + ".adapt");
    if (sc.adapt != "off" && sc.adapt != "told" && sc.adapt != "detect")
      r.Fail(v, f + ".adapt", fmt::format("unknown value '{}' (expected off, told or detect)", sc.adapt));
    if (!sc.world && sc.adapt != "off")
      r.Fail(v, f + ".adapt",
             fmt::format("'{}' applies to world runs (set mode: world); a controller-only run has no legs to lose", sc.adapt));
  }
  if (!variant.empty() && sc.world && FindControllerVariant(variant)->method == ControllerMethod::kHandSet)
    r.Fail(get.n["variants"], f + ".variants",
           fmt::format("variant '{}' is the hand-set reference, which runs controller-only (expected mode: controller, or a "
                       "self-organizing variant; the walker steps its own learning controller)",
                       variant));
}

/// `duration`, `dt`, `cpg_time_per_second` and `learn_iterations`.
void ParseTiming(const Reader& r, const ScenarioFields& get, Scenario& sc) {
  const std::string& f = get.f;
  if (auto v = get("duration")) sc.duration = r.Positive(v, f + ".duration");
  if (auto v = get("dt")) sc.dt = r.Positive(v, f + ".dt");
  if (sc.dt > sc.duration && !sc.world)
    r.Fail(get("dt") ? get("dt") : get.n, f + ".dt",
           fmt::format("{} is larger than the duration {} (expected 0 < dt <= duration)", sc.dt, sc.duration));
  if (sc.duration / sc.dt > 1e8)
    r.Fail(get("duration"), f + ".duration", fmt::format("{} / dt {} is more than 1e8 steps", sc.duration, sc.dt));
  sc.cpg_time_per_second = DefaultCpgTimePerSecond(sc.cpg);
  if (auto v = get("cpg_time_per_second")) {
    sc.cpg_time_per_second = r.Positive(v, f + ".cpg_time_per_second");
#ifdef GAITGEN_HAVE_WORLD
    // The walker's bounds, refused here rather than in every run.
    if (sc.world &&
        (sc.cpg_time_per_second < world::kMinCpgTimePerSecond || sc.cpg_time_per_second > world::kMaxCpgTimePerSecond))
      r.Fail(v, f + ".cpg_time_per_second",
             fmt::format("{} is out of range (expected a world scenario's value in [{}, {}])", sc.cpg_time_per_second,
                         world::kMinCpgTimePerSecond, world::kMaxCpgTimePerSecond));
#endif
  }
  if (auto v = get("learn_iterations"))
    sc.learn_iterations = static_cast<int>(r.Integer(v, f + ".learn_iterations", 0, 100000000));
}

/// `seeds`: a list of seeds or {first: N, count: M}; at least one, none twice.
std::vector<std::uint64_t> ParseSeeds(const Reader& r, const YAML::Node& v, const std::string& f) {
  std::vector<std::uint64_t> seeds;
  if (v.IsSequence()) {
    for (std::size_t i = 0; i < v.size(); ++i) seeds.push_back(r.Seed(v[i], fmt::format("{}.seeds[{}]", f, i)));
  } else if (v.IsMap()) {
    r.AllowKeys(v, f + ".seeds", {"first", "count"});
    const std::uint64_t first = v["first"] ? r.Seed(v["first"], f + ".seeds.first") : 1;
    if (!v["count"]) r.Fail(v, f + ".seeds.count", "missing");
    const long count = r.Integer(v["count"], f + ".seeds.count", 1, 100000);
    if (first > std::numeric_limits<std::uint64_t>::max() - static_cast<std::uint64_t>(count - 1))
      r.Fail(v, f + ".seeds", fmt::format("first {} + count {} runs past the largest seed 18446744073709551615", first, count));
    for (long i = 0; i < count; ++i) seeds.push_back(first + static_cast<std::uint64_t>(i));
  } else {
    r.Fail(v, f + ".seeds", "expected a list of seeds or {first: N, count: M}");
  }
  if (seeds.empty()) r.Fail(v, f + ".seeds", "expected at least one seed");
  const std::set<std::uint64_t> unique(seeds.begin(), seeds.end());
  if (unique.size() != seeds.size()) r.Fail(v, f + ".seeds", "a seed is listed twice");
  return seeds;
}

/// `set`, `init` (over the variant's or preset's initialisation) and `random_cpg_state`.
void ParseStart(const Reader& r, const ScenarioFields& get, Scenario& sc) {
  const std::string& f = get.f;
  if (auto v = get("set")) sc.initial_parameters = r.Parameters(v, f + ".set", sc.cpg, false);
  sc.init = BaseConfig(sc).init;
  if (auto v = get("init")) {
    r.RequireMap(v, f + ".init");
    r.AllowKeys(v, f + ".init", {"a", "epsilon", "center_spread", "random_phases"});
    if (v["a"]) sc.init.a = r.Number(v["a"], f + ".init.a");
    if (v["epsilon"]) sc.init.epsilon = r.Positive(v["epsilon"], f + ".init.epsilon");
    if (v["center_spread"]) sc.init.center_spread = r.NonNegative(v["center_spread"], f + ".init.center_spread");
    if (v["random_phases"]) sc.init.random_phases = r.Bool(v["random_phases"], f + ".init.random_phases");
  }
  if (auto v = get("random_cpg_state")) {
    sc.random_cpg_state = r.NonNegative(v, f + ".random_cpg_state");
    if (sc.random_cpg_state > io::kMaxRandomCpgState)
      r.Fail(v, f + ".random_cpg_state",
             fmt::format("expected a number in [0, {:g}], got {}", io::kMaxRandomCpgState, sc.random_cpg_state));
    if (sc.world && sc.random_cpg_state > 0) r.Fail(v, f + ".random_cpg_state", "applies to controller-only runs");
  }
}

/// `tolerances` of the convergence check.
void ParseTolerances(const Reader& r, const YAML::Node& v, const std::string& f, ConvergenceTolerances& t) {
  r.RequireMap(v, f + ".tolerances");
  r.AllowKeys(v, f + ".tolerances", {"frequency", "order", "timing", "hold_periods"});
  if (v["frequency"]) t.frequency = r.Positive(v["frequency"], f + ".tolerances.frequency");
  if (v["order"]) t.order = r.Positive(v["order"], f + ".tolerances.order");
  if (v["timing"]) t.timing = r.Positive(v["timing"], f + ".tolerances.timing");
  if (v["hold_periods"])
    t.hold_periods = static_cast<int>(r.Integer(v["hold_periods"], f + ".tolerances.hold_periods", 1, 10000));
}

/// Thresholds key by key: the suite's defaults, then the scenario's own (a scenario that sets one
/// threshold keeps the suite's others). The expectation belongs to the scenario alone.
void ParseThresholds(const Reader& r, const ScenarioFields& get, Scenario& sc) {
  const YAML::Node& defaults = get.defaults;
  const std::pair<YAML::Node, std::string> threshold_sources[] = {
      {defaults.IsDefined() && defaults.IsMap() && defaults["thresholds"] ? defaults["thresholds"]
                                                                          : YAML::Node(YAML::NodeType::Undefined),
       "defaults.thresholds"},
      {get.n["thresholds"] ? get.n["thresholds"] : YAML::Node(YAML::NodeType::Undefined), get.f + ".thresholds"}};
  for (const auto& [v, tf] : threshold_sources) {
    if (!v) continue;
    r.RequireMap(v, tf);
    r.AllowKeys(v, tf, kThresholdKeys);
    if (v["min_converged_fraction"])
      sc.thresholds.min_converged_fraction = r.Fraction(v["min_converged_fraction"], tf + ".min_converged_fraction");
    if (v["max_reconvergence_periods"])
      sc.thresholds.max_reconvergence_periods = r.Positive(v["max_reconvergence_periods"], tf + ".max_reconvergence_periods");
    if (v["min_reconverged_fraction"])
      sc.thresholds.min_reconverged_fraction = r.Fraction(v["min_reconverged_fraction"], tf + ".min_reconverged_fraction");
    if (v["max_diverged_fraction"])
      sc.thresholds.max_diverged_fraction = r.Fraction(v["max_diverged_fraction"], tf + ".max_diverged_fraction");
  }
  if (auto v = get.n["thresholds"]) sc.thresholds.convergence = r.Expect(v, get.f + ".thresholds");
}

/// `events`, in time order, each checked against the parameters as the run will have them at
/// its time.
void ParseEvents(const Reader& r, const YAML::Node& v, const std::string& f, Scenario& sc) {
  if (!v.IsSequence()) r.Fail(v, f + ".events", fmt::format("expected a list of events, got {}", Reader::Show(v)));
  CpgKind kind = sc.cpg;
  double last = 0.0;
  // The parameters as the run will have them (run.cpp starts the same way), so that a `scale`
  // that leaves its parameter's range is found here and not mid-run.
  ControllerConfig config = BaseConfig(sc);
  config.init = sc.init;
  AnyController probe = MakeController(sc.cpg, config, 1);
  for (const auto& [name, value] : sc.initial_parameters) SetParameter(probe, name, value);
  bool legs_changed = false;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string ef = fmt::format("{}.events[{}]", f, i);
    Event e = ParseEvent(r, v[i], ef, sc, kind);
    legs_changed = legs_changed || e.kind == EventKind::kDisableLeg || e.kind == EventKind::kEnableLeg;
    // The target walk (run.hpp) is a walk of a controller setting on the intact robot: after a
    // leg's loss or return nothing stands for the run, so there is no cycles-lost figure.
    if (legs_changed && e.cycles_lost.set)
      r.Fail(v[i]["cycles_lost"], ef + ".cycles_lost",
             "is not defined at or after a disable_leg / enable_leg event (the target walk is a walk of the intact "
             "robot); judge a leg's loss with speed_target");
    if (e.kind == EventKind::kSwitchCpg) SwitchCpg(probe, e.cpg, config);
    if (e.kind == EventKind::kSetParameter)
      for (const auto& [name, value] : e.parameters) SetParameter(probe, name, value);
    if (e.kind == EventKind::kScaleParameter)
      for (const auto& [name, factor] : e.parameters) {
        const double old = *GetParameter(probe, name), now = old * factor;
        if (!SetParameter(probe, name, now))
          r.Fail(v[i]["scale"][name], fmt::format("{}.scale.{}", ef, name),
                 fmt::format("{} × {} = {}", old, factor, OutOfRangeMessage(*FindParameterRange(name), now)));
      }
    if (e.time < last)
      r.Fail(v[i]["at"], ef + ".at",
             fmt::format("{} is before the previous event at {} (list events in time order)", e.time, last));
    last = e.time;
    sc.events.push_back(std::move(e));
  }
}

/// One scenario of the suite; `variant` ("" for none) is the controller variant it runs (the
/// caller checked the name and gives each variant its own call). The fields are read in an order
/// where each check can rely on the ones before it (mode before timing, the start before events).
Scenario ParseScenario(const Reader& r, const YAML::Node& n, const YAML::Node& defaults, const std::string& field,
                       const std::string& variant = "") {
  r.RequireMap(n, field);
  r.AllowKeys(n, field, kScenarioKeys);
  Scenario sc;
  sc.line = n.Mark().line + 1;
  if (!n["name"]) r.Fail(n, field + ".name", "missing");
  sc.name = r.String(n["name"], field + ".name");
  if (sc.name.empty() ||
      sc.name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_.") != std::string::npos)
    r.Fail(n["name"], field + ".name",
           fmt::format("'{}' must be non-empty letters, digits, '-', '_' or '.' (it names files)", sc.name));
  sc.group = sc.name;
  sc.variant = variant;
  const ScenarioFields get{n, defaults, field + "(" + sc.name + ")"};
  const std::string& f = get.f;
  if (auto v = get("description")) sc.description = r.String(v, f + ".description");
  if (auto v = get("cpg")) sc.cpg = r.Cpg(v, f + ".cpg");
  else r.Fail(n, f + ".cpg", "missing (matsuoka, vdp or coupled-matsuoka)");
  if (auto v = get("gait")) sc.gait = r.GaitOf(v, f + ".gait");
  ParseMode(r, get, variant, sc);
  ParseTiming(r, get, sc);
  if (auto v = get("seeds")) sc.seeds = ParseSeeds(r, v, f);
  ParseStart(r, get, sc);
  if (auto v = get("tolerances")) ParseTolerances(r, v, f, sc.tolerances);
  ParseThresholds(r, get, sc);
  if (auto v = get("traced_seeds")) sc.traced_seeds = static_cast<int>(r.Integer(v, f + ".traced_seeds", 0, 100));
  if (auto v = get("plot_window")) {
    if (!v.IsSequence() || v.size() != 2) r.Fail(v, f + ".plot_window", "expected [before, after] in the scenario's time unit");
    sc.plot_before = r.Positive(v[0], f + ".plot_window[0]");
    sc.plot_after = r.Positive(v[1], f + ".plot_window[1]");
  }
  if (auto v = n["events"]) ParseEvents(r, v, f, sc);
  return sc;
}

/// A scenario with `variants: [a, b, ...]`: one Scenario per variant, named NAME.VARIANT, with the
/// expected failures of `variant_expect` (marks on the scenario's own events or thresholds would
/// not say which variant they are about, so they are refused here).
/// The names of `variants:` (`list`), each a known controller variant, none twice.
std::vector<std::string> ParseVariantList(const Reader& r, const YAML::Node& list, const std::string& f) {
  std::vector<std::string> variants;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const std::string vf = fmt::format("{}.variants[{}]", f, k);
    const std::string v = r.String(list[k], vf);
    if (FindControllerVariant(v) == nullptr)
      r.Fail(list[k], vf,
             fmt::format("unknown controller variant '{}' (expected one of: {}{})", v, ControllerVariantNames(),
                         PresetRenameHint(v)));
    if (std::find(variants.begin(), variants.end(), v) != variants.end())
      r.Fail(list[k], vf, fmt::format("'{}' is listed twice", v));
    variants.push_back(v);
  }
  return variants;
}

/// With `variants`, an expected failure on the scenario's own thresholds or events would not say
/// which variant it is about: refused (variant_expect says it).
void RefuseSharedMarks(const Reader& r, const YAML::Node& n, const std::string& f) {
  const char* per_variant = "with 'variants', mark an expected failure for one variant under variant_expect.VARIANT";
  if (const YAML::Node t = n["thresholds"]; t && t.IsMap() && (t["expect"] || t["reason"]))
    r.Fail(t["expect"] ? t["expect"] : t["reason"], f + ".thresholds.expect", per_variant);
  const YAML::Node events = n["events"];
  if (events && events.IsSequence())
    for (std::size_t k = 0; k < events.size(); ++k) {
      if (!events[k].IsMap()) continue;
      if (events[k]["expect"] || events[k]["reason"])
        r.Fail(events[k]["expect"] ? events[k]["expect"] : events[k]["reason"], fmt::format("{}.events[{}].expect", f, k),
               per_variant);
      for (const char* target : {"speed_target", "cycles_lost", "no_fall"}) {
        const YAML::Node t = events[k][target];
        if (t && t.IsMap() && (t["expect"] || t["reason"]))
          r.Fail(t["expect"] ? t["expect"] : t["reason"], fmt::format("{}.events[{}].{}.expect", f, k, target), per_variant);
      }
    }
}

/// `variant_expect` names only variants of the list.
void CheckVariantMarks(const Reader& r, const YAML::Node& marks, const std::string& f, const std::vector<std::string>& variants) {
  r.RequireMap(marks, f + ".variant_expect");
  std::vector<std::string_view> keys(variants.begin(), variants.end());
  for (const auto& kv : marks) {
    const std::string v = kv.first.Scalar();
    if (std::find(variants.begin(), variants.end(), v) == variants.end()) {
      std::string allowed;
      for (const auto& x : variants) allowed += fmt::format("{}{}", allowed.empty() ? "" : ", ", x);
      r.Fail(kv.first, f + ".variant_expect." + v,
             fmt::format("'{}' is not one of this scenario's variants (expected one of: {})", v, allowed));
    }
  }
  r.AllowKeys(marks, f + ".variant_expect", keys);
}

/// The expected failures `m` (field `mf`) of one variant, on its scenario `sc`.
void ApplyVariantMarks(const Reader& r, const YAML::Node& m, const std::string& mf, Scenario& sc) {
  r.RequireMap(m, mf);
  r.AllowKeys(m, mf, {"convergence", "events"});
  if (m["convergence"]) {
    r.RequireMap(m["convergence"], mf + ".convergence");
    r.AllowKeys(m["convergence"], mf + ".convergence", {"expect", "reason"});
    sc.thresholds.convergence = r.Expect(m["convergence"], mf + ".convergence");
  }
  if (const YAML::Node em = m["events"]) {
    r.RequireMap(em, mf + ".events");
    std::set<long> seen;
    for (const auto& kv : em) {
      const std::string ef = mf + ".events." + kv.first.Scalar();
      if (sc.events.empty()) r.Fail(kv.first, ef, "the scenario has no events");
      // Numbered as in the check names: 1 is the first event.
      const long number = r.Integer(kv.first, ef, 1, static_cast<long>(sc.events.size()));
      if (!seen.insert(number).second) r.Fail(kv.first, ef, "given twice");
      r.RequireMap(kv.second, ef);
      r.AllowKeys(kv.second, ef, {"expect", "reason", "speed_target", "no_fall", "cycles_lost"});
      Event& ev = sc.events[static_cast<std::size_t>(number - 1)];
      if (kv.second["expect"] || kv.second["reason"]) ev.expect = r.Expect(kv.second, ef);
      // An event's world targets, marked one by one: {cycles_lost: {expect: fail, reason: ...}}.
      const std::pair<const char*, std::pair<bool, Expectation*>> targets[] = {
          {"speed_target", {ev.speed_target.set, &ev.speed_target.expect}},
          {"no_fall", {ev.no_fall.set, &ev.no_fall.expect}},
          {"cycles_lost", {ev.cycles_lost.set, &ev.cycles_lost.expect}}};
      for (const auto& [key, target] : targets) {
        const YAML::Node t = kv.second[key];
        if (!t) continue;
        const std::string tf = ef + "." + key;
        if (!target.first) r.Fail(t, tf, fmt::format("event {} has no {} target to mark", number, key));
        r.RequireMap(t, tf);
        r.AllowKeys(t, tf, {"expect", "reason"});
        *target.second = r.Expect(t, tf);
      }
    }
  }
}

std::vector<Scenario> ParseVariants(const Reader& r, const YAML::Node& n, const YAML::Node& defaults, const std::string& field) {
  r.RequireMap(n, field);
  r.AllowKeys(n, field, kScenarioKeys);
  const std::string name = n["name"] && n["name"].IsScalar() ? n["name"].Scalar() : "";
  const std::string f = field + "(" + name + ")";
  const YAML::Node list = n["variants"];
  if (!list)
    r.Fail(n["variant_expect"], f + ".variant_expect", "given without 'variants' (expected variants: [NAME, ...] first)");
  if (!list.IsSequence() || list.size() == 0)
    r.Fail(list, f + ".variants",
           fmt::format("expected a non-empty list of controller variants ({}), got {}", ControllerVariantNames(),
                       Reader::Show(list)));
  const std::vector<std::string> variants = ParseVariantList(r, list, f);
  RefuseSharedMarks(r, n, f);
  const YAML::Node marks = n["variant_expect"];
  if (marks) CheckVariantMarks(r, marks, f, variants);
  std::vector<Scenario> out;
  for (const std::string& v : variants) {
    Scenario sc = ParseScenario(r, n, defaults, field, v);
    sc.name = sc.group + "." + v;
    if (marks && marks[v]) ApplyVariantMarks(r, marks[v], f + ".variant_expect." + v, sc);
    out.push_back(std::move(sc));
  }
  return out;
}

}  // namespace

ControllerConfig ScenarioConfig(const Scenario& sc) {
  ControllerConfig c = BaseConfig(sc);
  c.init = sc.init;
  return c;
}

Suite ParseSuite(const std::string& text, const std::string& source) {
  const Reader r(source);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    r.Fail(e.mark.line + 1, "(syntax)", e.msg);
  }
  try {
    Suite s;
    s.source = source;
    s.text = text;
    if (!root.IsMap())
      r.Fail(root, "(top level)", fmt::format("expected a mapping with 'scenarios', got {}", Reader::Show(root)));
    r.AllowKeys(root, "", {"suite", "description", "time_limit_s", "compare", "defaults", "scenarios"});
    if (!root["suite"]) r.Fail(root, "suite", "missing (the suite's name)");
    s.name = r.String(root["suite"], "suite");
    if (root["description"]) s.description = r.String(root["description"], "description");
    if (root["time_limit_s"]) s.time_limit_s = r.Positive(root["time_limit_s"], "time_limit_s");
    if (root["compare"]) s.compare = ParseCompare(r, root["compare"]);
    const YAML::Node defaults = root["defaults"];
    if (defaults) {
      r.RequireMap(defaults, "defaults");
      r.AllowKeys(defaults, "defaults", kScenarioKeys);
      if (defaults["name"] || defaults["events"]) r.Fail(defaults, "defaults", "'name' and 'events' belong to each scenario");
      if (const YAML::Node t = defaults["thresholds"]; t && t.IsMap() && (t["expect"] || t["reason"]))
        r.Fail(t["expect"] ? t["expect"] : t["reason"], "defaults.thresholds.expect",
               "an expected failure belongs to one scenario's thresholds, not to the defaults");
    }
    const YAML::Node list = root["scenarios"];
    if (!list || !list.IsSequence() || list.size() == 0)
      r.Fail(list ? list : root, "scenarios", "expected a non-empty list of scenarios");
    std::set<std::string> names;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string field = fmt::format("scenarios[{}]", i);
      if (list[i].IsMap() && (list[i]["variants"] || list[i]["variant_expect"])) {
        for (Scenario& sc : ParseVariants(r, list[i], defaults, field)) {
          if (!names.insert(sc.name).second)
            r.Fail(list[i]["variants"], field + ".variants",
                   fmt::format("'{}' (scenario '{}' with variant '{}') is used twice", sc.name, sc.group, sc.variant));
          s.scenarios.push_back(std::move(sc));
        }
        continue;
      }
      Scenario sc = ParseScenario(r, list[i], defaults, field);
      if (!names.insert(sc.name).second)
        r.Fail(list[i]["name"], fmt::format("scenarios[{}].name", i), fmt::format("'{}' is used twice", sc.name));
      // A build without the Bullet world still checks a world scenario's fields, then sets it
      // aside: the rest of the suite runs, and the runner says what it left out.
      if (sc.world && !HaveWorld()) s.skipped_world_scenarios.push_back(sc.name);
      else s.scenarios.push_back(std::move(sc));
    }
    if (s.scenarios.empty())
      r.Fail(list, "scenarios",
             fmt::format("all {} scenarios run in the world, which this build does not have (built with GAITGEN_BUILD_WORLD=OFF)",
                         list.size()));
    return s;
  } catch (const YAML::Exception& e) {
    // Anything yaml-cpp rejects while reading (e.g. a bad conversion) still names the line.
    r.Fail(e.mark.line + 1, "(yaml)", e.msg);
  }
}

CompareThresholds ParseCompareThresholds(const std::string& text, const std::string& source) {
  const Reader r(source);
  try {
    const YAML::Node root = YAML::Load(text);
    if (!root.IsMap() || !root["compare"]) return {};
    return ParseCompare(r, root["compare"]);
  } catch (const YAML::Exception& e) {
    r.Fail(e.mark.line + 1, "(yaml)", e.msg);
  }
}

namespace {

/// `text` for a message: control characters as \xNN, so an argument cannot move the cursor or
/// rewrite a terminal line.
std::string Printable(const std::string& text) {
  std::string out;
  for (const char ch : text) {
    const auto u = static_cast<unsigned char>(ch);
    out += u < 0x20 || u == 0x7f ? fmt::format("\\x{:02x}", u) : std::string(1, ch);
  }
  return out;
}

}  // namespace

void KeepScenarios(Suite& suite, const std::vector<std::string>& patterns) {
  if (patterns.empty()) return;
  auto matches = [](const std::string& pattern, const std::string& name) {
    return fnmatch(pattern.c_str(), name.c_str(), 0) == 0;
  };
  for (const std::string& p : patterns) {
    if (p.empty()) throw ScenarioError("--only '': expected a scenario name or a pattern such as 'goal-*'");
    const bool any =
        std::any_of(suite.scenarios.begin(), suite.scenarios.end(), [&](const Scenario& sc) { return matches(p, sc.name); }) ||
        std::any_of(suite.skipped_world_scenarios.begin(), suite.skipped_world_scenarios.end(),
                    [&](const std::string& n) { return matches(p, n); });
    if (!any) {
      std::vector<std::string> names;
      for (const Scenario& sc : suite.scenarios) names.push_back(sc.name);
      for (const std::string& n : suite.skipped_world_scenarios) names.push_back(n);
      // A group of variants is run as GROUP.VARIANT: say so when the pattern is a group's name.
      std::string group;
      for (const std::string& n : names)
        if (n.rfind(p + ".", 0) == 0) group += (group.empty() ? "" : ", ") + n;
      std::string hint;
      if (!group.empty()) {
        hint =
            fmt::format("; '{}' is a scenario with variants, run as {} (e.g. --only '{}.*')", Printable(p), group, Printable(p));
      } else {
        std::string list;
        for (std::size_t i = 0; i < names.size() && i < 12; ++i) list += (i > 0 ? ", " : "") + names[i];
        if (names.size() > 12) list += fmt::format(", and {} more", names.size() - 12);
        hint = fmt::format("; they are: {} (a scenario with variants is NAME.VARIANT)", list);
      }
      throw ScenarioError(fmt::format("--only '{}': matches none of the {} scenarios of suite '{}' ({}){}", Printable(p),
                                      names.size(), suite.name, suite.source, hint));
    }
  }
  auto kept = [&](const std::string& name) {
    return std::any_of(patterns.begin(), patterns.end(), [&](const std::string& p) { return matches(p, name); });
  };
  std::erase_if(suite.scenarios, [&](const Scenario& sc) { return !kept(sc.name); });
  std::erase_if(suite.skipped_world_scenarios, [&](const std::string& n) { return !kept(n); });
  if (suite.scenarios.empty())
    throw ScenarioError(fmt::format("--only: the scenarios it chose all run in the world, which this build does not have"));
  suite.only = patterns;
}

Suite LoadSuite(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(fmt::format("{}: cannot open the suite file (expected a readable YAML file)", path.string()));
  std::ostringstream os;
  os << in.rdbuf();
  return ParseSuite(os.str(), path.string());
}

std::filesystem::path DefaultSuitePath() {
  if (const char* dir = std::getenv("GAITGEN_SUITES_DIR"); dir != nullptr && *dir != '\0')
    return std::filesystem::path(dir) / "default.yaml";
  return io::DataDir() / "suites" / "default.yaml";
}

}  // namespace gaitgen::robustness
