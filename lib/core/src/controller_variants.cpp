#include "gaitgen/core/controller_variants.hpp"

#include <array>

namespace gaitgen {

std::string_view ControllerMethodName(ControllerMethod method) {
  return method == ControllerMethod::kHandSet ? "hand-set" : "self-organizing";
}

ControllerConfig PaperVariantConfig(CpgKind kind, Gait gait) {
  ControllerConfig c = MakeConfig(kind, gait, Preset::kPaper);
  c.learner.frequency.reset = ResetMode::kLevel;
  c.learner.frequency.pulse_release = c.learner.frequency.pulse_threshold;
  c.learner.trigger_rearm = c.learner.trigger_threshold;
  return c;
}

namespace {

ControllerConfig PaperSineConfig(CpgKind kind, Gait gait) {
  ControllerConfig c = PaperVariantConfig(kind, gait);
  c.learner.ordering.form = OrderingForm::kSine;
  return c;
}

ControllerConfig PlainVariantConfig(CpgKind kind, Gait gait) { return MakeConfig(kind, gait, Preset::kPlain); }
ControllerConfig RobustVariantConfig(CpgKind kind, Gait gait) { return MakeConfig(kind, gait, Preset::kRobust); }

// The two references start from the plain preset's configuration: they use its CPG parameters, ψ and
// lift-off rule only, so robust's learning mechanisms would not apply, and trigger_dominance would
// change the hand-set rule the classical CPG-RBF uses.
// The table. Descriptions and departures are what the report and the README show; keep each to
// one line and say what the row does, not how well (the suite measures that).
constexpr std::array kVariants = {
    ControllerVariant{"paper", ControllerMethod::kSelfOrganizing, false,
                      "the paper's method with its values and its equations as printed",
                      "none the code can express; where the paper is silent (psi, psi_phase, xi, theta, the lift-off floor 0.5, "
                      "initial values) it uses our choices",
                      &PaperVariantConfig},
    ControllerVariant{
        "paper-sine", ControllerMethod::kSelfOrganizing, false,
        "the paper variant with eq. 3 in the sine form, the one change without which no random start reaches a gait",
        "eq. 3: sin(Delta_ij - (phi_i - phi_j)) instead of the printed sawtooth, whose fixed points repel", &PaperSineConfig},
    ControllerVariant{"plain", ControllerMethod::kSelfOrganizing, false,
                      "the project's learning law alone, the default until 2026-12-24 (gaitgen learn --preset plain)",
                      "eq. 3 sine form; kappa 0.05 (paper 0.02); sigma2 0.2 (paper 2); eq. 8 resets on the pulse's rising edge; "
                      "pulse hysteresis (ends below 0.5); lift-off re-armed below 0.25",
                      &PlainVariantConfig},
    ControllerVariant{
        "robust", ControllerMethod::kSelfOrganizing, false,
        "the default controller: plain plus the mechanisms of issue 10 (gaitgen learn, --preset robust)",
        "as plain, plus: a peak lifts its leg only if it is at least 0.8 of the largest leg output (trigger_dominance); "
        "the pivot re-anchors after 1.5 learned periods without a pulse (reanchor_periods), on its latest near pass "
        "(p_sig of at least 0.5) where it had one, else on the state (reanchor_near_pass); eq. 9 at a rate "
        "proportional to a, 0.6 a (kappa_relative), and a = 1/interval when a pulse interval is more than 5% off 1/a "
        "(period_jump) or when two in a row are more than 1% off it the same way (period_drift); eq. 1 at the rate "
        "max(1, 12 a) (learning_rate_relative); the "
        "dominance compares with the largest output of the last 8 learned periods (dominance_memory); for 2 learned "
        "periods after a near-pass re-anchor a leg that missed its lift-off lifts off 0.5 rad after its phase by the "
        "phase estimate (fallback_lift_off); a peak lifts its leg only once no larger output followed for 0.05 "
        "learned periods, 0.025 on Van der Pol (trigger_confirm)",
        &RobustVariantConfig},
    ControllerVariant{
        "reference", ControllerMethod::kHandSet, false,
        "hand-set CPG-RBF: measures the period once, places the centres on the CPG states at the gait's phases, never learns",
        "not the paper's method: no pivot, no frequency learning, no phase ordering, no Grossberg rule; keeps its centres "
        "and a after an event (a new gait re-places the centres on the old period)",
        &PlainVariantConfig},
    ControllerVariant{
        "reference-told", ControllerMethod::kHandSet, true,
        "the reference, told after every event to measure the period and place its centres again (a supervisor's oracle)",
        "as reference, plus a supervisor who knows when the CPG changed", &PlainVariantConfig},
};

}  // namespace

std::span<const ControllerVariant> ControllerVariants() { return kVariants; }

const ControllerVariant* FindControllerVariant(std::string_view name) {
  for (const ControllerVariant& v : kVariants)
    if (v.name == name) return &v;
  return nullptr;
}

std::string ControllerVariantNames() {
  std::string s;
  for (const ControllerVariant& v : kVariants) {
    if (!s.empty()) s += ", ";
    s += v.name;
  }
  return s;
}

}  // namespace gaitgen
