#pragma once
/// \file multibody.hpp
/// Builds a Bullet btMultiBody (Featherstone articulated body, floating base) from a RobotModel:
/// Debian's Bullet has no URDF importer, so this is ours. Works for any tree of revolute,
/// continuous and fixed joints.
///
/// Bullet keeps each link in its principal centre-of-mass frame (diagonal inertia); the URDF frames
/// are recovered through `link_to_urdf`.

#include <btBulletDynamicsCommon.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "gaitgen/world/robot_model.hpp"

namespace gaitgen::world {

/// A robot in a Bullet world. Bullet link index k − 1 is model link k (the base is model link 0);
/// joint j of the model moves Bullet link j.
struct MultiBodyRobot {
  std::unique_ptr<btMultiBody> body;
  /// Collider of model link k (nullptr when that link has no collision shape).
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  /// Every shape the colliders use (compound shapes and their children).
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  /// Transform from model link k's Bullet (principal, centre-of-mass) frame to its URDF frame.
  std::vector<Eigen::Isometry3d> link_to_urdf;
  /// Total mass, kg.
  double mass = 0.0;
};

/// Collision groups of the world: the robot collides with the ground only (no self-collision).
inline constexpr int kGroundGroup = 1;
inline constexpr int kRobotGroup = 2;

/// Builds `model` with its root URDF frame at `root_pose` (world frame) and all joints at 0, and
/// adds it with its colliders to `world`. Each collider gets friction `link_friction` (Bullet
/// multiplies it with the ground's). Removing it again is up to the owner.
MultiBodyRobot BuildMultiBody(const RobotModel& model, const Eigen::Isometry3d& root_pose, btMultiBodyDynamicsWorld& world,
                              double link_friction = 1.0);

/// Removes `robot` from `world` (before destroying either).
void RemoveMultiBody(MultiBodyRobot& robot, btMultiBodyDynamicsWorld& world);

/// Pose of model link k's URDF frame in the world, from the current Bullet state.
Eigen::Isometry3d LinkPose(const MultiBodyRobot& robot, int k);

/// Conversions between Eigen and Bullet values.
inline btVector3 ToBt(const Eigen::Vector3d& v) { return btVector3(btScalar(v.x()), btScalar(v.y()), btScalar(v.z())); }
inline Eigen::Vector3d ToEigen(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }
btTransform ToBt(const Eigen::Isometry3d& t);
Eigen::Isometry3d ToEigen(const btTransform& t);

}  // namespace gaitgen::world
