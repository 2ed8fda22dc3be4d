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
  /// (DefaultConfig in controller.hpp; docs/choices.md).
  double psi = 10.0;
  /// ψ_φ: phase-space width of the target signals p_i (eq. 2), 1/rad², > 0. Not given by the paper.
  double psi_phase = 20.0;
  /// Learning-rate factor on eq. 1 (1 = as printed), 1/time, > 0.
  double learning_rate = 1.0;
};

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

/// Eq. 2 on vectors of legs: p_i = exp(−ψ_φ ‖φ̂ − φ_i‖²), circle metric, any finite phases.
template <class V, int L>
GAITGEN_SIMD_INLINE simd::Legs<V, L> TargetSignalLanes(const RbfLayerParams& p, double phase_estimate,
                                                      const simd::Legs<V, L>& phases) {
  simd::Legs<V, L> out;
  for (int c = 0; c < simd::Legs<V, L>::kChunks; ++c) {
    // ‖φ̂ − φ_i‖² is the square of the signed shorter arc: no absolute value needed.
    const V d = simd::SignedArc<V>(simd::Splat<V>(phase_estimate), phases.chunk[c]);
    out.chunk[c] = simd::ExpUpTo709<V>(-p.psi_phase * d * d);
  }
  return out;
}

/// Eq. 1, one Euler step, on vectors of legs: w_i += dt·rate·p_i·(y − w_i).
template <class V, int D, int L>
GAITGEN_SIMD_INLINE void GrossbergLanes(const RbfLayerParams& p, CenterRows<V, D, L>& rows,
                                        const Eigen::Matrix<double, D, 1>& y, const simd::Legs<V, L>& target, double dt) {
  const double rate = dt * p.learning_rate;
  for (int c = 0; c < simd::Legs<V, L>::kChunks; ++c) {
    const V gain = rate * target.chunk[c];
    for (int k = 0; k < D; ++k) rows[k].chunk[c] += gain * (y[k] - rows[k].chunk[c]);
  }
}

/// φ(y; w_i) = exp(−ψ‖y − w_i‖²) on vectors of legs.
template <class V, int D, int L>
GAITGEN_SIMD_INLINE simd::Legs<V, L> LegOutputLanes(const RbfLayerParams& p, const CenterRows<V, D, L>& rows,
                                                   const Eigen::Matrix<double, D, 1>& y) {
  simd::Legs<V, L> out;
  for (int c = 0; c < simd::Legs<V, L>::kChunks; ++c) {
    V norm2{};
    for (int k = 0; k < D; ++k) {
      const V off = y[k] - rows[k].chunk[c];
      norm2 += off * off;
    }
    out.chunk[c] = simd::ExpUpTo709<V>(-p.psi * norm2);  // argument ≤ 0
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
