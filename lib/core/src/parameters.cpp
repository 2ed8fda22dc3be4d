#include "gaitgen/core/parameters.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <limits>

#include "gaitgen/core/controller.hpp"

namespace gaitgen {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

constexpr std::array kPresets = {Preset::kRobust, Preset::kPlain, Preset::kPaper};

// Field locators, one per kind of owner.
constexpr ParameterField Oscillator(double MatsuokaParams::*f) { return ParameterField{f, nullptr, nullptr, nullptr}; }
constexpr ParameterField Vdp(double VanDerPolParams::*f) { return ParameterField{nullptr, f, nullptr, nullptr}; }
constexpr ParameterField Network(double CoupledMatsuokaParams::*f) { return ParameterField{nullptr, nullptr, f, nullptr}; }
constexpr ParameterField Learner(double& (*f)(LearnerParams&)) { return ParameterField{nullptr, nullptr, nullptr, f}; }

constexpr std::optional<double> kNotInPaper = std::nullopt;

// The registry. Ranges: where a doc comment says "> 0" but 0 is a meaningful setting for an
// experiment (no tonic drive, frozen centres, no ordering, an uncoupled network), the range
// includes 0. Pairs that must also be ordered (pulse_release <= pulse_threshold, trigger_rearm <=
// trigger_threshold) are checked each on its own range. The paper's values are those it prints in
// §4 and §5; the project's are the plain preset's, which robust starts from (docs/choices.md says why each
// differs from the paper's or was chosen where the paper is silent). The order is the order of
// messages, of the JSON's `config` and of the README's table: the CPGs', then the learner's in
// the JSON's order.
// clang-format off
constexpr std::array<Parameter, 31> kParameters = {{
    {{"tau1", 0.0, true, kInf, true, "time units"}, "τ1", "Matsuoka adaptation time constant (eqs. 11–12)",
     "MatsuokaParams::tau1", Oscillator(&MatsuokaParams::tau1), 0.5, "§5, eqs. 11–14", 0.5, std::nullopt},
    {{"tau2", 0.0, true, kInf, true, "time units"}, "τ2", "Matsuoka membrane time constant (eqs. 13–14)",
     "MatsuokaParams::tau2", Oscillator(&MatsuokaParams::tau2), 0.25, "§5, eqs. 11–14", 0.25, std::nullopt},
    {{"beta1", 0.0, false, kInf, true, ""}, "β1", "Matsuoka mutual inhibition weight (eqs. 13–14)",
     "MatsuokaParams::beta1", Oscillator(&MatsuokaParams::beta1), 2.5, "§5, eqs. 13–14", 2.5, std::nullopt},
    {{"beta2", 0.0, false, kInf, true, ""}, "β2", "Matsuoka self-adaptation weight (eqs. 13–14)",
     "MatsuokaParams::beta2", Oscillator(&MatsuokaParams::beta2), 2.5, "§5, eqs. 13–14", 2.5, std::nullopt},
    {{"tonic", 0.0, false, kInf, true, ""}, "", "Matsuoka tonic input, the constant 1 of eqs. 13–14",
     "MatsuokaParams::tonic", Oscillator(&MatsuokaParams::tonic), 1.0, "eqs. 13–14", 1.0, std::nullopt},
    {{"coupling", 0.0, false, kInf, true, ""}, "c", "coupling weight between neighbours of the five-oscillator ring (scenario 2)",
     "CoupledMatsuokaParams::coupling", Network(&CoupledMatsuokaParams::coupling), kNotInPaper,
     "not given (no topology or weights)", 0.1, std::nullopt},
    {{"tau_scale", 0.0, true, kInf, true, ""}, "", "the ring's tempo: every oscillator's τ1 and τ2 times this (tau1/tau2 on the network are oscillator 0's alone)",
     "CoupledMatsuokaParams::tau_scale", Network(&CoupledMatsuokaParams::tau_scale), kNotInPaper,
     "not given (no topology)", 1.0, std::nullopt},
    {{"zeta", 0.0, true, kInf, true, ""}, "ζ", "Van der Pol damping (eq. 17)",
     "VanDerPolParams::zeta", Vdp(&VanDerPolParams::zeta), 3.0, "§5.1: 3, then 1", 3.0, std::nullopt},
    {{"ordering_gain", 0.0, false, kInf, true, "1/time"}, "", "overall gain on eq. 3 (1 = as printed)",
     "PhaseOrganizerParams::gain", Learner([](LearnerParams& p) -> double& { return p.ordering.gain; }), 1.0,
     "eq. 3 as printed", 1.0, std::nullopt},
    {{"psi", 0.0, true, kInf, true, "1/state^2"}, "ψ", "state-space RBF width of the leg outputs and of p_sig (§3)",
     "RbfLayerParams::psi", Learner([](LearnerParams& p) -> double& { return p.rbf.psi; }), kNotInPaper,
     "not given", KindValue(10.0, 1.0, 10.0), std::nullopt},
    {{"psi_phase", 0.0, true, kInf, true, "1/rad^2"}, "ψ_φ", "phase-space width of the target signals p_i (eq. 2)",
     "RbfLayerParams::psi_phase", Learner([](LearnerParams& p) -> double& { return p.rbf.psi_phase; }), kNotInPaper,
     "not given", 20.0, KindValue(20.0, 80.0, 20.0)},
    {{"learning_rate", 0.0, false, kInf, true, "1/time"}, "", "factor on the Grossberg rule, eq. 1 (1 = as printed)",
     "RbfLayerParams::learning_rate", Learner([](LearnerParams& p) -> double& { return p.rbf.learning_rate; }), 1.0,
     "eq. 1 as printed", 1.0, std::nullopt},
    {{"sigma1", 0.0, true, kInf, true, "state/time"}, "σ1", "contraction gain of ε (eq. 7)",
     "PivotNeuronParams::sigma1", Learner([](LearnerParams& p) -> double& { return p.pivot.sigma1; }), 80.0,
     "§4, eq. 7", 80.0, std::nullopt},
    {{"sigma2", 0.0, true, kInf, true, "1/(state time)"}, "σ2", "expansion gain of ε, γ = σ2 ε² (eq. 7)",
     "PivotNeuronParams::sigma2", Learner([](LearnerParams& p) -> double& { return p.pivot.sigma2; }), 2.0,
     "§4, eq. 7", 0.2, std::nullopt},
    {{"epsilon_min", 0.0, true, kInf, true, "state units"}, "ε_min", "lower bound on ε (eq. 6 divides by ε)",
     "PivotNeuronParams::epsilon_min", Learner([](LearnerParams& p) -> double& { return p.pivot.epsilon_min; }),
     kNotInPaper, "not in the paper", 1e-6, std::nullopt},
    {{"kappa", 0.0, true, kInf, true, "1/time"}, "κ", "learning rate of a (eq. 9)",
     "FrequencyEstimatorParams::kappa", Learner([](LearnerParams& p) -> double& { return p.frequency.kappa; }), 0.02,
     "§4, eq. 9", 0.05, std::nullopt},
    {{"xi", 0.0, true, kInf, true, "1/time"}, "ξ", "reset rate of s during a pulse (eq. 8)",
     "FrequencyEstimatorParams::xi", Learner([](LearnerParams& p) -> double& { return p.frequency.xi; }), kNotInPaper,
     "not given (\"large enough\")", 100.0, std::nullopt},
    {{"pulse_threshold", 0.0, true, 1.0, true, ""}, "θ", "p_sig above this reads as \"p_sig ≈ 1\" (eqs. 8–9)",
     "FrequencyEstimatorParams::pulse_threshold",
     Learner([](LearnerParams& p) -> double& { return p.frequency.pulse_threshold; }), kNotInPaper, "not given", 0.9,
     std::nullopt},
    {{"pulse_release", 0.0, true, 1.0, true, ""}, "", "a pulse ends when p_sig falls below this (hysteresis)",
     "FrequencyEstimatorParams::pulse_release",
     Learner([](LearnerParams& p) -> double& { return p.frequency.pulse_release; }), kNotInPaper, "not in the paper",
     0.5, std::nullopt},
    {{"trigger_threshold", 0.0, true, 1.0, true, ""}, "", "lowest leg-output peak that lifts the leg off",
     "LearnerParams::trigger_threshold", Learner([](LearnerParams& p) -> double& { return p.trigger_threshold; }),
     kNotInPaper, "not given (\"the peak\")", 0.5, std::nullopt},
    {{"trigger_rearm", 0.0, false, 1.0, true, ""}, "", "a leg triggers again only once its output fell below this",
     "LearnerParams::trigger_rearm", Learner([](LearnerParams& p) -> double& { return p.trigger_rearm; }),
     kNotInPaper, "not in the paper", 0.25, std::nullopt},
    // The mechanisms of the robust preset; 0 switches each off (the paper's rule).
    {{"trigger_dominance", 0.0, false, 1.0, false, ""}, "", "a peak lifts its leg only at this fraction of the largest output; 0 = off",
     "LearnerParams::trigger_dominance", Learner([](LearnerParams& p) -> double& { return p.trigger_dominance; }),
     kNotInPaper, "not in the paper", 0.0, 0.8},
    {{"reanchor_periods", 0.0, false, kInf, true, "periods"}, "", "the pivot re-anchors after this many learned periods without a pulse; 0 = off",
     "PivotNeuronParams::reanchor_periods", Learner([](LearnerParams& p) -> double& { return p.pivot.reanchor_periods; }),
     kNotInPaper, "not in the paper", 0.0, 1.5},
    {{"reanchor_near_pass", 0.0, false, 1.0, true, ""}, "", "a re-anchor puts the pivot on its latest near pass (a p_sig maximum of at least this) instead of the state; 0 = off",
     "PivotNeuronParams::reanchor_near_pass", Learner([](LearnerParams& p) -> double& { return p.pivot.reanchor_near_pass; }),
     kNotInPaper, "not in the paper", 0.0, 0.5},
    {{"kappa_relative", 0.0, false, 1.0, false, ""}, "g", "eq. 9 at the rate g·a while g·a > κ; 0 = off",
     "FrequencyEstimatorParams::kappa_relative",
     Learner([](LearnerParams& p) -> double& { return p.frequency.kappa_relative; }), kNotInPaper, "not in the paper",
     0.0, 0.6},
    {{"period_jump", 0.0, false, 1.0, true, ""}, "J", "eq. 9 sets a to 1/interval when the pulse interval is off 1/a by more than J; 0 = off",
     "FrequencyEstimatorParams::period_jump",
     Learner([](LearnerParams& p) -> double& { return p.frequency.period_jump; }), kNotInPaper, "not in the paper",
     0.0, 0.05},
    {{"learning_rate_relative", 0.0, false, kInf, true, ""}, "h", "eq. 1 at the rate max(learning_rate, h·a); 0 = off",
     "RbfLayerParams::learning_rate_relative",
     Learner([](LearnerParams& p) -> double& { return p.rbf.learning_rate_relative; }), kNotInPaper, "not in the paper",
     0.0, KindValue(12.0, 36.0, 12.0)},
    {{"period_drift", 0.0, false, 1.0, true, ""}, "D", "eq. 9 sets a to 1/interval when two pulse intervals in a row are off 1/a the same way by more than D; 0 = off",
     "FrequencyEstimatorParams::period_drift",
     Learner([](LearnerParams& p) -> double& { return p.frequency.period_drift; }), kNotInPaper, "not in the paper",
     0.0, 0.01},
    {{"dominance_memory", 0.0, false, kInf, true, "periods"}, "", "trigger_dominance compares with the largest output of this many learned periods; 0 = off",
     "LearnerParams::dominance_memory", Learner([](LearnerParams& p) -> double& { return p.dominance_memory; }),
     kNotInPaper, "not in the paper", 0.0, 8.0},
    {{"fallback_lift_off", 0.0, false, kInf, true, "periods"}, "", "for this many learned periods after a near-pass re-anchor, a leg that missed its lift-off lifts off by the phase estimate; 0 = off",
     "LearnerParams::fallback_lift_off", Learner([](LearnerParams& p) -> double& { return p.fallback_lift_off; }),
     kNotInPaper, "not in the paper", 0.0, 2.0},
    {{"trigger_confirm", 0.0, false, 0.25, false, "periods"}, "", "a peak lifts its leg only once no larger output followed for this many learned periods, and is reported then; 0 = off",
     "LearnerParams::trigger_confirm", Learner([](LearnerParams& p) -> double& { return p.trigger_confirm; }),
     kNotInPaper, "not in the paper", 0.0, KindValue(0.05, 0.025, 0.05)},
}};
// clang-format on

constexpr bool Applies(const Parameter& p, CpgKind kind) {
  switch (kind) {
    case CpgKind::kMatsuoka: return p.field.oscillator != nullptr || p.field.learner != nullptr;
    case CpgKind::kVanDerPol: return p.field.vdp != nullptr || p.field.learner != nullptr;
    case CpgKind::kCoupledMatsuoka:
      return p.field.oscillator != nullptr || p.field.network != nullptr || p.field.learner != nullptr;
  }
  return false;
}

constexpr std::size_t CountFor(CpgKind kind) {
  std::size_t n = 0;
  for (const Parameter& p : kParameters) n += Applies(p, kind) ? 1 : 0;
  return n;
}

template <std::size_t N>
constexpr std::array<std::string_view, N> NamesFor(CpgKind kind) {
  std::array<std::string_view, N> out{};
  std::size_t i = 0;
  for (const Parameter& p : kParameters)
    if (Applies(p, kind)) out[i++] = p.name;
  return out;
}

constexpr auto kMatsuokaNames = NamesFor<CountFor(CpgKind::kMatsuoka)>(CpgKind::kMatsuoka);
constexpr auto kVdpNames = NamesFor<CountFor(CpgKind::kVanDerPol)>(CpgKind::kVanDerPol);
constexpr auto kCoupledNames = NamesFor<CountFor(CpgKind::kCoupledMatsuoka)>(CpgKind::kCoupledMatsuoka);

// Each row: one field, a unique name, a range whose bounds are ordered, and values the project
// and the paper give that lie inside it.
constexpr bool Inside(const ParameterRange& r, double v) {
  return (r.lo_open ? v > r.lo : v >= r.lo) && (r.hi_open ? v < r.hi : v <= r.hi);
}
constexpr bool RegistryIsConsistent() {
  for (std::size_t i = 0; i < kParameters.size(); ++i) {
    const Parameter& p = kParameters[i];
    const int fields = (p.field.oscillator != nullptr ? 1 : 0) + (p.field.vdp != nullptr ? 1 : 0) +
                       (p.field.network != nullptr ? 1 : 0) + (p.field.learner != nullptr ? 1 : 0);
    if (fields != 1 || p.name.empty() || p.doc.empty() || p.field_name.empty() || p.paper_note.empty()) return false;
    if (!(p.lo < p.hi)) return false;
    for (double v : {p.project.matsuoka, p.project.vdp, p.project.coupled})
      if (!Inside(p, v)) return false;
    if (p.paper && !Inside(p, *p.paper)) return false;
    if (p.robust)
      for (double v : {p.robust->matsuoka, p.robust->vdp, p.robust->coupled})
        if (!Inside(p, v)) return false;
    for (std::size_t k = 0; k < i; ++k)
      if (kParameters[k].name == p.name) return false;
  }
  return true;
}
static_assert(RegistryIsConsistent(), "every registry row: one field, a unique name, its values inside its range");

std::string Join(std::span<const std::string_view> names, std::string_view separator) {
  std::string s;
  for (std::string_view n : names) {
    if (!s.empty()) s.append(separator);
    s.append(n);
  }
  return s;
}

std::string BoundsText(const ParameterRange& r) {
  auto bound = [](double v) { return std::isinf(v) ? std::string(v > 0 ? "inf" : "-inf") : ValueText(v); };
  std::string s;
  s.append(r.lo_open ? "(" : "[").append(bound(r.lo)).append(", ").append(bound(r.hi)).append(r.hi_open ? ")" : "]");
  return s;
}

}  // namespace

