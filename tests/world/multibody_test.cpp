#include "gaitgen/world/multibody.hpp"

#include <gtest/gtest.h>

#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>

#include <memory>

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

TEST(MultiBody, ZeroPoseLinkFramesMatchTheUrdfForEveryLink) {
  for (const auto& path : {kPhantomX, kPendulum}) {
    TestWorld w;
    const RobotModel m = LoadRobotModel(path);
    MultiBodyRobot r = BuildMultiBody(m, SomePose(), w.world);
    EXPECT_EQ(r.body->getNumLinks(), static_cast<int>(m.links.size()) - 1);
    EXPECT_NEAR(r.mass, m.TotalMass(), 1e-12);
    const auto frames = m.ZeroPoseLinkFrames();
    for (std::size_t k = 0; k < m.links.size(); ++k) ExpectPose(LinkPose(r, static_cast<int>(k)), SomePose() * frames[k], m.links[k].name);
    RemoveMultiBody(r, w.world);
  }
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
    MultiBodyRobot r = BuildMultiBody(m, SomePose(), w.world);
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

TEST(MultiBody, PrincipalFrameCarriesTheUrdfInertia) {
  // The rotated, non-diagonal tensor of "lower": Bullet's diagonal inertia in its frame must be the
  // same tensor seen from the URDF link frame.
  TestWorld w;
  const RobotModel m = LoadRobotModel(kPendulum);
  MultiBodyRobot r = BuildMultiBody(m, Eigen::Isometry3d::Identity(), w.world);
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
