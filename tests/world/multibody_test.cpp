#include "gaitgen/world/multibody.hpp"

#include <gtest/gtest.h>

#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

namespace gaitgen::world {
namespace {

const std::filesystem::path kPhantomX = std::filesystem::path(GAITGEN_TEST_MODELS_DIR) / "phantomx" / "phantomx.urdf";
const std::filesystem::path kPendulum = std::filesystem::path(GAITGEN_TEST_DATA_DIR) / "pendulum.urdf";

/// Poses computed through Bullet (single precision) against poses composed in double.
constexpr double kPoseTol = 1e-5;

/// A bare multibody world without gravity.
struct TestWorld {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  btMultiBodyDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  TestWorld() { world.setGravity(btVector3(0, 0, 0)); }
};

Eigen::Isometry3d SomePose() {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.translation() = Eigen::Vector3d(0.3, -0.2, 0.5);
  p.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.2, 0.3, 1.0).normalized()).toRotationMatrix();
  return p;
}

void ExpectPose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, const std::string& what) {
  EXPECT_LT((a.translation() - b.translation()).norm(), kPoseTol) << what;
  EXPECT_LT((a.linear() - b.linear()).cwiseAbs().maxCoeff(), kPoseTol) << what;
}

int MovingJoints(const RobotModel& m) {
  int n = 0;
  for (const RobotJoint& j : m.joints) n += j.type == RobotJoint::Type::kFixed ? 0 : 1;
  return n;
}

TEST(MultiBody, ZeroPoseLinkFramesMatchTheUrdfForEveryLink) {
  for (const auto& path : {kPhantomX, kPendulum})
    for (const bool merge : {false, true}) {
      TestWorld w;
      const RobotModel m = LoadRobotModel(path);
      MultiBodyRobot r = BuildMultiBody(m, SomePose(), w.world, 1.0, merge);
      // Merged: one Bullet link per moving joint (the feet, the pendulum's tip ride on their parents).
      EXPECT_EQ(r.body->getNumLinks(), merge ? MovingJoints(m) : static_cast<int>(m.links.size()) - 1);
      EXPECT_NEAR(r.mass, m.TotalMass(), 1e-12);
      double bullet_mass = r.body->getBaseMass();
      for (int l = 0; l < r.body->getNumLinks(); ++l) bullet_mass += r.body->getLinkMass(l);
      EXPECT_NEAR(bullet_mass, m.TotalMass(), 1e-6);
      const auto frames = m.ZeroPoseLinkFrames();
      for (std::size_t k = 0; k < m.links.size(); ++k)
        ExpectPose(LinkPose(r, static_cast<int>(k)), SomePose() * frames[k], m.links[k].name + (merge ? " (merged)" : ""));
      RemoveMultiBody(r, w.world);
    }
}

TEST(MultiBody, LinkFramesInOnePassEqualBulletsLinkByLink) {
  // BulletLinkFrames composes the frames from the base out, Bullet's localPosToWorld and
  // localFrameToWorld from each link down: the same poses up to single-precision rounding.
  for (const bool merge : {false, true}) {
    TestWorld w;
    const RobotModel m = LoadRobotModel(kPhantomX);
    MultiBodyRobot r = BuildMultiBody(m, SomePose(), w.world, 1.0, merge);
    btMultiBody& mb = *r.body;
    for (int l = 0; l < mb.getNumLinks(); ++l)
      if (mb.getLink(l).m_dofCount == 1) mb.setJointPos(l, btScalar(0.5 * std::sin(1.3 * l + 0.2)));
    std::vector<Eigen::Isometry3d> frames(static_cast<std::size_t>(mb.getNumLinks()) + 1, Eigen::Isometry3d::Identity());
    BulletLinkFrames(mb, frames);
    for (std::size_t k = 0; k < m.links.size(); ++k)
      ExpectPose(LinkPose(r, frames, static_cast<int>(k)), LinkPose(r, static_cast<int>(k)),
                 m.links[k].name + (merge ? " (merged)" : ""));
    std::vector<Eigen::Isometry3d> too_few(2);
    EXPECT_THROW(BulletLinkFrames(mb, too_few), std::invalid_argument);
    RemoveMultiBody(r, w.world);
  }
}

