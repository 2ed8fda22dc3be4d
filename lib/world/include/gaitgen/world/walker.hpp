#pragma once
/// \file walker.hpp
/// One walk of the simulated PhantomX-class hexapod driven by the CPG-RBF controller:
/// a fresh Bullet world per run, the controller's lift-off triggers start predefined swings and
/// stances, per-leg IK turns them into joint targets for position servos with the torque and speed
/// limits of Dynamixel AX-18A servos, and the run is measured from the feet's real contacts.
/// Deterministic: the same WalkConfig gives bit-identical results (wall times aside).
///
/// Time: the controller steps in CPG time units (dt = 0.01, the paper's); `cpg_time_per_second`
/// maps them to seconds. Each physics step of `physics_step_s` advances CPG time by
/// physics_step_s · cpg_time_per_second and the controller takes as many whole steps as fit
/// (the remainder carries over), so any ratio is exact on average and deterministic.
///
/// Every lift-off trigger of the controller starts a swing, also one that arrives during a swing
/// (a second output peak within a cycle is a second lift-off; the core's Schmitt re-arm already
/// merges ripples on one peak). A gait cycle of the measures is one measured CPG period
/// (gaitgen/core/icr.hpp), from a PeriodMeter on the CPG signal at every controller step.

#include <array>
#include <cstdint>
#include <Eigen/Core>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "gaitgen/core/controller.hpp"
#include "gaitgen/core/measures.hpp"
#include "gaitgen/world/gait_monitor.hpp"
#include "gaitgen/world/leg_loss.hpp"
#include "gaitgen/world/leg_stepper.hpp"

