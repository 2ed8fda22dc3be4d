#include "gaitgen/world/leg_kinematics.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <Eigen/Geometry>
#include <numbers>
#include <stdexcept>

namespace gaitgen::world {

namespace {
constexpr double kHalfPi = std::numbers::pi / 2.0;
/// Geometry checks of the URDF layout: relative tolerance on axes and offsets.
constexpr double kLayoutTolerance = 1e-6;
}  // namespace

Eigen::Vector3d LegForwardKinematics(const LegGeometry& leg, const LegAngles& q) {
  const double r = leg.coxa + leg.femur * std::cos(q[1]) + leg.tibia * std::sin(q[1] + q[2]);
  const double z = leg.femur * std::sin(q[1]) - leg.tibia * std::cos(q[1] + q[2]);
  const double yaw = leg.mount_yaw + q[0];
  return leg.mount + Eigen::Vector3d(r * std::cos(yaw), r * std::sin(yaw), z);
}

LegIkResult LegInverseKinematics(const LegGeometry& leg, const Eigen::Vector3d& foot) {
  LegIkResult out;
  const Eigen::Vector3d d = foot - leg.mount;
  const double c = std::cos(leg.mount_yaw), s = std::sin(leg.mount_yaw);
  const double x = c * d.x() + s * d.y(), y = -s * d.x() + c * d.y(), z = d.z();
  const double coxa = std::atan2(y, x);
  const double radial = std::hypot(x, y) - leg.coxa;
  double reach = std::hypot(radial, z);
  const double l2 = leg.femur, l3 = leg.tibia;
  // Keep the hip–foot distance strictly inside [|l2 − l3|, l2 + l3] (a margin keeps acos finite).
  const double lo = std::abs(l2 - l3) * (1.0 + 1e-9) + 1e-9, hi = (l2 + l3) * (1.0 - 1e-9);
  if (reach < lo || reach > hi) {
    out.exact = false;
    reach = std::clamp(reach, lo, hi);
  }
  const double knee = std::acos(std::clamp((l2 * l2 + l3 * l3 - reach * reach) / (2.0 * l2 * l3), -1.0, 1.0));
  const double hip = std::acos(std::clamp((l2 * l2 + reach * reach - l3 * l3) / (2.0 * l2 * reach), -1.0, 1.0));
  out.q = LegAngles(coxa, std::atan2(z, radial) + hip, knee - kHalfPi);
  for (int k = 0; k < 3; ++k) {
    const double clamped = std::clamp(out.q[k], leg.lower[k], leg.upper[k]);
    if (clamped != out.q[k]) out.exact = false;
    out.q[k] = clamped;
  }
  return out;
}

LegGeometry LegGeometryFromModel(const RobotModel& model, const std::string& name) {
  const std::string file = model.source.string();
  auto joint = [&](const std::string& suffix) -> const RobotJoint& {
    const std::string jn = name + suffix;
    const auto j = model.JointIndex(jn);
    if (!j) throw std::runtime_error(fmt::format("URDF {}: missing joint '{}' of leg '{}'", file, jn, name));
    return model.joints[static_cast<std::size_t>(*j)];
  };
  auto fail = [&](const RobotJoint& j, const std::string& what) {
    throw std::runtime_error(
        fmt::format("URDF {}: joint '{}' {}; the analytic leg IK needs the coxa–femur–tibia layout of "
                    "models/README.md",
                    file, j.name, what));
  };
  auto near = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return (a - b).norm() <= kLayoutTolerance; };
  const RobotJoint& jc = joint("_coxa_joint");
  const RobotJoint& jf = joint("_femur_joint");
  const RobotJoint& jt = joint("_tibia_joint");
  const RobotJoint& jp = joint("_foot_joint");
  if (jc.type != RobotJoint::Type::kRevolute || jf.type != RobotJoint::Type::kRevolute || jt.type != RobotJoint::Type::kRevolute)
    fail(jc, "or its femur/tibia joint is not revolute");
  if (jp.type != RobotJoint::Type::kFixed) fail(jp, "is not fixed");
  if (jc.parent_link != 0) fail(jc, "is not attached to the root link");
  if (jf.parent_link != jc.child_link || jt.parent_link != jf.child_link || jp.parent_link != jt.child_link)
    fail(jf, "does not chain coxa → femur → tibia → foot");
  // Coxa: vertical axis, frame rotated about z only.
  const Eigen::Vector3d up = jc.origin.linear() * jc.axis;
  if (!near(up, Eigen::Vector3d::UnitZ())) fail(jc, "does not turn about the body's +z axis");
  if (!near(jc.origin.linear() * Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ()))
    fail(jc, "frame is tilted (only yaw allowed)");
  for (const RobotJoint* j : {&jf, &jt}) {
    if (!jf.origin.linear().isIdentity(kLayoutTolerance) || !j->origin.linear().isIdentity(kLayoutTolerance))
      fail(*j, "origin is rotated (expected rpy 0 0 0)");
    if (!near(j->axis, -Eigen::Vector3d::UnitY())) fail(*j, "axis is not 0 -1 0");
  }
  const Eigen::Vector3d of = jf.origin.translation(), ot = jt.origin.translation(), op = jp.origin.translation();
  if (std::abs(of.y()) > kLayoutTolerance || std::abs(of.z()) > kLayoutTolerance || !(of.x() > 0.0))
    fail(jf, "origin is not (coxa length, 0, 0)");
  if (std::abs(ot.y()) > kLayoutTolerance || std::abs(ot.z()) > kLayoutTolerance || !(ot.x() > 0.0))
    fail(jt, "origin is not (femur length, 0, 0)");
  if (std::abs(op.x()) > kLayoutTolerance || std::abs(op.y()) > kLayoutTolerance || !(op.z() < 0.0))
    fail(jp, "origin is not (0, 0, −tibia length)");

  LegGeometry g;
  g.mount = jc.origin.translation();
  const Eigen::Vector3d x = jc.origin.linear() * Eigen::Vector3d::UnitX();
  g.mount_yaw = std::atan2(x.y(), x.x());
  g.coxa = of.x();
  g.femur = ot.x();
  g.tibia = -op.z();
  g.lower = LegAngles(jc.lower, jf.lower, jt.lower);
  g.upper = LegAngles(jc.upper, jf.upper, jt.upper);
  g.foot_link = jp.child_link;
  g.joints = {*model.JointIndex(jc.name), *model.JointIndex(jf.name), *model.JointIndex(jt.name)};
  return g;
}

}  // namespace gaitgen::world
