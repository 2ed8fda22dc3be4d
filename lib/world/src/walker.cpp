#include "gaitgen/world/walker.hpp"

#include <fmt/format.h>

#include <BulletCollision/CollisionShapes/btHeightfieldTerrainShape.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "gaitgen/core/circle.hpp"
#include "gaitgen/core/random.hpp"
#include "gaitgen/io/data_dir.hpp"
#include "gaitgen/world/leg_kinematics.hpp"
#include "gaitgen/world/multibody.hpp"
#include "gaitgen/world/robot_model.hpp"
#include "servo_row.hpp"
#include "world_solver.hpp"

namespace gaitgen::world {

namespace {

/// Leg names in the URDF, in the controller's leg order (gait_pattern.hpp's numbering).
constexpr std::array<const char*, kLegs> kLegNames{"front_left", "front_right", "hind_left",
                                                   "hind_right", "middle_left", "middle_right"};
/// A foot counts as touching when a contact point is closer than this, m (Bullet keeps contact
/// points slightly before touching).
constexpr double kContactDistance = 1e-3;
/// Blow-up bounds: body further than this from the origin (m) or faster than this (m/s).
constexpr double kMaxDistance = 1e4, kMaxSpeed = 100.0;
/// The controller state is checked for NaN and blow-up every this many physics steps.
constexpr int kControllerCheckEvery = 50;
/// Heightfield terrain: side of the square (m) and cell size (m).
constexpr double kTerrainSide = 24.0, kTerrainCell = 0.05;

void Require(bool ok, const std::string& field, double value, const std::string& expected) {
  if (!ok) throw std::invalid_argument(fmt::format("walk config: {} = {} is invalid; expected {}", field, value, expected));
}

void Validate(const WalkConfig& c) {
  const WorldParams& w = c.world;
  Require(std::isfinite(c.duration_s) && c.duration_s > 0.0, "duration_s", c.duration_s, "a finite number > 0");
  Require(c.learn_iterations >= 0, "learn_iterations", c.learn_iterations, ">= 0");
  Require(std::isfinite(c.controller_dt) && c.controller_dt > 0.0, "controller_dt", c.controller_dt, "> 0");
  // Bounded above so that one physics step runs a bounded number of controller steps (1e300 would
  // loop forever) and below so that the learning's robot time stays a printable number.
  Require(std::isfinite(c.cpg_time_per_second) &&
              (c.cpg_time_per_second == 0.0 ||
               (c.cpg_time_per_second >= kMinCpgTimePerSecond && c.cpg_time_per_second <= kMaxCpgTimePerSecond)),
          "cpg_time_per_second", c.cpg_time_per_second,
          fmt::format("in [{}, {}] (or 0 for the CPG's default)", kMinCpgTimePerSecond, kMaxCpgTimePerSecond));
  Require(std::isfinite(w.physics_step_s) && w.physics_step_s > 0.0 && w.physics_step_s <= 0.05, "world.physics_step_s",
          w.physics_step_s, "in (0, 0.05]");
  Require(w.solver_iterations >= 1, "world.solver_iterations", w.solver_iterations, ">= 1");
  Require(std::isfinite(w.solver_residual_threshold) && w.solver_residual_threshold >= 0.0, "world.solver_residual_threshold",
          w.solver_residual_threshold, "a finite number >= 0");
  Require(std::isfinite(w.warm_start_factor) && w.warm_start_factor >= 0.0 && w.warm_start_factor <= 1.0,
          "world.warm_start_factor", w.warm_start_factor, "in [0, 1]");
  Require(std::isfinite(w.contact_erp) && w.contact_erp > 0.0 && w.contact_erp <= 1.0, "world.contact_erp", w.contact_erp,
          "in (0, 1]");
  Require(std::isfinite(w.contact_cfm) && w.contact_cfm >= 0.0, "world.contact_cfm", w.contact_cfm, "a finite number >= 0");
  Require(std::isfinite(w.gravity_mps2) && w.gravity_mps2 > 0.0, "world.gravity_mps2", w.gravity_mps2, "> 0");
  Require(std::isfinite(w.ground_friction) && w.ground_friction > 0.0 && w.ground_friction <= kMaxGroundFriction,
          "world.ground_friction", w.ground_friction, fmt::format("in (0, {}]", kMaxGroundFriction));
  Require(std::isfinite(w.servo_stall_torque_Nm) && w.servo_stall_torque_Nm > 0.0, "world.servo_stall_torque_Nm",
          w.servo_stall_torque_Nm, "> 0");
  Require(std::isfinite(w.servo_max_speed_radps) && w.servo_max_speed_radps > 0.0, "world.servo_max_speed_radps",
          w.servo_max_speed_radps, "> 0");
  Require(w.servo_time_constant_s >= w.physics_step_s, "world.servo_time_constant_s", w.servo_time_constant_s,
          ">= world.physics_step_s");
  Require(w.standing_height_m > 0.0, "world.standing_height_m", w.standing_height_m, "> 0");
  Require(w.foot_reach_m > 0.0, "world.foot_reach_m", w.foot_reach_m, "> 0");
  Require(w.step.stride_m > 0.0, "world.step.stride_m", w.step.stride_m, "> 0");
  Require(w.step.step_height_m > 0.0, "world.step.step_height_m", w.step.step_height_m, "> 0");
  Require(w.step.air_fraction > 0.0 && w.step.air_fraction <= 1.0, "world.step.air_fraction", w.step.air_fraction, "in (0, 1]");
  Require(w.step.press_m >= 0.0, "world.step.press_m", w.step.press_m, ">= 0");
  Require(w.step.overreach >= 0.0, "world.step.overreach", w.step.overreach, ">= 0");
  Require(w.fall_tilt_rad > 0.0 && w.fall_tilt_rad <= kPi / 2.0, "world.fall_tilt_rad", w.fall_tilt_rad, "in (0, π/2]");
  Require(w.settle_s >= 0.0, "world.settle_s", w.settle_s, ">= 0");
  Require(w.min_period_s > 0.0 && w.max_period_s >= w.min_period_s, "world.min_period_s", w.min_period_s,
          "> 0 and <= world.max_period_s");
  Require(w.monitor.debounce_s >= 0.0, "world.monitor.debounce_s", w.monitor.debounce_s, ">= 0");
  Require(w.monitor.overlap_tolerance_s >= 0.0, "world.monitor.overlap_tolerance_s", w.monitor.overlap_tolerance_s, ">= 0");
  Require(w.monitor.transient_s >= 0.0, "world.monitor.transient_s", w.monitor.transient_s, ">= 0");
  const LegLossParams& l = w.loss;
  Require(l.lost_error_rad > 0.0, "world.loss.lost_error_rad", l.lost_error_rad, "> 0");
  Require(l.lost_after_s > 0.0, "world.loss.lost_after_s", l.lost_after_s, "> 0");
  Require(l.recovered_error_rad > 0.0, "world.loss.recovered_error_rad", l.recovered_error_rad, "> 0");
  Require(l.recovered_after_s > 0.0, "world.loss.recovered_after_s", l.recovered_after_s, "> 0");
  Require(l.neighbour_shift >= 0.0 && l.neighbour_shift < 1.0, "world.loss.neighbour_shift", l.neighbour_shift, "in [0, 1)");
  Require(l.body_shift_m >= 0.0 && l.body_shift_m <= 0.05, "world.loss.body_shift_m", l.body_shift_m, "in [0, 0.05]");
  Require(l.lift_height_m >= 0.0 && l.lift_height_m <= 0.1, "world.loss.lift_height_m", l.lift_height_m, "in [0, 0.1]");
  Require(l.max_stride_scale >= 1.0 && l.max_stride_scale <= 3.0, "world.loss.max_stride_scale", l.max_stride_scale, "in [1, 3]");
  Require(l.heading_gain >= 0.0 && std::isfinite(l.heading_gain), "world.loss.heading_gain", l.heading_gain, ">= 0");
  Require(l.max_heading_correction >= 0.0 && l.max_heading_correction < 1.0, "world.loss.max_heading_correction",
          l.max_heading_correction, "in [0, 1)");
}

BodyState ToBodyState(const Eigen::Isometry3d& pose) {
  const Eigen::Matrix3d& r = pose.linear();
  BodyState b;
  b.position = pose.translation();
  b.yaw = std::atan2(r(1, 0), r(0, 0));
  b.pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  b.roll = std::atan2(r(2, 1), r(2, 2));
  return b;
}

/// Tells the controller which legs carry load (bit i = leg i): it re-orders its phases for them.
void TellControllerLoad(AnyController& c, std::uint8_t load_mask) { SetLegMask(c, load_mask); }

std::uint8_t Triggers(const AnyController& c) {
  return std::visit([](const auto& ctl) { return ctl.state.learner.triggers; }, c);
}

/// PeriodSignal of the controller's observed CPG state, without a whole snapshot.
double CpgSignal(const AnyController& c) {
  return std::visit(
      [](const auto& ctl) {
        using C = std::decay_t<decltype(ctl)>;
        return static_cast<double>(C::CpgType::Observe(ctl.state.cpg)[0]);
      },
      c);
}

double LearnedA(const AnyController& c) {
  return std::visit([](const auto& ctl) { return ctl.state.learner.frequency.a; }, c);
}

}  // namespace

std::string_view WalkModeName(WalkMode mode) { return mode == WalkMode::kOnline ? "online" : "learn-first"; }

std::optional<WalkMode> ParseWalkMode(std::string_view name) {
  if (name == "learn-first") return WalkMode::kLearnFirst;
  if (name == "online") return WalkMode::kOnline;
  return std::nullopt;
}

double DefaultCpgTimePerSecond(CpgKind cpg) {
  switch (cpg) {
    case CpgKind::kMatsuoka: return 2.0;
    case CpgKind::kVanDerPol: return 8.0;
    case CpgKind::kCoupledMatsuoka: return 2.8;
  }
  return 2.0;
}

ControllerConfig WalkControllerConfig(CpgKind cpg, Gait gait, Preset preset) { return MakeConfig(cpg, gait, preset); }

WalkConfig MakeWalkConfig(CpgKind cpg, Gait gait, std::uint64_t seed) {
  WalkConfig c;
  c.cpg = cpg;
  c.gait = gait;
  c.controller = WalkControllerConfig(cpg, gait);
  c.seed = seed;
  c.cpg_time_per_second = DefaultCpgTimePerSecond(cpg);
  return c;
}

std::filesystem::path DefaultUrdfPath() {
  if (const char* dir = std::getenv("GAITGEN_MODELS_DIR"); dir != nullptr && *dir != '\0')
    return std::filesystem::path(dir) / "phantomx" / "phantomx.urdf";
  return io::DataDir() / "models" / "phantomx" / "phantomx.urdf";
}

/// The walk's fixed description, set up once from the configuration and never changed by a step
/// (Pinocchio's Model beside its Data): the configuration with its defaults filled in, the robot
/// as the URDF describes it, and each leg's geometry and neutral foot point.
struct WalkModel {
  WalkConfig config;
  double h = 0.0;    // physics step, s
  double cpt = 0.0;  // CPG time units per second
  RobotModel robot;
  std::array<LegGeometry, kLegs> legs;
  std::array<Eigen::Vector3d, kLegs> six_leg_neutral;  // neutral foot centre of the six-leg stance, body frame
  std::vector<int> foot_of_link;                       // model link → leg (−1: not a foot)

