#include "gaitgen/world/leg_kinematics.hpp"

#include <gtest/gtest.h>

#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>

#include "gaitgen/core/random.hpp"
#include "gaitgen/world/multibody.hpp"

namespace gaitgen::world {
namespace {

const std::filesystem::path kPhantomX = std::filesystem::path(GAITGEN_TEST_MODELS_DIR) / "phantomx" / "phantomx.urdf";
constexpr const char* kLegs[] = {"front_left", "front_right", "hind_left", "hind_right", "middle_left", "middle_right"};

/// Round trips in double precision.
constexpr double kRoundTripTol = 1e-9;
/// Against Bullet's single-precision link poses.
constexpr double kBulletTol = 1e-5;
/// Samples with the foot closer than this to the coxa axis are skipped, m.
constexpr double kMinRadial = 0.01;
/// Random samples per leg.
constexpr int kSamples = 2000;

TEST(LegKinematics, GeometryComesFromTheUrdf) {
  const RobotModel m = LoadRobotModel(kPhantomX);
  const LegGeometry fl = LegGeometryFromModel(m, "front_left");
  EXPECT_NEAR(fl.coxa, 0.052, 1e-12);
  EXPECT_NEAR(fl.femur, 0.066, 1e-12);
  EXPECT_NEAR(fl.tibia, 0.125, 1e-12);
  EXPECT_NEAR(fl.mount.x(), 0.12, 1e-12);
  EXPECT_NEAR(fl.mount.y(), 0.06, 1e-12);
  EXPECT_NEAR(fl.mount_yaw, std::numbers::pi / 4.0, 1e-9);
  EXPECT_NEAR(LegGeometryFromModel(m, "middle_right").mount_yaw, -std::numbers::pi / 2.0, 1e-9);
}

TEST(LegKinematics, InverseOfForwardRoundTripsOverTheWorkspace) {
  const RobotModel m = LoadRobotModel(kPhantomX);
  Rng rng(7);
  for (const char* name : kLegs) {
    const LegGeometry g = LegGeometryFromModel(m, name);
    for (int k = 0; k < kSamples; ++k) {
      // Knee-up configurations inside the limits: tibia angle above −π/2 keeps the knee above the
      // hip–foot line (the branch the IK returns).
      const LegAngles q(rng.Uniform(-1.0, 1.0), rng.Uniform(-1.2, 1.4), rng.Uniform(-1.3, 1.2));
      const Eigen::Vector3d foot = LegForwardKinematics(g, q);
      // A foot on or behind the coxa axis has the other (coxa + π) solution; not a stance pose.
      const double yaw = g.mount_yaw + q[0];
      if ((foot - g.mount).head<2>().dot(Eigen::Vector2d(std::cos(yaw), std::sin(yaw))) < kMinRadial) continue;
      const LegIkResult ik = LegInverseKinematics(g, foot);
      EXPECT_TRUE(ik.exact) << name << " q " << q.transpose();
      EXPECT_LT((LegForwardKinematics(g, ik.q) - foot).norm(), kRoundTripTol) << name << " q " << q.transpose();
      EXPECT_LT((ik.q - q).cwiseAbs().maxCoeff(), 1e-7) << name << " q " << q.transpose();
    }
  }
}

TEST(LegKinematics, ForwardKinematicsAgreesWithTheSimulatedFootLink) {
  const RobotModel m = LoadRobotModel(kPhantomX);
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher(&config);
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  btMultiBodyDynamicsWorld world(&dispatcher, &broadphase, &solver, &config);
  MultiBodyRobot r = BuildMultiBody(m, Eigen::Isometry3d::Identity(), world);
  Rng rng(3);
  for (const char* name : kLegs) {
    const LegGeometry g = LegGeometryFromModel(m, name);
    const LegAngles q(rng.Uniform(-1.0, 1.0), rng.Uniform(-1.0, 1.0), rng.Uniform(-1.0, 1.0));
    for (int k = 0; k < 3; ++k)
      r.body->setJointPos(r.joint_link[static_cast<std::size_t>(g.joints[static_cast<std::size_t>(k)])], btScalar(q[k]));
    EXPECT_LT((LinkPose(r, g.foot_link).translation() - LegForwardKinematics(g, q)).norm(), kBulletTol) << name;
  }
  RemoveMultiBody(r, world);
}

TEST(LegKinematics, UnreachableTargetsAreFlaggedAndReachAsFarAsPossible) {
  const RobotModel m = LoadRobotModel(kPhantomX);
  const LegGeometry g = LegGeometryFromModel(m, "middle_left");
  const Eigen::Vector3d far = g.mount + Eigen::Vector3d(0.0, 1.0, 0.0);
  const LegIkResult ik = LegInverseKinematics(g, far);
  EXPECT_FALSE(ik.exact);
  EXPECT_TRUE(ik.q.allFinite());
  // Fully stretched along the target direction.
  EXPECT_NEAR((LegForwardKinematics(g, ik.q) - g.mount).norm(), g.coxa + g.femur + g.tibia, 1e-6);
  // Outside the joint limits (coxa turned backwards) is clamped and flagged.
  const LegIkResult behind = LegInverseKinematics(g, g.mount + Eigen::Vector3d(0.0, -0.15, -0.08));
  EXPECT_FALSE(behind.exact);
  EXPECT_LE(std::abs(behind.q[0]), g.upper[0] + 1e-12);
}

TEST(LegKinematics, WrongLayoutIsRejectedNamingTheJoint) {
  RobotModel m = LoadRobotModel(kPhantomX);
  m.joints[static_cast<std::size_t>(*m.JointIndex("hind_left_femur_joint"))].axis = Eigen::Vector3d::UnitX();
  try {
    LegGeometryFromModel(m, "hind_left");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("hind_left_femur_joint"), std::string::npos) << e.what();
  }
  EXPECT_THROW(LegGeometryFromModel(m, "no_such_leg"), std::runtime_error);
}

}  // namespace
}  // namespace gaitgen::world
