#include "servo_row.hpp"

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodySolverConstraint.h>

#include <algorithm>

namespace gaitgen::world {

ServoRow::ServoRow(btMultiBody* body, int link, btScalar max_impulse)
    : btMultiBodyJointMotor(body, link, btScalar(0), max_impulse) {
  // One side only: the row's Jacobian has no second half and the solver no second response.
  m_bodyB = nullptr;
  m_linkB = -1;
}

void ServoRow::createConstraintRows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                                    const btContactSolverInfo& info) {
  if (m_numDofsFinalized != m_jacSizeBoth) finalizeMultiDof();
  if (m_numDofsFinalized != m_jacSizeBoth || m_maxAppliedImpulse == btScalar(0)) return;  // a limp servo has no row

  btMultiBody& body = *m_bodyA;
  const btMultibodyLink& link = body.getLink(m_linkA);
  const int ndof = body.getNumDofs() + 6;
  const int coordinate = 6 + link.m_dofOffset;  // this joint's entry of the velocity vector
  btMultiBodySolverConstraint& row = rows.expandNonInitializing();
  row.m_multiBodyA = m_bodyA;
  row.m_multiBodyB = nullptr;
  row.m_linkA = m_linkA;
  row.m_linkB = -1;
  // The other side is the world's fixed body (no velocity: the solver reads nothing from it).
  row.m_solverBodyIdA = data.m_fixedBodyId;
  row.m_solverBodyIdB = data.m_fixedBodyId;

  // The tree's slot in the solver's velocity buffer, shared by every row on this multibody.
  row.m_deltaVelAindex = body.getCompanionId();
  if (row.m_deltaVelAindex < 0) {
    row.m_deltaVelAindex = data.m_deltaVelocities.size();
    body.setCompanionId(row.m_deltaVelAindex);
    data.m_deltaVelocities.resize(data.m_deltaVelocities.size() + ndof);
  }
  // Jacobian: 1 on the joint's coordinate (set once by finalizeMultiDof), and the tree's response
  // to a unit impulse along it.
  row.m_jacAindex = data.m_jacobians.size();
  data.m_jacobians.resize(data.m_jacobians.size() + ndof);
  data.m_deltaVelocitiesUnitImpulse.resize(data.m_deltaVelocitiesUnitImpulse.size() + ndof);
  btScalar* jacobian = &data.m_jacobians[row.m_jacAindex];
  const btScalar* own = jacobianA(0);
  std::copy(own, own + ndof, jacobian);
  btScalar* response = &data.m_deltaVelocitiesUnitImpulse[row.m_jacAindex];
  body.calcAccelerationDeltasMultiDof(jacobian, response, data.scratch_r, data.scratch_v);

  // Effective inverse mass along the joint: the response on the joint's own coordinate.
  const btScalar inverse_mass = response[coordinate];
  row.m_jacDiagABInv = inverse_mass > SIMD_EPSILON ? btScalar(1) / inverse_mass : btScalar(0);

  // The servo law: the commanded joint speed, clamped to the no-load speed.
  const btScalar angle = body.getJointPos(m_linkA), speed = body.getJointVel(m_linkA);
  btScalar command = m_kp * (m_erp * (m_desiredPosition - angle) / info.m_timeStep) + speed + m_kd * (m_desiredVelocity - speed);
  command = std::clamp(command, -m_rhsClamp, m_rhsClamp);
  row.m_rhs = (command - speed) * row.m_jacDiagABInv;
  row.m_rhsPenetration = 0;
  row.m_cfm = 0;
  row.m_friction = 0;
  row.m_appliedImpulse = 0;
  row.m_appliedPushImpulse = 0;
  row.m_lowerLimit = -m_maxAppliedImpulse;
  row.m_upperLimit = m_maxAppliedImpulse;
  row.m_orgConstraint = this;
  row.m_orgDofIndex = 0;
  // Angular part for reporting (as Bullet's motor fills it): the joint axis in the world.
  const btVector3 axis = quatRotate(link.m_cachedWorldTransform.getRotation(), link.m_axes[0].m_topVec);
  row.m_contactNormal1.setZero();
  row.m_contactNormal2.setZero();
  row.m_relpos1CrossNormal = axis;
  row.m_relpos2CrossNormal = -axis;
  row.m_angularComponentA.setZero();
  row.m_angularComponentB.setZero();
}

}  // namespace gaitgen::world