  explicit WalkModel(const WalkConfig& c) : config(c) {
    Validate(config);
    if (config.cpg_time_per_second == 0.0) config.cpg_time_per_second = DefaultCpgTimePerSecond(config.cpg);
    if (config.urdf.empty()) config.urdf = DefaultUrdfPath();
    h = config.world.physics_step_s;
    cpt = config.cpg_time_per_second;
    robot = LoadRobotModel(config.urdf);
    foot_of_link.assign(robot.links.size(), -1);
    for (int i = 0; i < kLegs; ++i) {
      const auto idx = static_cast<std::size_t>(i);
      legs[idx] = LegGeometryFromModel(robot, kLegNames[idx]);
      const LegGeometry& g = legs[idx];
      foot_of_link[static_cast<std::size_t>(g.foot_link)] = i;
      six_leg_neutral[idx] = Eigen::Vector3d(g.mount.x() + config.world.foot_reach_m * std::cos(g.mount_yaw),
                                             g.mount.y() + config.world.foot_reach_m * std::sin(g.mount_yaw),
                                             -(config.world.standing_height_m - FootRadius(g.foot_link)));
    }
  }

  double FootRadius(int link) const {
    for (const CollisionShape& s : robot.links[static_cast<std::size_t>(link)].collisions)
      if (s.type == CollisionShape::Type::kSphere) return s.size[0];
    throw std::runtime_error(fmt::format("URDF {}: foot link '{}' has no sphere collision shape", robot.source.string(),
                                         robot.links[static_cast<std::size_t>(link)].name));
  }
};

/// One run: the fixed model, and below it the run's data (the Bullet world, the controller, the
/// gait, the measures), which every stage of Step reads and writes.
struct Walker::Impl {
  const WalkModel model;
  // Short names for the model's fields (read-only: a step cannot change the model).
  const WalkConfig& config = model.config;
  const double h = model.h, cpt = model.cpt;
  const std::array<LegGeometry, kLegs>& legs = model.legs;
  const std::array<Eigen::Vector3d, kLegs>& six_leg_neutral = model.six_leg_neutral;
  const std::vector<int>& foot_of_link = model.foot_of_link;

