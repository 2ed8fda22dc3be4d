#include "gaitgen/world/multibody.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <stdexcept>

namespace gaitgen::world {

btTransform ToBt(const Eigen::Isometry3d& t) {
  const Eigen::Quaterniond q(t.rotation());
  return btTransform(btQuaternion(btScalar(q.x()), btScalar(q.y()), btScalar(q.z()), btScalar(q.w())), ToBt(Eigen::Vector3d(t.translation())));
}

Eigen::Isometry3d ToEigen(const btTransform& t) {
  const btQuaternion q = t.getRotation();
  Eigen::Isometry3d e = Eigen::Isometry3d::Identity();
  e.linear() = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).normalized().toRotationMatrix();
  e.translation() = ToEigen(t.getOrigin());
  return e;
}

namespace {

btQuaternion ToBtQuat(const Eigen::Matrix3d& r) {
  const Eigen::Quaterniond q(r);
  return btQuaternion(btScalar(q.x()), btScalar(q.y()), btScalar(q.z()), btScalar(q.w()));
}

/// The principal frame of an inertia tensor: rotation R (columns = principal axes, right-handed)
/// and the diagonal moments, so that inertia = R diag(moments) Rᵀ.
void PrincipalAxes(const Eigen::Matrix3d& inertia, Eigen::Matrix3d& r, Eigen::Vector3d& moments) {
  // A diagonal tensor keeps the URDF axes exactly (no rounding from the eigen-solver).
  if ((inertia - Eigen::Matrix3d(inertia.diagonal().asDiagonal())).cwiseAbs().maxCoeff() == 0.0) {
    r.setIdentity();
    moments = inertia.diagonal();
    return;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(inertia);
  r = eig.eigenvectors();
  if (r.determinant() < 0.0) r.col(2) = -r.col(2);
  moments = eig.eigenvalues();
}

std::unique_ptr<btCollisionShape> MakeShape(const CollisionShape& s) {
  switch (s.type) {
    case CollisionShape::Type::kSphere:
      return std::make_unique<btSphereShape>(btScalar(s.size[0]));
    case CollisionShape::Type::kBox:
      return std::make_unique<btBoxShape>(ToBt(Eigen::Vector3d(0.5 * s.size)));
    case CollisionShape::Type::kCylinder:
      return std::make_unique<btCylinderShapeZ>(btVector3(btScalar(s.size[0]), btScalar(s.size[0]), btScalar(0.5 * s.size[1])));
  }
  return nullptr;
}

}  // namespace

MultiBodyRobot BuildMultiBody(const RobotModel& model, const Eigen::Isometry3d& root_pose, btMultiBodyDynamicsWorld& world,
                              double link_friction) {
  if (model.links.empty()) throw std::runtime_error(fmt::format("URDF {}: no links", model.source.string()));
  const std::size_t n = model.links.size();
  MultiBodyRobot robot;
  robot.mass = model.TotalMass();
  // World poses (at q = 0) of every URDF link frame and of every Bullet frame.
  const std::vector<Eigen::Isometry3d> urdf_frames = model.ZeroPoseLinkFrames();
  std::vector<Eigen::Isometry3d> bullet_frames(n);
  std::vector<Eigen::Vector3d> moments(n);
  robot.link_to_urdf.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    Eigen::Matrix3d r;
    PrincipalAxes(model.links[k].inertial.inertia, r, moments[k]);
    Eigen::Isometry3d urdf_to_bullet = model.links[k].inertial.origin;
    urdf_to_bullet.linear() = urdf_to_bullet.linear() * r;
    bullet_frames[k] = root_pose * urdf_frames[k] * urdf_to_bullet;
    robot.link_to_urdf[k] = urdf_to_bullet.inverse();
  }

