#pragma once
/// \file parameters.hpp
/// The one registry of the controller's named parameters and the presets built from it.
///
/// Each row names one parameter and gives everything the project knows about it: the field it
/// lives in (for every CPG kind that has it), a one-line doc, its unit, its valid range, the value
/// the paper prints (or that the paper does not give one), and the value of each preset. Nothing
/// else keeps a list of parameter names: SetParameter/GetParameter (controller.hpp), the checks of
/// `--set`, of a suite's `set`/`scale` and of the C++ and Python APIs, the JSON writer
/// (io::ConfigJson), the help of `--set`, and the README's parameter table (ParameterTableMarkdown,
/// printed by `gaitgen parameters --markdown` and compared with the README by a test) all read it.
///
/// The table is constexpr data in parameters.cpp; nothing here allocates except the functions
/// that return a std::string (messages, help, the Markdown table), none of which runs in a step.

#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "gaitgen/core/cpg.hpp"

namespace gaitgen {

struct LearnerParams;
struct ControllerConfig;

/// Named configurations (`--preset`, a suite's `preset`). Each sets every registered parameter
/// from its column of the registry, plus the equation forms noted below.
enum class Preset {
  /// The paper's values wherever it prints one (κ = 0.02, σ2 = 2, the CPG constants, σ1 = 80) and
  /// eq. 3 as printed (OrderingForm::kPaper); where the paper gives no value, the project's.
  kPaper,
  /// The project's learning law without the mechanisms that keep the gait (`--preset plain`; the
  /// default until 2026-12-24, when it was called "default"): the paper's values except κ = 0.05
  /// and σ2 = 0.2, eq. 3 in the sine form, and our choices where the paper is silent
  /// (docs/choices.md gives the reason for each).
  kPlain,
  /// The default (kDefaultPreset: what every command, suite and binding uses unless told
  /// otherwise). kPlain plus the mechanisms that keep the gait (trigger_dominance 0.8, reanchor_periods 1.5,
  /// reanchor_near_pass 0.5, kappa_relative 0.6, period_jump 0.05, period_drift 0.01, learning_rate_relative 12,
  /// dominance_memory 8, fallback_lift_off 2, trigger_confirm 0.05; on Van der Pol
  /// psi_phase 80, learning_rate_relative 36
  /// and trigger_confirm 0.025; docs/choices.md, "The robust preset").
  kRobust,
};

/// The preset every command, suite scenario, world walk, binding and benchmark uses unless told
/// otherwise: robust, since it meets the goals of issue 10 (README, "Side by side"), where plain
/// does not.
inline constexpr Preset kDefaultPreset = Preset::kRobust;

/// The name a command line, a suite file and a JSON document use: "paper", "plain", "robust".
std::string_view PresetName(Preset preset);
/// Inverse of PresetName; std::nullopt for an unknown name. "default" is not a name: what it meant
/// changed on 2026-12-24 (PresetRenameHint).
std::optional<Preset> ParsePreset(std::string_view name);
/// Every preset, in the order messages list them.
std::span<const Preset> Presets();
/// "robust (the default), plain, paper": the preset names for messages and help.
std::string PresetNames();
/// For the retired name "default" (a preset or a controller variant): a sentence saying that the
/// default is now robust and that the former default is called plain; empty for any other name.
/// Messages that refuse an unknown preset or variant append it.
std::string PresetRenameHint(std::string_view name);

/// A named valid range: the one each value of the parameter is checked against on every path in.
/// `lo`/`hi` may be ±infinity; an open bound excludes its value. Every value must also be finite.
struct ParameterRange {
  std::string_view name;
  double lo;
  bool lo_open;
  double hi;
  bool hi_open;
  /// Unit ("time units", "1/time", "" = dimensionless), as messages and the README print it.
  std::string_view unit;
};

/// Where a parameter lives. Exactly one member is set.
struct ParameterField {
  /// A Matsuoka oscillator's parameter: the plain oscillator's, and oscillator 0's (the observed
  /// one) on the coupled network.
  double MatsuokaParams::*oscillator = nullptr;
  double VanDerPolParams::*vdp = nullptr;
  /// A parameter of the coupled network itself.
  double CoupledMatsuokaParams::*network = nullptr;
  /// A parameter of the learning dynamics or the lift-off rule, common to every kind.
  double& (*learner)(LearnerParams&) = nullptr;
};

/// A value that may differ between CPG kinds (ψ scales with the limit cycle).
struct KindValue {
  double matsuoka;
  double vdp;
  double coupled;
  constexpr KindValue(double all) : matsuoka(all), vdp(all), coupled(all) {}  // implicit: most values are one for every kind
  constexpr KindValue(double m, double v, double c) : matsuoka(m), vdp(v), coupled(c) {}
  constexpr double For(CpgKind kind) const {
    return kind == CpgKind::kVanDerPol ? vdp : kind == CpgKind::kCoupledMatsuoka ? coupled : matsuoka;
  }
};

/// One row of the registry.
struct Parameter : ParameterRange {
  /// The paper's symbol, or "" when the paper has none.
  std::string_view symbol;
  /// What it is, one line (the README's table prints it).
  std::string_view doc;
  /// The field, e.g. "FrequencyEstimatorParams::kappa" (its doc comment has the full reasoning).
  std::string_view field_name;
  ParameterField field;
  /// The value the paper prints; std::nullopt when the paper gives none.
  std::optional<double> paper;
  /// Where the paper's value is, or why there is none ("eq. 9", "not in the paper").
  std::string_view paper_note;
  /// The plain preset's value (Preset::kPlain), per CPG kind.
  KindValue project;
  /// The robust preset's value where it differs from plain's, per CPG kind.
  std::optional<KindValue> robust;
};

/// Every registered parameter of every kind, in the order messages, JSON and the README list them.
std::span<const Parameter> Parameters();

/// The row named `name`, or nullptr when no kind has a parameter of that name.
const Parameter* FindParameter(std::string_view name);
/// The same as a range (for code that needs the range only).
const ParameterRange* FindParameterRange(std::string_view name);

/// Whether a controller of `kind` has this parameter.
bool AppliesTo(const Parameter& p, CpgKind kind);

/// The names of every parameter a controller of `kind` has, in registry order.
std::span<const std::string_view> ParameterNames(CpgKind kind);

/// The value `preset` gives `p` on a controller of `kind`.
double PresetValue(const Parameter& p, Preset preset, CpgKind kind);

/// The field of `p` in `config` for a controller of `kind`, or nullptr when `kind` lacks `p`.
/// On the coupled network an oscillator parameter is oscillator 0's.
double* FieldIn(const Parameter& p, ControllerConfig& config, CpgKind kind);
const double* FieldIn(const Parameter& p, const ControllerConfig& config, CpgKind kind);

/// Writes `preset`'s value of every registered parameter into `config`, for every kind's fields
/// (a configuration made for one kind is also used after SwitchCpg to another).
void ApplyPresetValues(ControllerConfig& config, CpgKind kind, Preset preset);

/// Whether `value` is finite and inside `range`.
bool InRange(const ParameterRange& range, double value);

/// The range in interval notation with its unit, e.g. "(0, inf) time units", for messages.
std::string RangeText(const ParameterRange& range);

/// What CheckParameter found.
enum class ParameterCheck {
  kOk,
  /// `kind` has no parameter of that name.
  kUnknownName,
  /// NaN, infinite or outside the name's range.
  kOutOfRange,
};

/// Checks a (name, value) pair for a controller of `kind` against the registry.
ParameterCheck CheckParameter(CpgKind kind, std::string_view name, double value);

/// The one message for an unknown name: "unknown parameter 'x' for the vdp CPG (expected one of:
/// zeta, ...)".
std::string UnknownParameterMessage(CpgKind kind, std::string_view name);
/// The one message for a value outside its range: "0 is out of range (expected zeta in (0, inf))".
std::string OutOfRangeMessage(const ParameterRange& range, double value);
/// Why (name, value) cannot be set on a controller of `kind` (one of the two messages above), or
/// "" when it can. The command line, the suite parser, the Python module and C++ callers of
/// SetParameter all report this same text, each after its own prefix (flag, file and field).
std::string ParameterProblem(CpgKind kind, std::string_view name, double value);

/// A value as messages print it: the shortest text that reads back as the same double.
std::string ValueText(double value);

/// The help of `--set`: every name with its range, one per line.
std::string SetFlagHelp();

/// The README's parameter table (Markdown, one row per registered parameter).
std::string ParameterTableMarkdown();

}  // namespace gaitgen