  std::array<Eigen::Vector3d, kLegs> neutral = model.six_leg_neutral;       // the one each leg walks around now
  std::array<Eigen::Vector3d, kLegs> next_neutral = model.six_leg_neutral;  // the one it takes at its next lift-off

  // Bullet world (members destroyed in reverse order: robot first, then the world).
  std::unique_ptr<btDefaultCollisionConfiguration> collision_config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<WorldSolver> solver;
  std::unique_ptr<btMultiBodyDynamicsWorld> world;
  std::unique_ptr<btCollisionShape> ground_shape;
  std::unique_ptr<btCollisionObject> ground;
  std::vector<float> terrain_heights;
  MultiBodyRobot robot;
  std::unique_ptr<JointResponse> response;                     // the servo rows' responses (or nullptr)
  std::vector<std::unique_ptr<btMultiBodyJointMotor>> motors;  // per model joint (nullptr for fixed)
  std::vector<std::unique_ptr<btMultiBodyJointLimitConstraint>> limits;
  std::array<bool, kLegs> enabled{};
  double max_impulse = 0.0, kp = 0.0;

  // Controller and gait.
  AnyController controller;
  double cpg_time_debt = 0.0;  // CPG time not yet stepped, units
  long controller_steps = 0;   // controller steps while walking
  std::array<LegStepper, kLegs> steppers;
  std::array<LegAngles, kLegs> previous_targets;
  LearningEvaluation learning;

  // Which legs carry load (leg_loss.hpp).
  std::uint8_t load_mask = kAllLegs;
  LegLossDetector detector;
  std::array<double, kLegs> tracking_error{};
  double margin = 0.0;
  std::vector<Eigen::Isometry3d> link_frames;       // scratch of CurrentStabilityMargin: one per Bullet link and the base
  double intact_swing = 0.5;                        // swing fraction of the pattern walked on all legs (last seen)
  double yaw_at_loss = 0.0;                         // unwrapped yaw when the load mask last left all legs, rad
  std::array<double, kLegs> phase_arc{};            // phase estimate − φ_i at the last controller step, rad
  bool have_phase_arc = false;                      // phase_arc holds the arcs of a step under this mask
  std::array<double, kLegs> last_phase_lift_off{};  // controller time of each leg's last one, units
  StabilityTally stability;                         // after the transient
  StabilityTally stability_window;                  // since StartStabilityWindow

  // Run state.
  double t = 0.0;
  long steps = 0;
  bool diverged = false;
  std::uint8_t contacts = 0;
  bool body_contact = false;
  Eigen::Vector3d push_force = Eigen::Vector3d::Zero();
  double push_remaining = 0.0;
  GaitMonitor monitor;
  TraceSink* sink = nullptr;
  double trace_period = 0.01, next_trace = 0.0;
  std::uint8_t trace_triggers = 0;
  std::uint8_t step_triggers = 0;   // OR of the controller's triggers in the last physics step
  std::uint8_t step_lift_offs = 0;  // the lift-offs the legs were given in it (phase-timed while a leg is lost)
  PeriodMeter cycle_meter;          // gait cycles: measured CPG periods, at every controller step
  long cycles_ended = 0;
  bool cycle_end = false;

  // Measures.
  BodyState start;
  double yaw_unwrapped = 0.0, last_yaw = 0.0;
  WalkMeasures m;
  double height_sum = 0.0;
  long height_samples = 0;
  double wall = 0.0;

