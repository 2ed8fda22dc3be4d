#pragma once
/// \file pivot_neuron.hpp
/// The pivot RBF neuron with dynamic neighbourhood radius, eqs. 4–7.

#include <cmath>
#include <Eigen/Core>

#include "gaitgen/core/frequency_estimator.hpp"
#include "gaitgen/core/simd.hpp"

namespace gaitgen {

/// Parameters of the pivot neuron (no update law).
struct PivotNeuronParams {
  /// σ1: contraction gain of ε (eq. 7), state units/time (γ is ε's rate), > 0. Paper: 80.
  double sigma1 = 80.0;
  /// σ2: expansion gain of ε (eq. 7), 1/(state · time) (γ = σ2 ε²), > 0. Paper: 2; plain and robust
  /// 0.2 (docs/choices.md, "σ2 = 0.2 instead of 2").
  double sigma2 = 0.2;
  /// Lower bound on ε, state units, > 0. Not in the paper: ε contracts while y passes within ε/2
  /// and Euler steps can push it to 0 or below, after which eq. 6 divides by zero. The floor is
  /// far below any limit cycle's scale and never binds on a converged run.
  double epsilon_min = 1e-6;
  /// Re-anchoring the pivot when its pulses stop, in learned periods 1/a, ≥ 0; 0 = off (the
  /// paper's eqs. 4–7 alone). Not in the paper. When s has descended to 1 − reanchor_periods, no
  /// pulse has come for that many periods at the learned rate: w_sig sits where the state no
  /// longer passes (issue 10: Van der Pol ζ 3 → 1, the ζ = 1 cycle misses the pivot left on the
  /// ζ = 3 cycle). Eqs. 4–5 attract w_sig only while the state is within ε, and ε, converged to
  /// ≈ 0.01 and growing as σ2 ε² (eq. 7), needs thousands of time units to reach the new cycle:
  /// it cannot recover by itself. The pivot then re-anchors on the current state (ReanchorPivot),
  /// waiting twice as long after each re-anchor that no pulse followed.
  /// Robust preset 1.5: a period up to 1.5 times the learned one (ζ 1 → 3 is 1.36, τ × 1/0.7
  /// 1.43) does not fire it. It was 2 before period_jump (FrequencyEstimatorParams): the first
  /// interval after a re-anchor now sets a within a pulse, so waiting less for a stranded pivot
  /// pays: Van der Pol ζ 3 → 1 median 5.0 → 4.0 periods, the kick 3.7 (nightly.yaml, robust goal rows).
  /// Alone (without period_jump) 1.5 leaves ζ 3 → 1 at 7.0.
  double reanchor_periods = 0.0;
  /// Where a re-anchor puts the pivot, in (0, 1) as a level of p_sig, or 0 = off (on the current
  /// state). Not in the paper. With it on, the pivot remembers its latest *near pass* since the
  /// last pulse: a local maximum of p_sig of at least this level that did not reach the pulse
  /// threshold θ, the state there and s there. A re-anchor (reanchor_periods) with a near pass on
  /// record puts w_sig on that state and sets s as if a pulse had started there
  /// (s = 1 − a·(time since the near pass)); without one it re-anchors on the current state as
  /// before. The wait before a re-anchor is unchanged, and a re-anchor on a near pass does not
  /// double it (the back-off is for a pivot that is not lost but late; a late pivot has no near
  /// pass: p_sig rises monotonically into its pulse). Why: after Van der Pol ζ 3 → 1 the new cycle
  /// passes the stranded pivot at 0.37–0.38 state units (p_sig 0.86–0.87 at ψ = 1, just below
  /// θ = 0.9) about one new period before the re-anchor fires (seeds 3, 4, 9 and 10 of the world
  /// scenario); re-anchored on the state at the re-anchor instead, the first pulse comes one new
  /// period after it, and until then `a` is the ζ = 3 one, which times the world's swings 36% too
  /// long (NearPassReanchor.*). On the near pass the first pulse comes one new period after the
  /// near pass, up to a period sooner, and period_jump sets `a` from it. 0.5: the RBF's
  /// half-height (the state within the pulse's half-width √(ln 2/ψ)); the near passes measured
  /// were 0.86–0.87, and a pass farther than that is not near enough for the next pass to pulse.
  /// Robust preset 0.5, default and paper 0.
  double reanchor_near_pass = 0.0;
};

/// State of the pivot neuron: the learned centre and radius (both have update laws).
template <int D>
struct PivotNeuronState {
  using Vector = Eigen::Matrix<double, D, 1>;
  /// w_sig: pivot centre in CPG state space (eq. 4), state units.
  Vector w = Vector::Zero();
  /// ε: neighbourhood radius (eq. 6), state units, > 0.
  double epsilon = 1.0;
  /// The latest near pass since the last pulse (PivotNeuronParams::reanchor_near_pass): the
  /// state there, state units, and s there; valid while `near_pass` is set. Kept only while
  /// re-anchoring and reanchor_near_pass are both on.
  Vector near_w = Vector::Zero();
  double near_s = 0.0;
  bool near_pass = false;
  /// Whether p_sig rose on the last step (for the local maxima of p_sig).
  bool rising = false;
  /// Set on the step the pivot re-anchored on a near pass, clear otherwise (read by
  /// LearnerParams::fallback_lift_off).
  bool reanchored_on_near_pass = false;
};

/// clip(x) = min(1, max(0, x)), §4.2; T: `double` or a simd::Vec.
template <class T = double>
GAITGEN_SIMD_INLINE T Clip01(T x) {
  const T lower = simd::Larger<T>(simd::Splat<T>(0.0), x);  // x < 0 ? 0 : x
  return simd::Smaller<T>(simd::Splat<T>(1.0), lower);      // lower > 1 ? 1 : lower
}

/// ‖x‖² of D components in a fixed order: pairs (0, 2) and (1, 3) first, then the pair sums, as
/// Eigen's vectorised squaredNorm of a 4-vector adds them (so a single controller on the generic
/// path keeps the bits it had when it called Eigen); D = 2: x0² + x1². T: `double` or a simd::Vec.
template <class T, int D>
GAITGEN_SIMD_INLINE T SquaredNorm(const std::array<T, D>& x) {
  static_assert(D == 2 || D == 4, "the CPGs' state dimensions");
  if constexpr (D == 2) return x[0] * x[0] + x[1] * x[1];
  else return (x[0] * x[0] + x[2] * x[2]) + (x[1] * x[1] + x[3] * x[3]);
}

/// One explicit Euler step of eqs. 4–7 for the observed CPG state y, in place:
///   eqs. 4–5: ẇ_sig = (1 − d²/ε²)(y − w_sig) while d = ‖y − w_sig‖ < ε, else 0;
///   eqs. 6–7: ε̇ = γ (clip(d/ε) − ½)³ with γ = σ1 when clip(d/ε) < ½ (contract fast), σ2 ε²
///   otherwise (expand slowly); ε then floored at epsilon_min.
/// The one pivot law: StepPivotNeuron (a single controller) and the batch call it. T: `double` or a
/// simd::Vec (one controller per lane); `w` (w_sig) and `y` hold D components of type T (an Eigen
/// vector or a std::array), state units; ε state units; dt time units. Returns d² = ‖y − w_sig‖²
/// before the step, state units² (p_sig = exp(−ψ d²) is computed from it: PivotActivation).
template <class T, int D, class W, class Y>
GAITGEN_SIMD_INLINE T PivotNeuronEuler(const PivotNeuronParams& p, W& w, T& epsilon, const Y& y, double dt) {
  std::array<T, D> diff;
  for (int k = 0; k < D; ++k) diff[k] = T(y[k]) - T(w[k]);
  const T d2 = SquaredNorm<T, D>(diff);
  const T eps = epsilon;
  const T eps2 = eps * eps;
  // One division, shared by d/ε and d²/ε².
  const T inv_eps = 1.0 / eps;
  const T r = Clip01<T>(simd::Sqrt<T>(d2) * inv_eps);
  // Eqs. 4–5: attraction inside the ε-neighbourhood, weighted by 1 − d²/ε².
  const auto inside = d2 < eps2;
  const T pull = dt * (1.0 - d2 * inv_eps * inv_eps);
  for (int k = 0; k < D; ++k) w[k] = simd::Select<T>(inside, T(w[k]) + pull * diff[k], T(w[k]));
  // Eqs. 6–7: contract fast when y is within ε/2, expand slowly (∝ ε²) otherwise.
  const T gamma = simd::Select<T>(r < 0.5, simd::Splat<T>(p.sigma1), p.sigma2 * eps2);
  const T x = r - 0.5;
  const T eps_next = eps + dt * x * x * x * gamma;
  epsilon = simd::Larger<T>(simd::Splat<T>(p.epsilon_min), eps_next);  // eps_next < ε_min ? ε_min : eps_next
  return d2;
}

/// One Euler step of eqs. 4–7 for CPG state y (PivotNeuronEuler). Returns ‖y − w_sig‖² before the
/// step (the squared distance the pivot activation p_sig = exp(−ψ‖y − w_sig‖²) is computed from).
template <int D>
inline __attribute__((always_inline)) double StepPivotNeuron(const PivotNeuronParams& p, PivotNeuronState<D>& s,
                                                             const Eigen::Matrix<double, D, 1>& y, double dt) {
  return PivotNeuronEuler<double, D>(p, s.w, s.epsilon, y, dt);
}

/// p_sig = exp(−ψ d²) of §4.2 (and every leg output φ(y; w_i), §3), in (0, 1]: the RBF of the
/// squared state distance d² (state units², ≥ 0), ψ in 1/state². T: `double` or a simd::Vec.
template <class T>
GAITGEN_SIMD_INLINE T RbfActivation(double psi, T d2) {
  return simd::ExpUpTo709<T>(-psi * d2);  // argument ≤ 0
}

/// Whether the pivot is lost: s has descended below 1 − reanchor_periods·backoff, no pulse for
/// that many learned periods (PivotNeuronParams::reanchor_periods > 0, the caller checks). The one
/// test of ReanchorLostPivot, ReanchorOnNearPass and the batch. T: `double` or a simd::Vec.
template <class T>
GAITGEN_SIMD_INLINE simd::MaskOf<T> PivotLost(const PivotNeuronParams& p, T s, T backoff) {
  return s < 1.0 - p.reanchor_periods * backoff;
}

/// Re-anchoring a pivot whose pulses have stopped (PivotNeuronParams::reanchor_periods) on the
/// current state y: w_sig = y, and the frequency estimator counts this as the start of a pulse
/// (s = 1, in a pulse until p_sig falls below the release) without updating a, because the
/// interval since the last pulse measured a lost pivot, not the period. ε keeps its value: the
/// state returns to within a pulse's reach of w_sig one period later if y was on the cycle.
/// Each re-anchor that no pulse follows doubles the wait for the next (reanchor_backoff): when
/// `a` is too large (s falls fast), the pivot is not lost but the pulse is only later than `a`
/// says, and the doubled wait lets it arrive (a 4× overestimate after the first pulse of a Van der
/// Pol start otherwise re-anchored the pivot every half period, forever).
/// Where s has descended below 1 − reanchor_periods·backoff (no pulse for that many learned
/// periods; PivotNeuronParams::reanchor_periods > 0, the caller checks): w_sig = y, s = 1, in a
/// pulse, the back-off doubled. The one re-anchoring law: ReanchorPivot and the batch call it. T: `double` or a simd::Vec; w, y
/// state units, s and backoff dimensionless. Returns where it re-anchored (the caller counts it and
/// reports no pulse there).
template <class T, int D, class W, class Y>
GAITGEN_SIMD_INLINE simd::MaskOf<T> ReanchorLostPivot(const PivotNeuronParams& p, W& w, T& s, simd::MaskOf<T>& in_pulse,
                                                      T& backoff, const Y& y) {
  const simd::MaskOf<T> lost = PivotLost<T>(p, s, backoff);
  for (int k = 0; k < D; ++k) w[k] = simd::Select<T>(lost, T(y[k]), T(w[k]));
  s = simd::Select<T>(lost, simd::Splat<T>(1.0), s);
  in_pulse = simd::Or<T>(in_pulse, lost);
  backoff = simd::Select<T>(lost, 2.0 * backoff, backoff);
  return lost;
}

/// The near-pass record of PivotNeuronParams::reanchor_near_pass for one step, in place: a pulse
/// (`pulse`: one rose this step) clears the record; a local maximum of p_sig at or above the level
/// outside a pulse (`in_pulse` as the frequency estimator left it this step) replaces it with this
/// step's state y and s (one step past the maximum); `rising` (p_sig rose on the last step) then
/// becomes whether it rose on this one. `previous_p_sig`, `p_sig`: the last step's and this step's
/// pivot activation. The one near-pass law, in three parts (NearPassRecorded, KeepNearPass,
/// NearPassFlags), so that the batch can skip the second where no controller of a vector records
/// (the record's state then stays in memory untouched); ReanchorOnNearPass (a single controller)
/// and the batch call them. T: `double` or a simd::Vec (one controller per lane); y and `near_w` D
/// components, state units; s and `near_s` dimensionless.
template <class T>
GAITGEN_SIMD_INLINE simd::MaskOf<T> NearPassRecorded(const PivotNeuronParams& p, simd::MaskOf<T> rising, simd::MaskOf<T> in_pulse,
                                                     T previous_p_sig, T p_sig) {
  const simd::MaskOf<T> peaked = simd::And<T>(rising, p_sig < previous_p_sig);
  return simd::AndNot<T>(simd::And<T>(peaked, previous_p_sig >= p.reanchor_near_pass), in_pulse);
}
/// The record's state where `record` (NearPassRecorded): y and s.
template <class T, int D, class NW, class Y>
GAITGEN_SIMD_INLINE void KeepNearPass(simd::MaskOf<T> record, NW& near_w, T& near_s, const Y& y, T s) {
  for (int k = 0; k < D; ++k) near_w[k] = simd::Select<T>(record, T(y[k]), T(near_w[k]));
  near_s = simd::Select<T>(record, s, near_s);
}
/// Whether a near pass is on record, and whether p_sig rose, after this step's `record`.
template <class T>
GAITGEN_SIMD_INLINE void NearPassFlags(simd::MaskOf<T> record, simd::MaskOf<T>& near_pass, simd::MaskOf<T>& rising,
                                       simd::MaskOf<T> pulse, T previous_p_sig, T p_sig) {
  near_pass = simd::Or<T>(simd::AndNot<T>(near_pass, pulse), record);
  rising = p_sig > previous_p_sig;
}
template <class T, int D, class NW, class Y>
GAITGEN_SIMD_INLINE void RecordNearPass(const PivotNeuronParams& p, NW& near_w, T& near_s, simd::MaskOf<T>& near_pass,
                                        simd::MaskOf<T>& rising, const Y& y, T s, simd::MaskOf<T> in_pulse, T previous_p_sig,
                                        T p_sig, simd::MaskOf<T> pulse) {
  const simd::MaskOf<T> record = NearPassRecorded<T>(p, rising, in_pulse, previous_p_sig, p_sig);
  KeepNearPass<T, D>(record, near_w, near_s, y, s);
  NearPassFlags<T>(record, near_pass, rising, pulse, previous_p_sig, p_sig);
}

/// The re-anchor on the near pass on record (PivotNeuronParams::reanchor_near_pass), where
/// `where` (a lost pivot with a near pass on record; the caller decides): w_sig = the near pass's
/// state, s = 1 + s − s_near (a pulse started at the near pass; the back-off kept), the record
/// cleared. The one law of that move: ReanchorOnNearPass and the batch call it. T: `double` or a
/// simd::Vec; w and `near_w` state units, s and `near_s` dimensionless.
template <class T, int D, class W, class NW>
GAITGEN_SIMD_INLINE void MoveToNearPass(simd::MaskOf<T> where, W& w, T& s, simd::MaskOf<T>& near_pass, const NW& near_w,
                                        T near_s) {
  for (int k = 0; k < D; ++k) w[k] = simd::Select<T>(where, T(near_w[k]), T(w[k]));
  s = simd::Select<T>(where, 1.0 + s - near_s, s);
  near_pass = simd::AndNot<T>(near_pass, where);
}

/// The near-pass record and re-anchor of PivotNeuronParams::reanchor_near_pass on a single
/// controller (RecordNearPass, then MoveToNearPass where the pivot is lost, PivotLost, with a
/// near pass on record). Returns whether it re-anchored.
template <int D>
inline bool ReanchorOnNearPass(const PivotNeuronParams& p, PivotNeuronState<D>& pivot, FrequencyEstimatorState& frequency,
                               const Eigen::Matrix<double, D, 1>& y, double previous_p_sig, double p_sig, bool pulse) {
  RecordNearPass<double, D>(p, pivot.near_w, pivot.near_s, pivot.near_pass, pivot.rising, y, frequency.s, frequency.in_pulse,
                            previous_p_sig, p_sig, pulse);
  if (!pivot.near_pass || !PivotLost<double>(p, frequency.s, frequency.reanchor_backoff)) return false;
  MoveToNearPass<double, D>(true, pivot.w, frequency.s, pivot.near_pass, pivot.near_w, pivot.near_s);
  return true;
}

/// ReanchorLostPivot on a single controller's states when re-anchoring is on, on the latest near
/// pass where reanchor_near_pass is on and one is on record (ReanchorOnNearPass); counts the
/// re-anchor (and, where reanchor_near_pass is on, records in `reanchored_on_near_pass` whether
/// this step re-anchored on a near pass). `previous_p_sig`, `p_sig`: the last step's and this
/// step's pivot activation; `pulse`: a pulse rose this step. Returns whether it re-anchored.
template <int D>
inline bool ReanchorPivot(const PivotNeuronParams& p, PivotNeuronState<D>& pivot, FrequencyEstimatorState& frequency,
                          const Eigen::Matrix<double, D, 1>& y, double previous_p_sig, double p_sig, bool pulse) {
  if (!(p.reanchor_periods > 0.0)) return false;
  if (p.reanchor_near_pass > 0.0) {
    pivot.reanchored_on_near_pass = ReanchorOnNearPass(p, pivot, frequency, y, previous_p_sig, p_sig, pulse);
    if (pivot.reanchored_on_near_pass) {
      frequency.reanchors += 1;
      return true;
    }
  }
  const bool lost = ReanchorLostPivot<double, D>(p, pivot.w, frequency.s, frequency.in_pulse, frequency.reanchor_backoff, y);
  frequency.reanchors += lost ? 1 : 0;
  return lost;
}

}  // namespace gaitgen
