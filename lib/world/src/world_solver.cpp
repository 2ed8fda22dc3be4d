#include "world_solver.hpp"

#include <BulletCollision/BroadphaseCollision/btCollisionAlgorithm.h>
#include <BulletCollision/CollisionShapes/btStaticPlaneShape.h>
#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>
#include <BulletDynamics/Dynamics/btRigidBody.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <algorithm>

#include "servo_row.hpp"

namespace gaitgen::world {

namespace {

/// Point flags that give a contact its own ERP, CFM or stiffness (Bullet's path handles those).
constexpr int kOwnContactParameters =
    BT_CONTACT_FLAG_HAS_CONTACT_CFM | BT_CONTACT_FLAG_HAS_CONTACT_ERP | BT_CONTACT_FLAG_CONTACT_STIFFNESS_DAMPING;
constexpr int kAnyAnisotropicFriction =
    btCollisionObject::CF_ANISOTROPIC_FRICTION | btCollisionObject::CF_ANISOTROPIC_ROLLING_FRICTION;

/// The manifolds of one pair (the callback's scratch, one per thread: the suite walks in threads).
btManifoldArray& PairManifolds() {
  thread_local btManifoldArray manifolds;
  return manifolds;
}

/// Manifolds a pair of the robot and the ground can have: one per child shape of a compound.
constexpr int kPairManifoldsReserved = 64;

/// The height of the top of a flat ground facing +z, or false for any other plane.
bool HorizontalPlaneTop(const btCollisionObject& object, btScalar& top) {
  const auto& plane = static_cast<const btStaticPlaneShape&>(*object.getCollisionShape());
  const btVector3& n = plane.getPlaneNormal();
  const btTransform& t = object.getWorldTransform();
  if (n.x() != 0 || n.y() != 0 || n.z() != 1 || !(t.getBasis() == btMatrix3x3::getIdentity())) return false;
  top = plane.getPlaneConstant() + t.getOrigin().z();
  return true;
}

}  // namespace

void ReserveGroundPairScratch() { PairManifolds().reserve(kPairManifoldsReserved); }

void SkipDistantGroundPairs(btBroadphasePair& pair, btCollisionDispatcher& dispatcher, const btDispatcherInfo& info) {
  if (pair.m_algorithm != nullptr) {
    const auto* a = static_cast<const btCollisionObject*>(pair.m_pProxy0->m_clientObject);
    const auto* b = static_cast<const btCollisionObject*>(pair.m_pProxy1->m_clientObject);
    const bool a_plane = a->getCollisionShape()->getShapeType() == STATIC_PLANE_PROXYTYPE;
    const bool b_plane = b->getCollisionShape()->getShapeType() == STATIC_PLANE_PROXYTYPE;
    btScalar top = 0;
    if (a_plane != b_plane && HorizontalPlaneTop(a_plane ? *a : *b, top)) {
      // The other's box of this step (Bullet widened it by the breaking threshold already), so
      // its lowest point is at least two thresholds above the plane: no point of it can come
      // within a manifold's breaking threshold (at most gContactBreakingThreshold).
      const btBroadphaseProxy& other = a_plane ? *pair.m_pProxy1 : *pair.m_pProxy0;
      if (other.m_aabbMin.z() > top + gContactBreakingThreshold) {
        btManifoldArray& manifolds = PairManifolds();
        manifolds.resize(0);
        pair.m_algorithm->getAllContactManifolds(manifolds);
        bool empty = true;
        for (int i = 0; i < manifolds.size() && empty; ++i) empty = manifolds[i]->getNumContacts() == 0;
        if (empty) return;
      }
    }
  }
  btCollisionDispatcher::defaultNearCallback(pair, dispatcher, info);
}

void WorldSolver::convertContacts(btPersistentManifold** manifolds, int count, const btContactSolverInfo& info) {
  others_.resize(0);
  for (int i = 0; i < count; ++i) {
    if (options_.contact_rows && ConvertOwnContact(*manifolds[i], info)) {
      ++own_manifolds_;
    } else {
      others_.push_back(manifolds[i]);
      ++bullet_manifolds_;
    }
  }
  // Bullet's conversion of the rest, then the rows of the multibody constraints (the servos, a
  // limp leg's limits) and their warm start.
  btMultiBodyConstraintSolver::convertContacts(others_.size() > 0 ? &others_[0] : nullptr, others_.size(), info);
}

bool WorldSolver::ConvertOwnContact(btPersistentManifold& manifold, const btContactSolverInfo& info) {
  if (response_ == nullptr) return false;
  const btMultiBodyLinkCollider* a = btMultiBodyLinkCollider::upcast(manifold.getBody0());
  const btMultiBodyLinkCollider* b = btMultiBodyLinkCollider::upcast(manifold.getBody1());
  if ((a == nullptr) == (b == nullptr)) return false;  // two multibodies, or none
  const btMultiBodyLinkCollider* robot = a != nullptr ? a : b;
  const btCollisionObject* other = a != nullptr ? manifold.getBody1() : manifold.getBody0();
  if (robot->m_multiBody != body_ || btRigidBody::upcast(other) != nullptr || !other->isStaticObject()) return false;
  if (robot->hasAnisotropicFriction(kAnyAnisotropicFriction) || other->hasAnisotropicFriction(kAnyAnisotropicFriction))
    return false;
  if ((info.m_solverMode & SOLVER_ENABLE_FRICTION_DIRECTION_CACHING) != 0) return false;
  for (int j = 0; j < manifold.getNumContacts(); ++j) {
    const btManifoldPoint& p = manifold.getContactPoint(j);
    if (p.m_combinedRollingFriction > 0 || p.m_combinedSpinningFriction > 0 ||
        (p.m_contactPointFlags & kOwnContactParameters) != 0)
      return false;
  }

  // The other side is the world's fixed solver body (no velocity, no response).
  const int fixed = getOrInitSolverBody(*const_cast<btCollisionObject*>(other), info.m_timeStep);
  const bool two_directions = (info.m_solverMode & SOLVER_USE_2_FRICTION_DIRECTIONS) != 0;
  for (int j = 0; j < manifold.getNumContacts(); ++j) {
    btManifoldPoint& p = manifold.getContactPoint(j);
    if (p.getDistance() > manifold.getContactProcessingThreshold()) {
      p.m_appliedImpulse = 0;  // no warm start for a point that comes back
      p.m_prevRHS = 0;
      continue;
    }
    const int normal_index = m_multiBodyNormalContactConstraints.size();
    SetupContactRow(m_multiBodyNormalContactConstraints.expandNonInitializing(), p, p.m_normalWorldOnB, a != nullptr,
                    robot->m_link, fixed, false, info);
    m_multiBodyNormalContactConstraints[normal_index].m_frictionIndex = m_multiBodyFrictionContactConstraints.size();
    // Friction directions: Bullet's plane space of the normal, each solved against the cone of
    // the normal row's impulse.
    btPlaneSpace1(p.m_normalWorldOnB, p.m_lateralFrictionDir1, p.m_lateralFrictionDir2);
    p.m_lateralFrictionDir1.normalize();
    p.m_lateralFrictionDir2.normalize();
    for (int d = 0; d < (two_directions ? 2 : 1); ++d) {
      btMultiBodySolverConstraint& row = m_multiBodyFrictionContactConstraints.expandNonInitializing();
      row.m_frictionIndex = normal_index;
      SetupContactRow(row, p, d == 0 ? p.m_lateralFrictionDir1 : p.m_lateralFrictionDir2, a != nullptr, robot->m_link, fixed,
                      true, info);
    }
    if (two_directions && (info.m_solverMode & SOLVER_DISABLE_VELOCITY_DEPENDENT_FRICTION_DIRECTION) != 0)
      p.m_contactPointFlags |= BT_CONTACT_FLAG_LATERAL_FRICTION_INITIALIZED;
  }
  return true;
}

void WorldSolver::SetupContactRow(btMultiBodySolverConstraint& row, btManifoldPoint& point, const btVector3& direction,
                                  bool robot_is_a, int link, int fixed_body, bool friction, const btContactSolverInfo& info) {
  btMultiBody* body = const_cast<btMultiBody*>(body_);
  const int ndof = body->getNumDofs() + 6;
  row.m_orgConstraint = nullptr;
  row.m_orgDofIndex = -1;
  row.m_originalContactPoint = &point;
  row.m_multiBodyA = robot_is_a ? body : nullptr;
  row.m_multiBodyB = robot_is_a ? nullptr : body;
  row.m_linkA = robot_is_a ? link : -1;
  row.m_linkB = robot_is_a ? -1 : link;
  row.m_solverBodyIdA = robot_is_a ? -1 : fixed_body;
  row.m_solverBodyIdB = robot_is_a ? fixed_body : -1;

  // The robot's slot of the solver's velocity changes (one per tree, shared by its rows).
  int slot = body->getCompanionId();
  if (slot < 0) {
    slot = m_data.m_deltaVelocities.size();
    body->setCompanionId(slot);
    m_data.m_deltaVelocities.resize(slot + ndof);
  }
  const int jac = m_data.m_jacobians.size();
  m_data.m_jacobians.resize(jac + ndof);
  m_data.m_deltaVelocitiesUnitImpulse.resize(jac + ndof);
  (robot_is_a ? row.m_deltaVelAindex : row.m_deltaVelBindex) = slot;
  (robot_is_a ? row.m_jacAindex : row.m_jacBindex) = jac;

  // The row pushes the robot along `direction` when it is body A, against it when body B (the
  // normal points from B to A). Its Jacobian at the robot's point, and the tree's response.
  const btVector3& on_robot = robot_is_a ? point.getPositionWorldOnA() : point.getPositionWorldOnB();
  const btVector3& on_other = robot_is_a ? point.getPositionWorldOnB() : point.getPositionWorldOnA();
  btScalar* jacobian = &m_data.m_jacobians[jac];
  btScalar* response = &m_data.m_deltaVelocitiesUnitImpulse[jac];
  response_->ContactJacobian(link, on_robot, robot_is_a ? direction : -direction, jacobian);
  response_->Respond(jacobian, response);

  // What the writeback reports as force and torque (as Bullet fills them); the fixed body sits
  // at the origin.
  const btVector3 origin = link < 0 ? body->getBasePos() : body->getLink(link).m_cachedWorldTransform.getOrigin();
  const btVector3 arm_robot = on_robot - origin;
  row.m_contactNormal1 = direction;
  row.m_contactNormal2 = -direction;
  if (robot_is_a) {
    row.m_relpos1CrossNormal = arm_robot.cross(direction);
    row.m_relpos2CrossNormal = -on_other.cross(direction);
    row.m_angularComponentB.setZero();
  } else {
    row.m_relpos1CrossNormal = on_other.cross(direction);
    row.m_relpos2CrossNormal = -arm_robot.cross(direction);
    row.m_angularComponentA.setZero();
  }

  // Effective mass along the row (the fixed side adds nothing), softened by the CFM.
  const btScalar step = info.m_timeStep;
  const btScalar cfm = (friction ? info.m_frictionCFM : info.m_globalCfm) * (btScalar(1) / step);
  btScalar inverse_mass = 0, speed = 0;  // speed: the robot's along the row before the solve
  const btScalar* velocity = body->getVelocityVector();
  for (int i = 0; i < ndof; ++i) inverse_mass += jacobian[i] * response[i];
  for (int i = 0; i < ndof; ++i) speed += velocity[i] * jacobian[i];
  const btScalar denominator = inverse_mass + cfm;
  row.m_jacDiagABInv = denominator > SIMD_EPSILON ? info.m_sor / denominator : btScalar(0);

  SetRightHandSide(row, point, direction, speed, cfm, friction, info);
  WarmStart(row, point, response, slot, friction, info);
}

void WorldSolver::SetRightHandSide(btMultiBodySolverConstraint& row, const btManifoldPoint& point, const btVector3& direction,
                                   btScalar speed, btScalar cfm, bool friction, const btContactSolverInfo& info) {
  const btScalar step = info.m_timeStep;
  const btScalar erp = friction ? info.m_frictionERP : info.m_erp2;
  // The velocity to cancel, and for a penetration the fraction ERP of it per
  // step (a gap closes at most by the speed that reaches it within the step); no restitution
  // below Bullet's threshold.
  btScalar velocity_error = -speed, position_error = 0;
  if (friction) {
    const btScalar gap = (point.m_contactPointFlags & BT_CONTACT_FLAG_FRICTION_ANCHOR) != 0
                             ? (point.getPositionWorldOnA() - point.getPositionWorldOnB()).dot(direction)
                             : btScalar(0);
    position_error = -gap * erp / step;
    row.m_lowerLimit = -point.m_combinedFriction;
    row.m_upperLimit = point.m_combinedFriction;
  } else {
    const btScalar bounce = restitutionCurve(speed, point.m_combinedRestitution, info.m_restitutionVelocityThreshold);
    velocity_error += std::max(bounce, btScalar(0));
    const btScalar gap = point.getDistance() + info.m_linearSlop;
    if (gap > 0) velocity_error -= gap / step;
    else position_error = -gap * erp / step;
    row.m_lowerLimit = 0;
    row.m_upperLimit = btScalar(1e10);
  }
  row.m_friction = point.m_combinedFriction;
  row.m_rhs = position_error * row.m_jacDiagABInv + velocity_error * row.m_jacDiagABInv;
  row.m_rhsPenetration = 0;
  row.m_cfm = cfm * row.m_jacDiagABInv;
}

void WorldSolver::WarmStart(btMultiBodySolverConstraint& row, const btManifoldPoint& point, btScalar* response, int slot,
                            bool friction, const btContactSolverInfo& info) {
  btMultiBody* body = const_cast<btMultiBody*>(body_);
  const int ndof = body->getNumDofs() + 6;
  // Warm start (Bullet's articulated rule): a normal row starts from the last step's impulse,
  // scaled by how its right-hand side changed, when that changed by less than a factor of two.
  row.m_appliedImpulse = 0;
  row.m_appliedPushImpulse = 0;
  if ((info.m_solverMode & SOLVER_USE_ARTICULATED_WARMSTARTING) != 0 && !friction) {
    const btScalar previous = point.m_prevRHS;
    if (btFabs(previous) > btScalar(1e-5) && previous < 2 * row.m_rhs && row.m_rhs < 2 * previous)
      row.m_appliedImpulse =
          std::max(point.m_appliedImpulse / previous * row.m_rhs * info.m_articulatedWarmstartingFactor, btScalar(0));
    if (row.m_appliedImpulse != 0) {
      body->applyDeltaVeeMultiDof2(response, row.m_appliedImpulse);
      applyDeltaVee(response, row.m_appliedImpulse, slot, ndof);
    }
  }
}

btScalar WorldSolver::solveGroupCacheFriendlySetup(btCollisionObject** bodies, int num_bodies, btPersistentManifold** manifolds,
                                                   int num_manifolds, btTypedConstraint** constraints, int num_constraints,
                                                   const btContactSolverInfo& info, btIDebugDraw* debug) {
  const btScalar r = btMultiBodyConstraintSolver::solveGroupCacheFriendlySetup(bodies, num_bodies, manifolds, num_manifolds,
                                                                               constraints, num_constraints, info, debug);
  compact_ = options_.compact_iterations && BuildCompact();
  return r;
}

void WorldSolver::AddSide(Side& side, btMultiBody* body, int jacobian_index, int velocity_index) {
  const int ndof = body->getNumDofs() + 6;
  const btScalar* jacobian = &m_data.m_jacobians[jacobian_index];
  side.response = &m_data.m_deltaVelocitiesUnitImpulse[jacobian_index];
  side.velocity = &m_data.m_deltaVelocities[velocity_index];
  side.ndof = ndof;
  side.first = static_cast<int>(values_.size());
  for (int i = 0; i < ndof; ++i)
    if (jacobian[i] != btScalar(0)) {
      values_.push_back(jacobian[i]);
      indices_.push_back(static_cast<std::uint16_t>(i));
    }
  side.count = static_cast<int>(values_.size()) - side.first;
  const bool known = std::any_of(trees_.begin(), trees_.end(), [&](const Tree& t) { return t.body == body; });
  if (!known) trees_.push_back({body, velocity_index});
}

bool WorldSolver::BuildCompact() {
  non_contact_.clear();
  normal_.clear();
  friction_.clear();
  values_.clear();
  indices_.clear();
  trees_.clear();
  if (m_multiBodyTorsionalFrictionContactConstraints.size() > 0 || m_multiBodySpinningFrictionContactConstraints.size() > 0)
    return false;
  const auto add = [&](btMultiBodyConstraintArray& rows, std::vector<Compact>& out) {
    for (int i = 0; i < rows.size(); ++i) {
      btMultiBodySolverConstraint& row = rows[i];
      // A side without a multibody must be the fixed body (it neither moves nor responds).
      if ((row.m_multiBodyA == nullptr && row.m_solverBodyIdA >= 0 && row.m_solverBodyIdA != m_fixedBodyId) ||
          (row.m_multiBodyB == nullptr && row.m_solverBodyIdB >= 0 && row.m_solverBodyIdB != m_fixedBodyId))
        return false;
      Compact c;
      c.row = &row;
      if (row.m_multiBodyA != nullptr) AddSide(c.a, row.m_multiBodyA, row.m_jacAindex, row.m_deltaVelAindex);
      if (row.m_multiBodyB != nullptr) AddSide(c.b, row.m_multiBodyB, row.m_jacBindex, row.m_deltaVelBindex);
      out.push_back(c);
    }
    return true;
  };
  return add(m_multiBodyNonContactConstraints, non_contact_) && add(m_multiBodyNormalContactConstraints, normal_) &&
         add(m_multiBodyFrictionContactConstraints, friction_);
}

btScalar WorldSolver::Dot(const Side& s) const {
  // Over the nonzero entries in increasing order: the same float sum as Bullet's over all of them.
  btScalar sum = 0;
  for (int k = s.first; k < s.first + s.count; ++k)
    sum += values_[static_cast<std::size_t>(k)] * s.velocity[indices_[static_cast<std::size_t>(k)]];
  return sum;
}

void WorldSolver::Apply(const Side& s, btScalar impulse) {
  for (int i = 0; i < s.ndof; ++i) s.velocity[i] += s.response[i] * impulse;
}

btScalar WorldSolver::Solve(const Compact& c) {
  btMultiBodySolverConstraint& r = *c.row;
  btScalar delta = r.m_rhs - btScalar(r.m_appliedImpulse) * r.m_cfm;
  const btScalar along_a = c.a.response != nullptr ? Dot(c.a) : btScalar(0);
  const btScalar along_b = c.b.response != nullptr ? Dot(c.b) : btScalar(0);
  delta -= along_a * r.m_jacDiagABInv;
  delta -= along_b * r.m_jacDiagABInv;
  const btScalar sum = btScalar(r.m_appliedImpulse) + delta;
  if (sum < r.m_lowerLimit) {
    delta = r.m_lowerLimit - r.m_appliedImpulse;
    r.m_appliedImpulse = r.m_lowerLimit;
  } else if (sum > r.m_upperLimit) {
    delta = r.m_upperLimit - r.m_appliedImpulse;
    r.m_appliedImpulse = r.m_upperLimit;
  } else {
    r.m_appliedImpulse = sum;
  }
  if (c.a.response != nullptr) Apply(c.a, delta);
  if (c.b.response != nullptr) Apply(c.b, delta);
  return delta / r.m_jacDiagABInv;
}

btScalar WorldSolver::SolveCone(const Compact& first, const Compact& second) {
  // The two friction rows of a point together: unclamped impulses, then scaled back onto the
  // ellipse of their limits (Bullet's implicit cone) along the same angle.
  btMultiBodySolverConstraint& ra = *first.row;
  btMultiBodySolverConstraint& rb = *second.row;
  const auto unclamped = [&](const Compact& c, btMultiBodySolverConstraint& r, btScalar& delta) {
    delta = r.m_rhs - btScalar(r.m_appliedImpulse) * r.m_cfm;
    const btScalar along_a = c.a.response != nullptr ? Dot(c.a) : btScalar(0);
    const btScalar along_b = c.b.response != nullptr ? Dot(c.b) : btScalar(0);
    delta -= along_a * r.m_jacDiagABInv;
    delta -= along_b * r.m_jacDiagABInv;
    return btScalar(r.m_appliedImpulse) + delta;
  };
  btScalar delta_b = 0, delta_a = 0;
  const btScalar sum_b = unclamped(second, rb, delta_b);
  const btScalar sum_a = unclamped(first, ra, delta_a);
  if (sum_a * sum_a + sum_b * sum_b >= ra.m_lowerLimit * rb.m_lowerLimit) {
    const btScalar angle = btAtan2(sum_a, sum_b);
    const btScalar limit_a = btFabs(ra.m_lowerLimit * btSin(angle));
    const btScalar limit_b = btFabs(rb.m_lowerLimit * btCos(angle));
    const auto clip = [](btMultiBodySolverConstraint& r, btScalar sum, btScalar limit, btScalar& delta) {
      if (sum < -limit) {
        delta = -limit - r.m_appliedImpulse;
        r.m_appliedImpulse = -limit;
      } else if (sum > limit) {
        delta = limit - r.m_appliedImpulse;
        r.m_appliedImpulse = limit;
      } else {
        r.m_appliedImpulse = sum;
      }
    };
    clip(ra, sum_a, limit_a, delta_a);
    clip(rb, sum_b, limit_b, delta_b);
  } else {
    ra.m_appliedImpulse = sum_a;
    rb.m_appliedImpulse = sum_b;
  }
  if (first.a.response != nullptr) Apply(first.a, delta_a);
  if (first.b.response != nullptr) Apply(first.b, delta_a);
  if (second.a.response != nullptr) Apply(second.a, delta_b);
  if (second.b.response != nullptr) Apply(second.b, delta_b);
  return delta_a / ra.m_jacDiagABInv + delta_b / rb.m_jacDiagABInv;
}

btScalar WorldSolver::solveSingleIteration(int iteration, btCollisionObject** bodies, int num_bodies,
                                           btPersistentManifold** manifolds, int num_manifolds, btTypedConstraint** constraints,
                                           int num_constraints, const btContactSolverInfo& info, btIDebugDraw* debug) {
  if (!compact_) {
    ++bullet_sweeps_;
    return btMultiBodyConstraintSolver::solveSingleIteration(iteration, bodies, num_bodies, manifolds, num_manifolds, constraints,
                                                             num_constraints, info, debug);
  }
  ++compact_sweeps_;
  // Rigid bodies and their constraints, if any (Bullet's), then the multibody rows in Bullet's order.
  // Bullet's rigid-body part only, on purpose: the multibody rows follow, compact.
  btScalar residual = btSequentialImpulseConstraintSolver::solveSingleIteration(  // NOLINT(bugprone-parent-virtual-call)
      iteration, bodies, num_bodies, manifolds, num_manifolds, constraints, num_constraints, info, debug);
  const auto square = [](btScalar x) { return x * x; };

  // Servo and limit rows, forwards on odd sweeps and backwards on even ones.
  btScalar non_contact = 0;
  const auto n = static_cast<int>(non_contact_.size());
  for (int inner = 0; inner < info.m_numNonContactInnerIterations; ++inner) {
    non_contact = 0;
    for (int j = 0; j < n; ++j) {
      const int index = (iteration & 1) != 0 ? j : n - 1 - j;
      non_contact = btMax(non_contact, square(Solve(non_contact_[static_cast<std::size_t>(index)])));
    }
  }
  residual = btMax(residual, non_contact);

  if (iteration < info.m_numIterations) {
    for (const Compact& c : normal_) residual = btMax(residual, square(Solve(c)));
    // Friction: the limits follow the normal row's impulse of this sweep.
    const bool cone = (info.m_solverMode & SOLVER_USE_2_FRICTION_DIRECTIONS) != 0 &&
                      (info.m_solverMode & SOLVER_DISABLE_IMPLICIT_CONE_FRICTION) == 0;
    const auto set_limits = [&](btMultiBodySolverConstraint& r) {
      const btScalar total = m_multiBodyNormalContactConstraints[r.m_frictionIndex].m_appliedImpulse;
      r.m_lowerLimit = -(r.m_friction * total);
      r.m_upperLimit = r.m_friction * total;
    };
    const auto f = static_cast<std::size_t>(friction_.size());
    if (cone) {
      for (std::size_t j = 0; j + 1 < f; j += 2) {
        btMultiBodySolverConstraint& ra = *friction_[j].row;
        btMultiBodySolverConstraint& rb = *friction_[j + 1].row;
        if (ra.m_frictionIndex != rb.m_frictionIndex) continue;
        set_limits(ra);
        set_limits(rb);
        residual = btMax(residual, square(SolveCone(friction_[j], friction_[j + 1])));
      }
    } else {
      for (const Compact& c : friction_)
        if (m_multiBodyNormalContactConstraints[c.row->m_frictionIndex].m_appliedImpulse > btScalar(0)) {
          set_limits(*c.row);
          residual = btMax(residual, square(Solve(c)));
        }
    }
  } else if (!normal_.empty()) {
    residual = btMax(residual, btScalar(0));  // Bullet counts the rows it skips as a residual of 0
  }

  // The trees' own velocity changes: Bullet adds every row's change to them as it goes, the
  // same float additions in the same order as the solver's copy, so they equal it.
  for (const Tree& t : trees_) {
    auto* own = const_cast<btScalar*>(t.body->getDeltaVelocityVector());
    const int ndof = t.body->getNumDofs() + 6;
    std::copy(&m_data.m_deltaVelocities[t.slot], &m_data.m_deltaVelocities[t.slot] + ndof, own);
    t.body->setPosUpdated(false);
  }
  return residual;
}

}  // namespace gaitgen::world