namespace gaitgen::world {

/// Physical parameters of the world and the robot's servos and posture (documented defaults).
struct WorldParams {
  /// Fixed physics step, s, in (0, 0.05]. 100 Hz with 10 solver iterations: over 60 s walks of
  /// every CPG and gait (seeds 1–3) it gives the same ICR counts (all zero) as 120 Hz and
  /// distances within 3% (tripod, Matsuoka, seed 1: 6.04 m vs 6.00 m at 120 Hz and 6.17 m at
  /// 240 Hz with 20 iterations), at 5/6 of the cost of 120 Hz.
  double physics_step_s = 1.0 / 100.0;
  /// Sequential-impulse solver iterations per step, ≥ 1.
  int solver_iterations = 10;
  /// Links on fixed joints (the feet) become part of their parent's Bullet link (multibody.hpp):
  /// the same rigid bodies with fewer links to pass over for every constraint row.
  bool merge_fixed_links = true;
  /// Each step's solver starts the servo rows from the impulses of the step before (Bullet's
  /// articulated warm starting, factor 0.85 as for the contacts): the servos hold the body with
  /// nearly the same torques from step to step, so fewer iterations reach them.
  bool warm_start_servos = true;
  /// Each servo is one solver row on its joint's coordinate alone (servo_row.hpp). Bullet's joint
  /// motor, used when false, is a constraint of the multibody with itself whose second side is all
  /// zeros: the same impulses, but the solver computes and iterates a second, empty response per
  /// row (a third of a step's instructions).
  bool one_sided_servo_rows = true;
  /// With one-sided rows: their responses to a unit impulse come from the joint-space mass matrix,
  /// built and factorised once per step (servo_row.hpp), instead of one pass over the tree per
  /// row. The same matrix up to rounding.
  bool joint_space_servo_response = true;
  /// The contact rows of the robot's colliders against the ground (Bullet's normal row and two
  /// friction rows per point, the same formulas) take their Jacobian and the tree's response to a
  /// unit impulse from the joint-space mass matrix too (world_solver.hpp), instead of one pass
  /// over the tree per row: the same physics up to rounding and 0.46 M -> 0.33 M instructions a
  /// step. On since the 10-seed accuracy check: its figures sit within the spread that a change
  /// of gravity or of the servos' time constant by a relative 1e-6 gives the old world (README
  /// "World speed and accuracy"); false gives Bullet's contact rows, the world before.
  bool joint_space_contact_response = true;
  /// The solver's iterations run over compact rows (each row's Jacobian as its nonzero entries;
  /// world_solver.hpp): Bullet's sweeps, order and clamping, bit-identical results, less work.
  bool compact_solver_rows = true;
  /// The collision pass leaves out a pair of the flat ground and a collider well clear of it that
  /// has no contact yet (world_solver.hpp): Bullet's narrow phase would find nothing there, so
  /// the walk is bit-identical, with a fifth fewer instructions in the collision pass.
  bool skip_distant_ground_pairs = true;
  /// The solver stops before `solver_iterations` once the squared sum of its last iteration's
  /// impulse changes falls below this (Bullet's least-squares residual threshold), ≥ 0; 0 always
  /// runs every iteration.
  double solver_residual_threshold = 0.0;
  /// Fraction of a contact's penetration the solver removes per step (Bullet's contact ERP,
  /// m_erp2), in (0, 1].
  double contact_erp = 0.2;
  /// Constraint force mixing of the contact rows (Bullet's m_globalCfm), ≥ 0; 0 = hard contacts.
  double contact_cfm = 0.0;
  /// Bullet's gyroscopic term ω × Iω on the links (on by default in Bullet).
  bool gyroscopic_term = true;
  /// Fraction of the step before's impulses each row starts from (Bullet's warm-starting factors
  /// of the contact and the articulated rows), in [0, 1]. Bullet's default 0.85.
  double warm_start_factor = 0.85;
  /// Gravity, m/s², > 0 (acts along −z).
  double gravity_mps2 = 9.81;
  /// Coulomb friction μ of the ground, > 0 (the robot's colliders have μ = 1; Bullet multiplies).
  double ground_friction = 0.9;
  /// Servo stall torque, N·m, > 0. Dynamixel AX-18A: 1.8 (AX-12A: 1.5).
  double servo_stall_torque_Nm = 1.8;
  /// Servo no-load speed, rad/s, > 0. AX-18A: 10.2 (AX-12A: 6.2). The servo never turns faster.
  double servo_max_speed_radps = 10.2;
  /// Time constant of the servo's position loop, s, ≥ physics_step_s: the commanded joint speed
  /// is (target − angle) / this, plus the target's own speed, clamped to the no-load speed.
  double servo_time_constant_s = 0.02;
  /// Standing height of the body centre above the ground, m (PhantomX class: 0.08–0.09; models/README.md).
  double standing_height_m = 0.085;
  /// Neutral foot distance from the coxa axis, m, horizontally along the leg's mounting direction.
  double foot_reach_m = 0.15;
  /// Shape of the swing and stance.
  StepParams step{};
  /// The body tipping past this roll or pitch counts as a fall, rad, in (0, π/2].
  double fall_tilt_rad = 1.0;
  /// Time the robot settles on its feet (motors holding the stance) before walking, s, ≥ 0.
  /// Not counted in the walking time.
  double settle_s = 0.5;
  /// Bounds on the estimated gait period 1/a in seconds (used while a is not yet learned), s.
  double min_period_s = 0.3, max_period_s = 5.0;
  /// Tolerances and transient of the gait measures.
  GaitMonitorParams monitor{};
  /// Detection of a failed leg and the stance of the remaining legs (leg_loss.hpp).
  LegLossParams loss{};
};

/// How learning and walking are combined.
enum class WalkMode {
  /// The controller learns for `learn_iterations` steps with the robot standing, then walks
  /// (learning continues while walking). The robot's physics is not simulated while it stands.
  kLearnFirst,
  /// The controller starts unlearned as the robot starts walking and learns on the way.
  kOnline,
};

/// "learn-first" / "online" and back.
std::string_view WalkModeName(WalkMode mode);
std::optional<WalkMode> ParseWalkMode(std::string_view name);

/// The controller configuration a walk uses: gaitgen::MakeConfig(cpg, gait, preset). The world
/// lifts a leg on exactly the controller's own lift-off triggers (the core's rule and threshold,
/// LearnerParams::trigger_threshold): no threshold or filter of its own. The one exception: while
/// a leg is lost, the lift-offs are timed from the controller's phases (LegLossParams::
/// phase_timed_lift_off).
ControllerConfig WalkControllerConfig(CpgKind cpg, Gait gait, Preset preset = kDefaultPreset);

/// Everything that defines one walk.
struct WalkConfig {
  CpgKind cpg = CpgKind::kMatsuoka;
  Gait gait = Gait::kTripod;
  /// Controller configuration (WalkControllerConfig(cpg, gait); keep it in step with cpg and gait).
  ControllerConfig controller = WalkControllerConfig(CpgKind::kMatsuoka, Gait::kTripod);
  /// Seed of the controller's random initialisation (and of nothing else).
  std::uint64_t seed = 1;
  /// Walking time, s, > 0 (settling and learning before it are not counted).
  double duration_s = 60.0;
  WalkMode mode = WalkMode::kLearnFirst;
  /// How the controller learns which legs carry load (leg_loss.hpp): off (never), told (by
  /// SetLegEnabled) or detect (from the joint tracking errors).
  LegAdapt adapt = LegAdapt::kOff;
  /// Learn-first: controller steps before walking, ≥ 0 (paper: 20000).
  int learn_iterations = 20000;
  /// Controller step, CPG time units, > 0 (paper: 0.01).
  double controller_dt = 0.01;
  /// CPG time units per second, > 0; 0 = DefaultCpgTimePerSecond(cpg).
  double cpg_time_per_second = 0.0;
  WorldParams world{};
  /// Controller parameters set by name (gaitgen::SetParameter) right after the controller is made,
  /// before any learning; an unknown name throws std::invalid_argument.
  std::vector<std::pair<std::string, double>> parameters;
  /// Robot description; empty = DefaultUrdfPath().
  std::filesystem::path urdf;
};

/// A configuration with the controller defaults of `cpg` and `gait` (WalkControllerConfig) and
/// the CPG's default time map.
WalkConfig MakeWalkConfig(CpgKind cpg, Gait gait, std::uint64_t seed = 1);

/// Bounds of WalkConfig::cpg_time_per_second, CPG units per second (the CPGs' defaults are 2 to 8):
/// above, one physics step would run an unbounded number of controller steps; below, the
/// learning's robot time stops being a printable number. The walk command, the Python Walker and
/// the suite's world scenarios check the same bounds.
inline constexpr double kMinCpgTimePerSecond = 0.01, kMaxCpgTimePerSecond = 1000.0;
/// Largest ground friction coefficient accepted at the start (the Python set_friction bound too).
inline constexpr double kMaxGroundFriction = 10.0;

/// CPG time units per second chosen per CPG so that its default rhythm gives a gait period of
/// about 1.1 s: Matsuoka 2.0 (T ≈ 2.2 units), Van der Pol ζ = 3 8.0 (T ≈ 9.1), coupled Matsuoka
/// 2.8 (T ≈ 3.1).
double DefaultCpgTimePerSecond(CpgKind cpg);

/// The URDF name of each leg (its links `<name>_coxa`, ... and joints `<name>_coxa_joint`, ...),
/// in the controller's leg order (index 0 = the paper's leg 1).
const std::array<const char*, kLegs>& LegUrdfNames();

/// phantomx/phantomx.urdf: under $GAITGEN_MODELS_DIR when set, else under models/ of the data
/// folder next to the running program (io::DataDir: <prefix>/share/gaitgen, which the build tree
/// mirrors).
std::filesystem::path DefaultUrdfPath();

/// Body pose: position of the body frame origin (m, world) and roll, pitch, yaw (rad, ZYX).
struct BodyState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double roll = 0.0, pitch = 0.0, yaw = 0.0;
};

