#include "gaitgen/robustness/report.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "gaitgen/robustness/checks.hpp"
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
  // The suite's wall time and runs per second, in the header of both reports.
  EXPECT_NE(md.find(WallTimeText(j)), std::string::npos) << md.substr(0, 400);
  EXPECT_NE(ReadText(d / "report.html").find(WallTimeText(j)), std::string::npos);
  if (!HaveWorld()) return;
  // The world events table ends with the cycles lost against the target walk (for a push, the
  // control) and the falls: the run's own figure, as results.json has it.
  const auto world = md.find("## World events against the paired control run");
  ASSERT_NE(world, std::string::npos) << md;
  EXPECT_NE(md.find("| Cycles lost vs target walk | Falls |", world), std::string::npos);
  for (const io::Json& r : j["runs"])
    if (r["scenario"] == "walk") {
      const double lost = r["events"][0]["cycles_lost"].get<double>();
      const auto row = md.find("| walk |", world);
      ASSERT_NE(row, std::string::npos);
      const std::string line = md.substr(row, md.find('\n', row) - row);
      EXPECT_NE(line.find(fmt::format("| {:.3g} | 0 |", lost)), std::string::npos)
          << line << " " << lost;  // 3 digits, as the report
    }
}

TEST(Report, WallTimeGivesRunsPerSecond) {
  io::Json r = {{"runs", io::Json::array({1, 2, 3, 4, 5})},
                {"execution", {{"jobs", 2}, {"wall_time_s", 10.0}, {"shards", io::Json::array({{{"index", 0}, {"count", 1}}})}}}};
  EXPECT_EQ(WallTimeText(r), "Wall time 10.0 s for 5 runs with 2 jobs: 0.50 runs per second.");
  r["execution"]["wall_time_s"] = 0.4;
  EXPECT_EQ(WallTimeText(r), "Wall time 0.4 s for 5 runs with 2 jobs: 12.5 runs per second.");
  // Merged shards: the wall times were added up, so the rate is per second of shard time.
  r["execution"]["shards"].push_back({{"index", 1}, {"count", 2}});
  r["execution"]["wall_time_s"] = 20.0;
  EXPECT_EQ(WallTimeText(r), "Wall time 20.0 s for 5 runs, summed over 2 shards: 0.25 runs per second of shard time.");
}

TEST(Report, HtmlIsSelfContained) {
  const fs::path d = FreshDir("selfcontained");
  RunSmall(d);
  const std::string html = ReadText(d / "report.html");
  // Scripts only inline (the 3D replay of the world run): three.js, the player and JSON data.
  std::size_t opened = 0, closed = 0;
  for (auto at = html.find("<script"); at != std::string::npos; at = html.find("<script", at + 1)) {
    ++opened;
    EXPECT_TRUE(html.compare(at, 8, "<script>") == 0 || html.compare(at, 37, "<script type=\"application/json\" class") == 0 ||
                html.compare(at, 34, "<script type=\"application/json\" id") == 0)
        << html.substr(at, 60);
  }
  for (auto at = html.find("</script"); at != std::string::npos; at = html.find("</script", at + 1)) ++closed;
  EXPECT_EQ(opened, closed);
  EXPECT_EQ(opened, HaveWorld() ? 4u : 0u);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);
  EXPECT_EQ(html.find("href=\"http"), std::string::npos);
  EXPECT_EQ(html.find("url(http"), std::string::npos);
  EXPECT_EQ(html.find("plot not made"), std::string::npos);
}

TEST(Report, RendersInHeadlessChromiumWithEveryPlot) {
  if (!HaveChromium()) GTEST_SKIP() << "chromium is not installed (Debian package chromium)";
  const fs::path d = FreshDir("chromium");
  const io::Json j = RunSmall(d);
  const int expected = ExpectedPlotCount(j);
  // The traced run of 'generous': whole run + its event; the walk: whole run, event, gait diagram, path.
  ASSERT_EQ(expected, HaveWorld() ? 6 : 2);
  const std::vector<std::string> argv =
      HeadlessChromiumArgv(90, d / "profile", d / "report.html", {"--disable-gpu", "--disable-quic", "--dump-dom"});
  ASSERT_EQ(RunProgram(argv, {.stdout_path = d / "dom.html", .stderr_path = d / "chromium.log"}).exit_code, 0)
      << ReadText(d / "chromium.log");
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
  const std::vector<std::string> argv = HeadlessChromiumArgv(
      90, d / "profile", d / "report.html",
      {"--disable-gpu", "--disable-quic", "--window-size=1200,3000", "--screenshot=" + (d / "shot.png").string()});
  ASSERT_EQ(RunProgram(argv, {.cwd = d, .stderr_to_stdout = true}).exit_code, 0);
  ASSERT_TRUE(fs::exists(d / "shot.png"));
  // A rendered page full of plots compresses far less than a blank one.
  EXPECT_GT(fs::file_size(d / "shot.png"), 50000u);
}

