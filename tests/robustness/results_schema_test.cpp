#include "gaitgen/robustness/results_schema.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <functional>
#include <limits>
#include <string>

#include "gaitgen/robustness/compare.hpp"
#include "gaitgen/robustness/report.hpp"
#include "gaitgen/robustness/scenario.hpp"
#include "gaitgen/robustness/suite_runner.hpp"
#include "test_util.hpp"

namespace gaitgen::robustness {
namespace {

using namespace gaitgen::robustness::testing;

/// A real results document (controller-only, one traced run with an event), made once.
const io::Json& Real() {
  static const io::Json j = [] {
    RunnerOptions o;
    o.out = FreshDir("schema-real");
    return RunSuite(
        ParseSuite(
            "suite: s\nscenarios:\n  - {name: a, cpg: vdp, duration: 60, seeds: [1, 2], events: [{at: 30, set: {zeta: 1}}]}\n",
            "s.yaml"),
        o);
  }();
  return j;
}

std::string ErrorOf(const io::Json& j) {
  try {
    ValidateResults(j, "r.json");
  } catch (const ResultsError& e) {
    return e.what();
  }
  return "";
}

TEST(ValidateResults, AcceptsWhatRunSuiteWrites) { EXPECT_EQ(ErrorOf(Real()), ""); }

/// compare reads a results file through the same checks as merge (review: runs copied ten times
/// were compared as n = 20 and read as a significant change); a baseline, which has no
/// `execution` record, is still read.
TEST(ValidateResults, CompareReadsThroughTheSameChecks) {
  const fs::path d = FreshDir("schema-compare");
  io::Json copied = Real();
  io::Json runs = io::Json::array();
  for (int k = 0; k < 10; ++k)
    for (const io::Json& r : Real()["runs"]) runs.push_back(r);
  copied["runs"] = runs;
  WriteText(d / "copied.json", copied.dump());
  try {
    ReadResults((d / "copied.json").string());
    ADD_FAILURE() << "copied runs accepted";
  } catch (const ResultsError& e) {
    EXPECT_NE(std::string(e.what()).find("copied.json: runs: 20 runs, more than total_runs = 2"), std::string::npos) << e.what();
  }
  WriteText(d / "baseline.json", ComparableResults(Real()).dump());
  EXPECT_NO_THROW(ReadResults((d / "baseline.json").string()));
  io::Json no_seed = ComparableResults(Real());
  no_seed["runs"][0]["seed"] = 7;
  WriteText(d / "seed.json", no_seed.dump());
  EXPECT_THROW(ReadResults((d / "seed.json").string()), ResultsError);
}

struct Tamper {
  const char* name;
  std::function<void(io::Json&)> edit;
  const char* expected;
};

class ValidateTampered : public ::testing::TestWithParam<Tamper> {};

TEST_P(ValidateTampered, NamesTheFileAndTheField) {
  io::Json j = Real();
  GetParam().edit(j);
  const std::string msg = ErrorOf(j);
  EXPECT_NE(msg.find(std::string("r.json: ") + GetParam().expected), std::string::npos) << msg;
}

INSTANTIATE_TEST_SUITE_P(
    Fields, ValidateTampered,
    ::testing::Values(
        Tamper{"not_an_object", [](io::Json& j) { j = io::Json::array(); }, "(top level): expected an object"},
        Tamper{"no_format", [](io::Json& j) { j.erase("format"); }, "format: missing"},
        Tamper{"runs_not_a_list", [](io::Json& j) { j["runs"] = "x"; }, "runs: expected a list"},
        Tamper{"index_out_of_range", [](io::Json& j) { j["runs"][0]["index"] = 99; },
               "runs[0].index: expected an integer in [0, 1]"},
        Tamper{"duplicate_index", [](io::Json& j) { j["runs"][1]["index"] = 0; }, "runs[1].index: run 0 is listed twice"},
        Tamper{"unknown_scenario", [](io::Json& j) { j["runs"][0]["scenario"] = "zz"; },
               "runs[0].scenario: 'zz' is not a scenario"},
        Tamper{"bad_status", [](io::Json& j) { j["runs"][0]["status"] = "great"; }, "runs[0].status: expected one of"},
        Tamper{"negative_seed", [](io::Json& j) { j["runs"][0]["seed"] = -1; }, "runs[0].seed: expected a seed"},
        Tamper{"seed_not_the_scenarios", [](io::Json& j) { j["runs"][0]["seed"] = 99; },
               "runs[0].seed: 99 is not one of the seeds of scenario 'a'"},
        Tamper{"scenario_seed_twice", [](io::Json& j) { j["runs"][1]["seed"] = 1; },
               "runs[1].seed: scenario 'a' with seed 1 is also runs[0]"},
        Tamper{"only_not_a_list", [](io::Json& j) { j["suite"]["only"] = 5; }, "suite.only: expected a list, got 5"},
        Tamper{"only_empty", [](io::Json& j) { j["suite"]["only"] = io::Json::array(); },
               "suite.only: expected at least one pattern"},
        Tamper{"only_empty_pattern", [](io::Json& j) { j["suite"]["only"] = {""}; },
               "suite.only[0]: expected a non-empty pattern"},
        Tamper{"total_runs_float", [](io::Json& j) { j["total_runs"] = 1e30; }, "total_runs: expected an integer, got 1e+30"},
        Tamper{"total_runs_huge", [](io::Json& j) { j["total_runs"] = std::numeric_limits<std::uint64_t>::max(); },
               "total_runs: expected an integer in [0, 10000000]"},
        Tamper{"events_count", [](io::Json& j) { j["runs"][0]["events"] = io::Json::array(); },
               "runs[0].events: 0 events, but scenario 'a' has 1"},
        Tamper{"icr_not_integer", [](io::Json& j) { j["runs"][0]["events"][0]["icr_reconverged"]["total"] = 1.5; },
               "runs[0].events[0].icr_reconverged.total: expected an integer"},
        Tamper{"window_end_null", [](io::Json& j) { j["runs"][0]["events"][0]["window_end"] = nullptr; },
               "runs[0].events[0].window_end: expected a number"},
        Tamper{"scenario_name_path", [](io::Json& j) { j["suite"]["scenarios"][0]["name"] = "../x"; },
               "suite.scenarios[0].name: expected letters"},
        Tamper{"cpg_html", [](io::Json& j) { j["suite"]["scenarios"][0]["cpg"] = "<script>"; },
               "suite.scenarios[0].cpg: expected one of"},
        Tamper{"time_unit_newline", [](io::Json& j) { j["suite"]["scenarios"][0]["time_unit"] = "s\nsystem 'id'"; },
               "suite.scenarios[0].time_unit: expected one of 'CPG time units'"},
        Tamper{"threshold_above_one", [](io::Json& j) { j["suite"]["scenarios"][0]["thresholds"]["min_converged_fraction"] = 2; },
               "suite.scenarios[0].thresholds.min_converged_fraction: expected a number in [0, 1]"},
        Tamper{"label_not_string", [](io::Json& j) { j["suite"]["scenarios"][0]["events"][0]["label"] = 3; },
               "suite.scenarios[0].events[0].label: expected a string"},
        Tamper{"shard_count_zero", [](io::Json& j) { j["execution"]["shards"][0]["count"] = 0; },
               "execution.shards[0].count: expected an integer in [1"},
        Tamper{"wall_not_number", [](io::Json& j) { j["execution"]["wall_time_s"] = "fast"; },
               "execution.wall_time_s: expected a number"},
        Tamper{"trace_traversal", [](io::Json& j) { j["runs"][0]["trace"] = "../../etc/passwd"; }, "runs[0].trace: "},
        Tamper{"trace_absolute", [](io::Json& j) { j["runs"][0]["trace"] = "/etc/passwd"; }, "runs[0].trace: "},
        // Leg loss (typed when present; results written before them have none).
        Tamper{"adapt_unknown", [](io::Json& j) { j["suite"]["scenarios"][0]["adapt"] = "sometimes"; },
               "suite.scenarios[0].adapt: expected one of"},
        Tamper{"cycles_lost_huge", [](io::Json& j) { j["runs"][0]["events"][0]["cycles_lost"] = 1e300; },
               "runs[0].events[0].cycles_lost: expected a number in [-1000000, 1000000] or null, got 1e+300"},
        Tamper{"cycles_lost_max", [](io::Json& j) { j["suite"]["scenarios"][0]["events"][0]["cycles_lost"] = {{"max", -2}}; },
               "suite.scenarios[0].events[0].cycles_lost.max: expected a number in [0, 1000]"},
        Tamper{"speed_target_cycles",
               [](io::Json& j) { j["suite"]["scenarios"][0]["events"][0]["speed_target"] = {{"fraction", 0.6}, {"cycles", 0}}; },
               "suite.scenarios[0].events[0].speed_target.cycles: expected an integer in [1, 1000]"},
        Tamper{
            "speed_target_fraction",
            [](io::Json& j) { j["suite"]["scenarios"][0]["events"][0]["speed_target"] = {{"fraction", "fast"}, {"cycles", 5}}; },
            "suite.scenarios[0].events[0].speed_target.fraction: expected a number"},
        Tamper{"speed_fraction_text", [](io::Json& j) { j["runs"][0]["events"][0]["speed_fraction"] = "most"; },
               "runs[0].events[0].speed_fraction: expected a number"},
        Tamper{"load_mask_range", [](io::Json& j) { j["runs"][0]["events"][0]["load_mask_after"] = 64; },
               "runs[0].events[0].load_mask_after: expected an integer in [0, 63]"}),
    [](const ::testing::TestParamInfo<Tamper>& i) { return std::string(i.param.name); });

/// A real results document of a scenario run for two variants.
const io::Json& RealVariants() {
  static const io::Json j = [] {
    RunnerOptions o;
    o.out = FreshDir("schema-variants");
    return RunSuite(ParseSuite("suite: s\nscenarios:\n  - {name: a, cpg: vdp, duration: 60, seeds: [1], traced_seeds: 0, "
                               "variants: [plain, reference], events: [{at: 30, set: {zeta: 1}}]}\n",
                               "s.yaml"),
                    o);
  }();
  return j;
}

// A variant brings its own configuration: its scenario record has no preset (null), where a
// scenario without variants names the preset it ran.
TEST(ResultsSchema, AVariantsScenarioHasNoPresetAndAPlainScenarioNamesItsOwn) {
  const io::Json& j = RealVariants();
  ASSERT_EQ(j["suite"]["scenarios"].size(), 2u);
  for (const io::Json& s : j["suite"]["scenarios"]) {
    EXPECT_TRUE(s["preset"].is_null()) << s["name"];
    EXPECT_FALSE(s["variant"].is_null()) << s["name"];
  }
  RunnerOptions o;
  o.out = FreshDir("schema-preset");
  const io::Json k = RunSuite(
      ParseSuite("suite: s\nscenarios:\n  - {name: a, cpg: vdp, duration: 20, seeds: [1], traced_seeds: 0}\n  - {name: b, "
                 "cpg: vdp, preset: plain, duration: 20, seeds: [1], traced_seeds: 0}\n",
                 "s.yaml"),
      o);
  EXPECT_EQ(k["suite"]["scenarios"][0]["preset"], "robust");
  EXPECT_EQ(k["suite"]["scenarios"][1]["preset"], "plain");
  EXPECT_EQ(ErrorOf(k), "");
}

class ValidateTamperedVariants : public ::testing::TestWithParam<Tamper> {};

TEST_P(ValidateTamperedVariants, NamesTheFileAndTheField) {
  io::Json j = RealVariants();
  ASSERT_EQ(ErrorOf(j), "");
  GetParam().edit(j);
  const std::string msg = ErrorOf(j);
  EXPECT_NE(msg.find(std::string("r.json: ") + GetParam().expected), std::string::npos) << msg;
}

INSTANTIATE_TEST_SUITE_P(
    Variants, ValidateTamperedVariants,
    ::testing::Values(Tamper{"variant_not_an_object", [](io::Json& j) { j["suite"]["scenarios"][1]["variant"] = "reference"; },
                             "suite.scenarios[1].variant: expected an object"},
                      Tamper{"variant_name_path", [](io::Json& j) { j["suite"]["scenarios"][1]["variant"]["name"] = "../x"; },
                             "suite.scenarios[1].variant.name: expected letters"},
                      Tamper{"group_does_not_match", [](io::Json& j) { j["suite"]["scenarios"][1]["variant"]["group"] = "b"; },
                             "suite.scenarios[1].variant: scenario 'a.reference' is not named GROUP.VARIANT for group 'b'"},
                      Tamper{"unknown_method", [](io::Json& j) { j["suite"]["scenarios"][1]["variant"]["method"] = "magic"; },
                             "suite.scenarios[1].variant.method: expected one of 'self-organizing', 'hand-set'"},
                      Tamper{"told_not_bool", [](io::Json& j) { j["suite"]["scenarios"][0]["variant"]["told_of_events"] = 1; },
                             "suite.scenarios[0].variant.told_of_events: expected true or false"},
                      Tamper{"description_missing",
                             [](io::Json& j) { j["suite"]["scenarios"][0]["variant"].erase("description"); },
                             "suite.scenarios[0].variant.description: missing"}),
    [](const ::testing::TestParamInfo<Tamper>& i) { return std::string(i.param.name); });

TEST(ValidateResults, AVariantsDocumentCanBeReportedWithoutAnyException) {
  EXPECT_EQ(RealVariants()["suite"]["scenarios"][1]["name"], "a.reference");
  EXPECT_NO_THROW(SummaryMarkdown(RealVariants()));
}

TEST(ValidateTraceName, OnlyPlainNamesInsideTraces) {
  for (const char* ok : {"", "traces/a-seed1.csv", "traces/x y.csv"}) EXPECT_NO_THROW(ValidateTraceName(ok, "f", "t")) << ok;
  for (const char* bad :
       {"a.csv", "traces/", "traces/..", "traces/.", "traces/a/b.csv", "/traces/a.csv", "traces/a\nb", "./traces/a.csv"})
    EXPECT_THROW(ValidateTraceName(bad, "f", "t"), ResultsError) << bad;
}

TEST(ValidateResults, AValidDocumentCanBeReportedWithoutAnyException) {
  // Null measures where a run diverged or never re-converged are part of the schema.
  io::Json j = Real();
  for (const char* k :
       {"reconvergence_time", "reconvergence_periods", "reconvergence_s", "distance_before_m", "distance_after_m"})
    j["runs"][0]["events"][0][k] = nullptr;
  ASSERT_EQ(ErrorOf(j), "");
  EXPECT_NO_THROW(SummaryMarkdown(j));
  EXPECT_NO_THROW(ExpectedPlotCount(j));
}

TEST(ReadResultsFolder, RefusesALinkedTracesFolder) {
  const fs::path d = FreshDir("schema-linked");
  RunnerOptions o;
  o.out = d / "o";
  RunSuite(ParseSuite("suite: s\nscenarios:\n  - {name: a, cpg: vdp, duration: 30, seeds: [1]}\n", "s.yaml"), o);
  EXPECT_NO_THROW(ReadResultsFolder(d / "o"));
  fs::rename(d / "o" / "traces", d / "elsewhere");
  fs::create_directory_symlink(d / "elsewhere", d / "o" / "traces");
  try {
    ReadResultsFolder(d / "o");
    FAIL() << "a linked traces/ was accepted";
  } catch (const ResultsError& e) {
    EXPECT_NE(std::string(e.what()).find("is not a folder (a link is refused)"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace gaitgen::robustness
