// gaitgen._gaitgen: the compiled half of the Python package `gaitgen` (pybind11). It binds the
// gait library's controller, the learning run behind `gaitgen learn --json` and the hexapod world
// behind `gaitgen walk --json`; the pure-Python half (python/gaitgen/*.py) builds the public API
// on top. Input is checked by the command line's own parsers (app/options.cpp), so a bad value
// raises ValueError with the message the CLI prints.

#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "commands.hpp"
#include "gaitgen/core/controller.hpp"
#include "gaitgen/core/measures.hpp"
#include "gaitgen/core/simd.hpp"
#include "gaitgen/io/input_limits.hpp"
#include "gaitgen/io/json.hpp"
#include "gaitgen/world/walker.hpp"
#include "gaitgen/world/world_json.hpp"
#include "options.hpp"

namespace py = pybind11;

namespace gaitgen::python {

namespace {

using app::UsageError;

/// `--set NAME=VALUE` strings from a Python {name: value} mapping (values already str()).
std::vector<std::string> SetStrings(const std::vector<std::pair<std::string, std::string>>& parameters) {
  std::vector<std::string> out;
  out.reserve(parameters.size());
  for (const auto& [name, value] : parameters) out.push_back(name + "=" + value);
  return out;
}

/// Largest |Δy| of a kick: the blow-up bound of IsFiniteSnapshot.
constexpr double kMaxKick = 1e6;

void CheckPositiveCount(long n, const char* flag) {
  if (n <= 0) throw UsageError(fmt::format("{} {}: expected a positive integer", flag, n));
}

void CheckPositiveFinite(double v, const char* flag) {
  if (!(v > 0.0) || !std::isfinite(v)) throw UsageError(fmt::format("{} {}: expected a finite number > 0", flag, v));
}

/// What the Python constructors share with `gaitgen learn`: CPG, gait, preset, ordering, ζ, a0.
struct ControllerSpec {
  CpgKind kind;
  ControllerConfig config;
  std::uint64_t seed;
  std::string preset;
};

ControllerSpec MakeSpec(const std::string& cpg, const std::string& gait, const std::string& seed, const std::string& preset,
                        const std::optional<std::string>& ordering, std::optional<double> zeta, std::optional<double> a0) {
  ControllerSpec s{app::ParseCpgFlag(cpg), {}, app::ParseSeedFlag(seed), preset};
  s.config = MakeConfig(s.kind, app::ParseGaitFlag(gait), app::ParsePresetFlag(preset));
  if (ordering) s.config.learner.ordering.form = app::ParseOrderingFlag(*ordering);
  if (zeta) {
    if (s.kind != CpgKind::kVanDerPol)
      throw UsageError(fmt::format("--zeta {} is a Van der Pol parameter; --cpg is '{}'", *zeta, cpg));
    CheckPositiveFinite(*zeta, "--zeta");
    s.config.vdp.zeta = *zeta;
  }
  if (a0) {
    if (!std::isfinite(*a0)) throw UsageError(fmt::format("--a0 {}: expected a finite number", *a0));
    s.config.init.a = *a0;
  }
  return s;
}

/// MakeSpec with `gaitgen learn`'s pattern flags (`--legs N --gait NAME | --duty β --legs-lost
/// I,J`): six legs, a named gait (default tripod) and no lost legs are MakeSpec's; otherwise the
/// pattern, then the same overrides (ordering, ζ, a0) on its configuration.
ControllerSpec MakeSpec(const std::string& cpg, const std::optional<std::string>& gait, const std::string& seed,
                        const std::string& preset, const std::optional<std::string>& ordering, std::optional<double> zeta,
                        std::optional<double> a0, long legs, std::optional<double> duty,
                        const std::optional<std::string>& legs_lost) {
  if (legs < 4 || legs > kMaxLegs)
    throw UsageError(fmt::format("--legs {}: expected an even number of legs from 4 to {}", legs, kMaxLegs));
  const bool pattern_flags = legs != kLegs || duty || legs_lost;
  // A bad gait name gets the CLI's message ("... for 6 legs (or --duty β)") on either path.
  if (!pattern_flags && gait) app::ParseGaitPatternFlags(static_cast<int>(legs), gait, duty, legs_lost);
  ControllerSpec spec = MakeSpec(cpg, pattern_flags ? "tripod" : gait.value_or("tripod"), seed, preset, ordering, zeta, a0);
  if (pattern_flags) {
    const GaitPattern pattern = app::ParseGaitPatternFlags(static_cast<int>(legs), gait, duty, legs_lost);
    const OrderingForm form = spec.config.learner.ordering.form;
    const double zeta_value = spec.config.vdp.zeta, a_value = spec.config.init.a;
    spec.config = MakeConfig(spec.kind, pattern, app::ParsePresetFlag(preset));
    spec.config.learner.ordering.form = form;
    spec.config.vdp.zeta = zeta_value;
    spec.config.init.a = a_value;
  }
  return spec;
}

/// `--random-cpg-state`: a half width in [0, kMaxRandomCpgState], as the CLI and the suite check.
void CheckRandomCpgState(double half_width) {
  if (!(half_width >= 0.0 && half_width <= io::kMaxRandomCpgState))
    throw UsageError(fmt::format("--random-cpg-state {}: expected a number in [0, {:g}]", half_width, io::kMaxRandomCpgState));
}

/// gaitgen learn --json, as a JSON string (the Python side parses it into a dict).
std::string Learn(const std::string& cpg, const std::optional<std::string>& gait, long iterations, const std::string& seed,
                  const std::string& preset, const std::optional<std::string>& ordering, std::optional<double> zeta,
                  std::optional<double> a0, double dt, double random_cpg_state,
                  const std::vector<std::pair<std::string, std::string>>& parameters, long legs, std::optional<double> duty,
                  const std::optional<std::string>& legs_lost) {
  ControllerSpec spec = MakeSpec(cpg, gait, seed, preset, ordering, zeta, a0, legs, duty, legs_lost);
  CheckPositiveCount(iterations, "--iterations");
  if (iterations > 2147483647L) throw UsageError(fmt::format("--iterations {}: expected at most 2147483647", iterations));
  if (!(dt >= 1e-4 && dt <= 1.0)) throw UsageError(fmt::format("--dt {}: expected a number in [0.0001, 1]", dt));
  // Into the configuration, as `gaitgen learn` does: the document's `config` records them.
  app::ApplySetFlags(spec.config, spec.kind, SetStrings(parameters));
  AnyController c = MakeController(spec.kind, spec.config, spec.seed);
  CheckRandomCpgState(random_cpg_state);
  RandomizeCpgState(c, random_cpg_state, spec.seed);
  io::LearningRun run;
  {
    py::gil_scoped_release unlocked;
    run = io::RunLearning(c, static_cast<int>(iterations), dt);
  }
  return io::LearnJson(run, spec.config, spec.kind, spec.seed, static_cast<int>(iterations), dt, preset, random_cpg_state,
                       GAITGEN_VERSION)
      .dump();
}

/// The first `n_legs` entries of a per-leg vector.
py::array_t<double> LegsArray(const LegVector& v, int n_legs) {
  py::array_t<double> a(n_legs);
  for (int i = 0; i < n_legs; ++i) a.mutable_at(i) = v[i];
  return a;
}

py::array_t<double> StateArray(const CpgVector& v, int dim) {
  py::array_t<double> a(dim);
  for (int k = 0; k < dim; ++k) a.mutable_at(k) = v[k];
  return a;
}

/// The controller as Python sees it: an AnyController plus its dt and the names it was made from.
class PyController {
 public:
  /// The controller `gaitgen learn` makes from the same flags, before its first step (the
  /// parameters applied, then the CPG state drawn as --random-cpg-state does).
  PyController(const std::string& cpg, const std::optional<std::string>& gait, const std::string& seed, const std::string& preset,
               const std::optional<std::string>& ordering, std::optional<double> zeta, std::optional<double> a0, double dt,
               const std::vector<std::pair<std::string, std::string>>& parameters, long legs, std::optional<double> duty,
               const std::optional<std::string>& legs_lost, double random_cpg_state)
      : spec_(MakeSpec(cpg, gait, seed, preset, ordering, zeta, a0, legs, duty, legs_lost)),
        c_(MakeController(spec_.kind, spec_.config, spec_.seed)) {
    CheckPositiveFinite(dt, "--dt");
    CheckRandomCpgState(random_cpg_state);
    dt_ = dt;
    app::ApplySetFlags(c_, SetStrings(parameters));
    RandomizeCpgState(c_, random_cpg_state, spec_.seed);
    n_legs_ = LegCountOf(c_);
  }