// No shell, nothing injected: paths and values reach gnuplot as inert text.

TEST(ReportSafety, OutPathsWithQuotesCommandsSpacesAndNonAsciiMakeAValidReport) {
  const fs::path d = FreshDir("hostile-out");
  WriteText(d / "s.yaml",
            "suite: s\nscenarios:\n  - {name: a, cpg: matsuoka, duration: 60, thresholds: {min_converged_fraction: 0, "
            "min_reconverged_fraction: 0}, seeds: [1], events: [{at: 30, gait: wave}]}\n");
  for (const std::string out : {"x'$(touch PWNED)'x", "a b `touch PWNED` \"q\" é ü 日本", "x';system('touch PWNED');'"}) {
    // Passed as one argument, with no shell in between, from inside d (where PWNED would appear).
    ASSERT_EQ(RunGaitgenArgs({"robustness", "--quiet", "--suite", (d / "s.yaml").string(), "--out", out}, d, d / "log"), 0)
        << out << "\n"
        << ReadText(d / "log");
    EXPECT_FALSE(fs::exists(d / "PWNED")) << out;
    EXPECT_FALSE(fs::exists(d / out / "PWNED")) << out;
    const std::string html = ReadText(d / out / "report.html");
    EXPECT_EQ(html.find("plot not made"), std::string::npos) << out;
    std::size_t svgs = 0;
    for (auto at = html.find("<svg"); at != std::string::npos; at = html.find("<svg", at + 1)) ++svgs;
    EXPECT_EQ(svgs, 2u) << out;  // the whole run and its event
  }
}

TEST(ReportSafety, ATimeUnitWithACommandGivenToMergeRunsNothing) {
  const fs::path d = FreshDir("hostile-unit");
  WriteText(d / "s.yaml",
            "suite: s\nscenarios:\n  - {name: a, cpg: matsuoka, duration: 60, thresholds: {min_converged_fraction: 0, "
            "min_reconverged_fraction: 0}, seeds: [1, 2], events: [{at: 30, gait: wave}]}\n");
  for (int i = 0; i < 2; ++i)
    ASSERT_EQ(RunGaitgenArgs({"robustness", "--quiet", "--suite", (d / "s.yaml").string(), "--out", i == 0 ? "s0" : "s1",
                              "--shard", i == 0 ? "0/2" : "1/2"},
                             d, d / "log"),
              0);
  io::Json j = ReadJson(d / "s0" / "results.json");
  j["suite"]["scenarios"][0]["time_unit"] = "x)'\nsystem 'touch PWNED'\nprint '`touch PWNED`";
  WriteText(d / "s0" / "results.json", j.dump());
  EXPECT_EQ(RunGaitgenArgs({"robustness", "merge", "s0", "s1", "--out", "m"}, d, d / "log"), 2);
  EXPECT_NE(ReadText(d / "log").find("s0/results.json: suite.scenarios[0].time_unit"), std::string::npos) << ReadText(d / "log");
  EXPECT_FALSE(fs::exists(d / "PWNED"));
  EXPECT_FALSE(fs::exists(d / "m"));
}

TEST(ReportSafety, SummaryEscapesNamesLabelsAndReasons) {
  const fs::path d = FreshDir("md-escape");
  const char* suite = R"(suite: "x | y\n# z <b>bold</b> `code`"
scenarios:
  - name: a
    cpg: matsuoka
    duration: 40
    seeds: [1]
    events: [{at: 20, gait: wave, label: "l | m\n## heading [link](http://e) <img src=x>"}]
)";
  RunnerOptions o;
  o.out = d / "o";
  const io::Json j = RunSuite(ParseSuite(suite, "md.yaml"), o);
  const std::string md = SummaryMarkdown(j);
  EXPECT_EQ(md.find("<b>"), std::string::npos) << md;
  EXPECT_EQ(md.find("<img"), std::string::npos) << md;
  EXPECT_EQ(md.find("\n## heading"), std::string::npos) << md;
  EXPECT_EQ(md.find("\n# z"), std::string::npos) << md;
  EXPECT_EQ(md.find("[link]"), std::string::npos) << md;
  EXPECT_NE(md.find("l \\| m"), std::string::npos) << md;
  EXPECT_NE(md.find("\\`code\\`"), std::string::npos) << md;
  // The event's row still has as many cells as the table's header.
  const std::string row = EventRow(md, "a");
  ASSERT_FALSE(row.empty()) << md;
  const auto table = md.find("| Scenario | Event |");
  ASSERT_NE(table, std::string::npos) << md;
  const std::string header = md.substr(table, md.find('\n', table) - table);
  auto cells = [](const std::string& line) {
    int bars = 0;
    for (std::size_t i = 0; i < line.size(); ++i) bars += line[i] == '|' && (i == 0 || line[i - 1] != '\\') ? 1 : 0;
    return bars;
  };
  EXPECT_EQ(cells(row), cells(header)) << row;
}

}  // namespace
}  // namespace gaitgen::robustness