/// What a walk is judged by. Distance, speed, drift, heading, energy and falls cover the whole
/// walk; duty factors, ICR violations, body height and the roll/pitch maxima only the time after
/// `transient_s`.
struct WalkMeasures {
  /// Forward displacement of the body along its heading at the start of the walk, m.
  double distance_m = 0.0;
  /// distance_m / sim_time_s, m/s.
  double mean_speed_mps = 0.0;
  /// Sideways displacement (left positive) relative to the initial heading, m.
  double lateral_drift_m = 0.0;
  /// Change of yaw since the start (unwrapped, left turn positive), rad.
  double heading_change_rad = 0.0;
  /// Whether the body touched the ground or tipped past the fall limit.
  bool fell = false;
  /// Walking time of the first fall, s (NaN if none).
  double fall_time_s = std::numeric_limits<double>::quiet_NaN();
  /// Largest |roll| and |pitch| after the transient, rad (NaN when the walk ended within it).
  double max_roll_rad = 0.0, max_pitch_rad = 0.0;
  /// Mean height of the body origin after the transient, m.
  double body_height_m = std::numeric_limits<double>::quiet_NaN();
  /// Per-leg fraction of the time in stance after the transient.
  std::array<double, 6> duty_factor{};
  IcrViolations icr_violations;
  /// Gait cycles (measured CPG periods) counted after the transient.
  long cycles_counted = 0;
  /// Lift-offs the legs were given (Walker::lift_offs), whole walk, the lost legs' included (a
  /// lost leg stays lifted and starts no swing).
  long triggers = 0;
  /// Mechanical energy of the servos Σ∫|τ ω| dt, J.
  double energy_J = 0.0;
  /// energy_J / (m g distance_m); NaN when the robot did not move forward.
  double cost_of_transport = std::numeric_limits<double>::quiet_NaN();
  /// The transient excluded from the gait measures, s.
  double transient_s = 0.0;
  /// Walking time simulated, s.
  double sim_time_s = 0.0;
  /// Wall time of the walking (not the learning), s. Not deterministic.
  double wall_time_s = 0.0;
  /// Learning before the walk: in robot time (learn_iterations · dt / cpg_time_per_second), s,
  /// and its wall time, s. 0 online.
  double learn_time_s = 0.0, learn_wall_time_s = 0.0;
  /// True when the simulation or the controller produced NaN or blew up (the run stopped there).
  bool diverged = false;
  /// Static stability margin (leg_loss.hpp) at every physics step after the transient: smallest
  /// and mean, m, and the fraction of those steps it was positive.
  double stability_margin_min_m = std::numeric_limits<double>::quiet_NaN();
  double stability_margin_mean_m = std::numeric_limits<double>::quiet_NaN();
  double stability_positive_fraction = std::numeric_limits<double>::quiet_NaN();
  /// Legs the controller was told carry load at the end (bit i = leg i).
  std::uint8_t load_mask = kAllLegs;
  /// Times a leg was taken out of the load mask (told or detected), whole walk, and how many of
  /// those took out a leg whose servos were holding (a false alarm; possible only in detect mode).
  long legs_dropped = 0, false_drops = 0;
};