  /// n steps; outputs (n, legs) float64 and triggers (n, legs) bool.
  py::tuple StepN(long n) {
    CheckPositiveCount(n, "step n");
    const int legs = n_legs_;
    py::array_t<double> outputs({n, static_cast<long>(legs)});
    py::array_t<bool> triggers({n, static_cast<long>(legs)});
    double* out = outputs.mutable_data();
    bool* trig = triggers.mutable_data();
    {
      py::gil_scoped_release unlocked;
      std::visit(
          [&](auto& ctl) {
            for (long k = 0; k < n; ++k) {
              ctl.Step(dt_);
              const auto& l = ctl.state.learner;
              for (int i = 0; i < legs; ++i) {
                out[k * legs + i] = l.outputs[i];
                trig[k * legs + i] = ((l.triggers >> i) & 1) != 0;
              }
            }
          },
          c_);
    }
    return py::make_tuple(outputs, triggers);
  }

  /// n steps recording every `every`th step's learning variables (for plots).
  py::dict Record(long n, long every) {
    CheckPositiveCount(n, "record n");
    CheckPositiveCount(every, "record every");
    const long rows = (n + every - 1) / every;
    const int d = DimensionOf(c_);
    const int legs = n_legs_;
    py::array_t<double> step({rows}), a({rows}), s({rows}), eps({rows}), psig({rows}), phat({rows});
    py::array_t<double> phases({rows, static_cast<long>(legs)}), outputs({rows, static_cast<long>(legs)});
    py::array_t<bool> triggers({rows, static_cast<long>(legs)});
    py::array_t<bool> pulse({rows});
    py::array_t<double> y({rows, static_cast<long>(d)}), pivot({rows, static_cast<long>(d)});
    py::array_t<double> centers({rows, static_cast<long>(legs), static_cast<long>(d)});
    double *p_step = step.mutable_data(), *p_a = a.mutable_data(), *p_s = s.mutable_data(), *p_eps = eps.mutable_data();
    double *p_psig = psig.mutable_data(), *p_phat = phat.mutable_data(), *p_ph = phases.mutable_data(),
           *p_out = outputs.mutable_data();
    double *p_y = y.mutable_data(), *p_piv = pivot.mutable_data(), *p_c = centers.mutable_data();
    bool *p_tr = triggers.mutable_data(), *p_pulse = pulse.mutable_data();
    {
      py::gil_scoped_release unlocked;
      long r = 0;
      std::uint8_t pending = 0;  // triggers between recorded rows are merged into the next row
      for (long k = 0; k < n; ++k) {
        StepController(c_, dt_);
        const ControllerSnapshot snap = Snapshot(c_);
        pending |= snap.triggers;
        if (k % every != 0) continue;
        p_step[r] = static_cast<double>(snap.steps);
        p_a[r] = snap.a;
        p_s[r] = snap.s;
        p_eps[r] = snap.epsilon;
        p_psig[r] = snap.pivot_activation;
        p_phat[r] = snap.phase_estimate;
        p_pulse[r] = snap.pulse;
        for (int i = 0; i < legs; ++i) {
          p_ph[r * legs + i] = snap.phases[i];
          p_out[r * legs + i] = snap.outputs[i];
          p_tr[r * legs + i] = ((pending >> i) & 1) != 0;
          for (int j = 0; j < d; ++j) p_c[(r * legs + i) * d + j] = snap.centers(j, i);
        }
        for (int j = 0; j < d; ++j) {
          p_y[r * d + j] = snap.y[j];
          p_piv[r * d + j] = snap.pivot_center[j];
        }
        pending = 0;
        ++r;
      }
    }
    py::dict out;
    out["step"] = step;
    out["a"] = a;
    out["s"] = s;
    out["epsilon"] = eps;
    out["p_sig"] = psig;
    out["phase_estimate"] = phat;
    out["pulse"] = pulse;
    out["phases"] = phases;
    out["outputs"] = outputs;
    out["triggers"] = triggers;
    out["y"] = y;
    out["pivot"] = pivot;
    out["centers"] = centers;
    return out;
  }

