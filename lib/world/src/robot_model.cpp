#include "gaitgen/world/robot_model.hpp"

#include <fmt/format.h>

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>
#include <cmath>
#include <Eigen/Eigenvalues>
#include <fstream>
#include <functional>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>

namespace gaitgen::world {

namespace {

/// Keeps urdfdom's messages (it reports parse errors through console_bridge) instead of printing
/// them, so the exception can say what was wrong.
class CaptureHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char* /*file*/, int /*line*/) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages += (messages.empty() ? "" : "; ") + text;
  }
  std::string messages;
};

std::mutex& ParseMutex() {
  static std::mutex m;
  return m;
}

Eigen::Isometry3d ToIsometry(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized().toRotationMatrix();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return t;
}

[[noreturn]] void Fail(const std::filesystem::path& source, const std::string& problem) {
  throw std::runtime_error(fmt::format("URDF {}: {}", source.string(), problem));
}

}  // namespace

std::optional<int> RobotModel::LinkIndex(const std::string& n) const {
  for (std::size_t i = 0; i < links.size(); ++i)
    if (links[i].name == n) return static_cast<int>(i);
  return std::nullopt;
}

std::optional<int> RobotModel::JointIndex(const std::string& n) const {
  for (std::size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == n) return static_cast<int>(i);
  return std::nullopt;
}

double RobotModel::TotalMass() const {
  double m = 0.0;
  for (const RobotLink& l : links) m += l.inertial.mass;
  return m;
}

std::vector<Eigen::Isometry3d> RobotModel::ZeroPoseLinkFrames() const {
  std::vector<Eigen::Isometry3d> frames(links.size(), Eigen::Isometry3d::Identity());
  for (std::size_t k = 1; k < links.size(); ++k) {
    const RobotJoint& j = joints[static_cast<std::size_t>(links[k].parent_joint)];
    frames[k] = frames[static_cast<std::size_t>(j.parent_link)] * j.origin;
  }
  return frames;
}

