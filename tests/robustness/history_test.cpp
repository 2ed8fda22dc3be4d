// `gaitgen robustness history`: results of several nights side by side. The figures are checked
// against results documents whose counts are known by construction; the page against headless
// Chromium, as the report is.

#include "gaitgen/robustness/history.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "test_util.hpp"

namespace gaitgen::robustness {
namespace {

using namespace gaitgen::robustness::testing;

/// A results document of one scenario ("switch", one event "zeta 3->1") with `runs` runs, of
/// which `converged` converged initially and `reconverged` re-converged after `periods[i]`.
io::Json Night(const std::string& commit, int runs, int converged, const std::vector<double>& periods) {
  io::Json results{{"format", "gaitgen-robustness/1"}, {"version", "0.1.0"}, {"commit", commit}};
  results["suite"] = {
      {"name", "nightly"},
      {"scenarios", io::Json::array({{{"name", "switch"}, {"events", io::Json::array({{{"label", "zeta 3->1"}}})}}})}};
  io::Json list = io::Json::array();
  for (int i = 0; i < runs; ++i) {
    const bool re = i < static_cast<int>(periods.size());
    io::Json event{
        {"reached", i < converged}, {"reconverged", re}, {"reconvergence_periods", re ? io::Json(periods[i]) : io::Json()}};
    list.push_back({{"scenario", "switch"},
                    {"seed", i + 1},
                    {"status", "ok"},
                    {"converged_initially", i < converged},
                    {"events", io::Json::array({event})}});
  }
  results["runs"] = list;
  return results;
}

TEST(History, CountsAndMediansFollowTheDocument) {
  const NightTrend n = SummarizeNight(Night("abc1234", 4, 3, {5.0, 2.0, 9.0}), "night-1");
  ASSERT_EQ(n.scenarios.size(), 1u);
  const ScenarioTrend& s = n.scenarios[0];
  EXPECT_EQ(s.runs, 4);
  EXPECT_EQ(s.converged, 3);
  ASSERT_EQ(s.events.size(), 1u);
  EXPECT_EQ(s.events[0].reached, 3);
  EXPECT_EQ(s.events[0].reconverged, 3);
  EXPECT_DOUBLE_EQ(s.events[0].median_periods, 5.0);  // median of 2, 5, 9
  // No run re-converged: the median is undefined, not 0.
  EXPECT_TRUE(std::isnan(SummarizeNight(Night("x", 2, 2, {}), "n").scenarios[0].events[0].median_periods));
}

TEST(History, ADocumentWithoutAFieldIsRejectedNamingIt) {
  io::Json j = Night("abc", 2, 2, {1.0});
  j["runs"][1].erase("converged_initially");
  try {
    SummarizeNight(j, "night-7");
    FAIL() << "accepted a run without converged_initially";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("night-7: runs[1].converged_initially"), std::string::npos) << e.what();
  }
}

TEST(History, ADocumentOfAnotherFormatIsRejected) {
  io::Json j = Night("abc", 2, 2, {1.0});
  j["format"] = "something-else/9";
  EXPECT_THROW(SummarizeNight(j, "n"), std::invalid_argument);
}

TEST(History, CommandWritesOnePageOverTheNightsInOrder) {
  const fs::path d = FreshDir("history-command");
  fs::create_directories(d / "n1");
  fs::create_directories(d / "n2");
  WriteText(d / "n1" / "results.json", Night("aaaa111", 4, 4, {3.0, 4.0, 5.0, 6.0}).dump());
  WriteText(d / "n2" / "results.json", Night("bbbb222", 4, 2, {7.0}).dump());
  ASSERT_EQ(RunGaitgenArgs({"robustness", "history", (d / "n1").string(), (d / "n2").string(), "--out", (d / "out").string()}, {},
                           d / "log"),
            0)
      << ReadText(d / "log");
  const std::string html = ReadText(d / "out" / "index.html");
  const auto first = html.find("aaaa111"), second = html.find("bbbb222");
  ASSERT_NE(first, std::string::npos);
  ASSERT_NE(second, std::string::npos);
  EXPECT_LT(first, second);
  EXPECT_NE(html.find("4/4 (100%)"), std::string::npos);    // night 1 converged
  EXPECT_NE(html.find("2/4 (50%)"), std::string::npos);     // night 2 converged
  EXPECT_NE(html.find("1/2 (50%)"), std::string::npos);     // night 2 re-converged of reached
  EXPECT_NE(html.find("<td>4.5</td>"), std::string::npos);  // night 1 median of 3, 4, 5, 6
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("http://"), html.find("http://www.w3.org/2000/svg"));  // only the SVG namespace
}