  void Set(const std::string& name, const std::string& value) { app::ApplySetFlags(c_, {name + "=" + value}); }

  double Get(const std::string& name) const {
    if (auto v = GetParameter(c_, name)) return *v;
    throw UsageError(fmt::format("--set {}: {}", name, UnknownParameterMessage(KindOf(c_), name)));
  }

  std::vector<std::string> Names() const {
    std::vector<std::string> out;
    for (auto n : ParameterNames(KindOf(c_))) out.emplace_back(n);
    return out;
  }

  void SwitchTo(const std::string& cpg) {
    const CpgKind to = app::ParseCpgFlag(cpg, "switch_cpg");
    ControllerConfig config = spec_.config;
    if (!SwitchCpg(c_, to, config))
      throw UsageError(fmt::format("switch_cpg '{}': the {} CPG's state has another dimension than the {} CPG's", cpg,
                                   CpgName(to), CpgName(KindOf(c_))));
  }

  /// A gait switch; the name must exist for the controller's leg count.
  void Gait(const std::string& gait) {
    const auto g = ParseGait(gait);
    if (!g || !SetGait(c_, *g))
      throw UsageError(fmt::format("set_gait '{}': expected one of {} for {} legs", gait, app::GaitNamesFor(n_legs_), n_legs_));
  }