std::optional<std::string> InertiaProblem(const Eigen::Matrix3d& inertia) {
  if (!inertia.allFinite()) return std::string("inertia has a non-finite entry");
  const double scale = inertia.cwiseAbs().maxCoeff();
  if (!(scale > 0.0)) return std::string("inertia is zero");
  if ((inertia - inertia.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale) return std::string("inertia is not symmetric");
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(inertia);
  const Eigen::Vector3d m = eig.eigenvalues();  // ascending
  if (!(m[0] > 0.0))
    return fmt::format("inertia is not positive definite (principal moments {:.3g}, {:.3g}, {:.3g} kg·m²)", m[0], m[1], m[2]);
  // A real body's principal moments obey I1 + I2 ≥ I3 (equality for a flat plate).
  if (m[0] + m[1] < m[2] * (1.0 - 1e-9))
    return fmt::format("principal moments {:.3g}, {:.3g}, {:.3g} kg·m² break the triangle inequality I1 + I2 ≥ I3", m[0], m[1],
                       m[2]);
  return std::nullopt;
}

namespace {

/// urdfdom's model of `xml`, with its messages in the failure.
urdf::ModelInterfaceSharedPtr ParseUrdfText(const std::string& xml, const std::filesystem::path& source) {
  urdf::ModelInterfaceSharedPtr urdf;
  std::string messages;
  {
    const std::lock_guard<std::mutex> lock(ParseMutex());
    CaptureHandler capture;
    console_bridge::useOutputHandler(&capture);
    try {
      urdf = urdf::parseURDF(xml);
    } catch (const std::exception& e) {
      capture.messages += (capture.messages.empty() ? "" : "; ") + std::string(e.what());
      urdf.reset();
    }
    console_bridge::restorePreviousOutputHandler();
    messages = capture.messages;
  }
  if (!urdf) Fail(source, messages.empty() ? "does not parse as URDF" : "does not parse as URDF: " + messages);
  if (!urdf->getRoot()) Fail(source, "has no root link");
  return urdf;
}

LinkInertial ReadInertial(const urdf::Link& l, const std::filesystem::path& source) {
  if (!l.inertial) Fail(source, fmt::format("link '{}' has no <inertial> (every link needs a mass > 0)", l.name));
  const urdf::Inertial& in = *l.inertial;
  if (!(in.mass > 0.0) || !std::isfinite(in.mass))
    Fail(source, fmt::format("link '{}' has mass {} kg; expected a finite mass > 0", l.name, in.mass));
  LinkInertial li;
  li.mass = in.mass;
  li.origin = ToIsometry(in.origin);
  li.inertia << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  if (auto problem = InertiaProblem(li.inertia)) Fail(source, fmt::format("link '{}': {}", l.name, *problem));
  return li;
}

/// A sphere, box or cylinder placed at `origin`; std::nullopt for any other geometry (a mesh).
std::optional<CollisionShape> ReadShape(const urdf::Geometry& g, const urdf::Pose& origin) {
  CollisionShape shape;
  shape.origin = ToIsometry(origin);
  switch (g.type) {
    case urdf::Geometry::SPHERE:
      shape.type = CollisionShape::Type::kSphere;
      shape.size = {static_cast<const urdf::Sphere&>(g).radius, 0.0, 0.0};
      return shape;
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(g);
      shape.type = CollisionShape::Type::kBox;
      shape.size = {b.dim.x, b.dim.y, b.dim.z};
      return shape;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& cy = static_cast<const urdf::Cylinder&>(g);
      shape.type = CollisionShape::Type::kCylinder;
      shape.size = {cy.radius, cy.length, 0.0};
      return shape;
    }
    default: return std::nullopt;
  }
}

/// The link's visuals it can draw (meshes and empty shapes are skipped) and its collision shapes
/// (a mesh or a size ≤ 0 is an error).
void ReadShapes(const urdf::Link& l, const std::filesystem::path& source, RobotLink& link) {
  for (const urdf::VisualSharedPtr& v : l.visual_array) {
    if (!v || !v->geometry) continue;
    const std::optional<CollisionShape> shape = ReadShape(*v->geometry, v->origin);
    if (shape && shape->size.allFinite() && shape->size.maxCoeff() > 0.0 && shape->size.minCoeff() >= 0.0)
      link.visuals.push_back(*shape);
  }
  for (const urdf::CollisionSharedPtr& c : l.collision_array) {
    if (!c || !c->geometry) continue;
    const std::optional<CollisionShape> shape = ReadShape(*c->geometry, c->origin);
    if (!shape)
      Fail(source, fmt::format("link '{}' has a mesh collision geometry; only sphere, box and cylinder are supported", l.name));
    const double smallest = shape->type == CollisionShape::Type::kBox      ? shape->size.minCoeff()
                            : shape->type == CollisionShape::Type::kSphere ? shape->size[0]
                                                                           : std::min(shape->size[0], shape->size[1]);
    if (!(smallest > 0.0) || !shape->size.allFinite())
      Fail(source, fmt::format("link '{}' has a collision shape with a size ≤ 0", l.name));
    link.collisions.push_back(*shape);
  }
}

/// Joint `uj` below link `parent_link`: its type, axis and limits (child_link is set by the caller).
RobotJoint ReadJoint(const urdf::Joint& uj, int parent_link, const std::filesystem::path& source) {
  RobotJoint j;
  j.name = uj.name;
  j.parent_link = parent_link;
  j.origin = ToIsometry(uj.parent_to_joint_origin_transform);
  const Eigen::Vector3d axis(uj.axis.x, uj.axis.y, uj.axis.z);
  switch (uj.type) {
    case urdf::Joint::REVOLUTE:
    case urdf::Joint::CONTINUOUS:
      if (!(axis.norm() > 1e-9) || !axis.allFinite()) Fail(source, fmt::format("joint '{}' has a zero axis", uj.name));
      j.axis = axis.normalized();
      j.type = uj.type == urdf::Joint::REVOLUTE ? RobotJoint::Type::kRevolute : RobotJoint::Type::kContinuous;
      break;
    case urdf::Joint::FIXED: j.type = RobotJoint::Type::kFixed; break;
    default: Fail(source, fmt::format("joint '{}' has an unsupported type (only revolute, continuous and fixed are)", uj.name));
  }
  j.lower = -std::numeric_limits<double>::infinity();
  j.upper = std::numeric_limits<double>::infinity();
  if (uj.limits) {
    if (j.type == RobotJoint::Type::kRevolute) {
      j.lower = uj.limits->lower;
      j.upper = uj.limits->upper;
      if (!(j.lower <= j.upper))
        Fail(source, fmt::format("joint '{}' has limits lower {} > upper {}", uj.name, j.lower, j.upper));
    }
    j.effort = uj.limits->effort;
    j.velocity = uj.limits->velocity;
  }
  return j;
}

}  // namespace

RobotModel ParseRobotModel(const std::string& xml, const std::filesystem::path& source) {
  const urdf::ModelInterfaceSharedPtr urdf = ParseUrdfText(xml, source);
  RobotModel model;
  model.name = urdf->getName();
  model.source = source;
  // Depth-first from the root, children in urdfdom's (name-sorted, deterministic) order.
  std::function<void(const urdf::LinkConstSharedPtr&, int)> add = [&](const urdf::LinkConstSharedPtr& l, int parent_joint) {
    RobotLink link;
    link.name = l->name;
    link.parent_joint = parent_joint;
    link.inertial = ReadInertial(*l, source);
    ReadShapes(*l, source, link);
    const int index = static_cast<int>(model.links.size());
    model.links.push_back(std::move(link));
    for (const urdf::JointSharedPtr& uj : l->child_joints) {
      const int joint_index = static_cast<int>(model.joints.size());
      model.joints.push_back(ReadJoint(*uj, index, source));
      auto child = urdf->getLink(uj->child_link_name);
      if (!child) Fail(source, fmt::format("joint '{}' names a missing child link '{}'", uj->name, uj->child_link_name));
      // Make links[k].parent_joint == k − 1: the child is the next link added.
      if (static_cast<int>(model.links.size()) != joint_index + 1) Fail(source, "internal: link/joint numbering out of step");
      model.joints[static_cast<std::size_t>(joint_index)].child_link = joint_index + 1;
      add(child, joint_index);
    }
  };
  add(urdf->getRoot(), -1);
  return model;
}

RobotModel LoadRobotModel(const std::filesystem::path& urdf) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(urdf, ec)) Fail(urdf, "file not found (or not a regular file)");
  std::ifstream in(urdf, std::ios::binary);
  if (!in) Fail(urdf, "cannot be opened for reading");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseRobotModel(text.str(), urdf);
}

}  // namespace gaitgen::world
