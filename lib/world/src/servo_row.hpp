#pragma once
/// \file servo_row.hpp
/// The position servo of one revolute joint as one solver row on that joint's own degree of
/// freedom (private to the world).
///
/// Bullet's btMultiBodyJointMotor describes a joint motor as a constraint between the multibody
/// and itself: the row has a second side whose Jacobian is all zeros, and the solver still asks
/// the tree for that side's response to a unit impulse (a second pass over every link) and
/// carries it through every iteration. A servo row acts on one joint coordinate only, so it has
/// one side: the same row, the same impulse, half the work (README "World speed and accuracy").
/// The servo law is the motor's: commanded speed = kp (target − angle)/h + kd (target speed −
/// speed) + speed, clamped to ± the no-load speed, and the row's impulse is limited to ± the stall
/// torque · h.

#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>

namespace gaitgen::world {

class ServoRow final : public btMultiBodyJointMotor {
 public:
  /// The servo of `link`'s (revolute) joint of `body`, holding at most `max_impulse` per step.
  ServoRow(btMultiBody* body, int link, btScalar max_impulse);

  int getIslandIdB() const override { return getIslandIdA(); }
  void createConstraintRows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                            const btContactSolverInfo& info) override;
};

}  // namespace gaitgen::world