/// One sample of a walk for a trace: body pose, joint angles, contacts and triggers.
struct TraceRow {
  double t = 0.0;
  BodyState body;
  /// Joint angles, rad: leg i's coxa, femur, tibia at 3i, 3i + 1, 3i + 2.
  std::array<double, 18> joints{};
  /// Bit i: foot i on the ground (raw contact).
  std::uint8_t contacts = 0;
  /// Bit i: leg i triggered since the previous row.
  std::uint8_t triggers = 0;
  /// Bit i: leg i in its swing.
  std::uint8_t swinging = 0;
  /// The controller's learned frequency a (1/CPG time unit) and phase estimate φ̂ (rad).
  double a = 0.0, phase_estimate = 0.0;
  /// Bit i: leg i carries load as the controller was told (leg_loss.hpp).
  std::uint8_t load = kAllLegs;
  /// Static stability margin this step, m (NaN with no foot down).
  double stability_margin = 0.0;
};

/// Receives trace rows.
class TraceSink {
 public:
  virtual ~TraceSink() = default;
  virtual void Write(const TraceRow& row) = 0;
};

/// One run: a fresh Bullet world with the robot, and a controller. Not copyable.
class Walker {
 public:
  /// Builds the world and the controller, learns first if the mode says so, and settles the robot.
  /// Throws std::runtime_error naming the file and the problem for a bad URDF, and
  /// std::invalid_argument naming the field for a bad configuration value.
  explicit Walker(const WalkConfig& config);
  ~Walker();
  Walker(const Walker&) = delete;
  Walker& operator=(const Walker&) = delete;

