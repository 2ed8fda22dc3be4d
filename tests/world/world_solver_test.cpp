// The world's solver (lib/world/src/world_solver.hpp) against Bullet's: compact iterations give
// bit-identical walks, and contact rows with joint-space responses the same physics up to rounding.

#include <gtest/gtest.h>

#include <BulletCollision/CollisionShapes/btStaticPlaneShape.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <vector>

#include "gaitgen/world/multibody.hpp"
#include "gaitgen/world/robot_model.hpp"
#include "gaitgen/world/walker.hpp"
#include "limp_walk_trace.hpp"
#include "servo_row.hpp"
#include "world_solver.hpp"

namespace gaitgen::world {
namespace {

const std::filesystem::path kPhantomX = std::filesystem::path(GAITGEN_TEST_MODELS_DIR) / "phantomx" / "phantomx.urdf";

std::vector<double> Trace(CpgKind cpg, Gait gait, bool contact_response, bool compact, WalkMeasures& measures,
                          bool skip_ground_pairs = true) {
  WalkConfig c = MakeWalkConfig(cpg, gait, 2);
  c.world.joint_space_contact_response = contact_response;
  c.world.compact_solver_rows = compact;
  c.world.skip_distant_ground_pairs = skip_ground_pairs;
  return test_support::LimpWalkTrace(c, measures);
}

class CompactRows : public ::testing::TestWithParam<std::pair<CpgKind, Gait>> {};

TEST_P(CompactRows, WalkBitIdenticallyToBulletsIterations) {
  const auto [cpg, gait] = GetParam();
  for (const bool contact_response : {false, true}) {
    WalkMeasures compact, bullet;
    const std::vector<double> a = Trace(cpg, gait, contact_response, true, compact);
    const std::vector<double> b = Trace(cpg, gait, contact_response, false, bullet);
    ASSERT_FALSE(a.empty());
    EXPECT_EQ(a, b) << "contact response " << contact_response;  // every step's pose, joints, contacts
    EXPECT_EQ(compact.energy_J, bullet.energy_J);                // the servo impulses, read back from the rows
    EXPECT_GT(compact.distance_m, 0.1);
  }
}

/// The collision pass without the ground pairs that cannot touch (skip_distant_ground_pairs)
/// against Bullet's whole pass: the same walk to the last bit, with and without the contact rows.
TEST_P(CompactRows, SkippingDistantGroundPairsWalksBitIdentically) {
  const auto [cpg, gait] = GetParam();
  for (const bool contact_response : {false, true}) {
    WalkMeasures skipping, bullet;
    const std::vector<double> a = Trace(cpg, gait, contact_response, true, skipping, true);
    const std::vector<double> b = Trace(cpg, gait, contact_response, true, bullet, false);
    ASSERT_FALSE(a.empty());
    EXPECT_EQ(a, b) << "contact response " << contact_response;
    EXPECT_EQ(skipping.energy_J, bullet.energy_J);
    EXPECT_GT(skipping.distance_m, 0.1);
  }
}

INSTANTIATE_TEST_SUITE_P(Walks, CompactRows,
                         ::testing::Values(std::pair{CpgKind::kMatsuoka, Gait::kTripod},
                                           std::pair{CpgKind::kVanDerPol, Gait::kWave}));

/// The contact Jacobian from the joint-space frames against Bullet's, relative to its largest
/// entry: the same single-precision quantities composed in double instead of float.
constexpr double kJacobianRelTol = 1e-5;

TEST(JointResponse, ContactJacobianEqualsBulletsOnEveryLink) {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher(&config);
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  btMultiBodyDynamicsWorld world(&dispatcher, &broadphase, &solver, &config);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(0.1, -0.2, 0.3);
  pose.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d(0.2, 0.7, -1.0).normalized()).toRotationMatrix();
  MultiBodyRobot r = BuildMultiBody(LoadRobotModel(kPhantomX), pose, world, 1.0, true);
  btMultiBody& mb = *r.body;
  for (int l = 0; l < mb.getNumLinks(); ++l)
    if (mb.getLink(l).m_dofCount == 1) mb.setJointPos(l, btScalar(0.4 * std::cos(2.1 * l + 0.3)));
  btAlignedObjectArray<btScalar> scratch_r;
  btAlignedObjectArray<btVector3> scratch_v;
  btAlignedObjectArray<btMatrix3x3> scratch_m;
  btAlignedObjectArray<btQuaternion> scratch_q;
  mb.forwardKinematics(scratch_q, scratch_v);
  mb.computeAccelerationsArticulatedBodyAlgorithmMultiDof(btScalar(0.01), scratch_r, scratch_v, scratch_m, false, false, false);
  JointResponse response(mb);
  const int n = mb.getNumDofs() + 6;
  for (int link = -1; link < mb.getNumLinks(); ++link) {
    // A point near the link's centre of mass, and a direction not along any axis.
    const btVector3 origin = link < 0 ? mb.getBasePos() : mb.getLink(link).m_cachedWorldTransform.getOrigin();
    const btVector3 point = origin + btVector3(btScalar(0.013), btScalar(-0.021), btScalar(0.008));
    const btVector3 direction = btVector3(btScalar(0.3), btScalar(-0.4), btScalar(0.866)).normalized();
    std::vector<btScalar> ours(static_cast<std::size_t>(n)), bullet(static_cast<std::size_t>(n));
    response.ContactJacobian(link, point, direction, ours.data());
    mb.fillContactJacobianMultiDof(link, point, direction, bullet.data(), scratch_r, scratch_v, scratch_m);
    double largest = 0.0, worst = 0.0;
    for (std::size_t i = 0; i < ours.size(); ++i) {
      largest = std::max(largest, std::abs(double(bullet[i])));
      worst = std::max(worst, std::abs(double(ours[i]) - double(bullet[i])));
      EXPECT_EQ(ours[i] == 0, bullet[i] == 0) << "link " << link << " entry " << i;  // the same sparsity
    }
    EXPECT_LT(worst, kJacobianRelTol * largest) << "link " << link;
  }
  RemoveMultiBody(r, world);
}

/// The robot standing on a plane with its servos holding the zero-pose joint angles, stepped by
/// a given solver; nothing else of the walker.
struct StandingWorld {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  std::unique_ptr<btMultiBodyConstraintSolver> solver;
  std::unique_ptr<btMultiBodyDynamicsWorld> world;
  btStaticPlaneShape plane{btVector3(0, 0, 1), 0};
  btCollisionObject ground;
  MultiBodyRobot robot;
  std::unique_ptr<JointResponse> response;
  std::vector<std::unique_ptr<ServoRow>> servos;

