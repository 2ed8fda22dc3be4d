#include "gaitgen/world/multibody.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <stdexcept>

namespace gaitgen::world {

btTransform ToBt(const Eigen::Isometry3d& t) {
  const Eigen::Quaterniond q(t.rotation());
  return btTransform(btQuaternion(btScalar(q.x()), btScalar(q.y()), btScalar(q.z()), btScalar(q.w())),
                     ToBt(Eigen::Vector3d(t.translation())));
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
    case CollisionShape::Type::kSphere: return std::make_unique<btSphereShape>(btScalar(s.size[0]));
    case CollisionShape::Type::kBox: return std::make_unique<btBoxShape>(ToBt(Eigen::Vector3d(0.5 * s.size)));
    case CollisionShape::Type::kCylinder:
      return std::make_unique<btCylinderShapeZ>(btVector3(btScalar(s.size[0]), btScalar(s.size[0]), btScalar(0.5 * s.size[1])));
  }
  return nullptr;
}

}  // namespace

namespace {

/// The rigid bodies of a model: body[k] is the model link whose Bullet link carries link k (k
/// itself unless k hangs on a fixed joint that is merged), and each body's mass properties
/// summed over its links, in the body's URDF frame.
struct Bodies {
  std::vector<int> body;
  std::vector<LinkInertial> inertial;
};

Bodies GroupIntoBodies(const RobotModel& model, const std::vector<Eigen::Isometry3d>& urdf_frames, bool merge_fixed_links) {
  const std::size_t n = model.links.size();
  Bodies b;
  b.body.resize(n);
  b.inertial.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const int pj = model.links[k].parent_joint;
    const RobotJoint* j = pj < 0 ? nullptr : &model.joints[static_cast<std::size_t>(pj)];
    const bool merged = merge_fixed_links && j != nullptr && j->type == RobotJoint::Type::kFixed;
    b.body[k] = merged ? b.body[static_cast<std::size_t>(j->parent_link)] : static_cast<int>(k);
  }
  // Sum masses, centres of mass and inertias (parallel axis theorem) in each body's frame.
  for (std::size_t owner = 0; owner < n; ++owner) {
    if (b.body[owner] != static_cast<int>(owner)) continue;
    const Eigen::Isometry3d to_owner = urdf_frames[owner].inverse();
    double mass = 0.0;
    Eigen::Vector3d moment = Eigen::Vector3d::Zero();
    int members = 0;
    for (std::size_t k = 0; k < n; ++k)
      if (b.body[k] == static_cast<int>(owner)) {
        const LinkInertial& li = model.links[k].inertial;
        mass += li.mass;
        moment += li.mass * (to_owner * urdf_frames[k] * li.origin).translation();
        ++members;
      }
    if (members == 1) {
      b.inertial[owner] = model.links[owner].inertial;  // exactly the URDF's (no rounding)
      continue;
    }
    const Eigen::Vector3d com = moment / mass;
    Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
    for (std::size_t k = 0; k < n; ++k)
      if (b.body[k] == static_cast<int>(owner)) {
        const LinkInertial& li = model.links[k].inertial;
        const Eigen::Isometry3d frame = to_owner * urdf_frames[k] * li.origin;
        const Eigen::Vector3d r = frame.translation() - com;
        inertia += frame.linear() * li.inertia * frame.linear().transpose() +
                   li.mass * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
      }
    b.inertial[owner].mass = mass;
    b.inertial[owner].origin = Eigen::Isometry3d::Identity();
    b.inertial[owner].origin.translation() = com;
    b.inertial[owner].inertia = 0.5 * (inertia + inertia.transpose());
  }
  return b;
}