/// A night that ran a part of the suite (--only) says so in its column, and the scenarios it did
/// not run read "not in this part" instead of blank cells; a whole night without a scenario (one
/// added since) leaves them blank.
TEST(History, APartOfTheSuiteMarksTheScenariosItDidNotRun) {
  io::Json whole = Night("aaaa111", 4, 4, {3.0});
  whole["suite"]["scenarios"].push_back({{"name", "other"}, {"events", io::Json::array()}});
  whole["runs"].push_back(
      {{"scenario", "other"}, {"seed", 9}, {"status", "ok"}, {"converged_initially", true}, {"events", io::Json::array()}});
  io::Json part = Night("bbbb222", 4, 2, {7.0});
  part["suite"]["only"] = io::Json::array({"switch"});
  const NightTrend p = SummarizeNight(part, "n2");
  EXPECT_EQ(p.part, "--only \"switch\"");
  EXPECT_EQ(SummarizeNight(whole, "n1").part, "");
  const std::string html = HistoryHtml({SummarizeNight(whole, "n1"), p});
  EXPECT_NE(html.find("part: --only &quot;switch&quot;"), std::string::npos) << html;
  const auto other = html.find("<h2>other</h2>");
  ASSERT_NE(other, std::string::npos);
  EXPECT_NE(html.find("not in this part", other), std::string::npos);
  EXPECT_EQ(html.substr(0, other).find("<td><span class=\"absent\">"), std::string::npos);  // "switch" ran in both
  // A whole night without the scenario: blank, not "not in this part".
  const std::string blank = HistoryHtml({SummarizeNight(whole, "n1"), SummarizeNight(Night("cccc333", 4, 2, {7.0}), "n3")});
  EXPECT_EQ(blank.find("<td><span class=\"absent\">"), std::string::npos);
  // A malformed part is named.
  part["suite"]["only"] = io::Json::array({1});
  try {
    SummarizeNight(part, "n2");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("suite.only[0]"), std::string::npos) << e.what();
  }
}

/// A night of scenarios `names` with the controllers `presets` (a preset, or {"variant", NAME}),
/// two runs each, both converged; no events.
io::Json NightOf(const std::string& commit, const std::vector<std::pair<std::string, io::Json>>& scenarios) {
  io::Json results{{"format", "gaitgen-robustness/1"}, {"version", "0.1.0"}, {"commit", commit}};
  io::Json list = io::Json::array(), runs = io::Json::array();
  for (const auto& [name, controller] : scenarios) {
    io::Json s{{"name", name}, {"events", io::Json::array()}};
    if (controller.is_object()) s["preset"] = nullptr, s["variant"] = controller;
    else s["preset"] = controller;
    list.push_back(s);
    for (int seed = 1; seed <= 2; ++seed)
      runs.push_back(
          {{"scenario", name}, {"seed", seed}, {"status", "ok"}, {"converged_initially", true}, {"events", io::Json::array()}});
  }
  results["suite"] = {{"name", "nightly"}, {"scenarios", list}};
  results["runs"] = runs;
  return results;
}