std::string_view PresetName(Preset preset) {
  switch (preset) {
    case Preset::kPaper: return "paper";
    case Preset::kPlain: return "plain";
    case Preset::kRobust: return "robust";
  }
  return "robust";
}

std::optional<Preset> ParsePreset(std::string_view name) {
  for (Preset p : kPresets)
    if (PresetName(p) == name) return p;
  return std::nullopt;
}

std::span<const Preset> Presets() { return kPresets; }

std::string PresetNames() {
  std::string s;
  for (Preset p : kPresets) {
    if (!s.empty()) s += ", ";
    s.append(PresetName(p));
    if (p == kDefaultPreset) s += " (the default)";
  }
  return s;
}

std::string PresetRenameHint(std::string_view name) {
  if (name != "default") return {};
  return "; 'default' is no longer a name: the default is now 'robust', and the former default is 'plain' (renamed on "
         "2026-12-24)";
}

std::span<const Parameter> Parameters() { return kParameters; }

const Parameter* FindParameter(std::string_view name) {
  for (const Parameter& p : kParameters)
    if (p.name == name) return &p;
  return nullptr;
}

const ParameterRange* FindParameterRange(std::string_view name) { return FindParameter(name); }

bool AppliesTo(const Parameter& p, CpgKind kind) { return Applies(p, kind); }

