#include "gaitgen/core/controller.hpp"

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

ControllerConfig MakeConfig(CpgKind kind, Gait gait, Preset preset) { return MakeConfig(kind, MakeGaitPattern(gait), preset); }

ControllerConfig MakeConfig(CpgKind kind, const GaitPattern& pattern, Preset preset) {
  ControllerConfig c;
  c.learner.gait = pattern;
  // Every registered parameter from the preset's column (the registry's reasons: parameters.cpp
  // and docs/choices.md): the paper's κ = 0.02 and σ2 = 2 for kPaper, the project's 0.05 and 0.2
  // otherwise, ψ by the CPG's scale, the robust mechanisms for kRobust.
  ApplyPresetValues(c, kind, preset);
  // The forms the registry's numbers do not cover: eq. 3 as printed for the paper's preset, the
  // sine form otherwise (docs/choices.md, "The form of eq. 3"); eq. 8 resets on the pulse's rising
  // edge in every preset (the printed reading is the `paper` controller variant's).
  c.learner.ordering.form = preset == Preset::kPaper ? OrderingForm::kPaper : OrderingForm::kSine;
  c.learner.frequency.reset = ResetMode::kEdge;
  // The random centres start inside the cycle's box: about one state unit for the Matsuoka
  // cycle, 4 × 10 for the Van der Pol cycle (ζ = 3).
  c.init.center_spread = kind == CpgKind::kVanDerPol ? 1.0 : 0.5;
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

// The field a registered parameter names in `c`, or nullptr when `c`'s kind lacks it. On the
// network an oscillator parameter is oscillator 0's (the observed one).
double* Field(const Parameter& p, Controller<Matsuoka>& c) {
  if (p.field.learner != nullptr) return &p.field.learner(c.params.learner);
  return p.field.oscillator != nullptr ? &(c.params.cpg.*p.field.oscillator) : nullptr;
}
double* Field(const Parameter& p, Controller<VanDerPol>& c) {
  if (p.field.learner != nullptr) return &p.field.learner(c.params.learner);
  return p.field.vdp != nullptr ? &(c.params.cpg.*p.field.vdp) : nullptr;
}
double* Field(const Parameter& p, Controller<CoupledMatsuoka>& c) {
  if (p.field.learner != nullptr) return &p.field.learner(c.params.learner);
  if (p.field.network != nullptr) return &(c.params.cpg.*p.field.network);
  return p.field.oscillator != nullptr ? &(c.params.cpg.oscillators[0].*p.field.oscillator) : nullptr;
}

double* Field(AnyController& c, std::string_view name) {
  const Parameter* p = FindParameter(name);
  if (p == nullptr) return nullptr;
  return std::visit([&](auto& x) { return Field(*p, x); }, c);
}

}  // namespace

bool SetParameter(AnyController& c, std::string_view name, double value) {
  double* f = Field(c, name);
  if (f == nullptr || CheckParameter(KindOf(c), name, value) != ParameterCheck::kOk) return false;
  *f = value;
  return true;
}

std::optional<double> GetParameter(const AnyController& c, std::string_view name) {
  // Field locates through mutable references; nothing is written here.
  double* f = Field(const_cast<AnyController&>(c), name);  // NOLINT(cppcoreguidelines-pro-type-const-cast)
  if (f == nullptr) return std::nullopt;
  return *f;
}

void KickCpg(AnyController& c, const CpgVector& delta) {
  std::visit(
      [&](auto& x) {
        using C = std::decay_t<decltype(x)>;
        constexpr int D = C::kDim;
        if constexpr (std::is_same_v<typename C::CpgType, CoupledMatsuoka>) x.state.cpg.y[0] += delta.template head<D>();
        else x.state.cpg.y += delta.template head<D>();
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
