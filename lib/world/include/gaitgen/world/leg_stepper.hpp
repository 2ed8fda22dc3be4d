#pragma once
/// \file leg_stepper.hpp
/// The predefined foot trajectory of one leg (paper §5): a lift-off trigger starts a swing (foot
/// raised and carried forward to the front of its stride), then a stance (foot on the ground,
/// pushed back at constant speed) lasts until the next trigger. Body frame, x forward, z up.

#include <algorithm>
#include <Eigen/Core>

namespace gaitgen::world {

/// Shape of the steps (documented defaults, chosen for a stable forward walk of the PhantomX model).
struct StepParams {
  /// Stride: fore–aft travel of a foot per cycle, m, > 0.
  double stride_m = 0.06;
  /// Height the foot is lifted to at mid-swing, m, > 0.
  double step_height_m = 0.03;
  /// Fraction of the swing time spent in the air; the rest the foot waits on the ground at the
  /// front of its stride, so a leg lands just before the next leg in the gait lifts. In (0, 1].
  double air_fraction = 0.92;
  /// Depth the foot target is set below the ground at touchdown, m, ≥ 0 (keeps the foot loaded).
  double press_m = 0.002;
  /// A late trigger lets the stance carry on past the back of the stride by this fraction of the
  /// half stride before the foot stops, ≥ 0.
  double overreach = 0.5;
};

/// One leg's trajectory state.
class LegStepper {
 public:
  /// Starts a swing of `swing_s` seconds from wherever the foot is now (relative to neutral); the
  /// stance that follows moves the foot back a whole stride in `stance_s` seconds. Both > 0.
  /// `stride_scale` > 0 scales this step's stride (and so its stance speed); 1 is StepParams' own.
  void Trigger(double swing_s, double stance_s, const StepParams& p, double stride_scale = 1.0);
  /// Advances by `h` s and returns the foot target relative to the leg's neutral stance point.
  Eigen::Vector3d Advance(double h, const StepParams& p);
  /// Takes the leg out of the gait: its foot rises to `height_m` above the neutral point (at the
  /// neutral x and y) at a swing's pace and is held there until the next Trigger, whose swing
  /// starts from up there.
  void Lift(double height_m);
  /// Whether the leg is lifted out of the gait.
  bool lifted() const { return lifted_; }
  /// Moves the neutral point the offsets are measured from by `shift` (body frame, m): the foot
  /// target stays where it is in the body, expressed against the new neutral point.
  void Rebase(const Eigen::Vector3d& shift) { offset_ -= shift; }
  /// Whether the leg is in its swing (including the wait on the ground at its end).
  bool swinging() const { return swinging_; }
  /// Fraction of the current swing done, in [0, 1] (1 when not swinging).
  double swing_progress() const { return swinging_ ? std::min(t_ / swing_s_, 1.0) : 1.0; }
  /// Current foot target relative to neutral, m.
  const Eigen::Vector3d& offset() const { return offset_; }

 private:
  bool swinging_ = false;
  bool lifted_ = false;
  double lift_height_ = 0.0;
  double t_ = 0.0, swing_s_ = 1.0, stance_speed_ = 0.0, stride_scale_ = 1.0;
  Eigen::Vector3d start_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d offset_ = Eigen::Vector3d::Zero();
};

}  // namespace gaitgen::world
