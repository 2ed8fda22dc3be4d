#include "gaitgen/world/replay.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>

#include "gaitgen/world/robot_model.hpp"

namespace gaitgen::world {
namespace {

const std::filesystem::path kUrdf = std::filesystem::path(GAITGEN_TEST_MODELS_DIR) / "phantomx" / "phantomx.urdf";

TEST(Replay, RobotModelKeepsTheVisualShapesBesideTheCollisionShapes) {
  const RobotModel m = LoadRobotModel(kUrdf);
  const RobotLink& tibia = m.links[static_cast<std::size_t>(*m.LinkIndex("front_left_tibia"))];
  ASSERT_EQ(tibia.visuals.size(), 1u);
  ASSERT_EQ(tibia.collisions.size(), 1u);
  // The URDF draws the tibia 134 mm long and collides with a 100 mm box.
  EXPECT_DOUBLE_EQ(tibia.visuals[0].size.z(), 0.134);
  EXPECT_DOUBLE_EQ(tibia.collisions[0].size.z(), 0.1);
}

TEST(Replay, RobotJsonMapsEveryTraceJointAndFootOnce) {
  const RobotModel m = LoadRobotModel(kUrdf);
  const io::Json j = ReplayRobotJson(m);
  ASSERT_EQ(j["links"].size(), m.links.size());
  ASSERT_EQ(j["joints"].size(), m.joints.size());
  std::set<int> columns, feet;
  for (const io::Json& joint : j["joints"])
    if (joint["trace"].get<int>() >= 0) columns.insert(joint["trace"].get<int>());
  for (const io::Json& link : j["links"]) {
    if (link["foot"].get<int>() >= 0) feet.insert(link["foot"].get<int>());
    EXPECT_FALSE(link["shapes"].empty()) << link["name"];
  }
  EXPECT_EQ(columns.size(), 18u);
  EXPECT_EQ(*columns.rbegin(), 17);
  EXPECT_EQ(feet, (std::set<int>{0, 1, 2, 3, 4, 5}));
  // Trace column 3 is leg 2's coxa: the front right leg (paper numbering, odd = left).
  for (const io::Json& joint : j["joints"]) {
    if (joint["trace"] == 3) {
      EXPECT_EQ(joint["name"], "front_right_coxa_joint");
    }
  }
}

TEST(Replay, FramesAreKeptAtMostTwentyFivePerSecond) {
  Replay r;
  int kept = 0;
  for (int k = 0; k <= 100; ++k) kept += r.Add({0.01 * k, {}, {}, 0}) ? 1 : 0;  // 1 s at 100 Hz
  EXPECT_EQ(kept, 26);
  EXPECT_NEAR(r.frames[1].t, 0.04, 1e-12);
}

TEST(Replay, ScriptJsonCannotCloseTheScriptOrEndAJavaScriptLine) {
  const io::Json j{{"label", "</script><script>alert(1)</script> <!-- \u2028 \u2029 & @@gaitgen-plot-1@@"}};
  const std::string s = ScriptJson(j);
  EXPECT_EQ(s.find('<'), std::string::npos) << s;
  EXPECT_EQ(s.find('>'), std::string::npos) << s;
  EXPECT_EQ(s.find('&'), std::string::npos) << s;
  EXPECT_EQ(s.find('@'), std::string::npos) << s;
  EXPECT_EQ(s.find("\xe2\x80\xa8"), std::string::npos) << s;
  EXPECT_EQ(s.find("\xe2\x80\xa9"), std::string::npos) << s;
  // Still the same JSON.
  EXPECT_EQ(io::Json::parse(s), j);
}

TEST(Replay, PageHasOneReplayAndNoExternalScript) {
  if (!ReplayAvailable()) GTEST_SKIP() << "built without three.js (libjs-three)";
  Replay r;
  r.title = "</script> title";
  for (int k = 0; k < 10; ++k) r.Add({0.04 * k, {}, {}, static_cast<std::uint8_t>(k % 64)});
  r.events.push_back({0.1, "</script><b>label</b>"});
  const std::string page = ReplayPage(r, ReplayRobotJson(LoadRobotModel(kUrdf)), "</script> heading", "note");
  std::size_t opened = 0, closed = 0;
  for (auto at = page.find("<script"); at != std::string::npos; at = page.find("<script", at + 1)) ++opened;
  for (auto at = page.find("</script"); at != std::string::npos; at = page.find("</script", at + 1)) ++closed;
  // The robot, the frame data, three.js and the player, each closed once; nothing else.
  EXPECT_EQ(opened, 4u);
  EXPECT_EQ(closed, 4u);
  EXPECT_EQ(page.find("<script src"), std::string::npos);
  EXPECT_EQ(page.find("src=\"http"), std::string::npos);
  EXPECT_EQ(page.find("<b>label"), std::string::npos);
  EXPECT_NE(page.find("REVISION=\"111\""), std::string::npos) << "three.js r111 is inlined";
}

}  // namespace
}  // namespace gaitgen::world