  explicit Impl(const WalkConfig& c)
      : model(c), controller(MakeController(c.cpg, c.controller, c.seed)), detector(c.world.loss), monitor(c.world.monitor) {
    for (const auto& [name, value] : config.parameters)
      if (!std::isfinite(value) || !SetParameter(controller, name, value))
        throw std::invalid_argument(
            fmt::format("walk config: parameters: cannot set '{}' = {} on the {} controller", name, value, CpgName(config.cpg)));
    enabled.fill(true);
    BuildWorld();
    m.transient_s = config.world.monitor.transient_s;

    // Learn first (the robot stands; its physics is not needed for that), then settle.
    if (config.mode == WalkMode::kLearnFirst) {
      const auto t0 = std::chrono::steady_clock::now();
      for (int k = 0; k < config.learn_iterations; ++k) gaitgen::StepController(controller, config.controller_dt);
      m.learn_wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      m.learn_time_s = config.learn_iterations * config.controller_dt / cpt;
    }
    learning = Evaluate(controller, config.controller_dt);
    const long settle_steps = std::lround(config.world.settle_s / h);
    for (long k = 0; k < settle_steps; ++k) {
      CommandLegs(/*walking=*/false);
      StepPhysics();
    }
    start = ToBodyState(BodyPose());
    last_yaw = start.yaw;
    ReadContacts();
  }

  ~Impl() {
    if (!world) return;
    for (auto& mo : motors)
      if (mo) world->removeMultiBodyConstraint(mo.get());
    for (int i = 0; i < kLegs; ++i)
      if (!enabled[static_cast<std::size_t>(i)]) SetLimits(i, false);
    RemoveMultiBody(robot, *world);
    if (ground) world->removeCollisionObject(ground.get());
  }

  void SetLimits(int leg, bool on) {
    for (int j : legs[static_cast<std::size_t>(leg)].joints) {
      btMultiBodyJointLimitConstraint* l = limits[static_cast<std::size_t>(j)].get();
      if (l == nullptr) continue;
      if (on) world->addMultiBodyConstraint(l);
      else world->removeMultiBodyConstraint(l);
    }
  }

  void BuildWorld() {
    collision_config = std::make_unique<btDefaultCollisionConfiguration>();
    dispatcher = std::make_unique<btCollisionDispatcher>(collision_config.get());
    if (config.world.skip_distant_ground_pairs) {
      ReserveGroundPairScratch();
      dispatcher->setNearCallback(SkipDistantGroundPairs);
    }
    broadphase = std::make_unique<btDbvtBroadphase>();
    solver = std::make_unique<WorldSolver>(
        WorldSolver::Options{config.world.joint_space_contact_response, config.world.compact_solver_rows});
    world = std::make_unique<btMultiBodyDynamicsWorld>(dispatcher.get(), broadphase.get(), solver.get(), collision_config.get());
    world->setGravity(btVector3(0, 0, btScalar(-config.world.gravity_mps2)));
    btContactSolverInfo& info = world->getSolverInfo();
    info.m_numIterations = config.world.solver_iterations;
    info.m_solverMode &= ~SOLVER_RANDMIZE_ORDER;  // deterministic order (the default, made explicit)
    if (config.world.warm_start_servos) info.m_solverMode |= SOLVER_USE_ARTICULATED_WARMSTARTING;
    info.m_leastSquaresResidualThreshold = btScalar(config.world.solver_residual_threshold);
    info.m_warmstartingFactor = btScalar(config.world.warm_start_factor);
    info.m_articulatedWarmstartingFactor = btScalar(config.world.warm_start_factor);
    info.m_erp2 = btScalar(config.world.contact_erp);
    info.m_globalCfm = btScalar(config.world.contact_cfm);
    SetTerrainShape(0.0, 0);

    // The robot in its standing posture, feet at the neutral points.
    Eigen::Isometry3d root = Eigen::Isometry3d::Identity();
    root.translation() = Eigen::Vector3d(0.0, 0.0, config.world.standing_height_m + config.world.step.press_m);
    robot = BuildMultiBody(model.robot, root, *world, 1.0, config.world.merge_fixed_links);
    btMultiBody& mb = *robot.body;
    mb.setLinearDamping(0.0);
    mb.setAngularDamping(0.0);
    mb.setUseGyroTerm(config.world.gyroscopic_term);
    link_frames.assign(static_cast<std::size_t>(mb.getNumLinks()) + 1, Eigen::Isometry3d::Identity());
    max_impulse = config.world.servo_stall_torque_Nm * h;
    kp = h / config.world.servo_time_constant_s;
    const bool servo_response = config.world.one_sided_servo_rows && config.world.joint_space_servo_response;
    if (servo_response || config.world.joint_space_contact_response) response = std::make_unique<JointResponse>(mb);
    solver->SetResponse(&mb, config.world.joint_space_contact_response ? response.get() : nullptr);
    motors.resize(model.robot.joints.size());
    limits.resize(model.robot.joints.size());
    for (std::size_t j = 0; j < model.robot.joints.size(); ++j) {
      const RobotJoint& joint = model.robot.joints[j];
      if (joint.type == RobotJoint::Type::kFixed) continue;
      const int link = robot.joint_link[j];
      if (config.world.one_sided_servo_rows)
        motors[j] = std::make_unique<ServoRow>(&mb, link, btScalar(max_impulse), servo_response ? response.get() : nullptr);
      else motors[j] = std::make_unique<btMultiBodyJointMotor>(&mb, link, 0, btScalar(0), btScalar(max_impulse));
      motors[j]->setRhsClamp(btScalar(config.world.servo_max_speed_radps));
      world->addMultiBodyConstraint(motors[j].get());
      // Joint limits: a powered joint stays inside them because its targets are clamped into them;
      // a limit constraint (2 solver rows, a third of the step's cost) is added only while the
      // leg is limp (SetLegEnabled(false)).
      if (joint.type == RobotJoint::Type::kRevolute)
        limits[j] = std::make_unique<btMultiBodyJointLimitConstraint>(&mb, link, btScalar(joint.lower), btScalar(joint.upper));
    }
    for (int i = 0; i < kLegs; ++i) {
      const auto idx = static_cast<std::size_t>(i);
      const LegAngles q = LegInverseKinematics(legs[idx], neutral[idx]).q;
      previous_targets[idx] = q;
      for (int k = 0; k < 3; ++k)
        mb.setJointPos(robot.joint_link[static_cast<std::size_t>(legs[idx].joints[static_cast<std::size_t>(k)])], btScalar(q[k]));
    }
    btAlignedObjectArray<btQuaternion> scratch_q;
    btAlignedObjectArray<btVector3> scratch_m;
    mb.updateCollisionObjectWorldTransforms(scratch_q, scratch_m);
  }

