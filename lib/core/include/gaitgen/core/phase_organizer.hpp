#pragma once
/// \file phase_organizer.hpp
/// Ordering of the leg lift-off phases by the inter-leg coordination dynamics, eq. 3 (§4.1).

#include <array>
#include <cmath>
#include <optional>
#include <string_view>
#include <utility>

#include "gaitgen/core/circle.hpp"
#include "gaitgen/core/gait_pattern.hpp"
#include "gaitgen/core/simd.hpp"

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

/// One relation's term of eq. 3 in the paper's and the wrapped form (OrderingForm):
///   paper:   α_ij (Δ_ij + sign(φ_i − φ_j) ‖φ_i − φ_j‖), circle metric ‖·‖;
///   wrapped: α_ij wrap(Δ_ij − (φ_i − φ_j)), wrap into (−π, π].
/// The one law of these forms: PhaseVelocity (a single controller) and the batch sum it over the
/// pattern's relations. T: `double` or a simd::Vec (one controller per lane); phases in rad,
/// α_ij in 1/time (with the gain); returns rad/time.
template <class T>
GAITGEN_SIMD_INLINE T OrderingTerm(OrderingForm form, const PhaseRelation& rel, T phi_i, T phi_j) {
  const T diff = phi_i - phi_j;
  if (form == OrderingForm::kPaper) {
    const T sign =
        simd::Select<T>(diff > 0.0, simd::Splat<T>(1.0), simd::Select<T>(diff < 0.0, simd::Splat<T>(-1.0), simd::Splat<T>(0.0)));
    return rel.alpha * (rel.delta + sign * simd::Abs<T>(simd::WrapPi<T>(diff)));
  }
  return rel.alpha * simd::WrapPi<T>(rel.delta - diff);
}

/// Eq. 3 in the sine form, φ̇_i = gain Σ_j α_ij sin(Δ_ij − (φ_i − φ_j)), by the angle-difference
/// identities: with A_ij = α_ij sin Δ_ij and B_ij = α_ij cos Δ_ij (GaitPattern::sin_weight,
/// cos_weight),
///   Σ_j α_ij sin(Δ_ij − (φ_i − φ_j)) = cos φ_i Σ_j (A_ij cos φ_j + B_ij sin φ_j)
///                                     + sin φ_i Σ_j (A_ij sin φ_j − B_ij cos φ_j),
/// one sin/cos per leg instead of one sine per relation. The law in two parts, called by the
/// single controller (legs as lanes: a dense sum over every j, as a tree) and by the batch
/// (controllers as lanes: a sum over the pattern's relations, the j with A_ij or B_ij ≠ 0):
/// SineOrderingPair is the (i, j) term of both sums, SineOrderingVelocity combines the sums.
/// T: `double` or a simd::Vec; W: the weights' type (a T, or a double broadcast), 1/time.
template <class T, class W>
GAITGEN_SIMD_INLINE void SineOrderingPair(W a, W b, T sin_j, T cos_j, T& u, T& v) {
  u = a * cos_j + b * sin_j;
  v = a * sin_j - b * cos_j;
}
/// φ̇_i = gain (cos φ_i · u + sin φ_i · v) from the sums u and v of SineOrderingPair; rad/time.
template <class T>
GAITGEN_SIMD_INLINE T SineOrderingVelocity(double gain, T sin_i, T cos_i, T u_sum, T v_sum) {
  return gain * (cos_i * u_sum + sin_i * v_sum);
}