TEST(MultiBody, AMergedLinkKeepsTheRigidBodysMassProperties) {
  // tibia + foot of one leg as one Bullet link: its mass, centre of mass and inertia about that
  // centre are the two links' together (parallel axis theorem), composed here in double.
  TestWorld w;
  const RobotModel m = LoadRobotModel(kPhantomX);
  MultiBodyRobot r = BuildMultiBody(m, Eigen::Isometry3d::Identity(), w.world, 1.0, true);
  const int tibia = *m.LinkIndex("front_left_tibia"), foot = *m.LinkIndex("front_left_foot");
  ASSERT_EQ(r.bullet_link[static_cast<std::size_t>(foot)], r.bullet_link[static_cast<std::size_t>(tibia)]);
  const auto frames = m.ZeroPoseLinkFrames();
  double mass = 0.0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (int k : {tibia, foot}) {
    const LinkInertial& li = m.links[static_cast<std::size_t>(k)].inertial;
    mass += li.mass;
    moment += li.mass * (frames[static_cast<std::size_t>(k)] * li.origin).translation();
  }
  const Eigen::Vector3d com = moment / mass;
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  for (int k : {tibia, foot}) {
    const LinkInertial& li = m.links[static_cast<std::size_t>(k)].inertial;
    const Eigen::Isometry3d f = frames[static_cast<std::size_t>(k)] * li.origin;
    const Eigen::Vector3d d = f.translation() - com;
    inertia += f.linear() * li.inertia * f.linear().transpose() +
               li.mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  }
  const int link = r.bullet_link[static_cast<std::size_t>(tibia)];
  EXPECT_NEAR(r.body->getLinkMass(link), mass, 1e-7);
  // The Bullet frame of the merged link sits at the common centre of mass, along its principal axes.
  const Eigen::Isometry3d bullet_frame = LinkPose(r, tibia) * r.link_to_urdf[static_cast<std::size_t>(tibia)].inverse();
  EXPECT_LT((bullet_frame.translation() - com).norm(), kPoseTol);
  const Eigen::Vector3d d = ToEigen(r.body->getLinkInertia(link));
  const Eigen::Matrix3d seen = bullet_frame.linear() * d.asDiagonal() * bullet_frame.linear().transpose();
  EXPECT_LT((seen - inertia).cwiseAbs().maxCoeff(), 1e-9);
  // Contacts on the foot's sphere (its child shape) are told apart from the tibia's box.
  const auto& children = r.shape_link[static_cast<std::size_t>(tibia)];
  ASSERT_EQ(children.size(), 2u);
  for (int c = 0; c < 2; ++c) EXPECT_EQ(ContactLink(r, link, c), children[static_cast<std::size_t>(c)]);
  EXPECT_EQ(ContactLink(r, link, 0), tibia);
  EXPECT_EQ(ContactLink(r, link, 1), foot);
  EXPECT_EQ(ContactLink(r, -1, -1), 0);
  RemoveMultiBody(r, w.world);
}

TEST(MultiBody, RevoluteJointsTurnTheChildAboutTheUrdfAxis) {
  TestWorld w;
  const RobotModel m = LoadRobotModel(kPendulum);
  MultiBodyRobot r = BuildMultiBody(m, SomePose(), w.world);
  const double q0 = 0.6, q1 = -1.1;
  r.body->setJointPos(0, btScalar(q0));
  r.body->setJointPos(1, btScalar(q1));
  const auto& j = m.joints;
  const Eigen::Isometry3d upper = SomePose() * j[0].origin * Eigen::AngleAxisd(q0, j[0].axis);
  const Eigen::Isometry3d lower = upper * j[1].origin * Eigen::AngleAxisd(q1, j[1].axis);
  ExpectPose(LinkPose(r, 1), upper, "upper");
  ExpectPose(LinkPose(r, 2), lower, "lower");
  ExpectPose(LinkPose(r, 3), lower * j[2].origin, "tip");
  RemoveMultiBody(r, w.world);
}

/// World pose of collider `k`'s first shape (through the compound when the shape is offset).
Eigen::Isometry3d ShapePose(const MultiBodyRobot& r, std::size_t k) {
  const btCollisionObject& c = *r.colliders[k];
  if (!c.getCollisionShape()->isCompound()) return ToEigen(c.getWorldTransform());
  const auto& compound = static_cast<const btCompoundShape&>(*c.getCollisionShape());
  return ToEigen(c.getWorldTransform() * compound.getChildTransform(0));
}

