#pragma once
/// \file controller.hpp
/// The CPG-RBF gait controller: one step composes, in the order of data flow,
/// y = CPG step → pivot neuron (eqs. 4–7) → p_sig → frequency estimator (eqs. 8–9) → φ̂ (eq. 10)
/// → phase organizer (eq. 3) → targets p_i (eq. 2) → Grossberg update of w_i (eq. 1) → leg outputs
/// φ(y; w_i) → lift-off triggers (peaks of the outputs).
///
/// `Controller<Cpg>` is the fixed-size, allocation-free form used in hot loops. `AnyController`
/// is the closed set over the three CPG kinds for code that picks the kind at run time.

#include <cstdint>
#include <Eigen/Core>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>

#include "gaitgen/core/cpg.hpp"
#include "gaitgen/core/frequency_estimator.hpp"
#include "gaitgen/core/gait_pattern.hpp"
#include "gaitgen/core/parameters.hpp"
#include "gaitgen/core/phase_organizer.hpp"
#include "gaitgen/core/pivot_neuron.hpp"
#include "gaitgen/core/random.hpp"
#include "gaitgen/core/rbf_layer.hpp"
#include "gaitgen/core/simd.hpp"

namespace gaitgen {

/// Parameters of the learning dynamics and the lift-off trigger (no update law). Names, ranges,
/// units, the paper's and each preset's values: the registry (parameters.hpp). The member
/// initialisers are the Params structs' own and not a preset (κ is the paper's, σ2 and eq. 3's
/// form the project's); a configuration comes from MakeConfig.
struct LearnerParams {
  PivotNeuronParams pivot;
  FrequencyEstimatorParams frequency;
  PhaseOrganizerParams ordering;
  RbfLayerParams rbf;
  /// The gait's relations Δ_ij, α_ij and offset Δφ (§4.1, Table 1).
  GaitPattern gait = TripodPattern();
  /// A leg output's local maximum triggers lift-off only if it reaches this height, in (0, 1).
  /// Not in the paper, which triggers on "peaks". This is the one lift-off rule of the project:
  /// the controller's triggers drive the world's legs and the robustness suite's virtual feet and
  /// convergence checks; nothing detects peaks again with a threshold of its own.
  /// Why 0.5: an output exp(−ψd²) reaches ½ when the state passes within the RBF's half-width
  /// √(ln 2/ψ) of the centre (0.26 state units for Matsuoka, 0.83 for Van der Pol), i.e. when the
  /// state passes through the neuron's receptive field. A learned centre peaks at ≈ 1 (min 0.976
  /// over the README's learning table), far above; an unlearned centre's ripples stay below.
  /// A higher floor (the world used 0.8) would hide the side peaks of wrongly learned centres —
  /// a second local maximum of ≈ 0.5–0.7 where the cycle passes near a centre twice — which
  /// then drive a real leg; at 0.5 they show as extra lift-offs, timing errors and ICR violations.
  double trigger_threshold = 0.5;
  /// After a trigger, a leg triggers again only once its output has fallen below this, in
  /// [0, trigger_threshold]: a Schmitt trigger, so noise on the state that ripples the output
  /// around its peak gives one lift-off, not several.
  double trigger_rearm = 0.25;
  /// Lift-off by the winning neuron only, in [0, 1]; 0 = off (the paper's rule). A leg's peak
  /// triggers only if its output is at least this fraction of the largest of the six outputs at
  /// that step. Not in the paper. Why: with one isotropic width ψ, a centre on a slow stretch of
  /// the limit cycle lies close (in state space) to the centre of the leg a phase step further on,
  /// so its output has a side peak of ≈ 0.6 where that neighbour peaks at ≈ 1 (issue 10: Matsuoka
  /// from random CPG states; the neighbour is 0.2 state units away, exp(−10·0.046) = 0.63). That
  /// side peak reaches the trigger floor before the leg's own peak and, not falling below the
  /// re-arm level in between, takes the leg's one lift-off 1–1.4 rad early. At its own peak a
  /// learned leg's output is ≈ 1 and every other output is lower (their centres are elsewhere),
  /// so the rule keeps the own peak and drops the side peak. 0.8 lets legs that share a phase
  /// (tripod: three) all trigger and drops side peaks below 80% of the winner (measured 0.58/0.98).
  double trigger_dominance = 0.0;
  /// Memory of the dominance rule, in learned periods 1/a, ≥ 0; 0 = off (a peak is compared with
  /// the largest output of its own step). Not in the paper. With a memory, trigger_dominance
  /// compares a peak with the largest output of the recent past: the largest output of each step,
  /// kept while it fades by e per `dominance_memory` learned periods (RememberedLargest,
  /// lift_off.hpp). Why: the Matsuoka cycle passes a learned centre a second time half a period
  /// after its peak, and the output there has a shoulder of ≈ 0.44, while no other leg is near
  /// its own peak (tripod: the other group's outputs are ≈ 0.16), so the dominance of a single step
  /// does not reject it. Observation noise σ = 0.02 moves an output by ±0.05 there (its slope in
  /// the state is 2ψd·out ≈ 2.5 per state unit): the shoulder crosses the floor 0.5, the output
  /// has fallen below the re-arm level in between, and the leg lifts off twice per period (issue
  /// 10: 14 of 50 runs under noise; NoiseShoulder.*). On the rising flank the noise also makes
  /// local maxima of 0.6–0.75 that take the lift-off early. A learned leg peaks at ≈ 1 once per
  /// period and the pattern's legs peak every T/6 to T/2, so the remembered largest output stays
  /// near 1 (0.94 half a period after the last peak at 8 periods of memory) and the floor near
  /// 0.75–0.8: the shoulder and the low flank maxima no longer trigger, and the memory still
  /// follows the outputs down within a few periods after an event lowers every peak. 8: measured
  /// 50 of 50 noise runs within 15 periods (worst 10.1, robust preset); 4 left one at 22.5.
  double dominance_memory = 0.0;
  /// Phase-timed fallback lift-offs after a re-anchor on a near pass, in learned periods 1/a,
  /// ≥ 0; 0 = off. Not in the paper. For this many learned periods after the pivot re-anchors on
  /// a near pass (PivotNeuronParams::reanchor_near_pass), a leg that has not lifted off for more
  /// than half a learned period lifts off when the phase estimate φ̂ passes its phase φ_i plus
  /// kFallbackLateness (FallbackLiftOffs, lift_off.hpp), whether or not its output peaked. Why: a
  /// near-pass re-anchor means the limit cycle moved under the pivot, and it moved under the legs'
  /// centres too. After Van der Pol ζ 3 → 1 in the world (seeds 3, 4, 6, 8, 9, 10 of
  /// vdp-tripod-world-zeta) `a` is right from the first pulse after the re-anchor, but a leg's
  /// centre learns the new cycle's state only on its first pass at the right φ̂, so its output
  /// reaches the dominance floor one pass later: each tripod group went 13–20 time units (2–3 new
  /// periods) without a lift-off, and the stance legs ran off the back of their stride. With the
  /// fallback those legs lift off on the first pass after the pulse, timed by φ̂, one period
  /// sooner. A leg whose own peak came in time has lifted off within the last half period and is
  /// left alone, so a learned gait is untouched; a fallback lift-off disarms the leg as its own
  /// trigger does. 2: the natural lift-offs resume within two learned periods after the re-anchor
  /// in every seed traced. Robust preset 2, default and paper 0.
  double fallback_lift_off = 0.0;
  /// Confirmation of a lift-off peak, in learned periods 1/a, ≥ 0; 0 = off (a peak lifts its leg
  /// off one step after it). Not in the paper. A peak the rule above finds is a candidate: it
  /// lifts the leg off only once no larger output has followed for this many learned periods, and
  /// is reported then; a larger output before that drops it and re-arms the leg, so the next,
  /// higher peak becomes the candidate (ConfirmLiftOff, lift_off.hpp). Why: on the slow branch of
  /// the Van der Pol cycle a hind leg's output rises by 0.0012 per step while observation noise
  /// σ = 0.01 moves it by sd 0.006–0.008 per step, so the output has 70–89 local maxima above the
  /// dominance floor per cycle; the first takes the lift-off, 1.15 rad early (issue 10: transition
  /// and wave under noise, 0 of 20 re-converge with the robust preset of before). Noise makes
  /// maxima that a larger output follows within a few steps; the cycle's own peak has none after
  /// it. The cost: every lift-off is reported this many periods after its peak (0.025: 0.157 rad).
  /// 0.025 (Van der Pol, about 20 steps of a period of 8 time units at dt 0.01): measured in
  /// docs/choices.md ("A confirmed peak"). On Matsuoka and the network the same defect shows under
  /// σ = 0.02 on transition and wave (15–25 of 50 hold within 15 periods; tripod holds by
  /// symmetry), and 0.05 holds all of them in 50 of 50 (the nightly's goal-noise rows). Robust
  /// preset 0.025 on Van der Pol, 0.05 on Matsuoka and the network (0.31 rad late); plain and
  /// paper 0.
  double trigger_confirm = 0.0;
};

/// How the learned quantities start (paper: "randomly initialised", a = −0.4).
struct LearnerInit {
  /// Initial slope a, 1/time. Paper: −0.4.
  double a = -0.4;
  /// Initial ε, state units, > 0.
  double epsilon = 1.0;
  /// w_sig and every w_i start uniformly in the box [−spread, spread]^D, state units, ≥ 0.
  double center_spread = 0.5;
  /// Initial φ_i uniform in [0, 2π) when true; all zero otherwise.
  bool random_phases = true;
};

/// State of the learning dynamics: everything with an update law, plus the last step's signals.
template <int D>
struct LearnerState {
  using Vector = Eigen::Matrix<double, D, 1>;
  PivotNeuronState<D> pivot;
  FrequencyEstimatorState frequency;
  /// φ_i: lift-off phases (eq. 3), rad, in [0, 2π).
  LegVector phases = LegVector::Zero();
  /// w_i: leg RBF centres (eq. 1), one column per leg, state units.
  LegCenters<D> centers = LegCenters<D>::Zero();