std::span<const std::string_view> ParameterNames(CpgKind kind) {
  switch (kind) {
    case CpgKind::kMatsuoka: return kMatsuokaNames;
    case CpgKind::kVanDerPol: return kVdpNames;
    case CpgKind::kCoupledMatsuoka: return kCoupledNames;
  }
  return kMatsuokaNames;
}

double PresetValue(const Parameter& p, Preset preset, CpgKind kind) {
  const double project = p.project.For(kind);
  switch (preset) {
    case Preset::kPaper: return p.paper.value_or(project);
    case Preset::kPlain: return project;
    case Preset::kRobust: return p.robust ? p.robust->For(kind) : project;
  }
  return project;
}

double* FieldIn(const Parameter& p, ControllerConfig& config, CpgKind kind) {
  if (!Applies(p, kind)) return nullptr;
  if (p.field.learner != nullptr) return &p.field.learner(config.learner);
  if (p.field.vdp != nullptr) return &(config.vdp.*p.field.vdp);
  if (p.field.network != nullptr) return &(config.coupled.*p.field.network);
  return kind == CpgKind::kCoupledMatsuoka ? &(config.coupled.oscillators[0].*p.field.oscillator)
                                           : &(config.matsuoka.*p.field.oscillator);
}

const double* FieldIn(const Parameter& p, const ControllerConfig& config, CpgKind kind) {
  // The locators take mutable references; nothing is written through them here.
  return FieldIn(p, const_cast<ControllerConfig&>(config), kind);  // NOLINT(cppcoreguidelines-pro-type-const-cast)
}

