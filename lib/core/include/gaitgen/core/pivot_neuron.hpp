#pragma once
/// \file pivot_neuron.hpp
/// The pivot RBF neuron with dynamic neighbourhood radius, eqs. 4–7.

#include <cmath>
#include <Eigen/Core>

#include "gaitgen/core/frequency_estimator.hpp"

namespace gaitgen {

/// Parameters of the pivot neuron (no update law).
struct PivotNeuronParams {
  /// σ1: contraction gain of ε (eq. 7), state units/time (γ is ε's rate), > 0. Paper: 80.
  double sigma1 = 80.0;
  /// σ2: expansion gain of ε (eq. 7), 1/(state · time) (γ = σ2 ε²), > 0. Paper: 2; default preset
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
  /// 2: a missed pulse after a kick, or a period up to twice the learned one, does not fire it.
  double reanchor_periods = 0.0;
};

/// State of the pivot neuron: the learned centre and radius (both have update laws).
template <int D>
struct PivotNeuronState {
  using Vector = Eigen::Matrix<double, D, 1>;
  /// w_sig: pivot centre in CPG state space (eq. 4), state units.
  Vector w = Vector::Zero();
  /// ε: neighbourhood radius (eq. 6), state units, > 0.
  double epsilon = 1.0;
};

/// clip(x) = min(1, max(0, x)), §4.2.
inline double Clip01(double x) { return x < 0.0 ? 0.0 : (x > 1.0 ? 1.0 : x); }

/// One Euler step of eqs. 4–7 for CPG state y. Returns ‖y − w_sig‖² before the step (the
/// squared distance the pivot activation p_sig = exp(−ψ‖y − w_sig‖²) is computed from).
template <int D>
inline __attribute__((always_inline)) double StepPivotNeuron(const PivotNeuronParams& p, PivotNeuronState<D>& s,
                       const Eigen::Matrix<double, D, 1>& y, double dt) {
  const Eigen::Matrix<double, D, 1> diff = y - s.w;
  const double d2 = diff.squaredNorm();
  const double eps2 = s.epsilon * s.epsilon;
  // One division, shared by d/ε and d²/ε² (ControllerBatch computes both the same way).
  const double inv_eps = 1.0 / s.epsilon;
  const double r = Clip01(std::sqrt(d2) * inv_eps);
  // Eqs. 4–5: attraction inside the ε-neighbourhood, weighted by 1 − d²/ε².
  if (d2 < eps2) s.w += dt * (1.0 - d2 * inv_eps * inv_eps) * diff;
  // Eqs. 6–7: contract fast when y is within ε/2, expand slowly (∝ ε²) otherwise.
  const double gamma = r < 0.5 ? p.sigma1 : p.sigma2 * eps2;
  const double x = r - 0.5;
  s.epsilon += dt * x * x * x * gamma;
  if (s.epsilon < p.epsilon_min) s.epsilon = p.epsilon_min;
  return d2;
}

/// Re-anchors a pivot whose pulses have stopped (PivotNeuronParams::reanchor_periods) on the
/// current state y: w_sig = y, and the frequency estimator counts this as the start of a pulse
/// (s = 1, in a pulse until p_sig falls below the release) without updating a, because the
/// interval since the last pulse measured a lost pivot, not the period. ε keeps its value: the
/// state returns to within a pulse's reach of w_sig one period later if y was on the cycle.
/// Each re-anchor that no pulse follows doubles the wait for the next (reanchor_backoff): when
/// `a` is too large (s falls fast), the pivot is not lost but the pulse is only later than `a`
/// says, and the doubled wait lets it arrive (a 4× overestimate after the first pulse of a Van der
/// Pol start otherwise re-anchored the pivot every half period, forever).
template <int D>
inline void ReanchorPivot(PivotNeuronState<D>& pivot, FrequencyEstimatorState& frequency,
                          const Eigen::Matrix<double, D, 1>& y) {
  pivot.w = y;
  frequency.s = 1.0;
  frequency.in_pulse = true;
  ++frequency.reanchors;
  frequency.reanchor_backoff *= 2.0;
}

}  // namespace gaitgen
