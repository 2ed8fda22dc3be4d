#pragma once
/// \file multibody.hpp
/// Builds a Bullet btMultiBody (Featherstone articulated body, floating base) from a RobotModel:
/// Debian's Bullet has no URDF importer, so this is ours. Works for any tree of revolute,
/// continuous and fixed joints.
///
/// Bullet keeps each link in its principal centre-of-mass frame (diagonal inertia); the URDF frames
/// are recovered through `link_to_urdf`.
///
/// A link on a fixed joint can be merged into its parent (the default): one rigid body with the
/// summed mass and inertia and both links' shapes in one compound collider. That is the same
/// rigid body, with fewer links for every constraint row's response (a Featherstone pass over
/// the tree per row) and for the forward dynamics.

#include <btBulletDynamicsCommon.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "gaitgen/world/robot_model.hpp"

namespace gaitgen::world {

/// A robot in a Bullet world. Model link 0 is the base (Bullet link −1); every other model link
/// is the Bullet link `bullet_link[k]` (shared with its parent when merged).
struct MultiBodyRobot {
  std::unique_ptr<btMultiBody> body;
  /// Bullet link of model link k (−1: the base, or merged into it).
  std::vector<int> bullet_link;
  /// Bullet link that model joint j moves (−1 for a fixed joint that was merged).
  std::vector<int> joint_link;
  /// Collider of model link k (nullptr when it has no collision shape of its own, or its shapes
  /// went into the collider of the link it was merged into).
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  /// Model link of each collision shape: shape_link[k][c] for child c of the compound shape of
  /// collider k (a collider that is not a compound has the one entry k).
  std::vector<std::vector<int>> shape_link;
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
/// multiplies it with the ground's). `merge_fixed_links`: links on fixed joints become part of
/// their parent's Bullet link. Removing it again is up to the owner.
MultiBodyRobot BuildMultiBody(const RobotModel& model, const Eigen::Isometry3d& root_pose, btMultiBodyDynamicsWorld& world,
                              double link_friction = 1.0, bool merge_fixed_links = true);

/// Model link whose shape a contact touches: the contact is on the collider of Bullet link
/// `bullet_link` (btMultiBodyLinkCollider::m_link, −1 for the base), child shape `child` of its
/// compound (btManifoldPoint::m_index0 or m_index1; not used when the collider is no compound).
int ContactLink(const MultiBodyRobot& robot, int bullet_link, int child);

/// Removes `robot` from `world` (before destroying either).
void RemoveMultiBody(MultiBodyRobot& robot, btMultiBodyDynamicsWorld& world);

/// Pose of model link k's URDF frame in the world, from the current Bullet state.
Eigen::Isometry3d LinkPose(const MultiBodyRobot& robot, int k);

/// The world frame of every Bullet link (entry 1 + link; entry 0 the base), all in one pass from
/// the base out over the joint rotations and offsets Bullet cached for the step. LinkPose asks
/// Bullet for one link at a time, and Bullet walks from that link down to the base for the
/// origin and again for each of the three axes, so for every link of a leg that is a dozen
/// rotations where this takes one. The same frames up to rounding (the products associate the
/// other way). `frames` must hold getNumLinks() + 1 entries; nothing is allocated.
void BulletLinkFrames(const btMultiBody& body, std::vector<Eigen::Isometry3d>& frames);
/// LinkPose from frames of BulletLinkFrames.
Eigen::Isometry3d LinkPose(const MultiBodyRobot& robot, const std::vector<Eigen::Isometry3d>& frames, int k);

/// Conversions between Eigen and Bullet values.
inline btVector3 ToBt(const Eigen::Vector3d& v) { return btVector3(btScalar(v.x()), btScalar(v.y()), btScalar(v.z())); }
inline Eigen::Vector3d ToEigen(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }
btTransform ToBt(const Eigen::Isometry3d& t);
Eigen::Isometry3d ToEigen(const btTransform& t);
/// The rotation matrix of a unit quaternion.
Eigen::Matrix3d ToEigen(const btQuaternion& q);

}  // namespace gaitgen::world