void ApplyPresetValues(ControllerConfig& config, CpgKind kind, Preset preset) {
  for (const Parameter& p : kParameters) {
    if (p.field.learner != nullptr) {
      p.field.learner(config.learner) = PresetValue(p, preset, kind);
      continue;
    }
    // Every kind's CPG fields, so SwitchCpg to another kind finds the preset's values too.
    for (CpgKind k : {CpgKind::kMatsuoka, CpgKind::kVanDerPol, CpgKind::kCoupledMatsuoka})
      if (double* f = FieldIn(p, config, k)) *f = PresetValue(p, preset, k);
  }
}

bool InRange(const ParameterRange& r, double v) { return std::isfinite(v) && Inside(r, v); }

std::string RangeText(const ParameterRange& r) {
  std::string s = BoundsText(r);
  if (!r.unit.empty()) s.append(" ").append(r.unit);
  return s;
}

ParameterCheck CheckParameter(CpgKind kind, std::string_view name, double value) {
  const Parameter* p = FindParameter(name);
  if (p == nullptr || !Applies(*p, kind)) return ParameterCheck::kUnknownName;
  return InRange(*p, value) ? ParameterCheck::kOk : ParameterCheck::kOutOfRange;
}

std::string UnknownParameterMessage(CpgKind kind, std::string_view name) {
  std::string s = "unknown parameter '";
  s.append(name).append("' for the ").append(CpgName(kind)).append(" CPG (expected one of: ");
  return s.append(Join(ParameterNames(kind), ", ")).append(")");
}