/// Colliders: one per body with shapes (its own and its merged links'); a compound when there are
/// several shapes or one is offset from the Bullet frame.
void AddColliders(const RobotModel& model, const Bodies& bodies, const std::vector<Eigen::Isometry3d>& bullet_frames,
                  double link_friction, btMultiBodyDynamicsWorld& world, MultiBodyRobot& robot) {
  const std::size_t n = model.links.size();
  btMultiBody& mb = *robot.body;
  robot.colliders.resize(n);
  robot.shape_link.resize(n);
  btAlignedObjectArray<btQuaternion> scratch_q;
  btAlignedObjectArray<btVector3> scratch_m;
  mb.forwardKinematics(scratch_q, scratch_m);
  for (std::size_t k = 0; k < n; ++k) {
    if (bodies.body[k] != static_cast<int>(k)) continue;
    std::vector<std::pair<int, const CollisionShape*>> shapes;  // (model link, shape)
    for (std::size_t m = k; m < n; ++m)
      if (bodies.body[m] == static_cast<int>(k))
        for (const CollisionShape& c : model.links[m].collisions) shapes.emplace_back(static_cast<int>(m), &c);
    if (shapes.empty()) continue;
    const int link = robot.bullet_link[k];
    btCollisionShape* shape = nullptr;
    const auto placed = [&](const std::pair<int, const CollisionShape*>& s) {
      return robot.link_to_urdf[static_cast<std::size_t>(s.first)] * s.second->origin;
    };
    const bool offset = !placed(shapes[0]).matrix().isApprox(Eigen::Matrix4d::Identity(), 1e-12);
    if (shapes.size() == 1 && !offset) {
      robot.shapes.push_back(MakeShape(*shapes[0].second));
      shape = robot.shapes.back().get();
      robot.shape_link[k] = {static_cast<int>(k)};
    } else {
      auto compound = std::make_unique<btCompoundShape>(/*enableDynamicAabbTree=*/false, static_cast<int>(shapes.size()));
      for (const auto& s : shapes) {
        robot.shapes.push_back(MakeShape(*s.second));
        compound->addChildShape(ToBt(placed(s)), robot.shapes.back().get());
        robot.shape_link[k].push_back(s.first);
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
}

}  // namespace

MultiBodyRobot BuildMultiBody(const RobotModel& model, const Eigen::Isometry3d& root_pose, btMultiBodyDynamicsWorld& world,
                              double link_friction, bool merge_fixed_links) {
  if (model.links.empty()) throw std::runtime_error(fmt::format("URDF {}: no links", model.source.string()));
  const std::size_t n = model.links.size();
  MultiBodyRobot robot;
  robot.mass = model.TotalMass();
  // World poses (at q = 0) of every URDF link frame and of every Bullet frame.
  const std::vector<Eigen::Isometry3d> urdf_frames = model.ZeroPoseLinkFrames();
  const Bodies bodies = GroupIntoBodies(model, urdf_frames, merge_fixed_links);
  std::vector<Eigen::Isometry3d> bullet_frames(n);
  std::vector<Eigen::Vector3d> moments(n);
  robot.link_to_urdf.resize(n);
  robot.bullet_link.assign(n, -1);
  robot.joint_link.assign(model.joints.size(), -1);
  int bullet_links = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const auto owner = static_cast<std::size_t>(bodies.body[k]);
    if (owner == k) {
      Eigen::Matrix3d r;
      PrincipalAxes(bodies.inertial[k].inertia, r, moments[k]);
      Eigen::Isometry3d urdf_to_bullet = bodies.inertial[k].origin;
      urdf_to_bullet.linear() = urdf_to_bullet.linear() * r;
      bullet_frames[k] = root_pose * urdf_frames[k] * urdf_to_bullet;
      robot.link_to_urdf[k] = urdf_to_bullet.inverse();
      if (k > 0) robot.bullet_link[k] = bullet_links++;
    } else {
      // A merged link: its URDF frame is fixed in its owner's Bullet frame.
      robot.link_to_urdf[k] = robot.link_to_urdf[owner] * urdf_frames[owner].inverse() * urdf_frames[k];
      robot.bullet_link[k] = robot.bullet_link[owner];
    }
  }

  const LinkInertial& root = bodies.inertial[0];
  robot.body = std::make_unique<btMultiBody>(bullet_links, btScalar(root.mass), ToBt(moments[0]),
                                             /*fixedBase=*/false, /*canSleep=*/false);
  btMultiBody& mb = *robot.body;
  mb.setBaseWorldTransform(ToBt(bullet_frames[0]));
  for (std::size_t k = 1; k < n; ++k) {
    if (bodies.body[k] != static_cast<int>(k)) continue;
    const auto ji = static_cast<std::size_t>(model.links[k].parent_joint);
    const RobotJoint& j = model.joints[ji];
    const auto p = static_cast<std::size_t>(bodies.body[static_cast<std::size_t>(j.parent_link)]);
    const Eigen::Isometry3d& bp = bullet_frames[p];
    const Eigen::Isometry3d& bc = bullet_frames[k];
    const Eigen::Vector3d pivot = (root_pose * urdf_frames[k]).translation();  // joint frame = child URDF frame
    const btQuaternion parent_to_this = ToBtQuat(bc.linear().transpose() * bp.linear());
    const btVector3 parent_com_to_pivot = ToBt(Eigen::Vector3d(bp.linear().transpose() * (pivot - bp.translation())));
    const btVector3 pivot_to_com = ToBt(Eigen::Vector3d(bc.linear().transpose() * (bc.translation() - pivot)));
    const int link = robot.bullet_link[k], parent = robot.bullet_link[p];
    robot.joint_link[ji] = link;
    const btScalar mass = btScalar(bodies.inertial[k].mass);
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

  AddColliders(model, bodies, bullet_frames, link_friction, world, robot);
  return robot;
}

int ContactLink(const MultiBodyRobot& robot, int bullet_link, int child) {
  // The owner of a Bullet link is the first model link mapped to it (parents come first).
  int owner = 0;
  if (bullet_link >= 0)
    for (std::size_t k = 1; k < robot.bullet_link.size(); ++k)
      if (robot.bullet_link[k] == bullet_link) {
        owner = static_cast<int>(k);
        break;
      }
  const std::vector<int>& links = robot.shape_link[static_cast<std::size_t>(owner)];
  if (child >= 0 && static_cast<std::size_t>(child) < links.size()) return links[static_cast<std::size_t>(child)];
  return owner;
}

void RemoveMultiBody(MultiBodyRobot& robot, btMultiBodyDynamicsWorld& world) {
  for (auto& c : robot.colliders)
    if (c) world.removeCollisionObject(c.get());
  if (robot.body) world.removeMultiBody(robot.body.get());
}

Eigen::Isometry3d LinkPose(const MultiBodyRobot& robot, int k) {
  const btMultiBody& mb = *robot.body;
  btTransform t;
  const int link = robot.bullet_link[static_cast<std::size_t>(k)];
  if (link < 0) {
    t = mb.getBaseWorldTransform();
  } else {
    t.setOrigin(mb.localPosToWorld(link, btVector3(0, 0, 0)));
    t.setBasis(mb.localFrameToWorld(link, btMatrix3x3::getIdentity()));  // columns: the link's axes in the world
  }
  return ToEigen(t) * robot.link_to_urdf[static_cast<std::size_t>(k)];
}

Eigen::Matrix3d ToEigen(const btQuaternion& q) {
  const btMatrix3x3 m(q);
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = double(m[i][j]);
  return r;
}

void BulletLinkFrames(const btMultiBody& body, std::vector<Eigen::Isometry3d>& frames) {
  if (frames.size() != static_cast<std::size_t>(body.getNumLinks()) + 1)
    throw std::invalid_argument(fmt::format("BulletLinkFrames: {} frames for a multibody of {} links (expected links + 1)",
                                            frames.size(), body.getNumLinks()));
  // The base's frame from its pose; each link's rotation is its parent's times the inverse of
  // the cached parent-to-link rotation, its origin (centre of mass) the parent's plus the cached
  // offset, which Bullet keeps in the link's own frame. Parents come before children.
  frames[0].linear() = ToEigen(body.getWorldToBaseRot()).transpose();
  frames[0].translation() = ToEigen(body.getBasePos());
  for (int i = 0; i < body.getNumLinks(); ++i) {
    const btMultibodyLink& link = body.getLink(i);
    const int parent_frame = link.m_parent + 1;  // m_parent is -1 for the base, frame 0
    const auto k = static_cast<std::size_t>(i) + 1, p = static_cast<std::size_t>(parent_frame);
    frames[k].linear() = frames[p].linear() * ToEigen(link.m_cachedRotParentToThis).transpose();
    frames[k].translation() = frames[p].translation() + frames[k].linear() * ToEigen(link.m_cachedRVector);
  }
}

Eigen::Isometry3d LinkPose(const MultiBodyRobot& robot, const std::vector<Eigen::Isometry3d>& frames, int k) {
  const auto ku = static_cast<std::size_t>(k);
  const int frame = robot.bullet_link[ku] + 1;  // -1 for the base, frame 0
  return frames[static_cast<std::size_t>(frame)] * robot.link_to_urdf[ku];
}

}  // namespace gaitgen::world
