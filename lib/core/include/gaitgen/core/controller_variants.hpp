#pragma once
/// \file controller_variants.hpp
/// The one table of controller variants: a name, the configuration it starts from, what it is and
/// where it departs from the paper. The robustness suite runs a scenario once per variant
/// (`variants: [paper, default, reference]`) and reports them side by side; nothing else keeps a
/// list of variants. Adding a variant is adding one row to the table in controller_variants.cpp
/// (and, for a new configuration, one function that builds it).

#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "gaitgen/core/controller.hpp"

namespace gaitgen {

/// How a variant produces its lift-off triggers.
enum class ControllerMethod {
  /// The self-organising CPG-RBF controller (`Controller<Cpg>`): pivot neuron, frequency
  /// estimator, phase organizer and Grossberg-learned centres, with the variant's configuration.
  kSelfOrganizing,
  /// The hand-set reference (reference_controller.hpp): it measures the CPG's period once and
  /// places the centres on the CPG states at the gait's phases; it never learns. It uses the
  /// configuration's CPG parameters, ψ and lift-off rule only.
  kHandSet,
};

/// "self-organizing" or "hand-set".
std::string_view ControllerMethodName(ControllerMethod method);

/// One row of the table.
struct ControllerVariant {
  /// The name a suite file uses, e.g. "paper". Letters, digits and '-' only (it becomes part of a
  /// scenario's name).
  std::string_view name;
  ControllerMethod method = ControllerMethod::kSelfOrganizing;
  /// kHandSet only: after every event the reference is told to measure the period and place its
  /// centres again (an oracle that knows when the CPG changed). False: it keeps what it placed.
  bool told_of_events = false;
  /// One line: what the variant is.
  std::string_view description;
  /// Where it departs from the paper's values and forms (one line; "none the code can express"
  /// where the code reproduces the paper).
  std::string_view departures;
  /// The configuration a controller of this variant starts from, for `kind` and `gait`.
  ControllerConfig (*config)(CpgKind kind, Gait gait) = nullptr;
};

/// Every variant, in the order reports list them.
std::span<const ControllerVariant> ControllerVariants();

/// The variant called `name`, or nullptr.
const ControllerVariant* FindControllerVariant(std::string_view name);

/// The names of every variant, comma-separated, for messages ("paper, paper-sine, default, ...").
std::string ControllerVariantNames();

/// The `paper` variant's configuration: `MakeConfig(kind, gait, Preset::kPaper)` (eq. 3 as
/// printed, κ = 0.02, σ2 = 2) plus the printed forms the preset leaves at our defaults: eq. 8 reset
/// on every step with p_sig ≈ 1 (ResetMode::kLevel, reading s before the step as printed), no
/// pulse hysteresis (a pulse ends as soon as p_sig < θ) and the lift-off trigger re-armed as soon
/// as the output falls below its floor (the weakest re-arm the trigger has).
/// What it cannot express: the paper gives no floor for "the peak triggers the lift-off" (we keep
/// 0.5: without one, every ripple of an unlearned centre would lift a leg), no ψ, ψ_φ, ξ or θ
/// (ours are used), no floor under ε (ours, 1e-6, never binds on a converged run), and no initial
/// ε, centres or CPG state (ours are used).
ControllerConfig PaperVariantConfig(CpgKind kind, Gait gait);

}  // namespace gaitgen
