#pragma once
/// \file reference_controller.hpp
/// The hand-set CPG-RBF controller, the baseline that does not learn: the classical way of
/// coupling RBF neurons to a CPG (as in CPG-RBFN, Thor, Kulvicius and Manoonpong, "Generic neural
/// locomotion control framework for legged robots", IEEE TNNLS 2020), where a designer runs the
/// CPG, reads its period off the signal and puts each leg's RBF centre on the CPG state at that
/// leg's phase of the gait.
///
/// The rule, step by step (StepReference):
///  1. Measure. The CPG runs; a PeriodMeter (measures.hpp, the same meter the convergence
///     detector uses) times the upward crossings of the CPG signal y[0]. The period counts as
///     known once two consecutive measured periods agree within `period_agreement`; T is the
///     last one and the crossing that ended it is phase 0 of the cycle. Then a = 1/T.
///  2. Phases. The lift-off phases φ_i are set by hand to an exact solution of the gait's
///     relations Δ_ij (HandSetPhases): leg 1 at phase 0, every other leg from its relations.
///  3. Place. Over the next cycle, at time φ_i/2π · T after phase 0, leg i's centre w_i is set
///     to the CPG state y(t) of that step (so it lies on the limit cycle, at most one step late).
///  4. Drive. From then on each placed leg's output is φ(y; w_i) = exp(−ψ‖y − w_i‖²) with the
///     configuration's ψ, and legs lift off by the project's one rule (lift_off.hpp); a leg whose
///     centre is not placed yet has output 0.
/// Nothing is learned: after an event the reference keeps its centres, phases and a. It measures
/// and places again only when told (Recalibrate). A gait switch (SetGait on `controller`) is a
/// command it follows: it sets the new gait's phases and places the centres again over the next
/// cycle on the period it already knows.
///
/// The learner state inside `controller` holds the hand-set values (a, φ_i, w_i, outputs,
/// triggers; s and φ̂ follow the known period from phase 0), so every reader of a
/// ControllerSnapshot — the convergence detector, the suite, traces — sees the reference exactly as
/// it sees a learning controller. Parameters, CPG switches, kicks and gait switches are applied to
/// `controller` with the usual functions. Fixed size; no allocation in a step.

#include <cstdint>
#include <limits>

#include "gaitgen/core/controller.hpp"
#include "gaitgen/core/measures.hpp"

namespace gaitgen {

/// Parameters of the hand-set reference (no update law).
struct ReferenceParams {
  /// The period counts as known when two consecutive measured periods differ by at most this
  /// fraction of the later one, dimensionless, > 0. 1%: the frequency tolerance of reaching a gait
  /// (the README's learning table); a CPG still settling onto its cycle changes its period by more.
  double period_agreement = 0.01;
};

/// Where the reference is in its rule.
enum class ReferenceStage {
  /// Measuring the period (rule step 1).
  kMeasuring,
  /// Placing the centres over one cycle (step 3).
  kPlacing,
  /// Every centre placed; driving the legs (step 4).
  kPlaced,
};

/// State of the reference's rule (the hand-set values themselves live in the learner state).
struct ReferenceState {
  ReferenceStage stage = ReferenceStage::kMeasuring;
  /// Times the upward crossings of y[0] (rule step 1).
  PeriodMeter meter{};
  /// The previous period the meter measured, time units (NaN before one).
  double previous_period = std::numeric_limits<double>::quiet_NaN();
  /// Controller time since the start, time units.
  double time = 0.0;
  /// The known period T, time units (NaN until measured).
  double period = std::numeric_limits<double>::quiet_NaN();
  /// Time of phase 0 of the cycle, time units (NaN until measured).
  double origin = std::numeric_limits<double>::quiet_NaN();
  /// Start of the cycle over which the centres are being placed, time units.
  double place_from = std::numeric_limits<double>::quiet_NaN();
  /// The gait the phases were set for (a different gait in the learner parameters re-places).
  Gait gait = Gait::kTripod;
  double phase_offset = std::numeric_limits<double>::quiet_NaN();
  /// Bit i: leg i's centre is placed (its output drives the leg).
  std::uint8_t placed = 0;
  /// Bit i: leg i's centre is still to be placed in the current placing cycle.
  std::uint8_t pending = 0;
  /// Completed placements of all centres, and measurements of the period (diagnostics).
  long placements = 0;
  long measurements = 0;
};

/// The hand-set reference controller: a controller of any CPG kind whose learner is replaced by
/// the rule above.
struct ReferenceController {
  /// The CPG, its parameters and the hand-set learner values every reader sees.
  AnyController controller;
  ReferenceParams params{};
  ReferenceState state{};
};

/// An exact solution of `gait`'s relations: leg 0 (the paper's leg 1) at phase 0, each other leg
/// reached through the relations with α_ij > 0 (φ_j = φ_i − Δ_ij), wrapped into [0, 2π). A leg
/// with no relation stays at 0. OrderError(gait, HandSetPhases(gait)) is 0 up to rounding for
/// every consistent pattern.
LegVector HandSetPhases(const GaitPattern& gait);

/// A reference of `kind` with `config`'s CPG parameters, ψ and lift-off rule. `seed` draws only
/// the learner's initial values, which the rule overwrites (centres of unplaced legs are unused).
ReferenceController MakeReferenceController(CpgKind kind, const ControllerConfig& config, std::uint64_t seed);

/// A reference that starts from `start`'s CPG state and parameters (a learning controller as a
/// run made it: random CPG state, parameters set by name); its learned values are replaced by the
/// rule's (hand-set phases, nothing placed, a as it was until the period is measured).
ReferenceController AdoptAsReference(AnyController start);

/// One step: the CPG advances by dt, then the rule sees its new state y plus `observation_offset`
/// (first D entries used), as a learning controller's Step does.
void StepReference(ReferenceController& r, double dt, const CpgVector& observation_offset = CpgVector::Zero());

/// Tells the reference that the CPG changed: it measures the period again and places every
/// centre again. Until then the old centres keep driving the legs and a keeps its value.
void Recalibrate(ReferenceController& r);

}  // namespace gaitgen