  void SetTerrainShape(double roughness, std::uint64_t seed) {
    double friction = config.world.ground_friction;
    if (ground) {
      friction = ground->getFriction();
      world->removeCollisionObject(ground.get());
    }
    auto object = std::make_unique<btCollisionObject>();
    btTransform tr;
    tr.setIdentity();
    if (roughness > 0.0) {
      const int n = static_cast<int>(std::lround(kTerrainSide / kTerrainCell)) + 1;
      terrain_heights.assign(static_cast<std::size_t>(n) * static_cast<std::size_t>(n), 0.0f);
      Rng rng(seed);
      for (float& v : terrain_heights) v = static_cast<float>(-roughness * rng.Uniform01());
      auto shape = std::make_unique<btHeightfieldTerrainShape>(n, n, terrain_heights.data(), btScalar(-roughness), btScalar(0.0),
                                                               2, false);
      shape->setLocalScaling(btVector3(btScalar(kTerrainCell), btScalar(kTerrainCell), 1));
      ground_shape = std::move(shape);
      const Eigen::Vector3d centre = robot.body ? Eigen::Vector3d(BodyPose().translation()) : Eigen::Vector3d::Zero();
      // Bullet centres a heightfield on the middle of its height range.
      tr.setOrigin(btVector3(btScalar(centre.x()), btScalar(centre.y()), btScalar(-0.5 * roughness)));
    } else {
      ground_shape = std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), btScalar(0));
      terrain_heights.clear();
    }
    object->setCollisionShape(ground_shape.get());
    object->setWorldTransform(tr);
    object->setFriction(btScalar(friction));
    ground = std::move(object);
    world->addCollisionObject(ground.get(), kGroundGroup, kRobotGroup);
  }

  /// One Bullet step (the servo rows' responses are rebuilt for its configuration). Not const:
  /// it changes the world this object owns, through the pointers that hold it.
  void StepPhysics() {  // NOLINT(readability-make-member-function-const)
    if (response) response->Invalidate();
    world->stepSimulation(btScalar(h), 0);
  }

  Eigen::Isometry3d BodyPose() const { return LinkPose(robot, 0); }

  double EstimatedPeriodSeconds() const {
    const double a = LearnedA(controller);
    const double period = (std::isfinite(a) && a > 0.0) ? 1.0 / (a * cpt) : config.world.max_period_s;
    return std::clamp(period, config.world.min_period_s, config.world.max_period_s);
  }

  void CommandLegs(bool walking) {
    for (int i = 0; i < kLegs; ++i) {
      const auto idx = static_cast<std::size_t>(i);
      const Eigen::Vector3d offset =
          walking ? steppers[idx].Advance(h, config.world.step) : Eigen::Vector3d(0, 0, -config.world.step.press_m);
      const LegAngles q = LegInverseKinematics(legs[idx], neutral[idx] + offset).q;
      for (int k = 0; k < 3; ++k) {
        btMultiBodyJointMotor& motor = *motors[static_cast<std::size_t>(legs[idx].joints[static_cast<std::size_t>(k)])];
        motor.setPositionTarget(btScalar(q[k]), btScalar(kp));
        motor.setVelocityTarget(btScalar((q[k] - previous_targets[idx][k]) / h), btScalar(1));
        motor.setMaxAppliedImpulse(btScalar(enabled[idx] ? max_impulse : 0.0));
      }
      previous_targets[idx] = q;
    }
  }

  void ReadContacts() {
    std::uint8_t c = 0;
    bool body = false;
    const int n = dispatcher->getNumManifolds();
    for (int k = 0; k < n; ++k) {
      const btPersistentManifold* man = dispatcher->getManifoldByIndexInternal(k);
      const btCollisionObject* a = man->getBody0();
      const btCollisionObject* b = man->getBody1();
      const btCollisionObject* other = a == ground.get() ? b : (b == ground.get() ? a : nullptr);
      if (other == nullptr) continue;
      const auto* collider = btMultiBodyLinkCollider::upcast(other);
      if (collider == nullptr) continue;
      const bool robot_is_a = other == a;
      for (int p = 0; p < man->getNumContacts(); ++p) {
        const btManifoldPoint& point = man->getContactPoint(p);
        if (point.getDistance() >= btScalar(kContactDistance)) continue;
        const int link = ContactLink(robot, collider->m_link, robot_is_a ? point.m_index0 : point.m_index1);
        if (link == 0) body = true;
        else if (const int leg = foot_of_link[static_cast<std::size_t>(link)]; leg >= 0)
          c = static_cast<std::uint8_t>(c | (1u << leg));
      }
    }
    contacts = c;
    body_contact = body;
  }

  /// One physics step as its stages, in order (each reads what the stages before it left).
  void Step() {
    if (diverged) return;
    StepController();
    StartSwings();
    CommandLegs(/*walking=*/true);
    ApplyPush();
    StepPhysics();
    t += h;
    ++steps;
    ReadContacts();
    UpdateTrackingErrors();
    if (config.adapt == LegAdapt::kDetect) SetLoadMask(detector.Update(h, tracking_error));
    const Eigen::Isometry3d pose = BodyPose();
    if (CheckDivergence(pose)) return;
    const BodyState b = ToBodyState(pose);
    UpdateMeasures(b);
    SampleTrace(b);
  }

  /// The CPG time map: as many whole controller steps as the elapsed CPG time allows (the rest
  /// carries over); their triggers are OR-ed, and a gait cycle ends when the CPG's period does.
  void StepController() {
    cpg_time_debt += h * cpt;
    std::uint8_t triggers = 0;
    bool cycle = false;
    const bool phase_timed = load_mask != kAllLegs && config.world.loss.phase_timed_lift_off;
    std::uint8_t lift_offs = 0;
    while (cpg_time_debt >= config.controller_dt) {
      gaitgen::StepController(controller, config.controller_dt);
      triggers |= Triggers(controller);
      lift_offs |= phase_timed ? PhaseTimedTriggers() : Triggers(controller);
      ++controller_steps;
      cycle = cycle_meter.Update(CpgSignal(controller), static_cast<double>(controller_steps) * config.controller_dt) || cycle;
      cpg_time_debt -= config.controller_dt;
    }
    step_triggers = triggers;
    step_lift_offs = lift_offs;
    cycle_end = cycle;
    cycles_ended += cycle ? 1 : 0;
    trace_triggers |= triggers;
  }

  /// The lift-offs while a leg is lost (LegLossParams::phase_timed_lift_off): leg i lifts off
  /// when the controller's phase estimate φ̂ (eq. 10, rising through the cycle) passes the leg's
  /// phase φ_i (eq. 3, re-ordered for the load mask) — the moment its target signal (eq. 2)
  /// peaks. φ̂ steps back a little when a pulse resets it early or late (eq. 8), and may then pass
  /// a φ_i again: a leg lifts off at most once per half period (1 / 2a). Legs outside the mask
  /// never lift off.
  std::uint8_t PhaseTimedTriggers() {
    const auto [phases, estimate, a] = std::visit(
        [](const auto& ctl) {
          const auto& l = ctl.state.learner;
          return std::tuple{l.phases, l.phase_estimate, l.frequency.a};
        },
        controller);
    const double now = static_cast<double>(controller_steps) * config.controller_dt;
    const double refractory = std::isfinite(a) && a > 0.0 ? 0.5 / a : 0.0;
    std::uint8_t out = 0;
    for (int i = 0; i < kLegs; ++i) {
      const auto idx = static_cast<std::size_t>(i);
      const double arc = WrapPi(estimate - phases[i]);
      // From behind φ_i to at or past it; the jump between ±π on the far side is no crossing.
      const bool crossed = have_phase_arc && phase_arc[idx] < 0.0 && arc >= 0.0 && arc - phase_arc[idx] < kPi / 2.0;
      if (crossed && ((load_mask >> i) & 1u) != 0 && now - last_phase_lift_off[idx] >= refractory) {
        out = static_cast<std::uint8_t>(out | (1u << i));
        last_phase_lift_off[idx] = now;
      }
      phase_arc[idx] = arc;
    }
    have_phase_arc = true;
    return out;
  }

  /// Every lift-off trigger of this step starts a swing of that leg, and the stance after it.
  void StartSwings() {
    const std::uint8_t triggers = step_lift_offs;
    if (triggers == 0) return;
    // The swing follows the gait and the period in force now, so a gait switch or a new rhythm
    // mid-walk changes the next swings.
    const double period = EstimatedPeriodSeconds();
    const double swing = LearnerParamsOf(controller).gait.SwingFraction();
    if (load_mask == kAllLegs) intact_swing = swing;
    // While a leg is lost: strides that keep the stance speed of the gait walked before, and
    // steer against the turn the side with fewer feet makes (leg_loss.hpp).
    double speed_scale = 1.0, steer = 0.0;
    if (load_mask != kAllLegs) {
      const LegLossParams& lp = config.world.loss;
      speed_scale = std::clamp((1.0 - swing) / (1.0 - intact_swing), 1.0 / lp.max_stride_scale, lp.max_stride_scale);
      steer = std::clamp(lp.heading_gain * (yaw_unwrapped - yaw_at_loss), -lp.max_heading_correction, lp.max_heading_correction);
    }
    for (int i = 0; i < kLegs; ++i) {
      if (((triggers >> i) & 1u) == 0u) continue;
      ++m.triggers;
      const auto idx = static_cast<std::size_t>(i);
      // A leg the controller was told carries no load stays lifted out of the gait.
      if (((load_mask >> i) & 1u) == 0u) continue;
      if (next_neutral[idx] != neutral[idx]) {
        // A new stance takes effect at lift-off: the swing carries the foot to the new point.
        steppers[idx].Rebase(next_neutral[idx] - neutral[idx]);
        neutral[idx] = next_neutral[idx];
      }
      const double stride_scale = load_mask == kAllLegs ? 1.0 : speed_scale * (1.0 + (IsLeftLeg(i) ? steer : -steer));
      steppers[idx].Trigger(swing * period, (1.0 - swing) * period, config.world.step, stride_scale);
    }
  }

  /// A push (Walker::Push) acts on the body centre while its time lasts.
  void ApplyPush() {
    if (push_remaining <= 0.0) return;
    robot.body->addBaseForce(ToBt(push_force));
    push_remaining -= h;
  }

  /// NaN or blow-up of the body or the controller (checked every kControllerCheckEvery steps)
  /// stops the run: it is a result, not a crash.
  bool CheckDivergence(const Eigen::Isometry3d& pose) {
    const Eigen::Vector3d v = ToEigen(robot.body->getBaseVel());
    if (!pose.matrix().allFinite() || !v.allFinite() || pose.translation().norm() > kMaxDistance || v.norm() > kMaxSpeed ||
        (steps % kControllerCheckEvery == 0 && !IsFiniteSnapshot(Snapshot(controller)))) {
      diverged = true;
      m.diverged = true;
    }
    return diverged;
  }

  /// Heading, gait measures, stability margin, falls, tilt, height and the servos' energy.
  void UpdateMeasures(const BodyState& b) {
    const btMultiBody& mb = *robot.body;
    yaw_unwrapped += WrapPi(b.yaw - last_yaw);
    last_yaw = b.yaw;
    monitor.Update(t, h, contacts, cycle_end, LearnerParamsOf(controller).gait);
    margin = CurrentStabilityMargin();
    stability_window.Add(margin);
    if (t > config.world.monitor.transient_s) stability.Add(margin);
    if ((body_contact || std::abs(b.roll) > config.world.fall_tilt_rad || std::abs(b.pitch) > config.world.fall_tilt_rad) &&
        !m.fell) {
      m.fell = true;
      m.fall_time_s = t;
    }
    if (t > config.world.monitor.transient_s) {
      m.max_roll_rad = std::max(m.max_roll_rad, std::abs(b.roll));
      m.max_pitch_rad = std::max(m.max_pitch_rad, std::abs(b.pitch));
      height_sum += b.position.z();
      ++height_samples;
    }
    for (std::size_t j = 0; j < motors.size(); ++j) {
      if (!motors[j]) continue;
      const double torque = motors[j]->getAppliedImpulse(0) / h;
      m.energy_J += std::abs(torque * mb.getJointVel(robot.joint_link[j])) * h;
    }
  }

  /// A trace row when one is due.
  void SampleTrace(const BodyState& b) {
    if (sink == nullptr || t + 1e-12 < next_trace) return;
    TraceRow row;
    row.t = t;
    row.body = b;
    row.joints = JointAngles();
    row.contacts = contacts;
    row.triggers = trace_triggers;
    row.swinging = Swinging();
    row.a = LearnedA(controller);
    row.phase_estimate = std::visit([](const auto& ctl) { return ctl.state.learner.phase_estimate; }, controller);
    row.load = load_mask;
    row.stability_margin = margin;
    sink->Write(row);
    trace_triggers = 0;
    next_trace += trace_period;
  }

  /// The load mask changed (told or detected): the controller is told, lost legs lift out of the
  /// gait, and the remaining legs take the adapted stance at their next lift-off.
  void SetLoadMask(std::uint8_t mask) {
    if (mask == load_mask) return;
    if (load_mask == kAllLegs) yaw_at_loss = yaw_unwrapped;
    for (int i = 0; i < kLegs; ++i) {
      const auto idx = static_cast<std::size_t>(i);
      const bool was = ((load_mask >> i) & 1u) != 0, now = ((mask >> i) & 1u) != 0;
      if (was && !now) {
        ++m.legs_dropped;
        if (enabled[idx]) ++m.false_drops;
        steppers[idx].Lift(config.world.loss.lift_height_m);
      }
    }
    load_mask = mask;
    have_phase_arc = false;
    last_phase_lift_off.fill(-std::numeric_limits<double>::infinity());
    TellControllerLoad(controller, mask);
    next_neutral = AdaptedNeutral(six_leg_neutral, mask, config.world.loss);
  }

  void UpdateTrackingErrors() {
    const btMultiBody& mb = *robot.body;
    for (std::size_t i = 0; i < kLegs; ++i) {
      double e = 0.0;
      for (std::size_t k = 0; k < 3; ++k)
        e = std::max(e, std::abs(previous_targets[i][static_cast<Eigen::Index>(k)] -
                                 mb.getJointPos(robot.joint_link[static_cast<std::size_t>(legs[i].joints[k])])));
      tracking_error[i] = e;
    }
  }

  /// Stability margin of the current state: the whole robot's centre of mass against the feet in
  /// stance (debounced, as the gait measures) of the legs whose servos hold.
  double CurrentStabilityMargin() {
    const btMultiBody& mb = *robot.body;
    BulletLinkFrames(mb, link_frames);
    Eigen::Vector3d weighted = static_cast<double>(mb.getBaseMass()) * link_frames[0].translation();
    double mass = mb.getBaseMass();
    for (int l = 0; l < mb.getNumLinks(); ++l) {
      const double ml = mb.getLinkMass(l);
      weighted += ml * link_frames[static_cast<std::size_t>(l) + 1].translation();
      mass += ml;
    }
    const Eigen::Vector2d com = (weighted / mass).head<2>();
    std::array<Eigen::Vector2d, kLegs> feet;
    std::uint8_t support = 0;
    for (int i = 0; i < kLegs; ++i) {
      const auto idx = static_cast<std::size_t>(i);
      feet[idx] = LinkPose(robot, link_frames, legs[idx].foot_link).translation().head<2>();
      if (enabled[idx] && ((monitor.stance() >> i) & 1u) != 0) support = static_cast<std::uint8_t>(support | (1u << i));
    }
    return StabilityMargin(com, feet, support);
  }

  std::array<double, 18> JointAngles() const {
    std::array<double, 18> q{};
    for (std::size_t i = 0; i < kLegs; ++i)
      for (std::size_t k = 0; k < 3; ++k)
        q[3 * i + k] = robot.body->getJointPos(robot.joint_link[static_cast<std::size_t>(legs[i].joints[k])]);
    return q;
  }

  std::uint8_t Swinging() const {
    std::uint8_t s = 0;
    for (int i = 0; i < kLegs; ++i)
      if (steppers[static_cast<std::size_t>(i)].swinging()) s = static_cast<std::uint8_t>(s | (1u << i));
    return s;
  }

  WalkMeasures Measures() const {
    WalkMeasures out = m;
    const BodyState b = ToBodyState(BodyPose());
    const Eigen::Vector2d d = (b.position - start.position).head<2>();
    const Eigen::Vector2d forward(std::cos(start.yaw), std::sin(start.yaw)), left(-std::sin(start.yaw), std::cos(start.yaw));
    out.distance_m = d.dot(forward);
    out.lateral_drift_m = d.dot(left);
    out.heading_change_rad = yaw_unwrapped;
    out.sim_time_s = t;
    out.mean_speed_mps = t > 0.0 ? out.distance_m / t : 0.0;
    out.body_height_m =
        height_samples > 0 ? height_sum / static_cast<double>(height_samples) : std::numeric_limits<double>::quiet_NaN();
    // Measured after the transient as the height: a walk that ended within it has none (not 0).
    if (height_samples == 0) out.max_roll_rad = out.max_pitch_rad = std::numeric_limits<double>::quiet_NaN();
    for (int i = 0; i < kLegs; ++i) out.duty_factor[static_cast<std::size_t>(i)] = monitor.DutyFactor(i);
    out.icr_violations = monitor.violations();
    out.cycles_counted = monitor.cycles();
    const double work_scale = robot.mass * config.world.gravity_mps2 * out.distance_m;
    out.cost_of_transport = out.distance_m > 1e-3 ? out.energy_J / work_scale : std::numeric_limits<double>::quiet_NaN();
    out.wall_time_s = wall;
    out.stability_margin_min_m = stability.Min();
    out.stability_margin_mean_m = stability.Mean();
    out.stability_positive_fraction = stability.PositiveFraction();
    out.load_mask = load_mask;
    return out;
  }
};

