#pragma once
/// \file gait_pattern.hpp
/// Gait patterns: the phase offset Δφ of Table 1 and the relations Δ_ij, α_ij of §4.1, for any
/// even number of legs up to kMaxLegs, and for any subset of a robot's legs (a leg mask).

#include <array>
#include <cstdint>
#include <Eigen/Core>
#include <optional>
#include <string_view>

namespace gaitgen {

/// Largest number of legs a controller handles (compile-time: every per-leg array is this long,
/// so no step allocates). Eight is also the lane count of the widest SIMD vector the hot paths use.
inline constexpr int kMaxLegs = 8;
/// Legs of the paper's robot and of the world's hexapod: the default leg count.
inline constexpr int kLegs = 6;
static_assert(kLegs <= kMaxLegs);

/// A value per leg, indexed 0..kMaxLegs−1; a pattern's `n_legs` says how many are in use
/// (entries past it are 0). For six legs index i is the paper's leg i + 1.
using LegVector = Eigen::Matrix<double, kMaxLegs, 1>;
// Eigen aligns fixed-size types by the instruction set a file is compiled for unless
// EIGEN_MAX_ALIGN_BYTES bounds it; the library is built with 16 and every struct holding a
// LegVector must have that layout in a program that includes this header too.
static_assert(alignof(LegVector) == 16,
              "gaitgen's headers need -DEIGEN_MAX_ALIGN_BYTES=16 (the gaitgen::core target and pkg-config gaitgen give it): "
              "without it Eigen lays out the library's structs by this file's instruction set");
/// A leg × leg matrix (row i, column j), kMaxLegs square.
using LegMatrix = Eigen::Matrix<double, kMaxLegs, kMaxLegs>;

/// A set of legs: bit i set = leg i is in the set (for a controller: leg i carries load and takes
/// part in the gait). Same indices as LegVector and as the suite's `disable_leg`.
using LegMask = std::uint8_t;
static_assert(kMaxLegs <= 8, "LegMask has eight bits");
/// The mask of legs 0..n_legs−1.
constexpr LegMask AllLegs(int n_legs) {
  return static_cast<LegMask>(n_legs >= 8 ? 0xFFu : ((1u << static_cast<unsigned>(n_legs)) - 1u));
}
constexpr bool HasLeg(LegMask mask, int leg) { return ((mask >> leg) & 1u) != 0u; }
/// Number of legs in `mask`.
constexpr int LegCount(LegMask mask) {
  int n = 0;
  for (int i = 0; i < 8; ++i) n += HasLeg(mask, i) ? 1 : 0;
  return n;
}

/// Named gaits. Tripod, transition and wave are Table 1's (six legs); trot and walk are the
/// four-legged ones; wave exists for every leg count (one leg swings at a time). `kCustom` is a
/// pattern made from a duty factor alone (`gaitgen learn --duty`).
enum class Gait { kTripod, kTransition, kWave, kTrot, kWalk, kCustom };

/// Leg numbering (paper Fig. 1, as docs/choices.md reads it). Index = paper number − 1.
/// Contralateral pairs (1,2), (3,4), (5,6); 1 and 2 front, 3 and 4 hind, 5 and 6 middle;
/// 1, 3, 5 on one side (left), 2, 4, 6 on the other (right).
enum Leg : int { kFrontLeft = 0, kFrontRight = 1, kHindLeft = 2, kHindRight = 3, kMiddleLeft = 4, kMiddleRight = 5 };

/// Whether leg `i` is on the left side (even indices, for every leg count).
constexpr bool IsLeftLeg(int i) { return i % 2 == 0; }

/// Whether `n_legs` is a leg count patterns exist for: even, 4..kMaxLegs.
constexpr bool ValidLegCount(int n_legs) { return n_legs >= 4 && n_legs <= kMaxLegs && n_legs % 2 == 0; }

/// The numbering for N legs generalises the six-leg one: legs 2k and 2k+1 are pair k (left,
/// right); pair 0 is the front pair, pair 1 the hind pair, pairs 2.. the middle pairs from front
/// to back. So four legs are front (0, 1) and hind (2, 3); six are today's; eight add a second
/// middle pair (6, 7) behind the first (4, 5).
/// Position of `leg` along its side, 0 = front .. n_legs/2 − 1 = hind.
constexpr int ChainPosition(int n_legs, int leg) {
  const int pair = leg / 2;
  if (pair == 0) return 0;
  if (pair == 1) return n_legs / 2 - 1;
  return pair - 1;
}
/// The leg at `position` (0 = front) on the left or right side.
constexpr int LegAt(int n_legs, bool left, int position) {
  const int pair = position == 0 ? 0 : (position == n_legs / 2 - 1 ? 1 : position + 1);
  return 2 * pair + (left ? 0 : 1);
}

/// One active relation of a pattern (α_ij > 0), as the phase organizer walks them.
struct PhaseRelation {
  int i = 0, j = 0;
  double alpha = 0.0, delta = 0.0;
  /// sin Δ_ij and cos Δ_ij, for the sine form of eq. 3 (angle-difference identities).
  double sin_delta = 0.0, cos_delta = 1.0;
};

/// Legs padded to a whole vector of 8 doubles (the widest SIMD vector the hot paths use).
inline constexpr int kPaddedLegs = 8;
static_assert(kMaxLegs <= kPaddedLegs);
/// A column of leg weights, padded with zeros to kPaddedLegs.
using PaddedLegColumn = std::array<double, kPaddedLegs>;

/// Relations between leg phases: φ_i − φ_j should equal Δ_ij wherever α_ij > 0 (§4.1).
struct GaitPattern {
  Gait gait = Gait::kTripod;
  /// Number of legs of the robot, ValidLegCount. Legs ≥ n_legs have no relations and no triggers.
  int n_legs = kLegs;
  /// The legs that take part (carry load); legs outside it have no relations and never trigger.
  /// AllLegs(n_legs) for a whole robot; MaskGaitPattern sets a subset.
  LegMask active = AllLegs(kLegs);
  /// Δφ: phase offset of consecutive ipsilateral legs (Table 1), rad, in (0, π]; also the swing
  /// fraction of the cycle times 2π: Δφ = 2π(1 − β) for duty factor β.
  double phase_offset = 0.0;
  /// The duty factor the robot walks with all its legs (what the user asked for). A masked
  /// pattern may walk a larger one (phase_offset); restoring every leg returns to this one.
  double intact_duty_factor = 0.5;
  /// Fewest legs of `active` on the ground at any moment of the cycle, if every leg lifts off at
  /// its target phase and swings for Δφ/2π of a cycle (SupportOf); for information and tests.
  int min_feet_down = 3;
  /// Δ_ij: target offset φ_i − φ_j, rad, in [−π, π]. Row i, column j.
  LegMatrix delta = LegMatrix::Zero();
  /// α_ij ≥ 0: weight of relation (i, j); 0 turns it off.
  LegMatrix alpha = LegMatrix::Zero();
  /// The relations with α_ij > 0 in row-major order, derived from `delta` and `alpha`.
  std::array<PhaseRelation, static_cast<std::size_t>(kMaxLegs) * kMaxLegs> relations{};
  int relation_count = 0;
  /// Column j of α_ij sin Δ_ij and of α_ij cos Δ_ij (entry i), derived: the sine form of eq. 3
  /// as a dense, vectorised sum over j (phase_organizer.hpp).
  std::array<PaddedLegColumn, kMaxLegs> sin_weight{}, cos_weight{};
  /// The pairs the inter-leg coordination rules judge (icr.hpp), among the active legs: both legs
  /// of a contralateral pair active; consecutive active legs along one side (a lost leg between
  /// two is skipped: its neighbours become consecutive). Derived by the Make* functions.
  std::array<std::array<int, 2>, kMaxLegs / 2> contralateral_pairs{};
  int contralateral_count = 0;
  std::array<std::array<int, 2>, kMaxLegs> ipsilateral_pairs{};
  int ipsilateral_count = 0;
  /// The swing fraction of the cycle Δφ / 2π (duty factor = 1 − this).
  double SwingFraction() const;
  /// Duty factor β = 1 − Δφ/2π.
  double DutyFactor() const { return 1.0 - SwingFraction(); }
  /// Rebuilds `relations`, `sin_weight` and `cos_weight` from `delta` and `alpha`; call it after
  /// changing either by hand
  /// (MakeGaitPattern calls it).
  void UpdateRelations();
};

/// Δφ of Table 1: tripod π, transition 2π/3, wave π/3 (six legs).
double PhaseOffset(Gait gait);

/// The duty factor of a named gait on `n_legs` legs, or std::nullopt where the name does not exist
/// for that count: tripod 1/2, transition 2/3 (six legs); trot 1/2, walk 3/4 (four legs);
/// wave 1 − 1/N (any N: 5/6 for six legs, 3/4 — the walk — for four, 7/8 for eight).
std::optional<double> NamedDutyFactor(Gait gait, int n_legs);

/// Whether `beta` is a duty factor patterns are made for: in [1/2, 1). Below 1/2 more legs are in
/// the air than on the ground on average and Δφ would exceed π.
constexpr bool ValidDutyFactor(double beta) { return beta >= 0.5 && beta < 1.0; }

/// Builds the relations of §4.1 for `gait` on six legs: contralateral Δ_{2,1} = Δ_{4,3} =
/// Δ_{6,5} = −π, Δ_{1,2} = Δ_{3,4} = Δ_{5,6} = π; ipsilateral Δ_{1,5} = Δ_{2,6} = Δφ,
/// Δ_{3,5} = Δ_{4,6} = −Δφ; α = 1 on those ten relations, 0 elsewhere.
/// Exactly MakeGaitPattern(6, NamedDutyFactor(gait, 6), gait).
GaitPattern MakeGaitPattern(Gait gait);

/// MakeGaitPattern(Gait::kTripod), built once: the default of every LearnerParams (a controller's
/// parameters are default-constructed often, and a pattern takes microseconds to build).
const GaitPattern& TripodPattern();

/// The pattern for `n_legs` legs (ValidLegCount) with duty factor `beta` (ValidDutyFactor),
/// Δφ = 2π(1 − β): every contralateral pair in antiphase (Δ_{left,right} = π, Δ_{right,left} = −π);
/// along each side the target phase falls by Δφ from one leg to the next, front to back
/// (θ = −position·Δφ: the front leg lifts off last, a wave running forward), and every leg is
/// related to its neighbour one step nearer the side's reference leg — position
/// (n_legs/2 − 1)/2 rounded down: the middle leg for six legs, the front leg for four — in that
/// direction only (α = 1). For six legs these are exactly the paper's ten relations.
/// `name` is recorded as the pattern's gait.
GaitPattern MakeGaitPattern(int n_legs, double beta, Gait name = Gait::kCustom);

/// The named gait on `n_legs` legs; std::nullopt where NamedDutyFactor has none.
std::optional<GaitPattern> MakeNamedGaitPattern(int n_legs, Gait gait);

/// The pattern for the legs of `active` of the robot `intact` was made for (its n_legs and
/// intact_duty_factor; its own mask is ignored): the rule of docs/choices.md ("A gait for any
/// subset of legs"). In short: starting at the intact duty factor and going up the ladder
/// β = 1 − k/N (k = N/2 .. 1), take the first pattern whose active legs keep at least three feet
/// on the ground and at least one on each side at every moment of the cycle; the candidates at
/// each β are, first, the pattern of the smaller robot the active legs make when they are whole
/// contralateral pairs, then the intact robot's pattern restricted to the active legs. If no
/// candidate is statically stable (three legs or fewer, or one side empty) the result is the
/// restricted wave pattern, with `min_feet_down` saying what it keeps. Relations connect only
/// active legs (a lost leg between two of one side is bridged), so the phases of lost legs are left
/// where they are. AllLegs(n_legs) gives back MakeGaitPattern(n_legs, intact_duty_factor) exactly.
GaitPattern MaskGaitPattern(const GaitPattern& intact, LegMask active);

/// Fewest legs of `g.active` on the ground at any moment, when each active leg i lifts off
/// at phase θ_i (any phases meeting the pattern's relations) and swings for Δφ/2π of the cycle;
/// `both_sides` = at every moment at least one foot on each side is down.
struct Support {
  int min_feet_down = 0;
  bool both_sides = false;
};
Support SupportOf(const GaitPattern& g);

/// Target phases meeting the pattern's relations (one solution; legs outside `active` 0),
/// leg 0 of the active set — or the lowest active index — at phase 0. In [0, 2π).
LegVector TargetPhases(const GaitPattern& g);

/// "tripod", "transition", "wave", "trot", "walk", "custom".
std::string_view GaitName(Gait gait);
/// Inverse of GaitName; std::nullopt for an unknown name ("custom" is not parsed: use a duty factor).
std::optional<Gait> ParseGait(std::string_view name);

/// Largest |wrap(φ_i − φ_j − Δ_ij)| over the relations with α_ij > 0, rad, in [0, π]:
/// 0 when the phases meet the pattern exactly (the "order error" of the README and docs/glossary.md).
double OrderError(const GaitPattern& pattern, const LegVector& phases);

}  // namespace gaitgen