  /// Advances one physics step (the controller steps as the time map says). A no-op once diverged.
  void Step();
  /// Walking time so far, s.
  double time() const;
  /// The controller; mutable so CPG events can be applied between steps.
  AnyController& controller();
  const AnyController& controller() const;
  /// Applies `force_N` (world frame) to the body centre for the next `duration_s` seconds.
  void Push(const Eigen::Vector3d& force_N, double duration_s);
  /// false: leg's three servos go limp (zero torque); true: they hold again. With adapt = told the
  /// controller is told at once (the load mask follows); otherwise only the physics changes.
  void SetLegEnabled(int leg, bool enabled);
  /// Bit i: leg i carries load as the controller was told (all six with adapt = off).
  std::uint8_t load_mask() const;
  /// Each leg's joint tracking error of the last step: the largest |commanded − measured angle|
  /// over its three joints, rad (what adapt = detect sees).
  const std::array<double, kLegs>& tracking_errors() const;
  /// Static stability margin of the last step, m (leg_loss.hpp; NaN with no foot down).
  double stability_margin() const;
  /// Stability margins of every step since the last StartStabilityWindow (or the start).
  void StartStabilityWindow();
  const StabilityTally& stability_window() const;
  /// Sets the ground's Coulomb friction μ (> 0).
  void SetGroundFriction(double mu);
  /// Replaces the ground: `roughness_m` > 0 gives a heightfield (24 m square around the robot,
  /// 5 cm cells, heights uniform in [−roughness, 0] from `seed`); 0 a flat plane.
  void SetTerrain(double roughness_m, std::uint64_t seed);
  /// Measures so far.
  WalkMeasures Measures() const;
  BodyState body() const;
  /// Bit i: foot i touches the ground (raw, this step).
  std::uint8_t contacts() const;
  /// Bit i: leg i in its swing.
  std::uint8_t swinging() const;
  /// Bit i: leg i's lift-off trigger fired in the last physics step — the OR of the controller's
  /// own trigger bits over every controller step that physics step held (several when the time
  /// map gives more than one controller step per physics step), so none is missed.
  std::uint8_t triggers() const;
  /// Bit i: leg i was given a lift-off in the last physics step. The controller's triggers while
  /// every leg carries load; while a leg is lost and LegLossParams::phase_timed_lift_off, the
  /// lift-offs timed from the controller's phases instead (leg_loss.hpp).
  std::uint8_t lift_offs() const;
  /// Gait cycles (measured CPG periods) ended so far, whole walk; bit set when one ended in the
  /// last physics step.
  long cycles() const;
  bool cycle_ended() const;
  /// Whether NaN or blow-up was detected.
  bool diverged() const;
  /// Joint angles as in TraceRow::joints, rad.
  std::array<double, 18> joint_angles() const;
  /// The learning evaluation of the controller when walking began (learn-first), or of the
  /// unlearned controller (online).
  const LearningEvaluation& learning_at_start() const;
  /// Sends a row every `period_s` of walking time to `sink` (nullptr: none). Triggers between rows
  /// are merged into the next row.
  void SetTraceSink(TraceSink* sink, double period_s = 0.01);
  const WalkConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The result of a whole walk.
struct WalkResult {
  WalkMeasures measures;
  /// The controller at the end of the walk.
  ControllerSnapshot controller;
  /// Learning evaluation when walking began.
  LearningEvaluation learning;
};

/// Runs a whole walk of config.duration_s (stops early on divergence), optionally tracing.
WalkResult RunWalk(const WalkConfig& config, TraceSink* trace = nullptr, double trace_period_s = 0.01);

}  // namespace gaitgen::world
