#pragma once
/// \file rbf_layer.hpp
/// The legs' RBF neurons: target signals (eq. 2), periodic Grossberg learning (eq. 1) and the
/// leg outputs φ(y; w_i) = exp(−ψ‖y − w_i‖²) of §3.

#include <cmath>
#include <Eigen/Core>

#include "gaitgen/core/circle.hpp"
#include "gaitgen/core/gait_pattern.hpp"

namespace gaitgen {

/// Parameters of the RBF layer (no update law).
struct RbfLayerParams {
  /// ψ: state-space RBF width of φ(y; w) (§3), 1/state², > 0. Used by the leg outputs and by the
  /// pivot activation p_sig. Not given by the paper; the default depends on the CPG's scale
  /// (DefaultLearnerParams).
  double psi = 10.0;
  /// ψ_φ: phase-space width of the target signals p_i (eq. 2), 1/rad², > 0. Not given by the paper.
  double psi_phase = 20.0;
  /// Learning-rate factor on eq. 1 (1 = as printed), 1/time, > 0.
  double learning_rate = 1.0;
};

/// The leg centres w_i, one column per leg (eq. 1), state units.
template <int D>
using LegCenters = Eigen::Matrix<double, D, kLegs>;

/// p_i = exp(−ψ_φ ‖φ̂ − φ_i‖²) of eq. 2 with the circle metric.
inline LegVector TargetSignals(const RbfLayerParams& p, double phase_estimate, const LegVector& phases) {
  // Exponents per leg, then one vectorised Eigen exp over all legs (within an ulp of std::exp).
  LegVector exponent;
  for (int i = 0; i < kLegs; ++i) {
    const double d = CircleDistance(phase_estimate, phases[i]);
    exponent[i] = -p.psi_phase * d * d;
  }
  return exponent.array().exp().matrix();
}

/// One Euler step of eq. 1, ẇ_i = (y − w_i) p_i.
template <int D>
void StepGrossberg(const RbfLayerParams& p, LegCenters<D>& w, const Eigen::Matrix<double, D, 1>& y,
                   const LegVector& target, double dt) {
  for (int i = 0; i < kLegs; ++i) w.col(i) += (dt * p.learning_rate * target[i]) * (y - w.col(i));
}

/// Leg outputs φ(y; w_i) = exp(−ψ‖y − w_i‖²), each in (0, 1].
template <int D>
LegVector LegOutputs(const RbfLayerParams& p, const LegCenters<D>& w, const Eigen::Matrix<double, D, 1>& y) {
  // Exponents per leg, then one vectorised Eigen exp over all legs (within an ulp of std::exp).
  LegVector exponent;
  for (int i = 0; i < kLegs; ++i) exponent[i] = -p.psi * (y - w.col(i)).squaredNorm();
  return exponent.array().exp().matrix();
}

}  // namespace gaitgen