  // Signals of the last step (derived, kept for readers and for peak detection).
  /// p_sig = exp(−ψ‖y − w_sig‖²), in (0, 1].
  double pivot_activation = 0.0;
  /// φ̂ of eq. 10, rad, in [0, 2π).
  double phase_estimate = 0.0;
  /// p_i of eq. 2, each in (0, 1].
  LegVector targets = LegVector::Zero();
  /// φ(y; w_i), each in (0, 1].
  LegVector outputs = LegVector::Zero();
  /// Bit i set while leg i's output was rising on the last step (peak detection).
  std::uint8_t rising = 0;
  /// Bit i set while leg i may trigger (cleared by a trigger, set again below trigger_rearm).
  std::uint8_t armed = 0xFF;
  /// The remembered largest leg output of the dominance rule (LearnerParams::dominance_memory),
  /// in [0, 1]; kept only while trigger_dominance and dominance_memory are both on (0 otherwise).
  double remembered_output = 0.0;
  /// Bit i set when leg i's output peaked (above the trigger threshold) one step ago: its
  /// lift-off trigger, reported one step late because a peak is known only once it has passed.
  std::uint8_t triggers = 0;
  /// True on the step a pivot pulse began (eq. 9 fired).
  bool pulse = false;
  /// Time units since each leg's last lift-off trigger (LearnerParams::fallback_lift_off), ≥ 0;
  /// kept only while it is on.
  LegVector since_lift = LegVector::Zero();
  /// Learned periods left during which fallback lift-offs are armed (set to fallback_lift_off by a
  /// re-anchor on a near pass), ≥ 0.
  double fallback_left = 0.0;
  /// Bit i set while leg i's lift-off peak waits for its confirmation (LearnerParams::
  /// trigger_confirm, ConfirmLiftOff in lift_off.hpp); kept only while it is on.
  std::uint8_t pending = 0;
  /// The output at each leg's pending peak, in (0, 1]; 0 where none is pending.
  LegVector pending_peak = LegVector::Zero();
  /// Time units since each leg's pending peak, ≥ 0; 0 where none is pending.
  LegVector since_pending = LegVector::Zero();
};

/// Additive input to the state the learning dynamics see (noise scenarios), state units.
template <int D>
struct ControllerInput {
  Eigen::Matrix<double, D, 1> observation_offset = Eigen::Matrix<double, D, 1>::Zero();
};

/// Parameters of a whole controller.
template <class Cpg>
struct ControllerParams {
  typename Cpg::Params cpg{};
  LearnerParams learner{};
};

/// State of a whole controller: a plain value that can be copied, compared and restored.
template <class Cpg>
struct ControllerState {
  typename Cpg::State cpg{};
  LearnerState<Cpg::kDim> learner{};
  /// Steps taken since the start.
  std::int64_t steps = 0;
};

/// Draws the learner's initial state for `n_legs` legs from `rng` as `init` describes (legs at or
/// past n_legs stay zero). The draws of legs 0..5 do not depend on n_legs.
template <int D>
LearnerState<D> InitialLearnerState(const LearnerInit& init, Rng& rng, int n_legs = kLegs) {
  LearnerState<D> s;
  s.frequency.a = init.a;
  s.pivot.epsilon = init.epsilon;
  for (int k = 0; k < D; ++k) s.pivot.w[k] = rng.Uniform(-init.center_spread, init.center_spread);
  for (int i = 0; i < n_legs && i < kMaxLegs; ++i) {
    for (int k = 0; k < D; ++k) s.centers(k, i) = rng.Uniform(-init.center_spread, init.center_spread);
    s.phases[i] = init.random_phases ? rng.Uniform(0.0, kTwoPi) : 0.0;
  }
  return s;
}

/// One step of the learning dynamics for an observed CPG state y (D = 2 or 4, the CPGs' state
/// dimensions; lib/core/src/learner.cpp). Runs the code path ControllerIsa() names (simd.hpp).
template <int D>
void StepLearner(const LearnerParams& p, LearnerState<D>& s, const Eigen::Matrix<double, D, 1>& y, double dt);

/// One controller step: the CPG advances by dt, then the learner sees its new state y (plus the
/// input's offset).
template <class Cpg>
void StepController(const ControllerParams<Cpg>& p, ControllerState<Cpg>& s, double dt,
                    const ControllerInput<Cpg::kDim>& input = {}) {
  Cpg::Step(p.cpg, s.cpg, dt);
  StepLearner<Cpg::kDim>(p.learner, s.learner, Cpg::Observe(s.cpg) + input.observation_offset, dt);
  ++s.steps;
}

/// Parameters and state of one controller of a fixed CPG type.
template <class Cpg>
struct Controller {
  using CpgType = Cpg;
  static constexpr int kDim = Cpg::kDim;
  ControllerParams<Cpg> params;
  ControllerState<Cpg> state;
  void Step(double dt, const ControllerInput<kDim>& input = {}) { StepController(params, state, dt, input); }
};

/// A controller of any of the three CPG kinds.
using AnyController = std::variant<Controller<Matsuoka>, Controller<VanDerPol>, Controller<CoupledMatsuoka>>;

/// Largest CPG state dimension D among the kinds.
inline constexpr int kMaxCpgDim = 4;
using CpgVector = Eigen::Matrix<double, kMaxCpgDim, 1>;

/// Which kind `c` holds.
CpgKind KindOf(const AnyController& c);

/// Dimension D of the state y that `c`'s RBF neurons see.
int DimensionOf(const AnyController& c);

/// One step of whichever controller `c` holds (StepController of its kind). `observation_offset`
/// (first D entries used) is added to the state the learner sees. Not named `Step`: inside a class
/// with a Step member (a backend, a binding) an unqualified call would find the member instead.
void StepController(AnyController& c, double dt, const CpgVector& observation_offset = CpgVector::Zero());

/// A copy of the quantities every controller has, padded to kMaxCpgDim (entries ≥ D are 0).
struct ControllerSnapshot {
  CpgKind kind = CpgKind::kMatsuoka;
  int dim = 0;
  std::int64_t steps = 0;
  CpgVector y = CpgVector::Zero();
  CpgVector pivot_center = CpgVector::Zero();
  Eigen::Matrix<double, kMaxCpgDim, kMaxLegs> centers = Eigen::Matrix<double, kMaxCpgDim, kMaxLegs>::Zero();
  double epsilon = 0.0, s = 0.0, a = 0.0, pivot_activation = 0.0, phase_estimate = 0.0;
  long pulses = 0;
  bool pulse = false;
  LegVector phases = LegVector::Zero(), targets = LegVector::Zero(), outputs = LegVector::Zero();
  std::uint8_t triggers = 0;
  /// The pattern's leg count and the legs it uses (GaitPattern::n_legs, active).
  int n_legs = kLegs;
  LegMask active = AllLegs(kLegs);
};
ControllerSnapshot Snapshot(const AnyController& c);

/// Every tunable of a controller, by kind. Build one with MakeConfig (a named preset).
struct ControllerConfig {
  LearnerParams learner;
  LearnerInit init;
  MatsuokaParams matsuoka;
  VanDerPolParams vdp;
  CoupledMatsuokaParams coupled;
};

/// The configuration of `preset` for `kind` and `gait`: every registered parameter
/// (parameters.hpp) set from the preset's column of the registry, eq. 3's form the preset's
/// (OrderingForm::kPaper for Preset::kPaper, kSine otherwise), and the initial spread of the
/// centres the CPG's (0.5 for Matsuoka and the network, 1 for Van der Pol). The member
/// initialisers of the Params structs are not a preset: LearnerParams{} holds the paper's κ but the
/// project's σ2 and eq. 3 form; start from MakeConfig.
ControllerConfig MakeConfig(CpgKind kind, Gait gait, Preset preset);
/// The same with any pattern (N legs, a duty factor, a leg mask: gait_pattern.hpp).
ControllerConfig MakeConfig(CpgKind kind, const GaitPattern& pattern, Preset preset);

/// A controller of `kind` with its learner drawn from `seed`.
AnyController MakeController(CpgKind kind, const ControllerConfig& config, std::uint64_t seed);

/// Switches `c` to another CPG kind mid-run, keeping the learned state. Matsuoka ↔ coupled
/// Matsuoka keeps oscillator 0's state (the others start from it, as if just coupled). Returns
/// false, leaving `c` unchanged, when the state dimensions differ.
bool SwitchCpg(AnyController& c, CpgKind to, const ControllerConfig& config);

/// Mutable access to the learner parameters of whatever `c` holds.
LearnerParams& LearnerParamsOf(AnyController& c);
const LearnerParams& LearnerParamsOf(const AnyController& c);

/// Sets a registered parameter (parameters.hpp; e.g. "zeta", "tau1", "coupling", "kappa", "psi").
/// Returns false, leaving `c` unchanged, for a name `c`'s kind does not have or a value outside
/// its range; ParameterProblem(KindOf(c), name, value) gives the message. `ParameterNames` lists
/// the valid names for a kind.
bool SetParameter(AnyController& c, std::string_view name, double value);
/// The value of a registered parameter, or std::nullopt for a name `c`'s kind does not have.
std::optional<double> GetParameter(const AnyController& c, std::string_view name);

/// Adds `delta` (first D entries) to the CPG state y (a kick); for the coupled network to
/// oscillator 0.
void KickCpg(AnyController& c, const CpgVector& delta);

/// A random start of the CPG: kicks `c`'s CPG state (KickCpg) by an offset uniform in
/// [−half_width, half_width] in each of its D components, drawn from a stream of its own derived
/// from `seed` (the seed with a fixed constant xor-ed in), so the same seed still draws the same
/// learner start in MakeController. The robustness suite's `random_cpg_state` and `gaitgen learn
/// --random-cpg-state` both call this, so one failing start of the suite reproduces from the
/// command line. half_width ≥ 0, state units; 0 leaves the state as it is.
void RandomizeCpgState(AnyController& c, double half_width, std::uint64_t seed);

/// Replaces the gait pattern (Δφ switch); phases keep their values and re-order from there.
/// Keeps the robot's leg count and leg mask: the new pattern is MaskGaitPattern of the named gait
/// on the pattern's n_legs (a gait the leg count has no name for leaves `c` unchanged and returns
/// false; every six-leg name exists for six legs).
bool SetGait(AnyController& c, Gait gait);

/// Tells the controller which legs carry load: bit i set = leg i takes part (the indices of the
/// suite's `disable_leg` and of LegVector). The gait pattern becomes
/// MaskGaitPattern(current pattern, active) — the subset's gait, by the rule in gait_pattern.hpp —
/// and the phases keep their values and re-order from there under eq. 3 (no reset, no jump: the
/// relations change, the state does not). From the next step on, legs outside `active` never
/// trigger (their trigger bits are 0) and take part in no relation. SetLegMask(c, AllLegs(n_legs))
/// returns to the intact pattern (the duty factor the robot started with). Bits at or above the
/// pattern's n_legs are ignored. Not a per-step call, but allocation-free.
void SetLegMask(AnyController& c, LegMask active);
/// The legs `c`'s pattern uses (GaitPattern::active).
LegMask LegMaskOf(const AnyController& c);
/// The number of legs `c` drives (GaitPattern::n_legs).
int LegCountOf(const AnyController& c);

}  // namespace gaitgen
