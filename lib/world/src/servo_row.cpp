#include "servo_row.hpp"

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodySolverConstraint.h>

#include <algorithm>

#include "gaitgen/world/multibody.hpp"

namespace gaitgen::world {

// llt_ is sized in the initialiser list, not move-assigned: Eigen 3.4's LLT leaves its `m_info`
// unset until the first compute, and a move copies that unset value (UBSan: an invalid enum load).
JointResponse::JointResponse(const btMultiBody& body, bool dense)
    : body_(body), n_(body.getNumDofs() + 6), llt_(n_), by_groups_(!dense) {
  mass_.setZero(n_, n_);
  inverse_.setZero(n_, n_);
  sum_.setZero(n_);
  const auto bodies = static_cast<std::size_t>(body.getNumLinks()) + 1;
  rotation_.resize(bodies);
  com_.resize(bodies);
  axis_.resize(bodies);
  bottom_.resize(bodies);
  jacobian_.setZero(6, n_);
  columns_.reserve(static_cast<std::size_t>(n_));
  // Groups: the subtree of each child of the base.
  const auto links = static_cast<std::size_t>(body.getNumLinks());
  group_of_link_.assign(links, -1);
  slot_of_link_.assign(links, -1);
  for (int l = 0; l < body.getNumLinks(); ++l) {
    const btMultibodyLink& link = body.getLink(l);
    const auto lu = static_cast<std::size_t>(l);
    if (link.m_parent < 0) {
      group_of_link_[lu] = static_cast<int>(groups_.size());
      groups_.emplace_back();
    } else {
      group_of_link_[lu] = group_of_link_[static_cast<std::size_t>(link.m_parent)];
    }
    if (link.m_dofCount == 0) continue;
    Group& g = groups_[static_cast<std::size_t>(group_of_link_[lu])];
    if (link.m_dofCount != 1 || g.dofs == kGroupDofs) {
      by_groups_ = false;
      continue;
    }
    slot_of_link_[lu] = g.dofs;
    g.coordinate[static_cast<std::size_t>(g.dofs++)] = 6 + link.m_dofOffset;
  }
}

void JointResponse::Build() {
  Frames();
  if (by_groups_) BuildByGroups();
  else BuildDense();
  valid_ = true;
}

void JointResponse::BuildByGroups() {
  const btMultiBody& b = body_;
  using Mat6 = Eigen::Matrix<double, 6, 6>;
  using Mat63 = Eigen::Matrix<double, 6, kGroupDofs>;
  Mat6 a = Mat6::Zero();
  for (Group& g : groups_) {
    g.b.setZero();
    g.c.setZero();
  }
  for (int k = 0; k <= b.getNumLinks(); ++k) {
    const auto ku = static_cast<std::size_t>(k);
    const double m = k == 0 ? double(b.getBaseMass()) : double(b.getLinkMass(k - 1));
    const Eigen::Vector3d local = ToEigen(k == 0 ? b.getBaseInertia() : b.getLinkInertia(k - 1));
    const Eigen::Matrix3d inertia = rotation_[ku].transpose() * local.asDiagonal() * rotation_[ku];
    // The body's Jacobian J (angular and centre-of-mass velocity per base velocity entry and per
    // joint speed of its group) is sparse and structured, so its blocks of M = Σ Jᵀ diag(I, m) J
    // are written out. Per base velocity: [1, 0; −[r]×, 1] with r = centre of mass − the base's,
    // giving the base block [I + m(|r|² − r rᵀ), m[r]×; m[r]×ᵀ, m].
    const Eigen::Vector3d r = com_[ku] - com_[0];
    const Eigen::Matrix3d cross = (Eigen::Matrix3d() << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0).finished();
    a.topLeftCorner<3, 3>() += inertia + m * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
    a.topRightCorner<3, 3>() += m * cross;
    a.bottomLeftCorner<3, 3>() -= m * cross;
    a.bottomRightCorner<3, 3>().diagonal().array() += m;
    if (k == 0) continue;
    // Per joint speed of an ancestor (axis a, centre-of-mass velocity l): the base × joint
    // column [I a + m r × l; m l] and the joint × joint entries aᵀ I a' + m l · l'.
    Group& g = groups_[static_cast<std::size_t>(group_of_link_[static_cast<std::size_t>(k - 1)])];
    std::array<Eigen::Vector3d, kGroupDofs> angular, linear, weighted;
    std::array<bool, kGroupDofs> moves{};
    for (int l = k - 1; l >= 0; l = b.getLink(l).m_parent) {
      const int slot = slot_of_link_[static_cast<std::size_t>(l)];
      if (slot < 0) continue;
      const auto su = static_cast<std::size_t>(slot);
      const auto lu = static_cast<std::size_t>(l) + 1;
      angular[su] = axis_[lu];
      linear[su] = axis_[lu].cross(com_[ku] - com_[lu]) + bottom_[lu];
      weighted[su] = inertia * angular[su];
      moves[su] = true;
    }
    for (std::size_t s = 0; s < kGroupDofs; ++s) {
      if (!moves[s]) continue;
      const auto si = static_cast<Eigen::Index>(s);
      g.b.col(si).head<3>() += weighted[s] + m * r.cross(linear[s]);
      g.b.col(si).tail<3>() += m * linear[s];
      for (std::size_t t = 0; t < kGroupDofs; ++t)
        if (moves[t]) g.c(si, static_cast<Eigen::Index>(t)) += weighted[s].dot(angular[t]) + m * linear[s].dot(linear[t]);
    }
  }
  // Schur complement of the base: S = A − Σ B C⁻¹ Bᵀ; unused slots of a group act as unit masses.
  Mat6 schur = a;
  for (Group& g : groups_) {
    for (int s = g.dofs; s < kGroupDofs; ++s) g.c(s, s) = 1.0;
    g.c_inverse = g.c.inverse();
    g.k.noalias() = g.b * g.c_inverse;
    schur.noalias() -= g.k * g.b.transpose();
  }
  const Mat6 schur_inverse = schur.llt().solve(Mat6::Identity());
  // M⁻¹: base × base = S⁻¹; base × group i = −S⁻¹ Kᵢ; group k × group i = δₖᵢ Cᵢ⁻¹ + Kₖᵀ S⁻¹ Kᵢ.
  inverse_.topLeftCorner<6, 6>() = schur_inverse;
  for (const Group& gi : groups_) {
    const Mat63 base_i = -schur_inverse * gi.k;
    for (int s = 0; s < gi.dofs; ++s) {
      inverse_.col(gi.coordinate[static_cast<std::size_t>(s)]).head<6>() = base_i.col(s);
      inverse_.row(gi.coordinate[static_cast<std::size_t>(s)]).head<6>() = base_i.col(s).transpose();
    }
    for (const Group& gk : groups_) {
      Eigen::Matrix3d block = -gk.k.transpose() * base_i;
      if (&gk == &gi) block += gi.c_inverse;
      for (int s = 0; s < gi.dofs; ++s)
        for (int t = 0; t < gk.dofs; ++t)
          inverse_(gk.coordinate[static_cast<std::size_t>(t)], gi.coordinate[static_cast<std::size_t>(s)]) = block(t, s);
    }
  }
}

void JointResponse::Frames() {
  const btMultiBody& b = body_;
  // Frames: the base's from its pose, each link's from its parent's and the rotation and offset
  // Bullet cached for this step (parents come before children).
  rotation_[0] = ToEigen(b.getWorldToBaseRot());
  com_[0] = ToEigen(b.getBasePos());
  for (int i = 0; i < b.getNumLinks(); ++i) {
    const btMultibodyLink& l = b.getLink(i);
    const auto k = static_cast<std::size_t>(i) + 1, p = static_cast<std::size_t>(l.m_parent) + 1;
    rotation_[k] = ToEigen(l.m_cachedRotParentToThis) * rotation_[p];
    const Eigen::Matrix3d to_world = rotation_[k].transpose();
    com_[k] = com_[p] + to_world * ToEigen(l.m_cachedRVector);
    if (l.m_dofCount == 1) {
      axis_[k] = to_world * ToEigen(l.getAxisTop(0));
      bottom_[k] = to_world * ToEigen(l.getAxisBottom(0));
    }
  }
}

void JointResponse::BuildDense() {
  const btMultiBody& b = body_;
  // M = Σ over bodies of Jᵀ diag(I_world, m·1) J, J = (angular; centre-of-mass velocity) per unit
  // velocity entry. A body's J has columns for the base (6) and its ancestors' joints only.
  mass_.setZero();
  for (int k = 0; k <= b.getNumLinks(); ++k) {
    const auto ku = static_cast<std::size_t>(k);
    const double m = k == 0 ? double(b.getBaseMass()) : double(b.getLinkMass(k - 1));
    const Eigen::Vector3d local = ToEigen(k == 0 ? b.getBaseInertia() : b.getLinkInertia(k - 1));
    const Eigen::Matrix3d inertia = rotation_[ku].transpose() * local.asDiagonal() * rotation_[ku];
    columns_.clear();
    const Eigen::Vector3d r = com_[ku] - com_[0];
    for (int c = 0; c < 3; ++c) {
      jacobian_.col(c).head<3>() = Eigen::Vector3d::Unit(c);
      jacobian_.col(c).tail<3>() = Eigen::Vector3d::Unit(c).cross(r);
      jacobian_.col(3 + c).head<3>().setZero();
      jacobian_.col(3 + c).tail<3>() = Eigen::Vector3d::Unit(c);
    }
    for (int c = 0; c < 6; ++c) columns_.push_back(c);
    for (int l = k - 1; l >= 0; l = b.getLink(l).m_parent) {
      const btMultibodyLink& link = b.getLink(l);
      if (link.m_dofCount != 1) continue;
      const auto lu = static_cast<std::size_t>(l) + 1;
      const auto col = static_cast<Eigen::Index>(columns_.size());
      jacobian_.col(col).head<3>() = axis_[lu];
      jacobian_.col(col).tail<3>() = axis_[lu].cross(com_[ku] - com_[lu]) + bottom_[lu];
      columns_.push_back(6 + link.m_dofOffset);
    }
    const auto used = static_cast<Eigen::Index>(columns_.size());
    for (Eigen::Index i = 0; i < used; ++i) {
      const Eigen::Vector3d w = inertia * jacobian_.col(i).head<3>();
      const Eigen::Vector3d v = m * jacobian_.col(i).tail<3>();
      const int row = columns_[static_cast<std::size_t>(i)];
      for (Eigen::Index j = 0; j < used; ++j)
        mass_(row, columns_[static_cast<std::size_t>(j)]) +=
            w.dot(jacobian_.col(j).head<3>()) + v.dot(jacobian_.col(j).tail<3>());
    }
  }
  llt_.compute(mass_);
  inverse_.setIdentity();
  llt_.solveInPlace(inverse_);
}

const double* JointResponse::Column(int coordinate) {
  if (!valid_) Build();
  return inverse_.col(coordinate).data();
}

void JointResponse::Respond(const btScalar* jacobian, btScalar* response) {
  if (!valid_) Build();
  sum_.setZero();
  for (int j = 0; j < n_; ++j)
    if (jacobian[j] != btScalar(0)) sum_.noalias() += double(jacobian[j]) * inverse_.col(j);
  for (int i = 0; i < n_; ++i) response[i] = btScalar(sum_[i]);
}

void JointResponse::ContactJacobian(int link, const btVector3& point, const btVector3& direction, btScalar* jacobian) {
  if (!valid_) Build();
  const Eigen::Vector3d p = ToEigen(point), n = ToEigen(direction);
  std::fill(jacobian, jacobian + n_, btScalar(0));
  // The base: n · (v + ω × (p − c)) = ω · ((p − c) × n) + v · n.
  const Eigen::Vector3d moment = (p - com_[0]).cross(n);
  for (int c = 0; c < 3; ++c) {
    jacobian[c] = btScalar(moment[c]);
    jacobian[3 + c] = btScalar(n[c]);
  }
  // Each joint from the link to the base: the point turns about the joint's axis with its link.
  for (int l = link; l >= 0; l = body_.getLink(l).m_parent) {
    const btMultibodyLink& joint = body_.getLink(l);
    if (joint.m_dofCount != 1) continue;
    const auto lu = static_cast<std::size_t>(l) + 1;
    jacobian[6 + joint.m_dofOffset] = btScalar(n.dot(axis_[lu].cross(p - com_[lu]) + bottom_[lu]));
  }
}

ServoRow::ServoRow(btMultiBody* body, int link, btScalar max_impulse, JointResponse* response)
    : btMultiBodyJointMotor(body, link, btScalar(0), max_impulse), response_(response) {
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
  if (response_ != nullptr) {
    const double* column = response_->Column(coordinate);
    for (int i = 0; i < ndof; ++i) response[i] = btScalar(column[i]);
  } else {
    body.calcAccelerationDeltasMultiDof(jacobian, response, data.scratch_r, data.scratch_v);
  }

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