  void Kick(const std::vector<double>& delta) {
    const int d = DimensionOf(c_);
    if (static_cast<int>(delta.size()) != d)
      throw UsageError(fmt::format("kick: {} values; expected {} (the CPG's state dimension)", delta.size(), d));
    CpgVector v = CpgVector::Zero();
    for (int k = 0; k < d; ++k) {
      const double x = delta[static_cast<std::size_t>(k)];
      // Beyond the blow-up bound the state counts as diverged (IsFiniteSnapshot); NaN poisons it.
      if (!std::isfinite(x) || std::abs(x) > kMaxKick)
        throw UsageError(
            fmt::format("kick: delta[{}] = {}: expected a finite number in [-{:g}, {:g}]", k, x, kMaxKick, kMaxKick));
      v[k] = x;
    }
    KickCpg(c_, v);
  }

  std::string Evaluate() const { return io::MetricsJson(gaitgen::Evaluate(c_, dt_)).dump(); }

  ControllerSnapshot Snap() const { return Snapshot(c_); }
  std::string Kind() const { return std::string(CpgName(KindOf(c_))); }
  double dt() const { return dt_; }
  int legs() const { return n_legs_; }

 private:
  ControllerSpec spec_;
  AnyController c_;
  double dt_ = 0.01;
  int n_legs_ = kLegs;
};

/// The hexapod world as Python sees it.
class PyWalker {
 public:
  PyWalker(const std::string& cpg, const std::string& gait, const std::string& seed, const std::string& preset,
           const std::optional<std::string>& ordering, const std::string& mode, long learn_iterations, double duration,
           std::optional<double> cpg_time_per_second, std::optional<double> friction, const std::string& urdf,
           const std::vector<std::pair<std::string, std::string>>& parameters) {
    const CpgKind kind = app::ParseCpgFlag(cpg);
    const Gait g = app::ParseGaitFlag(gait);
    const auto m = world::ParseWalkMode(mode);
    if (!m) throw UsageError(fmt::format("--mode '{}': expected learn-first or online", mode));
    config_ = world::MakeWalkConfig(kind, g, app::ParseSeedFlag(seed));
    config_.controller = world::WalkControllerConfig(kind, g, app::ParsePresetFlag(preset));
    if (ordering) config_.controller.learner.ordering.form = app::ParseOrderingFlag(*ordering);
    config_.mode = *m;
    CheckPositiveCount(learn_iterations, "--learn-iterations");
    if (learn_iterations > 2147483647L)
      throw UsageError(fmt::format("--learn-iterations {}: expected at most 2147483647", learn_iterations));
    config_.learn_iterations = static_cast<int>(learn_iterations);
    CheckPositiveFinite(duration, "--duration");
    config_.duration_s = duration;
    if (cpg_time_per_second) {
      // The walk command's bounds (walker.cpp checks them too).
      if (!(*cpg_time_per_second >= world::kMinCpgTimePerSecond && *cpg_time_per_second <= world::kMaxCpgTimePerSecond))
        throw UsageError(fmt::format("cpg_time_per_second {}: expected a number in [{}, {}]", *cpg_time_per_second,
                                     world::kMinCpgTimePerSecond, world::kMaxCpgTimePerSecond));
      config_.cpg_time_per_second = *cpg_time_per_second;
    }
    if (friction) {
      if (!(*friction > 0.0 && *friction <= world::kMaxGroundFriction))
        throw UsageError(fmt::format("friction {}: expected a coefficient in (0, 10]", *friction));
      config_.world.ground_friction = *friction;
    }
    config_.urdf = urdf.empty() ? world::DefaultUrdfPath() : std::filesystem::path(urdf);
    if (const char* dir = std::getenv("GAITGEN_MODELS_DIR"); urdf.empty() && dir != nullptr && *dir != '\0') {
      std::error_code ec;
      if (!std::filesystem::is_regular_file(config_.urdf, ec))
        throw UsageError(
            fmt::format("GAITGEN_MODELS_DIR '{}': the default robot '{}' is not there; expected a folder holding "
                        "phantomx/phantomx.urdf (or give urdf=)",
                        dir, config_.urdf.string()));
    }
    for (auto& p : app::ParseSetFlags(kind, SetStrings(parameters))) config_.parameters.push_back(std::move(p));
    try {
      py::gil_scoped_release unlocked;  // learn-first learns here
      walker_ = std::make_unique<world::Walker>(config_);
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    } catch (const std::runtime_error& e) {
      throw UsageError(e.what());
    }
  }

