#pragma once
/// \file accuracy.hpp
/// Accuracy of the world's physics settings against a reference: the same walks (CPG × gait ×
/// seed) run once at a fine reference setting and once at each setting under test, and every
/// figure the suite judges a walk by is compared walk for walk. This is what says whether a
/// faster world still has the same physics (`gaitgen world-accuracy`, tests/world/accuracy_test).
///
/// Lift-off times: the controller does not see the physics (adapt = off), so its k-th lift-off
/// trigger of a leg comes at the same CPG time in every setting (up to one physics step). The
/// lift-off compared is the first physics step after that trigger at which the foot has no
/// contact: the k-th lift-off of a leg in the candidate against the k-th in the reference.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "gaitgen/core/controller.hpp"
#include "gaitgen/world/walker.hpp"

namespace gaitgen::world {

/// A named physics setting (everything else of the walk stays at its defaults).
struct WorldSetting {
  std::string name;
  WorldParams world{};
};

/// The reference: a 2.5 ms step (4× finer than the default) with 40 solver iterations, the feet
/// merged into their tibiae and the servo rows warm-started (the best-converged solve), the servo
/// rows one-sided with Bullet's responses (bit-identical to Bullet's joint motors), the contact
/// rows and iterations Bullet's (so the reference has not moved since it was introduced); every
/// other field written out at Bullet's defaults.
WorldSetting ReferenceSetting();
/// The world's defaults (WorldParams{}), named "default".
WorldSetting DefaultSetting();
/// The settings the world had before the speed work (10 ms, 10 iterations, the feet as links of
/// their own, no warm start of the servo rows, Bullet's joint motors), named "before".
WorldSetting BeforeSetting();

/// Changes one physics field of `world` by name (WorldFieldNames). Throws std::invalid_argument
/// naming the key and the value when either is not valid.
void SetWorldField(WorldParams& world, const std::string& key, double value);
/// The fields SetWorldField knows, in the order above.
const std::vector<std::string>& WorldFieldNames();

/// The figures of one walk the comparison looks at.
struct AccuracyWalk {
  CpgKind cpg = CpgKind::kMatsuoka;
  Gait gait = Gait::kTripod;
  std::uint64_t seed = 1;
  double distance_m = 0.0, mean_speed_mps = 0.0;
  std::array<double, kLegs> duty_factor{};
  /// Mean body height and its range (max − min) after the transient, m.
  double body_height_m = 0.0, height_range_m = 0.0;
  /// Roll and pitch ranges (max − min) after the transient, rad.
  double roll_range_rad = 0.0, pitch_range_rad = 0.0;
  long icr_violations = 0;
  bool fell = false, diverged = false;
  /// Per leg: the time of the first contact loss after each lift-off trigger, s of walking time.
  std::array<std::vector<double>, kLegs> lift_off_s;
  /// Wall time of the walking per physics step, s (not deterministic).
  double wall_per_step_s = 0.0;
};

/// Walks `cpg`, `gait`, `seed` for `duration_s` at `world` (learn-first, adapt off) and measures it.
AccuracyWalk MeasureAccuracyWalk(CpgKind cpg, Gait gait, std::uint64_t seed, double duration_s, const WorldParams& world);

/// One walk of a candidate against the same walk of the reference.
struct AccuracyDifference {
  /// (candidate − reference) / max(|reference|, 0.1 m); mean speed's is the same number.
  double distance_rel = 0.0;
  /// Largest |candidate − reference| over the six duty factors.
  double duty_abs = 0.0;
  /// |candidate − reference| of the mean body height, m, and of the height range, m.
  double height_abs_m = 0.0, height_range_abs_m = 0.0;
  /// |candidate − reference| of the roll and pitch ranges, rad.
  double roll_range_abs_rad = 0.0, pitch_range_abs_rad = 0.0;
  /// Candidate's ICR violations minus the reference's (> 0: new violations).
  long new_icr = 0;
  /// The candidate fell or diverged where the reference did not.
  bool new_fall = false;
  /// Mean and largest |candidate − reference| of the matched lift-off times, s, and how many matched.
  double lift_off_mean_abs_s = 0.0, lift_off_max_abs_s = 0.0;
  long lift_offs_matched = 0;
};

AccuracyDifference Compare(const AccuracyWalk& candidate, const AccuracyWalk& reference);

/// What a setting must stay within, walk for walk, against the reference. Why these values:
/// README "World speed and accuracy" and the field comments.
struct AccuracyTolerances {
  /// Distance (and mean speed): 5%. The suite's distance checks are coarser (a fraction of a
  /// metre over 60 s); the run-to-run spread over seeds is larger than this.
  double distance_rel = 0.05;
  /// Duty factors: 0.02, two 10 ms steps of a 1.1 s cycle, where contact timing is resolved.
  double duty_abs = 0.02;
  /// Mean body height: 3 mm (3.5% of the 85 mm standing height).
  double height_abs_m = 0.003;
  /// Roll and pitch ranges: 0.03 rad (1.7°), well below the 1 rad fall limit.
  double tilt_range_abs_rad = 0.03;
  /// Mean lift-off time: 20 ms, half the gait monitor's 40 ms contact-timing tolerance, so a
  /// shift cannot flip an ICR verdict by itself.
  double lift_off_mean_abs_s = 0.02;
};

/// Whether `d` is within `tol` (no new ICR violations or falls either); `why` gets the first
/// figure outside, with its value and the bound, when not null.
bool WithinTolerances(const AccuracyDifference& d, const AccuracyTolerances& tol, std::string* why = nullptr);

/// The walks every setting runs: every CPG × gait (tripod, transition, wave) × seeds.
struct AccuracyCase {
  CpgKind cpg;
  Gait gait;
  std::uint64_t seed;
};
std::vector<AccuracyCase> AccuracyCases(const std::vector<std::uint64_t>& seeds);

}  // namespace gaitgen::world