Walker::Walker(const WalkConfig& config) : impl_(std::make_unique<Impl>(config)) {}
Walker::~Walker() = default;

void Walker::Step() {
  const auto t0 = std::chrono::steady_clock::now();
  impl_->Step();
  impl_->wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
double Walker::time() const { return impl_->t; }
AnyController& Walker::controller() { return impl_->controller; }
const AnyController& Walker::controller() const { return impl_->controller; }

void Walker::Push(const Eigen::Vector3d& force_N, double duration_s) {
  if (!force_N.allFinite() || !std::isfinite(duration_s) || duration_s < 0.0)
    throw std::invalid_argument(fmt::format("Push: force ({}, {}, {}) N for {} s; expected finite values and a duration >= 0",
                                            force_N.x(), force_N.y(), force_N.z(), duration_s));
  impl_->push_force = force_N;
  impl_->push_remaining = duration_s;
}

void Walker::SetLegEnabled(int leg, bool enabled) {
  if (leg < 0 || leg >= kLegs) throw std::invalid_argument(fmt::format("SetLegEnabled: leg {} out of range; expected 0..5", leg));
  bool& current = impl_->enabled[static_cast<std::size_t>(leg)];
  if (current != enabled) {
    current = enabled;
    impl_->SetLimits(leg, !enabled);
  }
  if (impl_->config.adapt == LegAdapt::kTold) {
    const auto bit = static_cast<std::uint8_t>(1u << leg);
    impl_->SetLoadMask(static_cast<std::uint8_t>(enabled ? impl_->load_mask | bit : impl_->load_mask & ~bit));
  }
}

std::uint8_t Walker::load_mask() const { return impl_->load_mask; }
const std::array<double, kLegs>& Walker::tracking_errors() const { return impl_->tracking_error; }
double Walker::stability_margin() const { return impl_->margin; }
void Walker::StartStabilityWindow() { impl_->stability_window = StabilityTally{}; }
const StabilityTally& Walker::stability_window() const { return impl_->stability_window; }

void Walker::SetGroundFriction(double mu) {
  if (!std::isfinite(mu) || !(mu > 0.0)) throw std::invalid_argument(fmt::format("SetGroundFriction: mu = {}; expected > 0", mu));
  impl_->ground->setFriction(btScalar(mu));
}

void Walker::SetTerrain(double roughness_m, std::uint64_t seed) {
  if (!std::isfinite(roughness_m) || roughness_m < 0.0 || roughness_m > 0.5)
    throw std::invalid_argument(fmt::format("SetTerrain: roughness {} m; expected in [0, 0.5]", roughness_m));
  impl_->SetTerrainShape(roughness_m, seed);
}

WalkMeasures Walker::Measures() const { return impl_->Measures(); }
BodyState Walker::body() const { return ToBodyState(impl_->BodyPose()); }
std::uint8_t Walker::contacts() const { return impl_->contacts; }
std::uint8_t Walker::swinging() const { return impl_->Swinging(); }
std::uint8_t Walker::triggers() const { return impl_->step_triggers; }
std::uint8_t Walker::lift_offs() const { return impl_->step_lift_offs; }
long Walker::cycles() const { return impl_->cycles_ended; }
bool Walker::cycle_ended() const { return impl_->cycle_end; }
bool Walker::diverged() const { return impl_->diverged; }
const std::array<const char*, kLegs>& LegUrdfNames() { return kLegNames; }

std::array<double, 18> Walker::joint_angles() const { return impl_->JointAngles(); }
const LearningEvaluation& Walker::learning_at_start() const { return impl_->learning; }
const WalkConfig& Walker::config() const { return impl_->config; }

void Walker::SetTraceSink(TraceSink* sink, double period_s) {
  if (!std::isfinite(period_s) || !(period_s > 0.0))
    throw std::invalid_argument(fmt::format("SetTraceSink: period {} s; expected > 0", period_s));
  impl_->sink = sink;
  impl_->trace_period = period_s;
  impl_->next_trace = impl_->t;
}

WalkResult RunWalk(const WalkConfig& config, TraceSink* trace, double trace_period_s) {
  Walker w(config);
  if (trace != nullptr) w.SetTraceSink(trace, trace_period_s);
  const double h = w.config().world.physics_step_s;
  const long steps = std::lround(config.duration_s / h);
  for (long k = 0; k < steps && !w.diverged(); ++k) w.Step();
  WalkResult r;
  r.measures = w.Measures();
  r.controller = Snapshot(w.controller());
  r.learning = w.learning_at_start();
  return r;
}

}  // namespace gaitgen::world
