// The one-sided servo rows (lib/world/src/servo_row.hpp) against Bullet's joint motor: the same
// servo, so whole walks must be bit-identical, limp legs included.

#include <gtest/gtest.h>

#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <vector>

#include "gaitgen/world/multibody.hpp"
#include "gaitgen/world/robot_model.hpp"
#include "gaitgen/world/walker.hpp"
#include "limp_walk_trace.hpp"
#include "servo_row.hpp"

namespace gaitgen::world {
namespace {

std::vector<double> Trace(CpgKind cpg, Gait gait, bool one_sided, WalkMeasures& measures) {
  WalkConfig c = MakeWalkConfig(cpg, gait, 3);
  c.world.one_sided_servo_rows = one_sided;
  c.world.joint_space_servo_response = false;  // Bullet's response on both sides: bit-identical
  return test_support::LimpWalkTrace(c, measures);
}

class ServoRows : public ::testing::TestWithParam<std::pair<CpgKind, Gait>> {};

TEST_P(ServoRows, OneSidedRowsWalkBitIdenticallyToBulletsMotor) {
  const auto [cpg, gait] = GetParam();
  WalkMeasures one, two;
  const std::vector<double> a = Trace(cpg, gait, true, one), b = Trace(cpg, gait, false, two);
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(a, b);                        // every step's pose, joint angles and contacts, bit for bit
  EXPECT_EQ(one.energy_J, two.energy_J);  // the servos' impulses, read back from the rows
  EXPECT_EQ(one.distance_m, two.distance_m);
  EXPECT_GT(one.distance_m, 0.1);
}

INSTANTIATE_TEST_SUITE_P(Walks, ServoRows,
                         ::testing::Values(std::pair{CpgKind::kMatsuoka, Gait::kTripod},
                                           std::pair{CpgKind::kVanDerPol, Gait::kWave}));

}  // namespace
}  // namespace gaitgen::world

namespace gaitgen::world {
namespace {

const std::filesystem::path kPhantomX = std::filesystem::path(GAITGEN_TEST_MODELS_DIR) / "phantomx" / "phantomx.urdf";
/// Bullet's response is single precision: agreement within this, relative to the column's largest entry.
constexpr double kResponseRelTol = 1e-4;

struct BareWorld {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  btMultiBodyDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  BareWorld() { world.setGravity(btVector3(0, 0, 0)); }
};

TEST(JointResponse, EqualsBulletsArticulatedResponseOnEveryCoordinate) {
  for (const bool merge : {true, false})
    for (const bool dense : {false, true}) {
      BareWorld w;
      Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
      pose.translation() = Eigen::Vector3d(0.1, 0.2, 0.3);
      pose.linear() = Eigen::AngleAxisd(0.6, Eigen::Vector3d(0.3, -0.5, 1.0).normalized()).toRotationMatrix();
      MultiBodyRobot r = BuildMultiBody(LoadRobotModel(kPhantomX), pose, w.world, 1.0, merge);
      btMultiBody& mb = *r.body;
      for (int l = 0; l < mb.getNumLinks(); ++l)
        if (mb.getLink(l).m_dofCount == 1) mb.setJointPos(l, btScalar(0.3 * std::sin(1.7 * l + 0.4)));
      btAlignedObjectArray<btScalar> scratch_r;
      btAlignedObjectArray<btVector3> scratch_v;
      btAlignedObjectArray<btMatrix3x3> scratch_m;
      mb.computeAccelerationsArticulatedBodyAlgorithmMultiDof(btScalar(0.01), scratch_r, scratch_v, scratch_m, false, false,
                                                              false);
      JointResponse response(mb, dense);
      const int n = mb.getNumDofs() + 6;
      for (int c = 0; c < n; ++c) {
        std::vector<btScalar> unit(static_cast<std::size_t>(n), btScalar(0)), bullet(static_cast<std::size_t>(n));
        unit[static_cast<std::size_t>(c)] = btScalar(1);
        mb.calcAccelerationDeltasMultiDof(unit.data(), bullet.data(), scratch_r, scratch_v);
        const double* ours = response.Column(c);
        double largest = 0.0, worst = 0.0;
        for (int i = 0; i < n; ++i) {
          largest = std::max(largest, std::abs(double(bullet[static_cast<std::size_t>(i)])));
          worst = std::max(worst, std::abs(ours[i] - double(bullet[static_cast<std::size_t>(i)])));
        }
        EXPECT_LT(worst, kResponseRelTol * largest)
            << "coordinate " << c << (merge ? " (merged)" : "") << (dense ? " (dense)" : "");
      }
      RemoveMultiBody(r, w.world);
    }
}

}  // namespace
}  // namespace gaitgen::world