  explicit StandingWorld(std::unique_ptr<btMultiBodyConstraintSolver> s) : solver(std::move(s)) {
    world = std::make_unique<btMultiBodyDynamicsWorld>(&dispatcher, &broadphase, solver.get(), &config);
    world->setGravity(btVector3(0, 0, btScalar(-9.81)));
    world->getSolverInfo().m_solverMode |= SOLVER_USE_ARTICULATED_WARMSTARTING;
    ground.setCollisionShape(&plane);
    ground.setFriction(btScalar(0.9));
    world->addCollisionObject(&ground, kGroundGroup, kRobotGroup);
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = Eigen::Vector3d(0.0, 0.0, 0.16);  // feet above the plane: it drops, lands and stands
    robot = BuildMultiBody(LoadRobotModel(kPhantomX), pose, *world, 1.0, true);
    btMultiBody& mb = *robot.body;
    response = std::make_unique<JointResponse>(mb);
    if (auto* own = dynamic_cast<WorldSolver*>(solver.get())) own->SetResponse(&mb, response.get());
    for (int l = 0; l < mb.getNumLinks(); ++l) {
      if (mb.getLink(l).m_dofCount != 1) continue;
      servos.push_back(std::make_unique<ServoRow>(&mb, l, btScalar(1.8 * 0.01), response.get()));
      servos.back()->setPositionTarget(btScalar(0.3 * std::sin(1.3 * l)), btScalar(0.5));
      servos.back()->setRhsClamp(btScalar(10.2));
      world->addMultiBodyConstraint(servos.back().get());
    }
  }
  ~StandingWorld() {
    for (auto& s : servos) world->removeMultiBodyConstraint(s.get());
    RemoveMultiBody(robot, *world);
    world->removeCollisionObject(&ground);
  }
  void Step() {  // NOLINT(readability-make-member-function-const): steps the world it owns
    response->Invalidate();
    world->stepSimulation(btScalar(0.01), 0);
  }
  std::vector<double> State() const {
    const btMultiBody& mb = *robot.body;
    std::vector<double> s{mb.getBasePos().x(), mb.getBasePos().y(), mb.getBasePos().z()};
    for (int l = 0; l < mb.getNumLinks(); ++l) s.push_back(mb.getJointPos(l));
    return s;
  }
};

/// Steps of the standing comparison: the drop, the landing and 1.5 s of standing.
constexpr int kStandingSteps = 200;
/// Steps over which the joint-space contact rows are compared with Bullet's: the drop and the
/// landing. Standing on these servo targets the robot chatters on its feet, and from there on any
/// rounding difference grows about tenfold every ten steps (a chaotic contact, not a drift), so
/// later steps compare nothing but that.
constexpr int kLandingSteps = 30;
/// The same matrix M⁻¹ in double instead of Bullet's single precision (JointResponse test: within
/// 1e-4 relative on every column): over the landing, measured at most 1.1e-6 (m and rad); the
/// bound leaves a factor of ten.
constexpr double kLandingTolerance = 1e-5;

TEST(WorldSolver, TakesItsOwnPathsAndMatchesBullet) {
  StandingWorld bullet(std::make_unique<btMultiBodyConstraintSolver>());
  auto compact_solver = std::make_unique<WorldSolver>(WorldSolver::Options{false, true});
  auto own_solver = std::make_unique<WorldSolver>(WorldSolver::Options{true, true});
  const WorldSolver* compact_only = compact_solver.get();
  const WorldSolver* own = own_solver.get();
  StandingWorld compact{std::move(compact_solver)};
  StandingWorld both{std::move(own_solver)};
  double worst = 0.0;
  for (int k = 0; k < kStandingSteps; ++k) {
    bullet.Step();
    compact.Step();
    both.Step();
    EXPECT_EQ(compact.State(), bullet.State()) << "step " << k;  // compact iterations: bit for bit
    if (k >= kLandingSteps) continue;
    const std::vector<double> b = bullet.State(), o = both.State();
    for (std::size_t i = 0; i < b.size(); ++i) worst = std::max(worst, std::abs(o[i] - b[i]));
  }
  EXPECT_LT(worst, kLandingTolerance);
  EXPECT_GT(worst, 0.0);              // not Bullet's rows after all: then this test compares nothing
  EXPECT_GT(bullet.State()[2], 0.1);  // it stands on its feet (the body centre is 0.14 m up)
  // Every sweep compact; the feet's manifolds by Bullet in one, by the world's rows in the other.
  EXPECT_EQ(compact_only->compact_sweeps(), 10L * kStandingSteps);
  EXPECT_EQ(compact_only->bullet_sweeps(), 0);
  EXPECT_EQ(compact_only->own_manifolds(), 0);
  EXPECT_GT(compact_only->bullet_manifolds(), 0);
  EXPECT_GE(own->own_manifolds(), 6L * kStandingSteps);  // at least the six feet's, every step
  EXPECT_EQ(own->bullet_manifolds(), 0);
}

}  // namespace
}  // namespace gaitgen::world
