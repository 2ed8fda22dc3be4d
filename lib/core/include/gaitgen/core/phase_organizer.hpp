#pragma once
/// \file phase_organizer.hpp
/// Ordering of the leg lift-off phases by the inter-leg coordination dynamics, eq. 3 (§4.1).

#include "gaitgen/core/circle.hpp"
#include "gaitgen/core/gait_pattern.hpp"

namespace gaitgen {

/// Which reading of eq. 3 drives the phases.
enum class OrderingForm {
  /// As printed: φ̇_i = Σ_j α_ij (Δ_ij + sign(φ_i − φ_j) ‖φ_i − φ_j‖), raw sign of the difference
  /// of phases kept in [0, 2π). Its fixed points are repelling (∂φ̇_i/∂φ_i = +α_ij), so the front
  /// and hind legs do not settle into the pattern (tests/core/phase_organizer_test.cpp).
  kPaper,
  /// Working form: φ̇_i = Σ_j α_ij (Δ_ij − wrap(φ_i − φ_j)), wrap into (−π, π]: pulls the signed
  /// circular difference towards Δ_ij, a stable fixed point. Default.
  kWrapped,
};

/// Parameters of the phase organizer.
struct PhaseOrganizerParams {
  OrderingForm form = OrderingForm::kWrapped;
  /// Overall gain on eq. 3 (1 = as printed), 1/time, > 0.
  double gain = 1.0;
};

/// φ̇ of eq. 3 for every leg, rad/time.
inline LegVector PhaseVelocity(const PhaseOrganizerParams& p, const GaitPattern& g, const LegVector& phi) {
  LegVector dphi = LegVector::Zero();
  for (int i = 0; i < kLegs; ++i) {
    double sum = 0.0;
    for (int j = 0; j < kLegs; ++j) {
      const double alpha = g.alpha(i, j);
      if (alpha == 0.0) continue;
      const double diff = phi[i] - phi[j];
      if (p.form == OrderingForm::kPaper) {
        const double sign = diff > 0.0 ? 1.0 : (diff < 0.0 ? -1.0 : 0.0);
        sum += alpha * (g.delta(i, j) + sign * CircleDistance(phi[i], phi[j]));
      } else {
        sum += alpha * (g.delta(i, j) - WrapPi(diff));
      }
    }
    dphi[i] = p.gain * sum;
  }
  return dphi;
}

/// One Euler step of eq. 3; phases stay in [0, 2π).
inline void StepPhaseOrganizer(const PhaseOrganizerParams& p, const GaitPattern& g, LegVector& phi, double dt) {
  const LegVector dphi = PhaseVelocity(p, g, phi);
  for (int i = 0; i < kLegs; ++i) phi[i] = WrapTwoPi(phi[i] + dt * dphi[i]);
}

}  // namespace gaitgen
