#include "gaitgen/world/leg_stepper.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace gaitgen::world {

void LegStepper::Trigger(double swing_s, double stance_s, const StepParams& p, double stride_scale) {
  swinging_ = true;
  t_ = 0.0;
  swing_s_ = swing_s;
  stride_scale_ = stride_scale;
  stance_speed_ = p.stride_m * stride_scale / stance_s;
  // A swing from a lifted foot starts up there; every other swing starts from the ground (0).
  start_ = Eigen::Vector3d(offset_.x(), offset_.y(), lifted_ ? offset_.z() : 0.0);
  lifted_ = false;
}

void LegStepper::Lift(double height_m) {
  lifted_ = true;
  swinging_ = false;
  lift_height_ = height_m;
}

Eigen::Vector3d LegStepper::Advance(double h, const StepParams& p) {
  const double half = 0.5 * p.stride_m * stride_scale_;
  if (lifted_) {
    // Towards (0, 0, lift height) no faster than a swing's foot: step height per tenth of a second.
    const double max_move = 10.0 * p.step_height_m * h;
    const Eigen::Vector3d target(0.0, 0.0, lift_height_);
    const Eigen::Vector3d d = target - offset_;
    offset_ += d.norm() > max_move ? Eigen::Vector3d(d.normalized() * max_move) : d;
    return offset_;
  }
  if (swinging_) {
    t_ += h;
    const double s = std::min(t_ / swing_s_, 1.0);
    const double a = std::min(s / p.air_fraction, 1.0);  // progress of the flight
    const double blend = 0.5 * (1.0 - std::cos(std::numbers::pi * a));
    offset_.x() = start_.x() + (half - start_.x()) * blend;
    offset_.y() = start_.y() * (1.0 - blend);
    offset_.z() = a < 1.0 ? start_.z() * (1.0 - blend) + p.step_height_m * std::sin(std::numbers::pi * a) : -p.press_m;
    if (s >= 1.0) swinging_ = false;
  } else {
    const double back = -half * (1.0 + p.overreach);
    offset_.x() = std::max(offset_.x() - stance_speed_ * h, back);
    offset_.z() = -p.press_m;
  }
  return offset_;
}

}  // namespace gaitgen::world