TEST(MultiBody, CollidersSitWhereTheUrdfPutsTheShapes) {
  bool saw_compound = false;
  for (const auto& path : {kPhantomX, kPendulum}) {
    TestWorld w;
    const RobotModel m = LoadRobotModel(path);
    MultiBodyRobot r = BuildMultiBody(m, SomePose(), w.world, 1.0, /*merge_fixed_links=*/false);
    const auto frames = m.ZeroPoseLinkFrames();
    for (std::size_t k = 0; k < m.links.size(); ++k) {
      if (m.links[k].collisions.empty()) {
        EXPECT_EQ(r.colliders[k], nullptr) << m.links[k].name;
        continue;
      }
      ASSERT_NE(r.colliders[k], nullptr) << m.links[k].name;
      saw_compound = saw_compound || r.colliders[k]->getCollisionShape()->isCompound();
      ExpectPose(ShapePose(r, k), SomePose() * frames[k] * m.links[k].collisions[0].origin, m.links[k].name);
    }
    RemoveMultiBody(r, w.world);
  }
  EXPECT_TRUE(saw_compound);  // the tibiae's shapes are offset from their centres of mass
}

TEST(MultiBody, MergedCollidersCarryEveryShapeOfTheirLinks) {
  TestWorld w;
  const RobotModel m = LoadRobotModel(kPhantomX);
  MultiBodyRobot r = BuildMultiBody(m, SomePose(), w.world, 1.0, /*merge_fixed_links=*/true);
  const auto frames = m.ZeroPoseLinkFrames();
  std::size_t shapes = 0, urdf_shapes = 0;
  for (const RobotLink& l : m.links) urdf_shapes += l.collisions.size();
  for (std::size_t k = 0; k < m.links.size(); ++k) {
    if (!r.colliders[k]) continue;
    const btCollisionObject& c = *r.colliders[k];
    if (!c.getCollisionShape()->isCompound()) {
      ++shapes;
      continue;
    }
    const auto& compound = static_cast<const btCompoundShape&>(*c.getCollisionShape());
    ASSERT_EQ(static_cast<std::size_t>(compound.getNumChildShapes()), r.shape_link[k].size());
    std::vector<std::size_t> next(m.links.size(), 0);  // next shape of each model link
    for (int child = 0; child < compound.getNumChildShapes(); ++child) {
      const auto link = static_cast<std::size_t>(r.shape_link[k][static_cast<std::size_t>(child)]);
      const CollisionShape& s = m.links[link].collisions[next[link]++];
      ExpectPose(ToEigen(c.getWorldTransform() * compound.getChildTransform(child)), SomePose() * frames[link] * s.origin,
                 m.links[link].name);
      ++shapes;
    }
  }
  EXPECT_EQ(shapes, urdf_shapes);
  RemoveMultiBody(r, w.world);
}

TEST(MultiBody, PrincipalFrameCarriesTheUrdfInertia) {
  // The rotated, non-diagonal tensor of "lower": Bullet's diagonal inertia in its frame must be the
  // same tensor seen from the URDF link frame.
  TestWorld w;
  const RobotModel m = LoadRobotModel(kPendulum);
  // Unmerged: the fixed tip would add its mass to "lower" (AMergedLinkKeepsTheRigidBodysMassProperties).
  MultiBodyRobot r = BuildMultiBody(m, Eigen::Isometry3d::Identity(), w.world, 1.0, /*merge_fixed_links=*/false);
  const Eigen::Isometry3d urdf_to_bullet = r.link_to_urdf[2].inverse();
  const Eigen::Vector3d d = ToEigen(r.body->getLinkInertia(1));
  const Eigen::Matrix3d in_link_frame = urdf_to_bullet.linear() * d.asDiagonal() * urdf_to_bullet.linear().transpose();
  const LinkInertial& li = m.links[2].inertial;
  const Eigen::Matrix3d expected = li.origin.linear() * li.inertia * li.origin.linear().transpose();
  EXPECT_LT((in_link_frame - expected).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((urdf_to_bullet.translation() - li.origin.translation()).norm(), 1e-12);
  RemoveMultiBody(r, w.world);
}

}  // namespace
}  // namespace gaitgen::world