namespace gaitgen::robustness {
namespace {

using namespace gaitgen::robustness::testing;

/// A scenario run for three variants: the reference reaches the gait and keeps the zeta = 3 period
/// after zeta 3 -> 1 (re-converges in no run); told, it re-converges in every run.
io::Json RunVariants(const fs::path& out) {
  RunnerOptions o;
  o.out = out;
  o.jobs = 2;
  return RunSuite(ParseSuite(R"(suite: side
scenarios:
  - name: zeta
    cpg: vdp
    set: {zeta: 3}
    duration: 400
    seeds: [1, 2]
    traced_seeds: 0
    variants: [reference, robust, reference-told]
    events: [{at: 200, set: {zeta: 1}, label: "zeta 3 -> 1"}]
  - {name: plain, cpg: matsuoka, duration: 100, seeds: [1], traced_seeds: 0}
)",
                             "side.yaml"),
                  o);
}

/// The Markdown row of the side-by-side table for `check` of `variant`.
std::string SideRow(const std::string& md, const std::string& check, const std::string& variant) {
  const auto at = md.find("## Controller variants side by side");
  if (at == std::string::npos) return "";
  const std::string key = fmt::format("| zeta | {} | {} |", check, variant);
  const auto row = md.find(key, at);
  return row == std::string::npos ? "" : md.substr(row, md.find('\n', row) - row);
}

TEST(Report, VariantsSideBySidePerEventWithTheDifferenceFromTheDefaultRobust) {
  const fs::path out = FreshDir("report-variants");
  const io::Json results = RunVariants(out);
  const std::string md = SummaryMarkdown(results);
  const std::string base = SideRow(md, "event 1: zeta 3 -&gt; 1", "robust");
  const std::string reference = SideRow(md, "event 1: zeta 3 -&gt; 1", "reference");
  const std::string told = SideRow(md, "event 1: zeta 3 -&gt; 1", "reference-told");
  ASSERT_FALSE(base.empty()) << md;
  ASSERT_FALSE(reference.empty()) << md;
  ASSERT_FALSE(told.empty()) << md;
  // The default (robust) is the base even though the scenario lists it second.
  EXPECT_NE(base.find("(base)"), std::string::npos) << base;
  // The reference never re-converges; its verdict is the evaluation's (checks.cpp).
  EXPECT_NE(reference.find("| 0/2 (0%) |"), std::string::npos) << reference;
  EXPECT_NE(reference.find("| FAIL |"), std::string::npos) << reference;
  EXPECT_EQ(EvaluateChecks(results).Find("zeta.reference", ReconvergenceCheckName(0, "zeta 3 -> 1"))->outcome, Outcome::kFail);
  EXPECT_NE(told.find("| 2/2 (100%) |"), std::string::npos) << told;
  EXPECT_NE(told.find("| PASS |"), std::string::npos) << told;
  // From the start: the reference's periods against the default's, as a difference.
  const std::string start = SideRow(md, "from the start", "reference");
  EXPECT_NE(start.find("T median"), std::string::npos) << start;
  // A scenario without variants is not in the table.
  const auto section = md.find("## Controller variants side by side");
  const std::string table = md.substr(section, md.find("\n## ", section + 1) - section);
  EXPECT_EQ(table.find("| plain |"), std::string::npos) << table;
  const std::string html = ReportHtml(results, out);
  EXPECT_NE(html.find("<table id=\"variants\">"), std::string::npos);
  EXPECT_NE(html.find("<td>reference-told</td>"), std::string::npos);
}

}  // namespace
}  // namespace gaitgen::robustness