  const RobotLink& root = model.links[0];
  robot.body = std::make_unique<btMultiBody>(static_cast<int>(n - 1), btScalar(root.inertial.mass), ToBt(moments[0]),
                                             /*fixedBase=*/false, /*canSleep=*/false);
  btMultiBody& mb = *robot.body;
  mb.setBaseWorldTransform(ToBt(bullet_frames[0]));
  for (std::size_t k = 1; k < n; ++k) {
    const RobotJoint& j = model.joints[static_cast<std::size_t>(model.links[k].parent_joint)];
    const std::size_t p = static_cast<std::size_t>(j.parent_link);
    const Eigen::Isometry3d& bp = bullet_frames[p];
    const Eigen::Isometry3d& bc = bullet_frames[k];
    const Eigen::Vector3d pivot = (root_pose * urdf_frames[k]).translation();  // joint frame = child URDF frame
    const btQuaternion parent_to_this = ToBtQuat(bc.linear().transpose() * bp.linear());
    const btVector3 parent_com_to_pivot = ToBt(Eigen::Vector3d(bp.linear().transpose() * (pivot - bp.translation())));
    const btVector3 pivot_to_com = ToBt(Eigen::Vector3d(bc.linear().transpose() * (bc.translation() - pivot)));
    const int link = static_cast<int>(k) - 1, parent = static_cast<int>(p) - 1;
    const btScalar mass = btScalar(model.links[k].inertial.mass);
    if (j.type == RobotJoint::Type::kFixed) {
      mb.setupFixed(link, mass, ToBt(moments[k]), parent, parent_to_this, parent_com_to_pivot, pivot_to_com);
    } else {
      const Eigen::Vector3d axis_world = (root_pose * urdf_frames[k]).linear() * j.axis;
      const btVector3 axis = ToBt(Eigen::Vector3d(bc.linear().transpose() * axis_world));
      mb.setupRevolute(link, mass, ToBt(moments[k]), parent, parent_to_this, axis, parent_com_to_pivot, pivot_to_com,
                       /*disableParentCollision=*/true);
    }
  }
  mb.finalizeMultiDof();
  mb.setHasSelfCollision(false);
  world.addMultiBody(&mb);

  // Colliders: one per link with shapes; a compound only when the shape is offset from the Bullet frame.
  robot.colliders.resize(n);
  btAlignedObjectArray<btQuaternion> scratch_q;
  btAlignedObjectArray<btVector3> scratch_m;
  mb.forwardKinematics(scratch_q, scratch_m);
  for (std::size_t k = 0; k < n; ++k) {
    const RobotLink& l = model.links[k];
    if (l.collisions.empty()) continue;
    const int link = static_cast<int>(k) - 1;
    btCollisionShape* shape = nullptr;
    const Eigen::Isometry3d first = robot.link_to_urdf[k] * l.collisions[0].origin;
    const bool offset = !first.matrix().isApprox(Eigen::Matrix4d::Identity(), 1e-12);
    if (l.collisions.size() == 1 && !offset) {
      robot.shapes.push_back(MakeShape(l.collisions[0]));
      shape = robot.shapes.back().get();
    } else {
      auto compound = std::make_unique<btCompoundShape>(/*enableDynamicAabbTree=*/false, static_cast<int>(l.collisions.size()));
      for (const CollisionShape& c : l.collisions) {
        robot.shapes.push_back(MakeShape(c));
        compound->addChildShape(ToBt(robot.link_to_urdf[k] * c.origin), robot.shapes.back().get());
      }
      robot.shapes.push_back(std::move(compound));
      shape = robot.shapes.back().get();
    }
    auto collider = std::make_unique<btMultiBodyLinkCollider>(&mb, link);
    collider->setCollisionShape(shape);
    collider->setFriction(btScalar(link_friction));
    collider->setWorldTransform(ToBt(bullet_frames[k]));
    world.addCollisionObject(collider.get(), kRobotGroup, kGroundGroup);
    if (link < 0) mb.setBaseCollider(collider.get());
    else mb.getLink(link).m_collider = collider.get();
    robot.colliders[k] = std::move(collider);
  }
  return robot;
}

void RemoveMultiBody(MultiBodyRobot& robot, btMultiBodyDynamicsWorld& world) {
  for (auto& c : robot.colliders)
    if (c) world.removeCollisionObject(c.get());
  if (robot.body) world.removeMultiBody(robot.body.get());
}

Eigen::Isometry3d LinkPose(const MultiBodyRobot& robot, int k) {
  const btMultiBody& mb = *robot.body;
  btTransform t;
  if (k == 0) {
    t = mb.getBaseWorldTransform();
  } else {
    const int link = k - 1;
    t.setOrigin(mb.localPosToWorld(link, btVector3(0, 0, 0)));
    t.setBasis(mb.localFrameToWorld(link, btMatrix3x3::getIdentity()));  // columns: the link's axes in the world
  }
  return ToEigen(t) * robot.link_to_urdf[static_cast<std::size_t>(k)];
}

}  // namespace gaitgen::world
