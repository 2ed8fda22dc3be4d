#pragma once
/// \file frequency_estimator.hpp
/// Frequency learning from the pivot pulses (eqs. 8–9) and the phase estimate (eq. 10).

#include "gaitgen/core/circle.hpp"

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
  /// stability, < 1 for no overshoot. Paper: 0.02; default preset 0.05 (docs/choices.md).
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
};

/// Eq. 9's update of a from s(t−) at a pulse: a + κ s(t−), or the relative form of
/// FrequencyEstimatorParams::kappa_relative.
inline double LearnedSlope(const FrequencyEstimatorParams& p, double a, double s_minus) {
  const double g = p.kappa_relative;
  if (!(g * a > p.kappa)) return a + p.kappa * s_minus;
  return s_minus >= 0.0 ? a * (1.0 + g * s_minus) : a / (1.0 - g * s_minus);
}

/// One step of eqs. 8–9 with pivot activation p_sig ∈ [0, 1]. Returns true on a pulse's rising
/// edge (the step at which eq. 9 updates a).
inline bool StepFrequencyEstimator(const FrequencyEstimatorParams& p, FrequencyEstimatorState& s,
                                   double p_sig, double dt) {
  const bool rising = !s.in_pulse && p_sig >= p.pulse_threshold;
  if (rising) s.in_pulse = true;
  else if (p_sig < p.pulse_release) s.in_pulse = false;
  const bool pulse = s.in_pulse;
  if (rising) {
    ++s.pulses;
    s.reanchor_backoff = 1.0;
  }
  if (p.reset == ResetMode::kEdge) {
    // s(t−): s descended through this step up to the pulse; eq. 9 reads it, then eq. 8 resets.
    // Reading the value before this step's descent instead would bias a by one step per period.
    const double s_minus = s.s - dt * s.a;
    if (rising) {
      s.a = LearnedSlope(p, s.a, s_minus);
      s.s = s_minus + dt * (1.0 - s_minus) * p.xi;
    } else {
      s.s = s_minus;
    }
  } else {
    // As printed: eq. 9 on the rising edge with the previous value, eq. 8 branch by branch.
    if (rising) s.a = LearnedSlope(p, s.a, s.s);
    if (pulse)
      s.s += dt * (1.0 - s.s) * p.xi;
    else
      s.s -= dt * s.a;
  }
  return rising;
}

/// φ̂ = 2π(1 − s) of eq. 10, wrapped into [0, 2π): when a is still too small, s falls below 0 or
/// rises above 1 and the estimate wraps around the circle instead of leaving it.
inline double EstimatedPhase(const FrequencyEstimatorState& s) { return WrapTwoPi(kTwoPi * (1.0 - s.s)); }

}  // namespace gaitgen
