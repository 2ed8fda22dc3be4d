#include "gaitgen/robustness/report.hpp"

#include <gtest/gtest.h>


#include "gaitgen/robustness/scenario.hpp"
#include "gaitgen/robustness/suite_runner.hpp"
#include "test_util.hpp"

namespace gaitgen::robustness {
namespace {

using namespace gaitgen::robustness::testing;

/// Two scenarios with opposite verdicts: the same event, a generous and an impossible limit
/// (seeds 3 and 4 re-converge after the switch to the wave; seeds 1 and 2 lose it, issue 10).
const char* kVerdictSuite = R"(suite: verdicts
defaults: {cpg: matsuoka, duration: 500, seeds: [3, 4]}
scenarios:
  - name: generous
    thresholds: {min_converged_fraction: 0.5, max_reconvergence_periods: 1000, min_reconverged_fraction: 0.5}
    events: [{at: 300, gait: wave}]
  - name: impossible
    traced_seeds: 0
    thresholds: {min_converged_fraction: 0.5, max_reconvergence_periods: 0.001, min_reconverged_fraction: 1}
    events: [{at: 300, gait: wave}]
)";

/// With the world built, a short walk adds its gait diagram and body path to the plots.
const char* kWorldScenario = R"(  - name: walk
    cpg: matsuoka
    mode: world
    duration: 12
    seeds: [1]
    plot_window: [3, 3]
    events: [{at: 6, push: {force: [0, 10, 0], duration: 0.2}}]
)";

io::Json RunSmall(const fs::path& out) {
  RunnerOptions o;
  o.out = out;
  o.jobs = 2;
  std::string text = kVerdictSuite;
  if (HaveWorld()) text += kWorldScenario;
  return RunSuite(ParseSuite(text, "verdicts.yaml"), o);
}

/// The Markdown row of the event table for `scenario`.
std::string EventRow(const std::string& md, const std::string& scenario) {
  const auto events = md.find("## Re-convergence");
  const auto at = md.find("| " + scenario + " |", events);
  if (at == std::string::npos) return "";
  return md.substr(at, md.find('\n', at) - at);
}

TEST(Report, VerdictsFollowTheThresholds) {
  const fs::path d = FreshDir("verdicts");
  const io::Json j = RunSmall(d);
  const std::string md = ReadText(d / "summary.md");
  EXPECT_EQ(md, SummaryMarkdown(j));
  const std::string generous = EventRow(md, "generous"), impossible = EventRow(md, "impossible");
  ASSERT_FALSE(generous.empty()) << md;
  ASSERT_FALSE(impossible.empty()) << md;
  EXPECT_NE(generous.find("PASS"), std::string::npos) << generous;
  EXPECT_NE(impossible.find("FAIL"), std::string::npos) << impossible;
  // Both rows see the same runs: the same re-convergence fraction.
  EXPECT_NE(generous.find("2/2 (100%)"), std::string::npos) << generous;
}

TEST(Report, HtmlIsSelfContained) {
  const fs::path d = FreshDir("selfcontained");
  RunSmall(d);
  const std::string html = ReadText(d / "report.html");
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);
  EXPECT_EQ(html.find("href=\"http"), std::string::npos);
  EXPECT_EQ(html.find("url(http"), std::string::npos);
  EXPECT_EQ(html.find("plot not made"), std::string::npos);
}

/// Whether headless Chromium is installed.
bool HaveChromium() { return Shell("command -v chromium > /dev/null 2>&1") == 0; }

TEST(Report, RendersInHeadlessChromiumWithEveryPlot) {
  if (!HaveChromium()) GTEST_SKIP() << "chromium is not installed (Debian package chromium)";
  const fs::path d = FreshDir("chromium");
  const io::Json j = RunSmall(d);
  const int expected = ExpectedPlotCount(j);
  // The traced run of 'generous': whole run + its event; the walk: whole run, event, gait diagram, path.
  ASSERT_EQ(expected, HaveWorld() ? 6 : 2);
  const std::string profile = (d / "profile").string();
  const std::string cmd = "timeout 90 chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
                          "--disable-background-networking --disable-component-update --disable-sync --user-data-dir=" +
                          profile + " --dump-dom file://" + (d / "report.html").string() + " > " + (d / "dom.html").string() +
                          " 2> " + (d / "chromium.log").string();
  ASSERT_EQ(Shell(cmd), 0) << ReadText(d / "chromium.log");
  const std::string dom = ReadText(d / "dom.html");
  ASSERT_NE(dom.find("id=\"summary\""), std::string::npos) << "the summary table did not render";
  // Every figure holds an SVG with drawn paths, as laid out by the browser's DOM.
  int figures = 0;
  const std::string open = "<figure class=\"plot\"";
  for (auto at = dom.find(open); at != std::string::npos; at = dom.find(open, at + 1)) {
    ++figures;
    const auto end = dom.find("</figure>", at);
    ASSERT_NE(end, std::string::npos);
    const std::string body = dom.substr(at, end - at);
    EXPECT_NE(body.find("<svg"), std::string::npos) << "figure " << figures << " has no SVG";
    EXPECT_NE(body.find("<path"), std::string::npos) << "figure " << figures << " draws nothing";
  }
  EXPECT_EQ(figures, expected);
}

TEST(Report, ScreenshotIsNotBlank) {
  if (!HaveChromium()) GTEST_SKIP() << "chromium is not installed (Debian package chromium)";
  const fs::path d = FreshDir("screenshot");
  RunSmall(d);
  const std::string cmd = "cd " + d.string() + " && timeout 90 chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
                          "--disable-background-networking --disable-component-update --disable-sync --user-data-dir=" +
                          (d / "profile").string() + " --window-size=1200,3000 --screenshot=" + (d / "shot.png").string() +
                          " file://" + (d / "report.html").string() + " > /dev/null 2>&1";
  ASSERT_EQ(Shell(cmd), 0);
  ASSERT_TRUE(fs::exists(d / "shot.png"));
  // A rendered page full of plots compresses far less than a blank one.
  EXPECT_GT(fs::file_size(d / "shot.png"), 50000u);
}

}  // namespace
}  // namespace gaitgen::robustness
