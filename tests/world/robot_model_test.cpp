#include "gaitgen/world/robot_model.hpp"

#include <gtest/gtest.h>

#include <string>

namespace gaitgen::world {
namespace {

const std::filesystem::path kPhantomX = std::filesystem::path(GAITGEN_TEST_MODELS_DIR) / "phantomx" / "phantomx.urdf";
const std::filesystem::path kPendulum = std::filesystem::path(GAITGEN_TEST_DATA_DIR) / "pendulum.urdf";

/// Total mass of a PhantomX Mark III-class robot, kg (public figure; models/README.md).
constexpr double kMinMass = 1.6, kMaxMass = 2.0;

/// Runs `f`, expects a std::runtime_error, returns its message.
template <class F>
std::string ErrorOf(F f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no exception";
  return {};
}

std::string Robot(const std::string& body) { return "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n" + body + "</robot>\n"; }

const std::string kBaseLink =
    "<link name=\"base\"><inertial><mass value=\"1\"/><inertia ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" "
    "izz=\"0.1\"/></inertial></link>\n";

TEST(RobotModel, PhantomXHasEighteenRevoluteJointsAndSixFeet) {
  const RobotModel m = LoadRobotModel(kPhantomX);
  EXPECT_EQ(m.name, "phantomx");
  EXPECT_EQ(m.links.size(), 25u);
  int revolute = 0, fixed = 0;
  for (const RobotJoint& j : m.joints) {
    if (j.type == RobotJoint::Type::kRevolute) {
      ++revolute;
      EXPECT_LT(j.lower, j.upper) << j.name;
      EXPECT_GT(j.effort, 0.0) << j.name;
      EXPECT_GT(j.velocity, 0.0) << j.name;
    }
    if (j.type == RobotJoint::Type::kFixed) ++fixed;
  }
  EXPECT_EQ(revolute, 18);
  EXPECT_EQ(fixed, 6);
  EXPECT_GE(m.TotalMass(), kMinMass);
  EXPECT_LE(m.TotalMass(), kMaxMass);
  // Tree invariant the builder relies on.
  for (std::size_t k = 1; k < m.links.size(); ++k) {
    EXPECT_EQ(m.links[k].parent_joint, static_cast<int>(k) - 1);
    EXPECT_EQ(m.joints[k - 1].child_link, static_cast<int>(k));
    EXPECT_LT(m.joints[k - 1].parent_link, static_cast<int>(k));
  }
}

TEST(RobotModel, EveryPhantomXInertiaIsPhysicallyValidAndEveryLinkCollides) {
  const RobotModel m = LoadRobotModel(kPhantomX);
  for (const RobotLink& l : m.links) {
    EXPECT_FALSE(InertiaProblem(l.inertial.inertia).has_value()) << l.name;
    EXPECT_GT(l.inertial.mass, 0.0) << l.name;
    EXPECT_FALSE(l.collisions.empty()) << l.name;
  }
  // The feet are spheres (contacts are read from them).
  for (const char* leg : {"front_left", "front_right", "hind_left", "hind_right", "middle_left", "middle_right"}) {
    const auto foot = m.LinkIndex(std::string(leg) + "_foot");
    ASSERT_TRUE(foot.has_value()) << leg;
    EXPECT_EQ(m.links[static_cast<std::size_t>(*foot)].collisions[0].type, CollisionShape::Type::kSphere);
  }
}

TEST(RobotModel, InertiaProblemRejectsWhatNoBodyHas) {
  EXPECT_FALSE(InertiaProblem(Eigen::Vector3d(1, 1, 1).asDiagonal()).has_value());
  EXPECT_FALSE(InertiaProblem(Eigen::Vector3d(1, 1, 2).asDiagonal()).has_value());   // flat plate: I1 + I2 = I3
  EXPECT_TRUE(InertiaProblem(Eigen::Vector3d(1, 1, 2.1).asDiagonal()).has_value());  // triangle inequality
  EXPECT_TRUE(InertiaProblem(Eigen::Vector3d(1, -1, 1).asDiagonal()).has_value());   // not positive definite
  EXPECT_TRUE(InertiaProblem(Eigen::Matrix3d::Zero()).has_value());
  Eigen::Matrix3d asym = Eigen::Matrix3d::Identity();
  asym(0, 1) = 0.1;
  EXPECT_TRUE(InertiaProblem(asym).has_value());
  Eigen::Matrix3d nan = Eigen::Matrix3d::Identity();
  nan(2, 2) = std::nan("");
  EXPECT_TRUE(InertiaProblem(nan).has_value());
}

TEST(RobotModel, MissingFileNamesTheFile) {
  const std::string msg = ErrorOf([] { LoadRobotModel("/nonexistent/robot.urdf"); });
  EXPECT_NE(msg.find("/nonexistent/robot.urdf"), std::string::npos) << msg;
  EXPECT_NE(msg.find("not found"), std::string::npos) << msg;
}

TEST(RobotModel, MalformedXmlNamesTheSourceAndTheParseFailure) {
  const std::string msg = ErrorOf([] { ParseRobotModel("<robot name=\"r\"><link name=\"a\">", "broken.urdf"); });
  EXPECT_NE(msg.find("broken.urdf"), std::string::npos) << msg;
  EXPECT_NE(msg.find("does not parse"), std::string::npos) << msg;
}

TEST(RobotModel, LinkWithoutInertialIsRejectedByName) {
  const std::string msg = ErrorOf([] {
    ParseRobotModel(
        Robot(kBaseLink +
              "<link name=\"arm\"/>\n<joint name=\"j\" type=\"fixed\"><parent link=\"base\"/><child link=\"arm\"/></joint>\n"),
        "m.urdf");
  });
  EXPECT_NE(msg.find("'arm'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("inertial"), std::string::npos) << msg;
}

TEST(RobotModel, InvalidInertiaIsRejectedByLinkName) {
  const std::string msg = ErrorOf([] {
    ParseRobotModel(Robot("<link name=\"base\"><inertial><mass value=\"1\"/><inertia ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" "
                          "iyz=\"0\" izz=\"0.5\"/></inertial></link>\n"),
                    "m.urdf");
  });
  EXPECT_NE(msg.find("'base'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("triangle"), std::string::npos) << msg;
}

TEST(RobotModel, UnsupportedJointTypeIsRejectedByName) {
  const std::string msg = ErrorOf([] {
    ParseRobotModel(
        Robot(kBaseLink + "<link name=\"arm\"><inertial><mass value=\"1\"/><inertia ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" "
                          "iyz=\"0\" izz=\"0.1\"/></inertial></link>\n<joint name=\"slide\" type=\"prismatic\"><parent "
                          "link=\"base\"/><child link=\"arm\"/><limit lower=\"0\" upper=\"1\" effort=\"1\" "
                          "velocity=\"1\"/></joint>\n"),
        "m.urdf");
  });
  EXPECT_NE(msg.find("'slide'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unsupported type"), std::string::npos) << msg;
}

TEST(RobotModel, MeshCollisionIsRejected) {
  const std::string msg = ErrorOf([] {
    ParseRobotModel(Robot("<link name=\"base\"><inertial><mass value=\"1\"/><inertia ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" "
                          "iyz=\"0\" izz=\"0.1\"/></inertial><collision><geometry><mesh filename=\"body.stl\"/></geometry>"
                          "</collision></link>\n"),
                    "m.urdf");
  });
  EXPECT_NE(msg.find("mesh"), std::string::npos) << msg;
}

TEST(RobotModel, AnotherRobotLoadsTheSameWay) {
  const RobotModel m = LoadRobotModel(kPendulum);
  ASSERT_EQ(m.links.size(), 4u);
  EXPECT_EQ(m.links[0].name, "base");
  EXPECT_EQ(m.joints[1].type, RobotJoint::Type::kContinuous);
  EXPECT_NEAR(m.joints[1].axis.norm(), 1.0, 1e-12);
  EXPECT_EQ(m.joints[2].type, RobotJoint::Type::kFixed);
  EXPECT_NEAR(m.TotalMass(), 2.55, 1e-12);
  // Zero-pose frames compose the joint origins.
  const auto frames = m.ZeroPoseLinkFrames();
  EXPECT_TRUE(frames[2].isApprox(m.joints[0].origin * m.joints[1].origin, 1e-12));
}

}  // namespace
}  // namespace gaitgen::world