  /// n physics steps (fewer when the run diverges); returns the walking time.
  double StepN(long n) {
    CheckPositiveCount(n, "step n");
    py::gil_scoped_release unlocked;
    // The walk ends at its duration, as `gaitgen walk`'s does (round(duration / step) steps).
    const double step_s = config_.world.physics_step_s;
    const long planned = std::max(1L, std::lround(config_.duration_s / step_s));
    for (long k = 0; k < n && !walker_->diverged() && std::lround(walker_->time() / step_s) < planned; ++k) walker_->Step();
    return walker_->time();
  }

  py::dict Observe() const {
    const world::BodyState b = walker_->body();
    py::array_t<double> position(3), rpy(3), joints({static_cast<long>(kLegs), 3L});
    py::array_t<bool> contacts(kLegs), swinging(kLegs);
    for (int k = 0; k < 3; ++k) position.mutable_at(k) = b.position[k];
    rpy.mutable_at(0) = b.roll;
    rpy.mutable_at(1) = b.pitch;
    rpy.mutable_at(2) = b.yaw;
    const auto q = walker_->joint_angles();
    for (int i = 0; i < kLegs; ++i)
      for (int j = 0; j < 3; ++j) joints.mutable_at(i, j) = q[(3 * static_cast<std::size_t>(i)) + static_cast<std::size_t>(j)];
    const std::uint8_t c = walker_->contacts(), s = walker_->swinging();
    for (int i = 0; i < kLegs; ++i) {
      contacts.mutable_at(i) = ((c >> i) & 1) != 0;
      swinging.mutable_at(i) = ((s >> i) & 1) != 0;
    }
    py::dict out;
    out["time"] = walker_->time();
    out["position"] = position;
    out["rpy"] = rpy;
    out["joints"] = joints;
    out["contacts"] = contacts;
    out["swinging"] = swinging;
    const ControllerSnapshot snap = Snapshot(walker_->controller());
    out["a"] = snap.a;
    out["phase_estimate"] = snap.phase_estimate;
    out["outputs"] = LegsArray(snap.outputs, kLegs);
    out["diverged"] = walker_->diverged();
    return out;
  }