std::string OutOfRangeMessage(const ParameterRange& range, double value) {
  std::string s = ValueText(value);
  return s.append(" is out of range (expected ").append(range.name).append(" in ").append(RangeText(range)).append(")");
}

std::string ParameterProblem(CpgKind kind, std::string_view name, double value) {
  switch (CheckParameter(kind, name, value)) {
    case ParameterCheck::kOk: return {};
    case ParameterCheck::kUnknownName: return UnknownParameterMessage(kind, name);
    case ParameterCheck::kOutOfRange: return OutOfRangeMessage(*FindParameter(name), value);
  }
  return {};
}

std::string ValueText(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  std::array<char, 32> buf{};
  auto* const end = std::to_chars(buf.data(), buf.data() + buf.size(), value).ptr;
  return {buf.data(), end};
}

std::string SetFlagHelp() {
  std::string s = "Set a parameter, NAME=VALUE (repeatable; e.g. kappa=0.05). NAME in RANGE:";
  for (const Parameter& p : kParameters) {
    s.append("\n  ").append(p.name).append(" in ").append(RangeText(p));
    // The CPGs a parameter applies to, when not all three.
    const bool m = Applies(p, CpgKind::kMatsuoka), v = Applies(p, CpgKind::kVanDerPol), c = Applies(p, CpgKind::kCoupledMatsuoka);
    if (m && c && !v) s.append(" (Matsuoka and coupled)");
    else if (c && !m && !v) s.append(" (coupled Matsuoka only)");
    else if (v && !m && !c) s.append(" (Van der Pol)");
    else if (!(m && v && c)) {
      std::string kinds;
      for (const auto& [ok, label] : {std::pair{m, "Matsuoka"}, std::pair{v, "Van der Pol"}, std::pair{c, "coupled"}})
        if (ok) kinds.append(kinds.empty() ? "" : " and ").append(label);
      s.append(" (").append(kinds).append(")");
    }
  }
  return s;
}

