#pragma once
/// \file phase_organizer.hpp
/// Ordering of the leg lift-off phases by the inter-leg coordination dynamics, eq. 3 (§4.1).

#include <array>
#include <cmath>
#include <optional>
#include <string_view>

#include "gaitgen/core/circle.hpp"
#include "gaitgen/core/gait_pattern.hpp"

namespace gaitgen {

/// Which reading of eq. 3 drives the phases.
enum class OrderingForm {
  /// As printed: φ̇_i = Σ_j α_ij (Δ_ij + sign(φ_i − φ_j) ‖φ_i − φ_j‖), raw sign of the difference
  /// of phases kept in [0, 2π). Its fixed points are repelling (∂φ̇_i/∂φ_i = +α_ij), so the front
  /// and hind legs do not settle into the pattern (tests/core/phase_organizer_test.cpp).
  kPaper,
  /// Working form: φ̇_i = Σ_j α_ij wrap(Δ_ij − (φ_i − φ_j)), wrap into (−π, π]: pulls the signed
  /// circular difference φ_i − φ_j towards Δ_ij. Wrapping the deviation (not the difference) puts
  /// each relation's target in the middle of its continuous branch, so the fixed point attracts
  /// from both sides; wrapping only the difference leaves the contralateral targets ±π on the
  /// discontinuity, where round-off throws a pair once around the circle. Its weakness: the loops
  /// front–middle–middle–front (and hind) also have stable "twisted" equilibria, where each of the
  /// three free relations of a loop is off by 2π/3 (order error 2π/3); about half of random starts
  /// end there (tests/core/phase_organizer_test.cpp).
  kWrapped,
  /// Sine form: φ̇_i = Σ_j α_ij sin(Δ_ij − (φ_i − φ_j)). Same relations, same fixed point, same
  /// slope −α_ij there (sin x ≈ x), so locally it is the wrapped form; globally the twisted states
  /// become unstable (a deviation of 2π/3 has cos < 0), and every random start we tried reaches
  /// the pattern. Default; a departure from eq. 3's sawtooth shape, documented in the README.
  kSine,
};

/// "paper", "wrapped", "sine".
std::string_view OrderingName(OrderingForm form);
/// Inverse of OrderingName; std::nullopt for an unknown name.
std::optional<OrderingForm> ParseOrdering(std::string_view name);

/// Parameters of the phase organizer.
struct PhaseOrganizerParams {
  OrderingForm form = OrderingForm::kSine;
  /// Overall gain on eq. 3 (1 = as printed), 1/time, > 0.
  double gain = 1.0;
};

/// φ̇ of eq. 3 for every leg, rad/time.
inline LegVector PhaseVelocity(const PhaseOrganizerParams& p, const GaitPattern& g, const LegVector& phi) {
  LegVector sum = LegVector::Zero();
  // The sine form reuses, negated, the sine of a reverse relation with the opposite target
  // (every contralateral pair): its argument is exactly the negative, and sin is odd.
  std::array<double, kLegs * kLegs> sine;
  for (int r = 0; r < g.relation_count; ++r) {
    const PhaseRelation& rel = g.relations[r];
    const double diff = phi[rel.i] - phi[rel.j];
    double term = 0.0;
    switch (p.form) {
      case OrderingForm::kPaper: {
        const double sign = diff > 0.0 ? 1.0 : (diff < 0.0 ? -1.0 : 0.0);
        term = rel.delta + sign * CircleDistance(phi[rel.i], phi[rel.j]);
        break;
      }
      case OrderingForm::kWrapped: term = WrapPi(rel.delta - diff); break;
      case OrderingForm::kSine:
        sine[r] = rel.reverse >= 0 ? -sine[rel.reverse] : Sine(rel.delta - diff);
        term = sine[r];
        break;
    }
    sum[rel.i] += rel.alpha * term;
  }
  return p.gain * sum;
}

/// One Euler step of eq. 3; phases stay in [0, 2π).
inline void StepPhaseOrganizer(const PhaseOrganizerParams& p, const GaitPattern& g, LegVector& phi, double dt) {
  const LegVector dphi = PhaseVelocity(p, g, phi);
  for (int i = 0; i < kLegs; ++i) phi[i] = WrapTwoPi(phi[i] + dt * dphi[i]);
}

}  // namespace gaitgen