  /// The `gaitgen walk --json` document as a JSON string.
  std::string MeasuresJson() const {
    world::WalkResult r;
    r.measures = walker_->Measures();
    r.controller = Snapshot(walker_->controller());
    r.learning = walker_->learning_at_start();
    io::Json j{{"command", "walk"}, {"version", GAITGEN_VERSION}, {"isa", SimdIsaName(ControllerIsa())}};
    j.update(world::WalkResultJson(config_, r));
    return j.dump();
  }

  void Push(const std::vector<double>& force, double duration) {
    if (force.size() != 3) throw UsageError(fmt::format("push: force has {} values; expected 3 (x, y, z in N)", force.size()));
    for (double f : force)
      if (!std::isfinite(f) || std::abs(f) > 1e4)
        throw UsageError(fmt::format("push: force {}: expected a finite value in [-1e4, 1e4] N", f));
    CheckPositiveFinite(duration, "push: duration");
    walker_->Push(Eigen::Vector3d(force[0], force[1], force[2]), duration);
  }

  void SetLeg(int leg, bool enabled) {
    if (leg < 0 || leg >= kLegs)
      throw UsageError(
          fmt::format("{}: leg {}: expected an index in [0, {}]", enabled ? "enable_leg" : "disable_leg", leg, kLegs - 1));
    walker_->SetLegEnabled(leg, enabled);
  }

  void Friction(double mu) {
    if (!(mu > 0.0) || !(mu <= world::kMaxGroundFriction))
      throw UsageError(fmt::format("friction {}: expected a coefficient in (0, 10]", mu));
    walker_->SetGroundFriction(mu);
  }

  void Terrain(double roughness, const std::string& seed) {
    if (!(roughness >= 0.0) || !(roughness <= 0.5))
      throw UsageError(fmt::format("terrain: roughness {}: expected a height in [0, 0.5] m", roughness));
    walker_->SetTerrain(roughness, app::ParseSeedFlag(seed, "terrain: seed"));
  }

  void SetControllerParameter(const std::string& name, const std::string& value) {
    app::ApplySetFlags(walker_->controller(), {name + "=" + value});
  }

  double GetControllerParameter(const std::string& name) const {
    if (auto v = GetParameter(walker_->controller(), name)) return *v;
    throw UsageError(fmt::format("--set: unknown parameter '{}' for the {} CPG", name, CpgName(KindOf(walker_->controller()))));
  }

  double time() const { return walker_->time(); }
  bool diverged() const { return walker_->diverged(); }
  double physics_step() const { return config_.world.physics_step_s; }
  double fall_tilt() const { return config_.world.fall_tilt_rad; }
  std::string Kind() const { return std::string(CpgName(config_.cpg)); }
  ControllerSnapshot Snap() const { return Snapshot(walker_->controller()); }

