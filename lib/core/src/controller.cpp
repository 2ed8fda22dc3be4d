#include "gaitgen/core/controller.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <type_traits>

namespace gaitgen {

namespace {

template <class Cpg>
AnyController MakeTyped(const typename Cpg::Params& cpg, const ControllerConfig& config, std::uint64_t seed) {
  Controller<Cpg> c;
  c.params.cpg = cpg;
  c.params.learner = config.learner;
  Rng rng(seed);
  c.state.learner = InitialLearnerState<Cpg::kDim>(config.init, rng, config.learner.gait.n_legs);
  return c;
}

}  // namespace

CpgKind KindOf(const AnyController& c) {
  return std::visit([](const auto& x) { return std::decay_t<decltype(x)>::CpgType::kKind; }, c);
}

int DimensionOf(const AnyController& c) {
  return std::visit([](const auto& x) { return std::decay_t<decltype(x)>::kDim; }, c);
}

void StepController(AnyController& c, double dt, const CpgVector& observation_offset) {
  std::visit(
      [&](auto& x) {
        constexpr int D = std::decay_t<decltype(x)>::kDim;
        ControllerInput<D> input;
        input.observation_offset = observation_offset.template head<D>();
        x.Step(dt, input);
      },
      c);
}

ControllerSnapshot Snapshot(const AnyController& c) {
  return std::visit(
      [](const auto& x) {
        using C = std::decay_t<decltype(x)>;
        constexpr int D = C::kDim;
        const auto& l = x.state.learner;
        ControllerSnapshot s;
        s.kind = C::CpgType::kKind;
        s.dim = D;
        s.steps = x.state.steps;
        s.y.template head<D>() = C::CpgType::Observe(x.state.cpg);
        s.pivot_center.template head<D>() = l.pivot.w;
        s.centers.template topRows<D>() = l.centers;
        s.epsilon = l.pivot.epsilon;
        s.s = l.frequency.s;
        s.a = l.frequency.a;
        s.pulses = l.frequency.pulses;
        s.pulse = l.pulse;
        s.pivot_activation = l.pivot_activation;
        s.phase_estimate = l.phase_estimate;
        s.phases = l.phases;
        s.targets = l.targets;
        s.outputs = l.outputs;
        s.triggers = l.triggers;
        s.n_legs = x.params.learner.gait.n_legs;
        s.active = x.params.learner.gait.active;
        return s;
      },
      c);
}

std::string_view PresetName(Preset preset) {
  switch (preset) {
    case Preset::kPaper: return "paper";
    case Preset::kDefault: return "default";
    case Preset::kRobust: return "robust";
  }
  return "default";
}

std::optional<Preset> ParsePreset(std::string_view name) {
  if (name == "paper") return Preset::kPaper;
  if (name == "default") return Preset::kDefault;
  if (name == "robust") return Preset::kRobust;
  return std::nullopt;
}

ControllerConfig DefaultConfig(CpgKind kind, Gait gait, Preset preset) {
  return DefaultConfig(kind, MakeGaitPattern(gait), preset);
}

ControllerConfig DefaultConfig(CpgKind kind, const GaitPattern& pattern, Preset preset) {
  ControllerConfig c;
  c.learner.gait = pattern;
  // ψ, the state-space RBF width, scales with the limit cycle: the Matsuoka cycle spans about
  // one state unit, the Van der Pol cycle (ζ = 3) about 4 × 10. See docs/choices.md (ψ) and the
  // README's "What the paper leaves open, and what we chose".
  switch (kind) {
    case CpgKind::kMatsuoka:
    case CpgKind::kCoupledMatsuoka:
      c.learner.rbf.psi = 10.0;
      c.init.center_spread = 0.5;
      break;
    case CpgKind::kVanDerPol:
      c.learner.rbf.psi = 1.0;
      c.init.center_spread = 1.0;
      break;
  }
  if (preset == Preset::kPaper) {
    // Eq. 3 exactly as printed and the paper's κ and σ2.
    c.learner.ordering.form = OrderingForm::kPaper;
    c.learner.frequency.kappa = 0.02;
    c.learner.pivot.sigma2 = 2.0;
  } else {
    // κ = 0.02 leaves a 1.5–3% error after 20000 iterations from a = −0.4 (the error shrinks by
    // 1 − κT per period); 0.05 settles below 0.1% for every CPG and keeps κT < 1 (no overshoot).
    c.learner.frequency.kappa = 0.05;
    // σ2 = 2 makes ε̇ ∝ ε² blow up in finite time once the state is outside: on the near-circular
    // Van der Pol ζ = 1 cycle ε then swallows the whole cycle before w_sig reaches it, and w_sig
    // ends circling inside the cycle behind the state, with no pulse ever (a never learns).
    // σ2 = 0.2 grows ε ten times slower, so w_sig reaches the cycle first, for every CPG.
    c.learner.pivot.sigma2 = 0.2;
  }
  if (preset == Preset::kRobust) {
    // The mechanisms of issue 10, each with its reason at its field and in docs/choices.md.
    c.learner.trigger_dominance = 0.8;
    c.learner.pivot.reanchor_periods = 2.0;
    c.learner.frequency.kappa_relative = 0.5;
  }
  return c;
}

AnyController MakeController(CpgKind kind, const ControllerConfig& config, std::uint64_t seed) {
  switch (kind) {
    case CpgKind::kMatsuoka: return MakeTyped<Matsuoka>(config.matsuoka, config, seed);
    case CpgKind::kVanDerPol: return MakeTyped<VanDerPol>(config.vdp, config, seed);
    case CpgKind::kCoupledMatsuoka: return MakeTyped<CoupledMatsuoka>(config.coupled, config, seed);
  }
  return MakeTyped<Matsuoka>(config.matsuoka, config, seed);
}

bool SwitchCpg(AnyController& c, CpgKind to, const ControllerConfig& config) {
  const CpgKind from = KindOf(c);
  if (from == to) return true;
  if (from == CpgKind::kMatsuoka && to == CpgKind::kCoupledMatsuoka) {
    const auto& m = std::get<Controller<Matsuoka>>(c);
    Controller<CoupledMatsuoka> n;
    n.params.cpg = config.coupled;
    n.params.learner = m.params.learner;
    n.state.learner = m.state.learner;
    n.state.steps = m.state.steps;
    for (auto& y : n.state.cpg.y) y = m.state.cpg.y;
    // The others join slightly off the observed oscillator's phase.
    for (int k = 1; k < kNetworkOscillators; ++k) n.state.cpg.y[k][0] += 0.05 * k;
    c = n;
    return true;
  }
  if (from == CpgKind::kCoupledMatsuoka && to == CpgKind::kMatsuoka) {
    const auto& m = std::get<Controller<CoupledMatsuoka>>(c);
    Controller<Matsuoka> n;
    n.params.cpg = config.matsuoka;
    n.params.learner = m.params.learner;
    n.state.learner = m.state.learner;
    n.state.steps = m.state.steps;
    n.state.cpg.y = m.state.cpg.y[0];
    c = n;
    return true;
  }
  return false;
}

LearnerParams& LearnerParamsOf(AnyController& c) {
  return std::visit([](auto& x) -> LearnerParams& { return x.params.learner; }, c);
}
const LearnerParams& LearnerParamsOf(const AnyController& c) {
  return std::visit([](const auto& x) -> const LearnerParams& { return x.params.learner; }, c);
}

namespace {

// Learner parameters, common to every kind.
double* LearnerField(LearnerParams& p, std::string_view name) {
  if (name == "kappa") return &p.frequency.kappa;
  if (name == "xi") return &p.frequency.xi;
  if (name == "pulse_threshold") return &p.frequency.pulse_threshold;
  if (name == "pulse_release") return &p.frequency.pulse_release;
  if (name == "trigger_rearm") return &p.trigger_rearm;
  if (name == "sigma1") return &p.pivot.sigma1;
  if (name == "sigma2") return &p.pivot.sigma2;
  if (name == "psi") return &p.rbf.psi;
  if (name == "psi_phase") return &p.rbf.psi_phase;
  if (name == "learning_rate") return &p.rbf.learning_rate;
  if (name == "ordering_gain") return &p.ordering.gain;
  if (name == "trigger_threshold") return &p.trigger_threshold;
  if (name == "trigger_dominance") return &p.trigger_dominance;
  if (name == "reanchor_periods") return &p.pivot.reanchor_periods;
  if (name == "kappa_relative") return &p.frequency.kappa_relative;
  return nullptr;
}

double* MatsuokaField(MatsuokaParams& p, std::string_view name) {
  if (name == "tau1") return &p.tau1;
  if (name == "tau2") return &p.tau2;
  if (name == "beta1") return &p.beta1;
  if (name == "beta2") return &p.beta2;
  if (name == "tonic") return &p.tonic;
  return nullptr;
}

double* CpgField(Controller<Matsuoka>& c, std::string_view name) { return MatsuokaField(c.params.cpg, name); }
double* CpgField(Controller<VanDerPol>& c, std::string_view name) {
  return name == "zeta" ? &c.params.cpg.zeta : nullptr;
}
// On the network, a Matsuoka parameter name sets it on oscillator 0 (the observed one).
double* CpgField(Controller<CoupledMatsuoka>& c, std::string_view name) {
  if (name == "coupling") return &c.params.cpg.coupling;
  return MatsuokaField(c.params.cpg.oscillators[0], name);
}

double* Field(AnyController& c, std::string_view name) {
  return std::visit(
      [&](auto& x) -> double* {
        if (double* f = CpgField(x, name)) return f;
        return LearnerField(x.params.learner, name);
      },
      c);
}

constexpr std::string_view kLearnerNames[] = {"kappa",     "xi",         "pulse_threshold", "pulse_release",
                                              "sigma1",    "sigma2",     "psi",             "psi_phase",
                                              "learning_rate", "ordering_gain", "trigger_threshold", "trigger_rearm",
                                              "trigger_dominance", "reanchor_periods", "kappa_relative"};
template <std::size_t N>
constexpr auto WithLearnerNames(std::array<std::string_view, N> cpg) {
  std::array<std::string_view, N + std::size(kLearnerNames)> all{};
  for (std::size_t i = 0; i < N; ++i) all[i] = cpg[i];
  for (std::size_t i = 0; i < std::size(kLearnerNames); ++i) all[N + i] = kLearnerNames[i];
  return all;
}
constexpr auto kMatsuokaNames =
    WithLearnerNames(std::array<std::string_view, 5>{"tau1", "tau2", "beta1", "beta2", "tonic"});
constexpr auto kVdpNames = WithLearnerNames(std::array<std::string_view, 1>{"zeta"});
constexpr auto kCoupledNames =
    WithLearnerNames(std::array<std::string_view, 6>{"tau1", "tau2", "beta1", "beta2", "tonic", "coupling"});

constexpr double kInf = std::numeric_limits<double>::infinity();

// The valid ranges, from each parameter's doc comment (cpg.hpp, frequency_estimator.hpp,
// pivot_neuron.hpp, rbf_layer.hpp, phase_organizer.hpp, LearnerParams). Where a doc comment says
// "> 0" but 0 is a meaningful setting for an experiment (no tonic drive, frozen centres, no
// ordering, an uncoupled network), the range includes 0. Pairs that must also be ordered
// (pulse_release <= pulse_threshold, trigger_rearm <= trigger_threshold) are checked each on its
// own range here.
constexpr std::array<ParameterRange, 22> kRanges = {{
    {"tau1", 0.0, true, kInf, true, "time units"},
    {"tau2", 0.0, true, kInf, true, "time units"},
    {"beta1", 0.0, false, kInf, true, ""},
    {"beta2", 0.0, false, kInf, true, ""},
    {"tonic", 0.0, false, kInf, true, ""},
    {"coupling", 0.0, false, kInf, true, ""},
    {"zeta", 0.0, true, kInf, true, ""},
    {"kappa", 0.0, true, kInf, true, ""},
    {"xi", 0.0, true, kInf, true, "1/time"},
    {"pulse_threshold", 0.0, true, 1.0, true, ""},
    {"pulse_release", 0.0, true, 1.0, true, ""},
    {"sigma1", 0.0, true, kInf, true, "1/time"},
    {"sigma2", 0.0, true, kInf, true, "1/(state^2 time)"},
    {"psi", 0.0, true, kInf, true, "1/state^2"},
    {"psi_phase", 0.0, true, kInf, true, "1/rad^2"},
    {"learning_rate", 0.0, false, kInf, true, "1/time"},
    {"ordering_gain", 0.0, false, kInf, true, "1/time"},
    {"trigger_threshold", 0.0, true, 1.0, true, ""},
    {"trigger_rearm", 0.0, false, 1.0, true, ""},
    // The mechanisms of the robust preset (issue 10); 0 switches each off.
    {"trigger_dominance", 0.0, false, 1.0, false, ""},
    {"reanchor_periods", 0.0, false, kInf, true, "periods"},
    {"kappa_relative", 0.0, false, 1.0, false, ""},
}};

constexpr bool EveryNameHasARange() {
  auto has = [](std::string_view n) {
    for (const ParameterRange& r : kRanges)
      if (r.name == n) return true;
    return false;
  };
  for (auto n : kCoupledNames)
    if (!has(n)) return false;
  return has("zeta") && kRanges.size() == kCoupledNames.size() + 1;
}
static_assert(EveryNameHasARange(), "every name in ParameterNames needs exactly one entry in kRanges");

}  // namespace

std::span<const ParameterRange> ParameterRanges() { return kRanges; }

const ParameterRange* FindParameterRange(std::string_view name) {
  for (const ParameterRange& r : kRanges)
    if (r.name == name) return &r;
  return nullptr;
}

bool InRange(const ParameterRange& r, double v) {
  if (!std::isfinite(v)) return false;
  const bool above = r.lo_open ? v > r.lo : v >= r.lo;
  const bool below = r.hi_open ? v < r.hi : v <= r.hi;
  return above && below;
}

std::string RangeText(const ParameterRange& r) {
  auto bound = [](double v) {
    if (std::isinf(v)) return std::string(v > 0 ? "inf" : "-inf");
    std::array<char, 32> buf{};
    const auto end = std::to_chars(buf.data(), buf.data() + buf.size(), v).ptr;
    return std::string(buf.data(), end);
  };
  std::string s;
  s.append(r.lo_open ? "(" : "[").append(bound(r.lo)).append(", ").append(bound(r.hi)).append(r.hi_open ? ")" : "]");
  if (!r.unit.empty()) s.append(" ").append(r.unit);
  return s;
}

ParameterCheck CheckParameter(CpgKind kind, std::string_view name, double value) {
  const auto names = ParameterNames(kind);
  if (std::find(names.begin(), names.end(), name) == names.end()) return ParameterCheck::kUnknownName;
  const ParameterRange* r = FindParameterRange(name);
  return r != nullptr && InRange(*r, value) ? ParameterCheck::kOk : ParameterCheck::kOutOfRange;
}

bool SetParameter(AnyController& c, std::string_view name, double value) {
  double* f = Field(c, name);
  if (f == nullptr) return false;
  const ParameterRange* r = FindParameterRange(name);
  if (r == nullptr || !InRange(*r, value)) return false;
  *f = value;
  return true;
}

std::optional<double> GetParameter(const AnyController& c, std::string_view name) {
  double* f = Field(const_cast<AnyController&>(c), name);
  if (f == nullptr) return std::nullopt;
  return *f;
}

std::span<const std::string_view> ParameterNames(CpgKind kind) {
  switch (kind) {
    case CpgKind::kMatsuoka: return kMatsuokaNames;
    case CpgKind::kVanDerPol: return kVdpNames;
    case CpgKind::kCoupledMatsuoka: return kCoupledNames;
  }
  return kMatsuokaNames;
}

void KickCpg(AnyController& c, const CpgVector& delta) {
  std::visit(
      [&](auto& x) {
        using C = std::decay_t<decltype(x)>;
        constexpr int D = C::kDim;
        if constexpr (std::is_same_v<typename C::CpgType, CoupledMatsuoka>)
          x.state.cpg.y[0] += delta.template head<D>();
        else
          x.state.cpg.y += delta.template head<D>();
      },
      c);
}

void RandomizeCpgState(AnyController& c, double half_width, std::uint64_t seed) {
  if (!(half_width > 0.0)) return;
  Rng rng(seed ^ 0xC2B2AE3D27D4EB4Full);
  CpgVector kick = CpgVector::Zero();
  for (int k = 0; k < DimensionOf(c); ++k) kick[k] = rng.Uniform(-half_width, half_width);
  KickCpg(c, kick);
}

bool SetGait(AnyController& c, Gait gait) {
  GaitPattern& g = LearnerParamsOf(c).gait;
  const auto intact = MakeNamedGaitPattern(g.n_legs, gait);
  if (!intact) return false;
  g = MaskGaitPattern(*intact, g.active);
  return true;
}

void SetLegMask(AnyController& c, LegMask active) {
  GaitPattern& g = LearnerParamsOf(c).gait;
  g = MaskGaitPattern(g, active);
}

LegMask LegMaskOf(const AnyController& c) { return LearnerParamsOf(c).gait.active; }

int LegCountOf(const AnyController& c) { return LearnerParamsOf(c).gait.n_legs; }

}  // namespace gaitgen
