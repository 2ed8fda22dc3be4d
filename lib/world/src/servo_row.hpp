#pragma once
/// \file servo_row.hpp
/// The position servo of one revolute joint as one solver row on that joint's own degree of
/// freedom, and the tree's response to it from the joint-space mass matrix (private to the world).
///
/// Bullet's btMultiBodyJointMotor describes a joint motor as a constraint between the multibody
/// and itself: the row has a second side whose Jacobian is all zeros, and the solver still asks
/// the tree for that side's response to a unit impulse (a second pass over every link) and
/// carries it through every iteration. A servo row acts on one joint coordinate only, so it has
/// one side: the same row, the same impulse, half the work (README "World speed and accuracy").
/// The servo law is the motor's: commanded speed = kp (target − angle)/h + kd (target speed −
/// speed) + speed, clamped to ± the no-load speed, and the row's impulse is limited to ± the stall
/// torque · h.
///
/// The response of a row (how every velocity of the tree changes per unit impulse on its joint)
/// is column 6 + dof of M⁻¹, M the joint-space mass matrix. Bullet gets it from one articulated
/// pass over all links per row; JointResponse gets all 18 columns from one M built and factorised
/// per step (the same matrix up to rounding; servo_row_test compares the two).

#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>

#include <array>
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace gaitgen::world {

/// M⁻¹ of a floating-base btMultiBody with revolute (or fixed) links, in the order of Bullet's
/// velocity vector: base angular velocity (world), base centre-of-mass velocity (world), joint
/// speeds. Built from the link frames Bullet caches for the step, so it is valid from Bullet's
/// forward dynamics of a step until the step's end: Invalidate() before each step.
class JointResponse {
 public:
  /// `dense`: always the dense path (for the tests; the grouped one is used where it applies).
  explicit JointResponse(const btMultiBody& body, bool dense = false);
  void Invalidate() { valid_ = false; }
  /// Column `coordinate` of M⁻¹ (index into the velocity vector), computed at the first call
  /// after Invalidate.
  const double* Column(int coordinate);
  /// The tree's response to a unit impulse along a row with Jacobian `jacobian` (the velocity
  /// vector's length): response = M⁻¹ jacobianᵀ, summed over the Jacobian's nonzero entries only
  /// (a contact on a leg has at most the base's six and the leg's three). Computed in double,
  /// stored in Bullet's precision. Builds M at the first call after Invalidate, as Column does.
  void Respond(const btScalar* jacobian, btScalar* response);
  /// The Jacobian of a row pushing `link` (−1: the base) at the world point `point` along the
  /// unit `direction`: how fast that point moves along it per entry of the velocity vector, from
  /// the frames of this step (Bullet's fillContactJacobianMultiDof without its pass over the
  /// tree; equal up to rounding). Builds M first, as Column does.
  void ContactJacobian(int link, const btVector3& point, const btVector3& direction, btScalar* jacobian);
  /// The length of the velocity vector (6 + the tree's joint coordinates).
  int size() const { return n_; }
  /// The mass matrix last built (for the tests).
  const Eigen::MatrixXd& mass_matrix() const { return mass_; }

 private:
  /// The joints below one child of the base (a leg): at most kGroupDofs of them.
  static constexpr int kGroupDofs = 3;
  struct Group {
    int dofs = 0;
    std::array<int, kGroupDofs> coordinate{};  // velocity entries of its joints
    Eigen::Matrix3d c;                         // its joints' block of M
    Eigen::Matrix<double, 6, kGroupDofs> b;    // base × its joints block of M
    Eigen::Matrix<double, 6, kGroupDofs> k;    // b c⁻¹
    Eigen::Matrix3d c_inverse;
  };

  void Build();
  void Frames();
  /// A tree whose base children carry at most kGroupDofs joints each: M is an arrow (base block,
  /// one block per group, no coupling between groups), inverted through the base's Schur
  /// complement. Else the dense matrix and its Cholesky factor.
  void BuildByGroups();
  void BuildDense();

  const btMultiBody& body_;
  int n_ = 0;
  Eigen::MatrixXd mass_, inverse_;
  Eigen::VectorXd sum_;  // scratch of Respond
  Eigen::LLT<Eigen::MatrixXd> llt_;
  // Per body (0 = base, 1 + i = link i): world-to-local rotation, centre of mass, and per link
  // the joint's axis and the linear velocity of its own centre of mass per unit joint speed.
  std::vector<Eigen::Matrix3d> rotation_;
  std::vector<Eigen::Vector3d> com_, axis_, bottom_;
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian_;  // scratch: one body's Jacobian (compact columns)
  std::vector<int> columns_;                           // scratch: which velocity entries those columns are
  std::vector<Group> groups_;
  std::vector<int> group_of_link_, slot_of_link_;  // per link: its group, its joint's place in it (−1: none)
  bool by_groups_ = true;
  bool valid_ = false;
};

class ServoRow final : public btMultiBodyJointMotor {
 public:
  /// The servo of `link`'s (revolute) joint of `body`, holding at most `max_impulse` per step.
  /// With `response`, the row's response comes from it; else from Bullet's articulated pass.
  ServoRow(btMultiBody* body, int link, btScalar max_impulse, JointResponse* response = nullptr);

  int getIslandIdB() const override { return getIslandIdA(); }
  void createConstraintRows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                            const btContactSolverInfo& info) override;

 private:
  JointResponse* response_;
};

}  // namespace gaitgen::world