 private:
  world::WalkConfig config_;
  std::unique_ptr<world::Walker> walker_;
};

py::dict SnapshotDict(const ControllerSnapshot& s) {
  const int legs = s.n_legs;
  py::array_t<double> centers({static_cast<long>(legs), static_cast<long>(s.dim)});
  for (int i = 0; i < legs; ++i)
    for (int k = 0; k < s.dim; ++k) centers.mutable_at(i, k) = s.centers(k, i);
  py::array_t<bool> triggers(legs);
  for (int i = 0; i < legs; ++i) triggers.mutable_at(i) = ((s.triggers >> i) & 1) != 0;
  py::dict d;
  d["kind"] = std::string(CpgName(s.kind));
  d["dim"] = s.dim;
  d["steps"] = s.steps;
  d["y"] = StateArray(s.y, s.dim);
  d["pivot"] = StateArray(s.pivot_center, s.dim);
  d["centers"] = centers;
  d["epsilon"] = s.epsilon;
  d["s"] = s.s;
  d["a"] = s.a;
  d["p_sig"] = s.pivot_activation;
  d["phase_estimate"] = s.phase_estimate;
  d["pulses"] = s.pulses;
  d["pulse"] = s.pulse;
  d["legs"] = legs;
  d["phases"] = LegsArray(s.phases, legs);
  d["targets"] = LegsArray(s.targets, legs);
  d["outputs"] = LegsArray(s.outputs, legs);
  d["triggers"] = triggers;
  return d;
}

py::list ParameterTable() {
  py::list out;
  for (const Parameter& p : Parameters()) {
    py::dict d;
    d["name"] = std::string(p.name);
    d["symbol"] = std::string(p.symbol);
    d["doc"] = std::string(p.doc);
    d["field"] = std::string(p.field_name);
    d["lo"] = p.lo;
    d["lo_open"] = p.lo_open;
    d["hi"] = p.hi;
    d["hi_open"] = p.hi_open;
    d["unit"] = std::string(p.unit);
    d["text"] = RangeText(p);
    d["paper"] = p.paper ? py::object(py::float_(*p.paper)) : py::object(py::none());
    d["paper_note"] = std::string(p.paper_note);
    py::list kinds;
    py::dict presets;
    for (CpgKind k : {CpgKind::kMatsuoka, CpgKind::kVanDerPol, CpgKind::kCoupledMatsuoka}) {
      if (!AppliesTo(p, k)) continue;
      kinds.append(std::string(CpgName(k)));
      py::dict values;
      for (Preset preset : Presets()) values[py::str(std::string(PresetName(preset)))] = PresetValue(p, preset, k);
      presets[py::str(std::string(CpgName(k)))] = values;
    }
    d["cpgs"] = kinds;
    d["presets"] = presets;
    out.append(d);
  }
  return out;
}

}  // namespace

PYBIND11_MODULE(_gaitgen, m) {
  m.doc() = "The compiled part of gaitgen (pybind11). Use the `gaitgen` package, not this module directly.";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const UsageError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  m.attr("version") = GAITGEN_VERSION;
  m.def(
      "isa", [] { return std::string(SimdIsaName(ControllerIsa())); },
      "The SIMD path the controller step runs (as `isa` in JSON).");
  m.def("learn", &Learn, py::arg("cpg"), py::arg("gait"), py::arg("iterations"), py::arg("seed"), py::arg("preset"),
        py::arg("ordering"), py::arg("zeta"), py::arg("a0"), py::arg("dt"), py::arg("random_cpg_state"), py::arg("parameters"),
        py::arg("legs") = kLegs, py::arg("duty") = std::nullopt, py::arg("legs_lost") = std::nullopt,
        "One learning run; returns the `gaitgen learn --json` document as a JSON string.");
  m.def("parameter_table", &ParameterTable,
        "Every registered parameter: range, unit, doc, the paper's value, each preset's value, the CPGs that have it.");

  py::class_<PyController>(m, "Controller", "A CPG-RBF controller (see gaitgen.Controller).")
      .def(py::init<const std::string&, const std::optional<std::string>&, const std::string&, const std::string&,
                    const std::optional<std::string>&, std::optional<double>, std::optional<double>, double,
                    const std::vector<std::pair<std::string, std::string>>&, long, std::optional<double>,
                    const std::optional<std::string>&, double>(),
           py::arg("cpg"), py::arg("gait"), py::arg("seed"), py::arg("preset"), py::arg("ordering"), py::arg("zeta"),
           py::arg("a0"), py::arg("dt"), py::arg("parameters"), py::arg("legs") = kLegs, py::arg("duty") = std::nullopt,
           py::arg("legs_lost") = std::nullopt, py::arg("random_cpg_state") = 0.0)
      .def("step", &PyController::StepN, py::arg("n"), "n steps; (outputs, triggers), each of shape (n, legs).")
      .def("record", &PyController::Record, py::arg("n"), py::arg("every"), "n steps, recording every `every`th.")
      .def("set", &PyController::Set, py::arg("name"), py::arg("value"), "Sets a named parameter (value as text).")
      .def("get", &PyController::Get, py::arg("name"), "A named parameter's value.")
      .def("names", &PyController::Names, "The parameter names of this CPG kind.")
      .def("switch_cpg", &PyController::SwitchTo, py::arg("cpg"), "Switches the CPG kind, keeping the learned state.")
      .def("set_gait", &PyController::Gait, py::arg("gait"), "Replaces the gait pattern.")
      .def("kick", &PyController::Kick, py::arg("delta"), "Adds delta to the CPG state.")
      .def("evaluate", &PyController::Evaluate, "The learning evaluation (the `metrics` of learn --json) as a JSON string.")
      .def(
          "snapshot", [](const PyController& c) { return SnapshotDict(c.Snap()); }, "The learned state and last signals.")
      .def_property_readonly("kind", &PyController::Kind, "The CPG kind's name.")
      .def_property_readonly("dt", &PyController::dt, "The Euler step, time units.")
      .def_property_readonly("legs", &PyController::legs, "The number of legs the controller drives.");

  py::class_<PyWalker>(m, "Walker", "A walk of the simulated hexapod (see gaitgen.Walker).")
      .def(py::init<const std::string&, const std::string&, const std::string&, const std::string&,
                    const std::optional<std::string>&, const std::string&, long, double, std::optional<double>,
                    std::optional<double>, const std::string&, const std::vector<std::pair<std::string, std::string>>&>(),
           py::arg("cpg"), py::arg("gait"), py::arg("seed"), py::arg("preset"), py::arg("ordering"), py::arg("mode"),
           py::arg("learn_iterations"), py::arg("duration"), py::arg("cpg_time_per_second"), py::arg("friction"), py::arg("urdf"),
           py::arg("parameters"))
      .def("step", &PyWalker::StepN, py::arg("n"), "n physics steps; returns the walking time, s.")
      .def("observe", &PyWalker::Observe, "Body pose, joint angles, contacts.")
      .def("measures", &PyWalker::MeasuresJson, "The `gaitgen walk --json` document as a JSON string.")
      .def("push", &PyWalker::Push, py::arg("force"), py::arg("duration"), "Pushes the body.")
      .def("set_leg_enabled", &PyWalker::SetLeg, py::arg("leg"), py::arg("enabled"), "Disables or enables a leg's servos.")
      .def("set_friction", &PyWalker::Friction, py::arg("mu"), "Sets the ground friction.")
      .def("set_terrain", &PyWalker::Terrain, py::arg("roughness"), py::arg("seed"), "Replaces the ground.")
      .def("set", &PyWalker::SetControllerParameter, py::arg("name"), py::arg("value"), "Sets a controller parameter.")
      .def("get", &PyWalker::GetControllerParameter, py::arg("name"), "A controller parameter's value.")
      .def(
          "snapshot", [](const PyWalker& w) { return SnapshotDict(w.Snap()); }, "The controller's learned state.")
      .def_property_readonly("time", &PyWalker::time, "Walking time, s.")
      .def_property_readonly("diverged", &PyWalker::diverged, "Whether the run diverged.")
      .def_property_readonly("physics_step", &PyWalker::physics_step, "The physics step, s.")
      .def_property_readonly("fall_tilt", &PyWalker::fall_tilt, "Roll or pitch beyond which the robot has fallen, rad.")
      .def_property_readonly("kind", &PyWalker::Kind, "The CPG kind's name.");
}

}  // namespace gaitgen::python
