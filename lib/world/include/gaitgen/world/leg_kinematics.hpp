#pragma once
/// \file leg_kinematics.hpp
/// Analytic kinematics of one coxa–femur–tibia leg. Conventions (models/README.md): the coxa joint
/// turns about the body's vertical axis; at zero angles the coxa and femur point radially outward
/// and horizontally, the tibia straight down; positive femur and tibia angles turn about the
/// leg's −y axis (femur up, tibia outward). "Foot" is the centre of the foot sphere.

#include <array>
#include <Eigen/Core>
#include <string>

#include "gaitgen/world/robot_model.hpp"

namespace gaitgen::world {

/// Joint angles (coxa, femur, tibia), rad.
using LegAngles = Eigen::Vector3d;

/// One leg's geometry in the body (root URDF) frame.
struct LegGeometry {
  /// Coxa joint position in the body frame, m.
  Eigen::Vector3d mount = Eigen::Vector3d::Zero();
  /// Direction the leg points at coxa angle 0 (about the body z axis from +x), rad.
  double mount_yaw = 0.0;
  /// Coxa axis → femur axis, femur axis → tibia axis, tibia axis → foot centre, m, each > 0.
  double coxa = 0.0, femur = 0.0, tibia = 0.0;
  /// Joint limits (coxa, femur, tibia), rad.
  LegAngles lower = LegAngles::Constant(-3.0), upper = LegAngles::Constant(3.0);
  /// Model link index of the foot and joint indices of coxa, femur, tibia.
  int foot_link = -1;
  std::array<int, 3> joints{-1, -1, -1};
};

/// Foot centre in the body frame for joint angles `q`.
Eigen::Vector3d LegForwardKinematics(const LegGeometry& leg, const LegAngles& q);

/// Result of the inverse kinematics.
struct LegIkResult {
  /// Joint angles, clamped into the joint limits.
  LegAngles q = LegAngles::Zero();
  /// False when the target was out of reach (then `q` reaches as far as it can towards it) or
  /// an angle had to be clamped into its limits.
  bool exact = true;
};

/// Joint angles that put the foot centre at `foot` (body frame), knee above the hip–foot line.
LegIkResult LegInverseKinematics(const LegGeometry& leg, const Eigen::Vector3d& foot);

/// Reads leg `name` (links `<name>_coxa|_femur|_tibia|_foot`, joints `<name>_coxa_joint|...`) from
/// `model`. Throws std::runtime_error naming the URDF and the joint when a part is missing or the
/// layout is not the one this analytic IK solves.
LegGeometry LegGeometryFromModel(const RobotModel& model, const std::string& name);

}  // namespace gaitgen::world
