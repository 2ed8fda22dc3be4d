#pragma once
/// \file frequency_estimator.hpp
/// Frequency learning from the pivot pulses (eqs. 8–9) and the phase estimate (eq. 10).

#include <limits>

#include "gaitgen/core/circle.hpp"
#include "gaitgen/core/simd.hpp"

namespace gaitgen {

/// How eq. 8's reset branch (ṡ = (1 − s)ξ while p_sig ≈ 1) is applied.
enum class ResetMode {
  /// On every step with p_sig ≈ 1, as printed. s then rests at 1 for the whole pulse, so `a`
  /// settles at 1/(T − pulse width) rather than 1/T.
  kLevel,
  /// Only on the rising edge of the pulse, like eq. 9's slope update. s descends through the
  /// pulse, so `a` settles at 1/T. Default (docs/choices.md, "When eq. 8 resets s").
  kEdge,
};

/// Parameters of the frequency estimator (no update law).
struct FrequencyEstimatorParams {
  /// κ: slope learning rate (eq. 9), 1/time (the unit of a; s is dimensionless), > 0, κ·T < 2 for
  /// stability, < 1 for no overshoot. Paper: 0.02; plain and robust 0.05 (docs/choices.md).
  double kappa = 0.02;
  /// ξ: reset rate of s (eq. 8), 1/time, > 0. Not given by the paper ("large enough"). 100 with
  /// dt = 0.01 makes ξ·dt = 1, so one Euler step resets s exactly to 1; ξ·dt > 1 overshoots past 1
  /// and ξ·dt > 2 diverges.
  double xi = 100.0;
  /// Threshold θ for "p_sig ≈ 1" (eqs. 8–9), in (0, 1). Not given by the paper; docs/choices.md.
  double pulse_threshold = 0.9;
  /// A pulse ends only when p_sig falls below this, in (0, θ]: hysteresis, so noise on the state
  /// that makes p_sig flicker around θ does not count as several pulses. θ itself = no hysteresis.
  double pulse_release = 0.5;
  /// How the reset of eq. 8 is applied.
  ResetMode reset = ResetMode::kEdge;
  /// g: eq. 9 with a rate proportional to the learned frequency, dimensionless, in [0, 1]; 0 = off
  /// (eq. 9 as printed, rate κ). Not in the paper. While g·a > κ, eq. 9 becomes
  /// a ← a·(1 + g·s(t−)) for s(t−) ≥ 0 and a ← a/(1 − g·s(t−)) for s(t−) < 0 (the same slope
  /// g·a at s = 0; g = 1 and s < 0 give exactly a ← 1/T, since 1 − s(t−) = aT); otherwise the
  /// printed a ← a + κ s(t−). Why: the error of a shrinks by 1 − κT per period (docs/choices.md,
  /// κ), so a fixed κ is slow for a short period: Matsuoka (T = 2.2, κ = 0.05) keeps 89% of its
  /// error each period and needs ≈ 25 periods to re-learn a after τ × 0.7 (issue 10). Here the
  /// error shrinks by about 1 − g per period whatever the period, a stays positive however late
  /// a pulse comes, and κ still moves a while it is small or negative (it starts at −0.4).
  double kappa_relative = 0.0;
  /// J: eq. 9 jumps to the measured period when the pulse interval is far from the learned one,
  /// dimensionless, in [0, 1); 0 = off. Not in the paper; acts only with kappa_relative on and in
  /// its regime (g·a > κ). At a pulse, s(t−) = 1 − a·T_pulse, where T_pulse is the interval since
  /// the last pulse (or re-anchor): s(t−) is the relative error of a·T_pulse, and a/(1 − s(t−)) is
  /// exactly 1/T_pulse. Where |s(t−)| > J, a ← 1/T_pulse at once; otherwise the relative law above.
  /// Why: after an event that changes the period by 25–35% (τ × 0.7, Van der Pol ζ 3 ↔ 1) the
  /// relative law shrinks the error by 1 − g = 0.4 per period, so a is within 1% only after about
  /// five pulses, and while a is wrong so is φ̂ (eq. 10), so the centres learn the states of
  /// wrong phases and must learn again (issue 10: the medians 5.6, 7.0 and 5.5 periods of those
  /// three events; FrequencyLag.*). An interval that far from 1/a is a change of rhythm, not
  /// jitter, which the relative law keeps filtering below J. A single odd interval (a kick) makes
  /// a jump wrong for one period and the next interval jumps it back. 0.05: the switch to the
  /// coupled network changes the period by 10% (2.22 → 2.44), which J = 0.1 does not see (its
  /// median 4.7 periods against 2.7 at 0.05, nightly.yaml goal rows); and the first interval after a
  /// re-anchor is a few percent short (the rising edge comes where the state enters the pulse's
  /// reach of w_sig, not at w_sig), which J = 0.05 corrects at the next pulse. Noise σ = 0.02
  /// still holds the gait in 50 of 50 runs at 0.05 (median 1.5 periods, as without).
  double period_jump = 0.0;
  /// D: eq. 9 follows a drifting rhythm, dimensionless, in [0, 1); 0 = off. Not in the paper;
  /// acts only with kappa_relative on and in its regime (g·a > κ). Where this pulse's s(t−) and
  /// the previous pulse's both exceed D in size and have the same sign (two intervals in a row
  /// longer, or two shorter, than 1/a by more than D), a ← 1/T_pulse as period_jump does; otherwise
  /// the laws above. Why: after β2 2.0 → 2.5 on oscillator 0 of the coupled network, the ring of
  /// five takes about three periods to find its common rhythm; the pulse intervals run 2.37, 2.41,
  /// 2.43, 2.44 time units, each within J of the learned 1/a, so the relative law filters each
  /// one and `a` trails the drift: 1.9%, 1.4%, 0.9% off even the interval just measured, and
  /// 3.2%, 2.2%, 1.1% off the CPG's period at the checks (issue 10: median 5.2 periods against
  /// the goal's 5; PeriodDrift.*). Jitter of the pulse times (noise) makes successive
  /// intervals err in opposite directions (a late pulse lengthens one interval and shortens the
  /// next), a drift in the same one, so the sign test tells them apart. 0.01: the suite's
  /// frequency tolerance; an interval within it is not worth following.
  double period_drift = 0.0;
};

/// State of the frequency estimator.
struct FrequencyEstimatorState {
  /// s: descending variable (eq. 8), dimensionless; in [0, 1] once converged.
  double s = 1.0;
  /// a: slope of s, the learned CPG frequency (eq. 9), 1/time. Paper initial value: −0.4.
  double a = -0.4;
  /// Whether a pulse is under way: set when p_sig reaches θ, cleared when it falls below the release.
  bool in_pulse = false;
  /// Number of pivot pulses seen (rising edges), for diagnostics.
  long pulses = 0;
  /// Number of times the pivot was re-anchored (ReanchorPivot), for diagnostics.
  long reanchors = 0;
  /// The pivot re-anchors once s < 1 − reanchor_periods·backoff (PivotNeuronParams::
  /// reanchor_periods): 1 after a pulse, doubled by each re-anchor that no pulse followed.
  double reanchor_backoff = 1.0;
  /// s(t−) at the last pulse (FrequencyEstimatorParams::period_drift), dimensionless; 0 before
  /// the first.
  double last_s_minus = 0.0;
};

/// Eq. 9's update of a from s(t−) at a pulse: a + κ s(t−), or, while g·a > κ
/// (FrequencyEstimatorParams::kappa_relative = g > 0), a·(1 + g s(t−)) for s(t−) ≥ 0 and
/// a/(1 − g s(t−)) for s(t−) < 0, and a/(1 − s(t−)) = 1/T_pulse where |s(t−)| > J
/// (period_jump > 0), or where s(t−) and the previous pulse's `s_previous` both exceed D in size
/// with the same sign (period_drift > 0). The one slope law: the scalar estimator and the batch
/// call it. T: `double` or a simd::Vec (one controller per lane); a in 1/time, s(t−) and
/// `s_previous` dimensionless; returns the new a, 1/time.
template <class T = double>
GAITGEN_SIMD_INLINE T LearnedSlope(const FrequencyEstimatorParams& p, T a, T s_minus, T s_previous) {
  const T additive = a + p.kappa * s_minus;
  const double g = p.kappa_relative;
  if (g == 0.0) return additive;
  const T gs = g * s_minus;
  const auto grows = gs >= 0.0;
  // One division for both laws: the relative law is a·(1 + g s(t−)) / 1 where g s(t−) ≥ 0 (so
  // those lanes never divide by ≤ 0) and a / (1 − g s(t−)) elsewhere; the jump a / (1 − s(t−)).
  // With a > 0 (the lanes that use the result: g·a > κ > 0) and an interval of at least one step,
  // s(t−) = 1 − a·T_pulse < 1, so 1 − s(t−) > 0. period_jump = 0 never jumps.
  const double jump_at = p.period_jump > 0.0 ? p.period_jump : std::numeric_limits<double>::infinity();
  auto jump = simd::Or<T>(s_minus > jump_at, s_minus < -jump_at);
  if (p.period_drift > 0.0) {
    // Same sign and both beyond D: s(t−)·s_previous > 0 with each of |·| > D.
    const double d = p.period_drift;
    const auto longer = simd::And<T>(s_minus < -d, s_previous < -d);
    const auto shorter = simd::And<T>(s_minus > d, s_previous > d);
    jump = simd::Or<T>(jump, simd::Or<T>(longer, shorter));
  }
  const T numerator = simd::Select<T>(simd::AndNot<T>(grows, jump), a * (1.0 + gs), a);
  const T divisor = simd::Select<T>(jump, 1.0 - s_minus, 1.0 - simd::Select<T>(grows, simd::Splat<T>(0.0), gs));
  return simd::Select<T>(g * a > p.kappa, numerator / divisor, additive);
}
/// LearnedSlope without a previous pulse's s(t−) (period_drift never acts).
template <class T = double>
GAITGEN_SIMD_INLINE T LearnedSlope(const FrequencyEstimatorParams& p, T a, T s_minus) {
  return LearnedSlope<T>(p, a, s_minus, simd::Splat<T>(0.0));
}

/// Where a pulse rises this step: p_sig at or above the pulse threshold outside a pulse. The
/// first line of FrequencyEstimatorEuler, by itself for the batch, which reads some state only
/// where a pulse rises. T: `double` or a simd::Vec.
template <class T>
GAITGEN_SIMD_INLINE simd::MaskOf<T> PulseRises(const FrequencyEstimatorParams& p, simd::MaskOf<T> in_pulse, T p_sig) {
  return simd::AndNot<T>(p_sig >= p.pulse_threshold, in_pulse);
}

/// One step of eqs. 8–9 with the pivot activation p_sig ∈ [0, 1], in place:
///   eq. 8: ṡ = (1 − s)ξ while p_sig ≈ 1 (a pulse: p_sig ≥ θ, held until below the release
///   level), ṡ = −a otherwise; under ResetMode::kEdge the reset applies on the pulse's rising edge
///   only, after this step's descent;
///   eq. 9: on the rising edge, a ← LearnedSlope(a, s(t−)).
/// The one frequency law: StepFrequencyEstimator and the batch call it. T: `double` or a simd::Vec
/// (one controller per lane); s dimensionless, a in 1/time, `in_pulse` the pulse flag (a mask),
/// `backoff` the re-anchoring back-off (reset to 1 by a pulse), `last_s_minus` s(t−) at the last
/// pulse (read and written only with period_drift on), dt time units. Returns where a pulse rose
/// (the caller counts pulses).
template <class T>
GAITGEN_SIMD_INLINE simd::MaskOf<T> FrequencyEstimatorEuler(const FrequencyEstimatorParams& p, T& s, T& a,
                                                            simd::MaskOf<T>& in_pulse, T& backoff, T& last_s_minus, T p_sig,
                                                            double dt) {
  const simd::MaskOf<T> rising = PulseRises<T>(p, in_pulse, p_sig);
  in_pulse = simd::Or<T>(rising, simd::AndNot<T>(in_pulse, p_sig < p.pulse_release));
  backoff = simd::Select<T>(rising, simd::Splat<T>(1.0), backoff);
  if (p.reset == ResetMode::kEdge) {
    // s(t−): s descended through this step up to the pulse; eq. 9 reads it, then eq. 8 resets.
    // Reading the value before this step's descent instead would bias a by one step per period.
    const T s_minus = s - dt * a;
    // A single controller updates a only at a pulse (a branch taken once per period); lanes select.
    if constexpr (simd::kIsScalar<T>) {
      if (rising) {
        a = LearnedSlope<T>(p, a, s_minus, last_s_minus);
        if (p.period_drift > 0.0) last_s_minus = s_minus;
      }
    } else if (simd::AnyLane<T>(rising)) {
      // A vector where no lane's pulse rises (nearly every step) keeps a and s(t−), as every
      // lane's select would, without evaluating eq. 9 (a division).
      a = simd::Select<T>(rising, LearnedSlope<T>(p, a, s_minus, last_s_minus), a);
      if (p.period_drift > 0.0) last_s_minus = simd::Select<T>(rising, s_minus, last_s_minus);
    }
    s = simd::Select<T>(rising, s_minus + dt * (1.0 - s_minus) * p.xi, s_minus);
  } else {
    // As printed: eq. 9 on the rising edge with the previous value, eq. 8 branch by branch.
    a = simd::Select<T>(rising, LearnedSlope<T>(p, a, s, last_s_minus), a);
    if (p.period_drift > 0.0) last_s_minus = simd::Select<T>(rising, s, last_s_minus);
    s = simd::Select<T>(in_pulse, s + dt * (1.0 - s) * p.xi, s - dt * a);
  }
  return rising;
}

/// One step of eqs. 8–9 (FrequencyEstimatorEuler) with pivot activation p_sig ∈ [0, 1]. Returns
/// true on a pulse's rising edge (the step at which eq. 9 updates a).
inline bool StepFrequencyEstimator(const FrequencyEstimatorParams& p, FrequencyEstimatorState& s, double p_sig, double dt) {
  const bool rising = FrequencyEstimatorEuler<double>(p, s.s, s.a, s.in_pulse, s.reanchor_backoff, s.last_s_minus, p_sig, dt);
  s.pulses += rising ? 1 : 0;
  return rising;
}

/// φ̂ = 2π(1 − s) of eq. 10, wrapped into [0, 2π): when a is still too small, s falls below 0 or
/// rises above 1 and the estimate wraps around the circle instead of leaving it. The one phase
/// estimate: T `double` (circle.hpp's exact wrap) or a simd::Vec (simd::WrapTwoPi); rad.
template <class T>
GAITGEN_SIMD_INLINE T PhaseEstimate(T s) {
  return simd::WrapTwoPi<T>(kTwoPi * (1.0 - s));
}
inline double EstimatedPhase(const FrequencyEstimatorState& s) { return PhaseEstimate<double>(s.s); }

}  // namespace gaitgen
