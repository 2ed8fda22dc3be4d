#pragma once
/// \file rbf_layer.hpp
/// The legs' RBF neurons: target signals (eq. 2), periodic Grossberg learning (eq. 1) and the
/// leg outputs φ(y; w_i) = exp(−ψ‖y − w_i‖²) of §3.

#include <array>
#include <cmath>
#include <Eigen/Core>

#include "gaitgen/core/circle.hpp"
#include "gaitgen/core/gait_pattern.hpp"
#include "gaitgen/core/simd.hpp"

namespace gaitgen {

/// Parameters of the RBF layer (no update law).
struct RbfLayerParams {
  /// ψ: state-space RBF width of φ(y; w) (§3), 1/state², > 0. Used by the leg outputs and by the
  /// pivot activation p_sig. Not given by the paper; the default depends on the CPG's scale
  /// (the parameter registry, parameters.hpp; docs/choices.md).
  double psi = 10.0;
  /// ψ_φ: phase-space width of the target signals p_i (eq. 2), 1/rad², > 0. Not given by the paper.
  double psi_phase = 20.0;
  /// Learning-rate factor on eq. 1 (1 = as printed), 1/time, > 0.
  double learning_rate = 1.0;
  /// h: eq. 1 at a rate of at least h·a (a the learned frequency), dimensionless, ≥ 0; 0 = off
  /// (the rate is learning_rate). Not in the paper. The rate is max(learning_rate, h·a): a centre
  /// then moves the same share of the way to its target per period whatever the CPG's period.
  /// Why: a target p_i is non-zero for about √(π/ψ_φ) = 0.40 rad of each cycle (6% of it), so a
  /// centre moves 1 − exp(−η·0.063·T) of the way to its new point per period: 13% for Matsuoka
  /// (T = 2.2) at η = 1, 43% for Van der Pol (T = 8.9). After a gait switch each leg's centre must
  /// travel to the state at its new phase, and on Matsuoka that took a median 16.6 periods
  /// (tripod → wave, 15 of 50 runs within 15; issue 10; SlowCentres.*). h = 12 gives Matsuoka
  /// (a = 0.45) the rate 5.4, about 50% of the way per period, and Van der Pol (a = 0.11 at
  /// ζ = 3) 1.3. Faster still weights the later samples of each pass more (by e^(η·0.063·T) from
  /// the first to the last), which moves a centre along its arc; we estimate about 0.05 rad at
  /// h = 12 (after the suite's gait switches the timing errors are 0.004–0.06 rad).
  double learning_rate_relative = 0.0;
};

/// The rate of eq. 1: max(learning_rate, h·a) with h = learning_rate_relative (learning_rate when
/// h = 0), 1/time. The one rate law: the single controller and the batch call it. T: `double` or a
/// simd::Vec; a, the learned frequency, in 1/time.
template <class T>
GAITGEN_SIMD_INLINE T GrossbergRate(const RbfLayerParams& p, T a) {
  if (!(p.learning_rate_relative > 0.0)) return simd::Splat<T>(p.learning_rate);
  const T relative = p.learning_rate_relative * a;
  return simd::Larger<T>(relative, simd::Splat<T>(p.learning_rate));
}

/// The leg centres w_i, one column per leg (eq. 1), state units. Stored row by row, so each
/// state component of the six centres is one contiguous vector of legs (simd::Legs).
template <int D>
using LegCenters = Eigen::Matrix<double, D, kMaxLegs, Eigen::RowMajor>;

/// The rows of LegCenters as vectors of the first L legs: component k of the centres.
template <class V, int D, int L = kLegs>
using CenterRows = std::array<simd::Legs<V, L>, D>;

template <class V, int D, int L = kLegs>
GAITGEN_SIMD_INLINE CenterRows<V, D, L> LoadCenterRows(const LegCenters<D>& w) {
  CenterRows<V, D, L> rows;
  for (int k = 0; k < D; ++k) rows[k] = simd::LoadLegs<V, L>(w.data() + k * kMaxLegs);
  return rows;
}
template <class V, int D, int L>
GAITGEN_SIMD_INLINE void StoreCenterRows(LegCenters<D>& w, const CenterRows<V, D, L>& rows) {
  for (int k = 0; k < D; ++k) simd::StoreLegs<V, L>(w.data() + k * kMaxLegs, rows[k]);
}

/// Eq. 2: p_i = exp(−ψ_φ ‖φ̂ − φ_i‖²), circle metric, for any finite phases (rad); ψ_φ in 1/rad²;
/// in (0, 1]. The one target law: the single controller (legs as lanes) and the batch
/// (controllers as lanes) call it. T: `double` or a simd::Vec; φ̂ may be a double (broadcast).
template <class T, class E>
GAITGEN_SIMD_INLINE T TargetSignal(const RbfLayerParams& p, E phase_estimate, T phase) {
  // ‖φ̂ − φ_i‖² is the square of the signed shorter arc: no absolute value needed.
  const T d = simd::SignedArc<T>(simd::Broadcast<T>(phase_estimate), phase);
  return simd::ExpUpTo709<T>(-p.psi_phase * d * d);
}

/// Eq. 1, one explicit Euler step of ẇ_i = learning_rate · p_i (y − w_i) for one component of a
/// leg centre: returns w_i + dt·learning_rate·p_i·(y − w_i), state units. The one Grossberg law
/// (single controller and batch). T: `double` or a simd::Vec; `y` a T or a double (broadcast);
/// p_i in (0, 1]; dt time units.
template <class T, class Y>
GAITGEN_SIMD_INLINE T GrossbergEuler(const RbfLayerParams& p, T target, T w, Y y, double dt) {
  const T gain = (dt * p.learning_rate) * target;
  return w + gain * (y - w);
}
/// The same at the rate `rate` (GrossbergRate), 1/time: w_i + dt·rate·p_i·(y − w_i). T and R:
/// `double` or a simd::Vec (R may be a double broadcast).
template <class T, class Y, class R>
GAITGEN_SIMD_INLINE T GrossbergEulerAt(R rate, T target, T w, Y y, double dt) {
  const T gain = (dt * rate) * target;
  return w + gain * (y - w);
}

/// φ(y; w_i) = exp(−ψ‖y − w_i‖²) of §3, a leg's output, in (0, 1]: ψ in 1/state², y and w_i D
/// components in state units (w[k] of type T, y[k] a T or a double), the squared distance summed
/// in component order. The one output law (single controller, batch, hand-set reference).
template <class T, int D, class W, class Y>
GAITGEN_SIMD_INLINE T LegOutput(const RbfLayerParams& p, const W& w, const Y& y) {
  T norm2 = simd::Splat<T>(0.0);
  for (int k = 0; k < D; ++k) {
    const T off = y[k] - w[k];
    norm2 = k == 0 ? off * off : norm2 + off * off;
  }
  return simd::ExpUpTo709<T>(-p.psi * norm2);  // argument ≤ 0
}

/// Eq. 2 on vectors of legs (TargetSignal).
template <class V, int L>
GAITGEN_SIMD_INLINE simd::Legs<V, L> TargetSignalLanes(const RbfLayerParams& p, double phase_estimate,
                                                       const simd::Legs<V, L>& phases) {
  simd::Legs<V, L> out;
  for (int c = 0; c < simd::Legs<V, L>::kChunks; ++c) out.chunk[c] = TargetSignal<V>(p, phase_estimate, phases.chunk[c]);
  return out;
}

/// Eq. 1 on vectors of legs (GrossbergEuler).
template <class V, int D, int L>
GAITGEN_SIMD_INLINE void GrossbergLanes(const RbfLayerParams& p, CenterRows<V, D, L>& rows, const Eigen::Matrix<double, D, 1>& y,
                                        const simd::Legs<V, L>& target, double dt) {
  for (int c = 0; c < simd::Legs<V, L>::kChunks; ++c)
    for (int k = 0; k < D; ++k) rows[k].chunk[c] = GrossbergEuler<V>(p, target.chunk[c], rows[k].chunk[c], y[k], dt);
}
/// Eq. 1 on vectors of legs at the rate `rate` (GrossbergEulerAt), 1/time.
template <class V, int D, int L>
GAITGEN_SIMD_INLINE void GrossbergLanesAt(double rate, CenterRows<V, D, L>& rows, const Eigen::Matrix<double, D, 1>& y,
                                          const simd::Legs<V, L>& target, double dt) {
  for (int c = 0; c < simd::Legs<V, L>::kChunks; ++c)
    for (int k = 0; k < D; ++k) rows[k].chunk[c] = GrossbergEulerAt<V>(rate, target.chunk[c], rows[k].chunk[c], y[k], dt);
}

/// φ(y; w_i) on vectors of legs (LegOutput).
template <class V, int D, int L>
GAITGEN_SIMD_INLINE simd::Legs<V, L> LegOutputLanes(const RbfLayerParams& p, const CenterRows<V, D, L>& rows,
                                                    const Eigen::Matrix<double, D, 1>& y) {
  simd::Legs<V, L> out;
  for (int c = 0; c < simd::Legs<V, L>::kChunks; ++c) {
    std::array<V, D> w;
    for (int k = 0; k < D; ++k) w[k] = rows[k].chunk[c];
    out.chunk[c] = LegOutput<V, D>(p, w, y);
  }
  return out;
}

/// p_i = exp(−ψ_φ ‖φ̂ − φ_i‖²) of eq. 2 with the circle metric; any finite phases.
inline LegVector TargetSignals(const RbfLayerParams& p, double phase_estimate, const LegVector& phases) {
  using V = simd::GenericVec;
  return simd::ToLegVector(TargetSignalLanes<V>(p, phase_estimate, simd::LoadLegs<V, kMaxLegs>(phases.data())));
}

/// One Euler step of eq. 1, ẇ_i = (y − w_i) p_i.
template <int D>
void StepGrossberg(const RbfLayerParams& p, LegCenters<D>& w, const Eigen::Matrix<double, D, 1>& y, const LegVector& target,
                   double dt) {
  using V = simd::GenericVec;
  CenterRows<V, D, kMaxLegs> rows = LoadCenterRows<V, D, kMaxLegs>(w);
  GrossbergLanes<V, D>(p, rows, y, simd::LoadLegs<V, kMaxLegs>(target.data()), dt);
  StoreCenterRows<V, D>(w, rows);
}

/// Leg outputs φ(y; w_i) = exp(−ψ‖y − w_i‖²), each in (0, 1].
template <int D>
LegVector LegOutputs(const RbfLayerParams& p, const LegCenters<D>& w, const Eigen::Matrix<double, D, 1>& y) {
  using V = simd::GenericVec;
  return simd::ToLegVector(LegOutputLanes<V, D>(p, LoadCenterRows<V, D, kMaxLegs>(w), y));
}

}  // namespace gaitgen