/// Before 2026-12-24 the plain preset was called "default", and a scenario without a preset ran it;
/// since, such a scenario runs robust. A night of then and one of now: the renamed rows (a variant
/// "default", a goal row "-default") continue as the "plain" rows, and the scenario whose controller
/// changed says so instead of joining two controllers' figures silently.
TEST(History, TheRetiredNameDefaultReadsAsPlainAndAChangedControllerIsMarked) {
  const io::Json then = NightOf("aaaa111", {{"tau", "default"},
                                            {"side-tau.default", {{"name", "default"}}},
                                            {"side-tau.paper", {{"name", "paper"}}},
                                            {"goal-tau-default", "default"}});
  const io::Json now = NightOf("bbbb222", {{"tau", "robust"},
                                           {"side-tau.plain", {{"name", "plain"}}},
                                           {"side-tau.paper", {{"name", "paper"}}},
                                           {"goal-tau-plain", "plain"}});
  const NightTrend old = SummarizeNight(then, "n1");
  ASSERT_EQ(old.scenarios.size(), 4u);
  EXPECT_EQ(old.scenarios[0].name, "tau");
  EXPECT_EQ(old.scenarios[0].controller, "plain");
  EXPECT_EQ(old.scenarios[1].name, "side-tau.plain");
  EXPECT_EQ(old.scenarios[1].controller, "plain");
  EXPECT_EQ(old.scenarios[2].name, "side-tau.paper");
  EXPECT_EQ(old.scenarios[2].controller, "paper");
  EXPECT_EQ(old.scenarios[3].name, "goal-tau-plain");
  EXPECT_EQ(old.scenarios[1].runs, 2);  // the runs, which name the old scenario, still count
  const std::string html = HistoryHtml({old, SummarizeNight(now, "n2")});
  EXPECT_EQ(html.find("default</h2>"), std::string::npos) << html;  // one row per scenario, not two
  EXPECT_NE(html.find("<h2>side-tau.plain</h2>"), std::string::npos);
  EXPECT_NE(html.find("<h2>goal-tau-plain</h2>"), std::string::npos);
  // Only "tau" changed controller, and only its second night is marked.
  const auto tau = html.find("<h2>tau</h2>");
  ASSERT_NE(tau, std::string::npos);
  const std::string changed = "<td class=\"changed\">robust (was plain)</td>";
  const auto mark = html.find(changed);
  EXPECT_GT(mark, tau);
  EXPECT_EQ(html.find("class=\"changed\"", mark + changed.size()), std::string::npos) << html;
  // A document without presets (older still, or hand-made) names no controller and marks nothing.
  const std::string none =
      HistoryHtml({SummarizeNight(Night("c", 2, 2, {1.0}), "a"), SummarizeNight(Night("d", 2, 2, {1.0}), "b")});
  EXPECT_EQ(none.find("class=\"changed\""), std::string::npos);
}

TEST(History, AFolderWithoutResultsIsAUsageError) {
  const fs::path d = FreshDir("history-bad");
  fs::create_directories(d / "empty");
  const int code =
      RunGaitgenArgs({"robustness", "history", (d / "empty").string(), "--out", (d / "out").string()}, {}, d / "log");
  EXPECT_EQ(code, 2);
  EXPECT_NE(ReadText(d / "log").find("has no results.json"), std::string::npos) << ReadText(d / "log");
  EXPECT_FALSE(fs::exists(d / "out" / "index.html"));
}

TEST(History, RendersInHeadlessChromium) {
  if (!HaveChromium()) GTEST_SKIP() << "chromium is not installed (Debian package chromium)";
  const fs::path d = FreshDir("history-chromium");
  std::vector<NightTrend> nights{SummarizeNight(Night("aaaa111", 4, 4, {3.0, 4.0}), "n1"),
                                 SummarizeNight(Night("bbbb222", 4, 2, {7.0}), "n2")};
  WriteHistory(nights, d / "out");
  const std::vector<std::string> argv =
      HeadlessChromiumArgv(90, d / "profile", d / "out" / "index.html", {"--disable-gpu", "--disable-quic", "--dump-dom"});
  ASSERT_EQ(RunProgram(argv, {.stdout_path = d / "dom.html", .stderr_path = d / "chromium.log"}).exit_code, 0)
      << ReadText(d / "chromium.log");
  const std::string dom = ReadText(d / "dom.html");
  ASSERT_NE(dom.find("id=\"about\""), std::string::npos) << "the page did not render";
  const auto svg = dom.find("<svg class=\"trend\"");
  ASSERT_NE(svg, std::string::npos) << "no trend plot";
  EXPECT_NE(dom.find("<path", svg), std::string::npos) << "the trend plot draws no line";
  EXPECT_NE(dom.find("<circle", svg), std::string::npos) << "the trend plot marks no night";
}

}  // namespace
}  // namespace gaitgen::robustness
