#pragma once
/// \file leg_loss.hpp
/// Walking on after a leg fails: which legs carry load (told by the event, or detected from what a
/// robot senses), the stance the remaining legs take, and the static stability margin. Pure
/// computation on fixed-size arrays; no Bullet, no allocation.
///
/// Definitions (one meaning everywhere: README, tests, suite results):
/// - A leg *carries load* when its servos hold. The world tells the controller the set of legs
///   that carry load (the load mask, bit i = leg i); the controller re-orders its phases for them.
/// - `told`: the mask follows the disable_leg / enable_leg events themselves.
/// - `detect`: the mask follows LegLossDetector, which sees only each leg's joint tracking error
///   (the largest |commanded − measured angle| over its three joints): the quantities a robot's
///   servos report. It never reads the event or the servos' enabled state.
/// - Static stability margin: the signed horizontal distance from the projection of the whole
///   robot's centre of mass to the edge of the support polygon, the convex hull of the feet on the
///   ground of the legs whose servos hold (a limp leg's foot carries no load). Positive inside,
///   negative outside; with fewer than three feet down the polygon has no inside and the margin is
///   minus the distance to the segment or point; with no foot down it is undefined (NaN).

#include <array>
#include <cstdint>
#include <Eigen/Core>
#include <limits>
#include <optional>
#include <string_view>

#include "gaitgen/core/gait_pattern.hpp"

namespace gaitgen::world {

/// How the world tells the controller which legs carry load.
enum class LegAdapt {
  /// Never: the controller keeps its six-leg pattern whatever happens (the world before issue 11).
  kOff,
  /// From the event: disable_leg / enable_leg change the load mask at once.
  kTold,
  /// From the joint tracking errors (LegLossDetector), never from the event.
  kDetect,
};

/// "off", "told", "detect" and back.
std::string_view LegAdaptName(LegAdapt adapt);
std::optional<LegAdapt> ParseLegAdapt(std::string_view name);

/// Every leg carries load.
inline constexpr std::uint8_t kAllLegs = (1u << kLegs) - 1u;

/// Detection thresholds and the stance of the remaining legs (documented defaults).
struct LegLossParams {
  /// Tracking error that counts as evidence of a failed leg, rad, > 0. A holding AX-18A servo
  /// tracks its trajectory within about 0.1 rad while walking, also on 1 cm rough terrain and
  /// under a 15 N push; a limp leg hangs or lies 0.5–1.5 rad from its target.
  double lost_error_rad = 0.35;
  /// Evidence needed before a leg is declared lost, s, > 0. Evidence accumulates while the error
  /// is above lost_error_rad and drains at the same rate while it is below, so a foot caught on
  /// a bump for a few tenths of a second is not a loss.
  double lost_after_s = 0.4;
  /// A lost leg is declared back once its error stays below this, rad, > 0, ...
  double recovered_error_rad = 0.1;
  /// ... for this long without a break, s, > 0.
  double recovered_after_s = 1.0;
  /// The neighbours of a lost leg on its side move their neutral foot points this fraction of the
  /// fore–aft distance towards the lost leg's, in [0, 1) (a lost middle leg: front and hind
  /// neighbours towards the middle; a lost front or hind leg: the middle neighbour towards it).
  double neighbour_shift = 0.4;
  /// Every remaining foot moves this far towards the lost leg (horizontally, along the direction
  /// from the body centre to the lost leg's neutral point), m, ≥ 0: the body, and its centre of
  /// mass, shift away from the gap. Opposite losses (both middles) cancel.
  double body_shift_m = 0.015;
  /// A lost leg's foot is held this far above its neutral point, m, ≥ 0, out of the way.
  double lift_height_m = 0.04;
  /// While a leg is lost, each step's stride is scaled by the stance fraction (1 − swing fraction)
  /// of the pattern in force over the one walked on all legs, so that the feet push the body at
  /// the speed of the gait walked before; at most this factor, ≥ 1 (1 turns it off).
  double max_stride_scale = 1.5;
  /// While a leg is lost, the stride of each side is scaled by 1 ± heading_gain · (yaw − yaw at the
  /// loss) (the left side +), so that the side with fewer feet does not turn the robot: rad⁻¹,
  /// ≥ 0 (0 turns it off). The correction is clamped to ±max_heading_correction, in [0, 1).
  double heading_gain = 3.0;
  double max_heading_correction = 0.4;
  /// While a leg is lost, the remaining legs lift off when the controller's phase estimate
  /// (eq. 10) passes their phases φ_i (eq. 3, re-ordered for the load mask), once per cycle,
  /// instead of at the peaks of the controller's leg outputs. The phases meet the new pattern
  /// within about 4 cycles of a loss (order error < 0.04 rad), but the leg outputs' RBF centres
  /// re-learn the new timing far more slowly: on their peaks the two legs left on the side of a
  /// lost middle leg lift off within 0.07 s of each other, and that side has no foot down for a
  /// third of a cycle (the walk keeps about half its speed). false: the controller's own triggers
  /// throughout. The controller's triggers stay what Walker::triggers reports.
  bool phase_timed_lift_off = true;
};

/// Decides from the joint tracking errors which legs carry load. Fixed size; no allocation.
class LegLossDetector {
 public:
  explicit LegLossDetector(const LegLossParams& params = {}) : params_(params) {}
  /// Feeds one step of `h` s: the tracking error of each leg, rad. Returns the load mask.
  std::uint8_t Update(double h, const std::array<double, kLegs>& tracking_error);
  std::uint8_t load_mask() const { return mask_; }

 private:
  LegLossParams params_;
  std::uint8_t mask_ = kAllLegs;
  std::array<double, kLegs> evidence_{};  // s above lost_error_rad, net of the time below
  std::array<double, kLegs> healthy_{};   // s below recovered_error_rad without a break (lost legs)
};

/// The neutral foot points (body frame) the legs of `load_mask` walk around, from the six-leg
/// ones: the shifts of LegLossParams for every leg outside the mask. All six legs: unchanged.
/// Legs outside the mask keep their own point.
std::array<Eigen::Vector3d, kLegs> AdaptedNeutral(const std::array<Eigen::Vector3d, kLegs>& neutral, std::uint8_t load_mask,
                                                  const LegLossParams& params);

/// Static stability margin (definition above) of `com` against the feet of `support` (bit i:
/// foot i, at `feet[i]`), m. NaN when `support` is empty.
double StabilityMargin(const Eigen::Vector2d& com, const std::array<Eigen::Vector2d, kLegs>& feet, std::uint8_t support);

/// Minimum, mean and positive fraction of the stability margin over a stretch of steps.
struct StabilityTally {
  /// Steps counted, steps with a positive margin (NaN counts as not positive).
  long steps = 0, positive = 0;
  /// Smallest margin seen (NaN steps excluded; +inf before any), m, and the sum for the mean.
  double min_m = std::numeric_limits<double>::infinity(), sum_m = 0.0;
  long finite = 0;
  void Add(double margin);
  /// positive / steps (NaN when no step was counted).
  double PositiveFraction() const;
  /// Smallest margin, NaN when no finite one was counted.
  double Min() const;
  double Mean() const;
};

}  // namespace gaitgen::world