namespace {

std::string KindValueText(const KindValue& v) {
  std::string s;
  auto add = [&](const char* kinds, double x) {
    if (!s.empty()) s.append(", ");
    s.append(ValueText(x)).append(kinds);
  };
  if (v.matsuoka == v.vdp && v.vdp == v.coupled) return ValueText(v.matsuoka);
  if (v.matsuoka == v.coupled) {
    add(" (Matsuoka, coupled)", v.matsuoka);
    add(" (Van der Pol)", v.vdp);
    return s;
  }
  add(" (Matsuoka)", v.matsuoka);
  add(" (Van der Pol)", v.vdp);
  add(" (coupled)", v.coupled);
  return s;
}

std::string KindsText(const Parameter& p) {
  if (p.field.learner != nullptr) return "all";
  if (p.field.vdp != nullptr) return "vdp";
  if (p.field.network != nullptr) return "coupled";
  return "matsuoka, coupled (oscillator 0)";
}

}  // namespace

std::string ParameterTableMarkdown() {
  std::string s =
      "| name | symbol | what | CPGs | unit | range | paper | plain | robust (the default) | field |\n"
      "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Parameter& p : kParameters) {
    const std::string paper =
        p.paper ? ValueText(*p.paper) + " (" + std::string(p.paper_note) + ")" : "— (" + std::string(p.paper_note) + ")";
    const std::string robust = p.robust ? KindValueText(*p.robust) : "as plain";
    s.append("| `").append(p.name).append("` | ").append(p.symbol).append(" | ").append(p.doc).append(" | ");
    s.append(KindsText(p)).append(" | ").append(p.unit.empty() ? "—" : p.unit).append(" | ").append(BoundsText(p)).append(" | ");
    s.append(paper).append(" | ").append(KindValueText(p.project)).append(" | ").append(robust).append(" | `");
    s.append(p.field_name).append("` |\n");
  }
  return s;
}

}  // namespace gaitgen
