// The 3D replays: the world trace's pose and joint columns, the report's replay of a traced world
// run and `gaitgen walk --replay`, played in headless Chromium (software WebGL through SwiftShader).

#include "gaitgen/robustness/replay.hpp"

#include <gtest/gtest.h>

#include "gaitgen/robustness/report.hpp"
#include "gaitgen/robustness/scenario.hpp"
#include "gaitgen/robustness/suite_runner.hpp"
#include "test_util.hpp"

namespace gaitgen::robustness {
namespace {

using namespace gaitgen::robustness::testing;

/// A short walk with a push whose label tries to end the page's script and break a JS line.
const char* kWalkSuite = R"(suite: replay
scenarios:
  - name: walk
    cpg: matsuoka
    mode: world
    duration: 8
    seeds: [1]
    plot_window: [2, 2]
    events: [{at: 4, push: {force: [0, 10, 0], duration: 0.2}, label: "</script><script>document.title='PWNED'</script> <!-- \u2028 x"}]
)";

/// `page` with tests/robustness/replay_errors.js first in its <head> and replay_driver.js last in
/// its <body>: the page itself is unchanged in between.
std::string Instrumented(const std::string& page) {
  const std::string dir = std::string(GAITGEN_SOURCE_DIR) + "/tests/robustness/";
  std::string s = page;
  const auto head = s.find("<head>");
  const auto body = s.rfind("</body>");
  if (head == std::string::npos || body == std::string::npos) return "";
  s.insert(body, "<script>" + ReadText(dir + "replay_driver.js") + "</script>");
  s.insert(head + 6, "<script>" + ReadText(dir + "replay_errors.js") + "</script>");
  return s;
}

std::string Unescape(std::string s) {
  for (const auto& [from, to] :
       {std::pair<std::string, std::string>{"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&amp;", "&"}})
    for (auto at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) s.replace(at, from.size(), to);
  return s;
}

// clang-tidy 14 reads the io::Json member's noexcept move constructor as throwing (it calls
// nlohmann's assert_invariant); nothing here throws.
// NOLINTNEXTLINE(bugprone-exception-escape)
struct Played {
  io::Json result;  ///< what replay_driver.js saw
  std::string dom;  ///< the page's DOM after it
  std::string log;  ///< Chromium's log (console messages included)
};

/// Loads the instrumented `page` in headless Chromium with 60 s of virtual time (the driver's
/// waits run on it) and returns the driver's report and the final DOM.
Played Play(const fs::path& page, const fs::path& dir) {
  const fs::path test_page = dir / "replay-under-test.html";
  WriteText(test_page, Instrumented(ReadText(page)));
  const std::vector<std::string> argv =
      HeadlessChromiumArgv(150, dir / "profile", test_page,
                           {"--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--enable-logging=stderr", "--v=0",
                            "--virtual-time-budget=60000", "--window-size=1200,900", "--dump-dom"});
  Played p;
  RunProgram(argv, {.stdout_path = dir / "dom.html", .stderr_path = dir / "chromium.log"});  // judged by what the page shows
  p.dom = ReadText(dir / "dom.html");
  p.log = ReadText(dir / "chromium.log");
  const std::string open = "<pre id=\"replay-test\">";
  const auto at = p.dom.rfind(open);  // the driver appends it last (its own source names it too)
  if (at != std::string::npos) {
    const auto end = p.dom.find("</pre>", at);
    p.result = io::Json::parse(Unescape(p.dom.substr(at + open.size(), end - at - open.size())), nullptr, false);
  }
  return p;
}

/// The replay drew something, moved while playing, paused, followed the slider, and nothing
/// reached the console as an error or warning.
void ExpectPlayedCleanly(const Played& p) {
  const io::Json& r = p.result;
  ASSERT_TRUE(r.is_object()) << "the driver reported nothing\n" << p.log;
  EXPECT_FALSE(r.contains("exception")) << r.dump();
  ASSERT_TRUE(r["canvas"].get<bool>()) << "no replay canvas: " << r.dump() << "\n" << p.log;
  EXPECT_TRUE(r["errors"].empty()) << r["errors"].dump();
  ASSERT_EQ(r["steps"].size(), 5u) << r.dump();
  const io::Json& loaded = r["steps"][0];
  const io::Json& scrubbed = r["steps"][1];
  const io::Json& first = r["steps"][2];
  const io::Json& second = r["steps"][3];
  const io::Json& paused = r["steps"][4];
  // A blank canvas holds one colour; the robot on its ground holds many.
  for (const io::Json& s : r["steps"]) EXPECT_GT(s["colours"].get<int>(), 20) << s.dump();
  EXPECT_EQ(loaded["time"], 0.0);
  EXPECT_NEAR(scrubbed["time"].get<double>(), 0.4 * r["duration"].get<double>(), 0.011);
  EXPECT_EQ(first["button"], "Pause");
  EXPECT_GT(first["time"].get<double>(), scrubbed["time"].get<double>()) << "Play did not start the replay: " << r.dump();
  EXPECT_GT(second["time"].get<double>(), first["time"].get<double>())
      << "the replay did not advance while playing: " << r.dump();
  EXPECT_EQ(paused["button"], "Play");
  // Pixels that changed with the scrub and between the two moments of play (of 1000 × 440).
  EXPECT_GT(r["changed_by_scrub"].get<int>(), 200) << r.dump();
  EXPECT_GT(r["changed_while_playing"].get<int>(), 200) << r.dump();
  // The browser's own console messages (WebGL errors do not pass through console.error).
  for (const char* bad : {"Uncaught", "GL_INVALID", "WebGL: ", "CONTEXT_LOST"})
    EXPECT_EQ(p.log.find(bad), std::string::npos) << bad << "\n" << p.log;
}

TEST(Replay, WorldTraceHoldsThePoseAndEveryJointAngle) {
  if (!HaveWorld()) GTEST_SKIP() << "built without the world";
  const fs::path d = FreshDir("replay-trace");
  RunnerOptions o;
  o.out = d / "out";
  const io::Json j = RunSuite(ParseSuite(kWalkSuite, "replay.yaml"), o);
  const std::string trace = ReadText(d / "out" / j["runs"][0]["trace"].get<std::string>());
  const std::string header = trace.substr(0, trace.find('\n'));
  EXPECT_NE(header.find(",x,y,contacts,z,roll,pitch,yaw,q1_coxa,q1_femur,q1_tibia,"), std::string::npos) << header;
  EXPECT_NE(header.find(",q6_tibia"), std::string::npos) << header;
  // Every row has as many cells as the header; the body stands near its 85 mm height.
  std::istringstream lines(trace);
  std::string line;
  std::getline(lines, line);
  auto cells = [](const std::string& l) { return std::count(l.begin(), l.end(), ',') + 1; };
  const auto columns = cells(header);
  int rows = 0;
  while (std::getline(lines, line)) {
    ++rows;
    ASSERT_EQ(cells(line), columns) << line;
  }
  EXPECT_GT(rows, 700);  // 8 s of 100 Hz physics steps, every step traced
}

TEST(Replay, ReportReplaysATracedWorldRunInHeadlessChromium) {
  if (!HaveWorld()) GTEST_SKIP() << "built without the world";
  if (!HaveChromium()) GTEST_SKIP() << "chromium is not installed (Debian package chromium)";
  const fs::path d = FreshDir("replay-report");
  RunnerOptions o;
  o.out = d / "out";
  RunSuite(ParseSuite(kWalkSuite, "replay.yaml"), o);
  const std::string html = ReadText(d / "out" / "report.html");
  ASSERT_NE(html.find("class=\"replay-data\""), std::string::npos) << "no replay in the report";
  EXPECT_EQ(html.find("3D replay not available"), std::string::npos);
  EXPECT_EQ(html.find("<script src"), std::string::npos);
  const Played p = Play(d / "out" / "report.html", d);
  ExpectPlayedCleanly(p);
  // The hostile label is text in the event list, not markup: no script of it ran.
  EXPECT_EQ(p.dom.find("PWNED</title>"), std::string::npos);
  EXPECT_NE(p.dom.find("&lt;/script&gt;&lt;script&gt;document.title='PWNED'"), std::string::npos);
}

TEST(Replay, WalkReplayPlaysInHeadlessChromium) {
  if (!HaveWorld()) GTEST_SKIP() << "built without the world";
  if (!HaveChromium()) GTEST_SKIP() << "chromium is not installed (Debian package chromium)";
  const fs::path d = FreshDir("replay-walk");
  ASSERT_EQ(RunGaitgenArgs({"walk", "--duration", "6", "--replay", "walk.html"}, d, d / "walk.log"), 0)
      << ReadText(d / "walk.log");
  const std::string page = ReadText(d / "walk.html");
  ASSERT_NE(page.find("class=\"replay-data\""), std::string::npos);
  ExpectPlayedCleanly(Play(d / "walk.html", d));
}

TEST(Replay, WalkReplayPathIsCheckedWithTheOtherOutputsBeforeTheRun) {
  if (!HaveWorld()) GTEST_SKIP() << "built without the world";
  const fs::path d = FreshDir("replay-paths");
  // A walk of a day: refused at once, or the test times out.
  EXPECT_EQ(RunGaitgenArgs({"walk", "--duration", "86400", "--json", "same.html", "--replay", "same.html"}, d, d / "log"), 2);
  EXPECT_NE(ReadText(d / "log").find("--json 'same.html' and --replay 'same.html' are the same file"), std::string::npos)
      << ReadText(d / "log");
  EXPECT_EQ(RunGaitgenArgs({"walk", "--duration", "86400", "--replay", "nowhere/r.html"}, d, d / "log"), 2);
  EXPECT_NE(ReadText(d / "log").find("--replay 'nowhere/r.html'"), std::string::npos) << ReadText(d / "log");
  EXPECT_FALSE(fs::exists(d / "same.html"));
}

TEST(Replay, ATraceWithoutJointAnglesGivesANoteNotABrokenPage) {
  if (!HaveWorld()) GTEST_SKIP() << "built without the world";
  const fs::path d = FreshDir("replay-old-trace");
  RunnerOptions o;
  o.out = d / "out";
  const io::Json j = RunSuite(ParseSuite(kWalkSuite, "replay.yaml"), o);
  // The trace as an older gaitgen wrote it: no columns after contacts.
  const fs::path trace = d / "out" / j["runs"][0]["trace"].get<std::string>();
  std::istringstream in(ReadText(trace));
  std::string line, old;
  while (std::getline(in, line)) {
    std::size_t cut = 0;
    for (int commas = 0; cut < line.size() && commas < 17; ++cut) commas += line[cut] == ',' ? 1 : 0;
    old += line.substr(0, cut - 1) + "\n";
  }
  WriteText(trace, old);
  const std::string html = ReportHtml(j, d / "out");
  EXPECT_NE(html.find("3D replay not available: its trace has no column 'z'"), std::string::npos);
  EXPECT_EQ(html.find("class=\"replay-data\""), std::string::npos);
}

}  // namespace
}  // namespace gaitgen::robustness
