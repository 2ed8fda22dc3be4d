#pragma once
/// \file gait_pattern.hpp
/// Gait patterns: the phase offset Δφ of Table 1 and the relations Δ_ij, α_ij of §4.1.

#include <array>
#include <Eigen/Core>
#include <optional>
#include <string_view>

namespace gaitgen {

/// Number of legs. One named constant, never a literal spread through the code; a pattern with a
/// leg removed is a pattern whose α row and column for that leg are zero.
inline constexpr int kLegs = 6;

/// A value per leg, indexed 0..kLegs−1 for the paper's legs 1..6.
using LegVector = Eigen::Matrix<double, kLegs, 1>;
/// A leg × leg matrix (row i, column j).
using LegMatrix = Eigen::Matrix<double, kLegs, kLegs>;

/// The three gaits of Table 1.
enum class Gait { kTripod, kTransition, kWave };

/// Leg numbering (paper Fig. 1, as docs/choices.md reads it). Index = paper number − 1.
/// Contralateral pairs (1,2), (3,4), (5,6); 1 and 2 front, 3 and 4 hind, 5 and 6 middle;
/// 1, 3, 5 on one side (left), 2, 4, 6 on the other (right).
enum Leg : int { kFrontLeft = 0, kFrontRight = 1, kHindLeft = 2, kHindRight = 3, kMiddleLeft = 4, kMiddleRight = 5 };

/// Whether leg `i` is on the left side (paper legs 1, 3, 5).
constexpr bool IsLeftLeg(int i) { return i % 2 == 0; }

/// One active relation of a pattern (α_ij > 0), as the phase organizer walks them.
struct PhaseRelation {
  int i = 0, j = 0;
  double alpha = 0.0, delta = 0.0;
  /// sin Δ_ij and cos Δ_ij, for the sine form of eq. 3 (angle-difference identities).
  double sin_delta = 0.0, cos_delta = 1.0;
};

/// Legs padded to a whole vector of 8 doubles (the widest SIMD vector the hot paths use).
inline constexpr int kPaddedLegs = 8;
static_assert(kLegs <= kPaddedLegs);
/// A column of leg weights, padded with zeros to kPaddedLegs.
using PaddedLegColumn = std::array<double, kPaddedLegs>;

/// Relations between leg phases: φ_i − φ_j should equal Δ_ij wherever α_ij > 0 (§4.1).
struct GaitPattern {
  Gait gait = Gait::kTripod;
  /// Δφ: phase offset of consecutive ipsilateral legs (Table 1), rad, in (0, π].
  double phase_offset = 0.0;
  /// Δ_ij: target offset φ_i − φ_j, rad, in [−π, π]. Row i, column j.
  LegMatrix delta = LegMatrix::Zero();
  /// α_ij ≥ 0: weight of relation (i, j); 0 turns it off.
  LegMatrix alpha = LegMatrix::Zero();
  /// The relations with α_ij > 0 in row-major order, derived from `delta` and `alpha`.
  std::array<PhaseRelation, kLegs * kLegs> relations{};
  int relation_count = 0;
  /// Column j of α_ij sin Δ_ij and of α_ij cos Δ_ij (entry i), derived: the sine form of eq. 3
  /// as a dense, vectorised sum over j (phase_organizer.hpp).
  std::array<PaddedLegColumn, kLegs> sin_weight{}, cos_weight{};
  /// The swing fraction of the cycle Δφ / 2π (duty factor = 1 − this).
  double SwingFraction() const;
  /// Rebuilds `relations`, `sin_weight` and `cos_weight` from `delta` and `alpha`; call it after
  /// changing either by hand
  /// (MakeGaitPattern calls it).
  void UpdateRelations();
};

/// Δφ of Table 1: tripod π, transition 2π/3, wave π/3.
double PhaseOffset(Gait gait);

/// Builds the relations of §4.1 for `gait`: contralateral Δ_{2,1} = Δ_{4,3} = Δ_{6,5} = −π,
/// Δ_{1,2} = Δ_{3,4} = Δ_{5,6} = π; ipsilateral Δ_{1,5} = Δ_{2,6} = Δφ, Δ_{3,5} = Δ_{4,6} = −Δφ;
/// α = 1 on those ten relations, 0 elsewhere.
GaitPattern MakeGaitPattern(Gait gait);

/// "tripod", "transition", "wave".
std::string_view GaitName(Gait gait);
/// Inverse of GaitName; std::nullopt for an unknown name.
std::optional<Gait> ParseGait(std::string_view name);

/// Largest |wrap(φ_i − φ_j − Δ_ij)| over the relations with α_ij > 0, rad, in [0, π]:
/// 0 when the phases meet the pattern exactly (the "order error" of the README and docs/glossary.md).
double OrderError(const GaitPattern& pattern, const LegVector& phases);

}  // namespace gaitgen
