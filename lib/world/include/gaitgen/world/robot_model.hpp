#pragma once
/// \file robot_model.hpp
/// A robot read from a URDF file (through urdfdom) into plain values: a tree of rigid links joined by
/// revolute, continuous or fixed joints. No Bullet here; `multibody.hpp` builds the simulation from it.

#include <Eigen/Geometry>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace gaitgen::world {

/// A link's mass properties: mass (kg, > 0), the centre-of-mass frame relative to the link frame
/// (`origin`, m and rad) and the inertia tensor about the centre of mass in that frame (kg·m²).
struct LinkInertial {
  double mass = 0.0;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
};

/// One collision primitive of a link, placed by `origin` in the link frame.
struct CollisionShape {
  enum class Type { kSphere, kBox, kCylinder };
  Type type = Type::kSphere;
  /// Sphere: (radius, 0, 0); box: full extents (x, y, z); cylinder (axis z): (radius, length, 0). m.
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
};

/// A rigid link. `parent_joint` indexes RobotModel::joints (−1 for the root).
struct RobotLink {
  std::string name;
  int parent_joint = -1;
  LinkInertial inertial;
  std::vector<CollisionShape> collisions;
  /// The link's <visual> primitives (sphere, box, cylinder; a mesh visual is skipped), for
  /// drawing it (the replay); the simulation uses only `collisions`.
  std::vector<CollisionShape> visuals;
};

/// A joint between two links. `origin` places the child link frame in the parent link frame at
/// q = 0; `axis` (unit) is in the child frame; positive q turns the child about it (right hand).
struct RobotJoint {
  enum class Type { kRevolute, kContinuous, kFixed };
  std::string name;
  Type type = Type::kFixed;
  int parent_link = -1;
  int child_link = -1;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  /// Position limits, rad (revolute only; ±infinity otherwise), lower ≤ upper.
  double lower = 0.0, upper = 0.0;
  /// Effort limit, N·m, and velocity limit, rad/s, as the URDF states them (0 when absent).
  double effort = 0.0, velocity = 0.0;
};

/// A whole robot. links[0] is the root; links are ordered parents first, and for k ≥ 1
/// links[k].parent_joint == k − 1 (joint k − 1 is the joint above link k).
struct RobotModel {
  std::string name;
  std::filesystem::path source;
  std::vector<RobotLink> links;
  std::vector<RobotJoint> joints;
  /// Index of the link called `name`, or std::nullopt.
  std::optional<int> LinkIndex(const std::string& name) const;
  /// Index of the joint called `name`, or std::nullopt.
  std::optional<int> JointIndex(const std::string& name) const;
  /// Sum of the link masses, kg.
  double TotalMass() const;
  /// Pose of every link frame in the root frame with all joints at q = 0.
  std::vector<Eigen::Isometry3d> ZeroPoseLinkFrames() const;
};

/// Why an inertia tensor is not physically valid (not symmetric, not positive definite, or its
/// principal moments break the triangle inequality I1 + I2 ≥ I3), or std::nullopt when it is.
std::optional<std::string> InertiaProblem(const Eigen::Matrix3d& inertia);

/// Reads and checks a URDF file. Throws std::runtime_error naming the file and the problem when the
/// file is missing or unreadable, does not parse, has a link without positive mass or with an
/// invalid inertia, a joint of an unsupported type (prismatic, floating, planar), or a mesh
/// collision geometry.
RobotModel LoadRobotModel(const std::filesystem::path& urdf);

/// The same from URDF text; `source` names it in messages.
RobotModel ParseRobotModel(const std::string& xml, const std::filesystem::path& source);

}  // namespace gaitgen::world