/// Eq. 3's sine form on vectors V of legs (the first L legs, L = 6 or 8; weights of legs past L
/// must be zero).
template <class V, int L, int... J>
GAITGEN_SIMD_INLINE simd::Legs<V, L> SinePhaseVelocityOf(const PhaseOrganizerParams& p, const GaitPattern& g,
                                                         const simd::Legs<V, L>& phi,
                                                         std::integer_sequence<int, J...> /*lanes*/) {
  using Legs = simd::Legs<V, L>;
  Legs sin_phi, cos_phi;
  for (int c = 0; c < Legs::kChunks; ++c) simd::SinCos<V>(phi.chunk[c], sin_phi.chunk[c], cos_phi.chunk[c]);
  // Each leg's sin φ_j and cos φ_j in every lane, by register shuffles (not a store and reloads:
  // the phases' dependency chain from one step to the next runs through here).
  const std::array<V, L> sn = {simd::BroadcastLeg<J, V, L>(sin_phi)...};
  const std::array<V, L> cs = {simd::BroadcastLeg<J, V, L>(cos_phi)...};
  Legs out;
  for (int c = 0; c < Legs::kChunks; ++c) {
    // The L terms of each sum independently, then added as a tree (depth, not count, matters);
    // zero weights (no relation) add exactly zero.
    std::array<V, L> u, v;
    for (int j = 0; j < L; ++j)
      SineOrderingPair<V, V>(simd::LoadPaddedChunk<V>(g.sin_weight[j], c), simd::LoadPaddedChunk<V>(g.cos_weight[j], c), sn[j],
                             cs[j], u[j], v[j]);
    V u_sum, v_sum;
    if constexpr (L == 6) {
      u_sum = ((u[0] + u[1]) + (u[2] + u[3])) + (u[4] + u[5]);
      v_sum = ((v[0] + v[1]) + (v[2] + v[3])) + (v[4] + v[5]);
    } else {
      u_sum = ((u[0] + u[1]) + (u[2] + u[3])) + ((u[4] + u[5]) + (u[6] + u[7]));
      v_sum = ((v[0] + v[1]) + (v[2] + v[3])) + ((v[4] + v[5]) + (v[6] + v[7]));
    }
    out.chunk[c] = SineOrderingVelocity<V>(p.gain, sin_phi.chunk[c], cos_phi.chunk[c], u_sum, v_sum);
  }
  return out;
}

template <class V, int L>
GAITGEN_SIMD_INLINE simd::Legs<V, L> SinePhaseVelocity(const PhaseOrganizerParams& p, const GaitPattern& g,
                                                       const simd::Legs<V, L>& phi) {
  return SinePhaseVelocityOf<V, L>(p, g, phi, std::make_integer_sequence<int, L>{});
}

/// φ̇ of eq. 3 for every leg, rad/time.
inline LegVector PhaseVelocity(const PhaseOrganizerParams& p, const GaitPattern& g, const LegVector& phi) {
  if (p.form == OrderingForm::kSine)
    return simd::ToLegVector(SinePhaseVelocity<simd::GenericVec>(p, g, simd::LoadLegs<simd::GenericVec, kMaxLegs>(phi.data())));
  LegVector sum = LegVector::Zero();
  for (int r = 0; r < g.relation_count; ++r) {
    const PhaseRelation& rel = g.relations[r];
    sum[rel.i] += OrderingTerm<double>(p.form, rel, phi[rel.i], phi[rel.j]);
  }
  return p.gain * sum;
}

/// φ ← wrap(φ + dt·φ̇) on vectors of legs: into [0, 2π).
template <class V, int L>
GAITGEN_SIMD_INLINE void AdvancePhases(simd::Legs<V, L>& phi, const simd::Legs<V, L>& dphi, double dt) {
  for (int c = 0; c < simd::Legs<V, L>::kChunks; ++c) phi.chunk[c] = simd::WrapTwoPi<V>(phi.chunk[c] + dt * dphi.chunk[c]);
}

/// One Euler step of eq. 3; phases stay in [0, 2π).
inline void StepPhaseOrganizer(const PhaseOrganizerParams& p, const GaitPattern& g, LegVector& phi, double dt) {
  using V = simd::GenericVec;
  auto lanes = simd::LoadLegs<V, kMaxLegs>(phi.data());
  AdvancePhases<V>(lanes, simd::LoadLegs<V, kMaxLegs>(PhaseVelocity(p, g, phi).data()), dt);
  simd::StoreLegs<V>(phi.data(), lanes);
}

}  // namespace gaitgen
