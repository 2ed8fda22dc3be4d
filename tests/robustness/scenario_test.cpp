#include "gaitgen/robustness/scenario.hpp"

#include <gtest/gtest.h>

#include <string>

namespace gaitgen::robustness {
namespace {

const char* kGood = R"(suite: t
defaults:
  seeds: [3, 5]
scenarios:
  - name: vdp
    cpg: vdp
    gait: wave
    duration: 100
    set: {zeta: 3}
    events:
      - {at: 20, set: {zeta: 1}}
      - {at: 40, kick: [0.1, -0.2]}
      - {at: 60, noise: {sigma: 0.05}}
  - name: mats
    cpg: matsuoka
    seeds: {first: 10, count: 4}
    duration: 50
    tolerances: {hold_periods: 3}
    events:
      - {at: 10, switch_cpg: coupled-matsuoka}
      - {at: 20, set: {coupling: 0.2}}
      - {at: 30, scale: {tau1: 0.5}}
      - {at: 40, gait: transition, label: to transition}
)";

TEST(ParseSuite, ReadsScenariosDefaultsAndEvents) {
  const Suite s = ParseSuite(kGood, "good.yaml");
  ASSERT_EQ(s.scenarios.size(), 2u);
  const Scenario& v = s.scenarios[0];
  EXPECT_EQ(v.cpg, CpgKind::kVanDerPol);
  EXPECT_EQ(v.gait, Gait::kWave);
  EXPECT_EQ(v.seeds, (std::vector<std::uint64_t>{3, 5}));
  ASSERT_EQ(v.events.size(), 3u);
  EXPECT_EQ(v.events[0].kind, EventKind::kSetParameter);
  EXPECT_EQ(v.events[0].parameters[0].first, "zeta");
  EXPECT_DOUBLE_EQ(v.events[0].parameters[0].second, 1.0);
  EXPECT_EQ(v.events[0].line, 11);
  EXPECT_EQ(v.events[1].kind, EventKind::kKick);
  EXPECT_DOUBLE_EQ(v.events[1].kick[1], -0.2);
  EXPECT_DOUBLE_EQ(v.events[2].sigma, 0.05);
  const Scenario& m = s.scenarios[1];
  EXPECT_EQ(m.seeds, (std::vector<std::uint64_t>{10, 11, 12, 13}));
  EXPECT_EQ(m.tolerances.hold_periods, 3);
  // After the switch, network parameter names are valid.
  EXPECT_EQ(m.events[0].cpg, CpgKind::kCoupledMatsuoka);
  EXPECT_EQ(m.events[1].parameters[0].first, "coupling");
  EXPECT_EQ(m.events[3].gait, Gait::kTransition);
  EXPECT_EQ(m.events[3].label, "to transition");
}

/// Parses `text` and returns the error message ("" if it parsed).
std::string ErrorOf(const std::string& text) {
  try {
    ParseSuite(text, "bad.yaml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

struct BadCase {
  const char* name;
  const char* text;
  const char* expected;  // substring of the message, which always starts with "bad.yaml:LINE:"
};

class BadSuite : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadSuite, ErrorNamesFileLineAndField) {
  const std::string msg = ErrorOf(GetParam().text);
  ASSERT_FALSE(msg.empty()) << "parsed without error";
  EXPECT_NE(msg.find(GetParam().expected), std::string::npos) << msg;
  EXPECT_EQ(msg.rfind("bad.yaml:", 0), 0u) << msg;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadSuite,
    ::testing::Values(
        BadCase{"syntax", "suite: x\nscenarios: [\n", "bad.yaml:3:"},
        BadCase{"unknown_event", "suite: x\nscenarios:\n  - name: a\n    cpg: vdp\n    events:\n      - {at: 5, explode: 1}\n",
                "bad.yaml:6: scenarios[0](a).events[0].explode: unknown field"},
        BadCase{"unknown_parameter", "suite: x\nscenarios:\n  - name: a\n    cpg: vdp\n    events:\n      - {at: 5, set: {tau1: 1}}\n",
                "bad.yaml:6: scenarios[0](a).events[0].set.tau1: unknown parameter 'tau1' for the vdp CPG"},
        BadCase{"time_outside", "suite: x\nscenarios:\n  - name: a\n    cpg: vdp\n    duration: 100\n    events:\n      - {at: 700, set: {zeta: 1}}\n",
                "bad.yaml:7: scenarios[0](a).events[0].at: 700 is outside the run"},
        BadCase{"negative_duration", "suite: x\nscenarios:\n  - name: a\n    cpg: vdp\n    duration: -5\n",
                "bad.yaml:5: scenarios[0](a).duration: expected a number > 0, got -5"},
        BadCase{"not_a_number", "suite: x\nscenarios:\n  - name: a\n    cpg: vdp\n    duration: long\n",
                "bad.yaml:5: scenarios[0](a).duration: expected a finite number, got 'long'"},
        BadCase{"unknown_cpg", "suite: x\nscenarios:\n  - name: a\n    cpg: hopf\n", "bad.yaml:4: scenarios[0](a).cpg: unknown CPG 'hopf'"},
        BadCase{"bad_switch", "suite: x\nscenarios:\n  - name: a\n    cpg: vdp\n    events:\n      - {at: 5, switch_cpg: matsuoka}\n",
                "cannot switch vdp to matsuoka"},
        BadCase{"world_event_alone", "suite: x\nscenarios:\n  - name: a\n    cpg: matsuoka\n    events:\n      - {at: 5, friction: 0.2}\n",
                "bad.yaml:6: scenarios[0](a).events[0].friction: is a world event"},
        BadCase{"two_actions", "suite: x\nscenarios:\n  - name: a\n    cpg: matsuoka\n    events:\n      - {at: 5, gait: wave, kick: [1]}\n",
                "expected exactly one action"},
        BadCase{"out_of_order", "suite: x\nscenarios:\n  - name: a\n    cpg: matsuoka\n    events:\n      - {at: 50, gait: wave}\n      - {at: 10, gait: tripod}\n",
                "bad.yaml:7: scenarios[0](a).events[1].at: 10 is before the previous event"},
        BadCase{"missing_scenarios", "suite: x\n", "scenarios: expected a non-empty list"},
        BadCase{"unknown_top_level", "suite: x\nscenarioz: []\n", "bad.yaml:2: scenarioz: unknown field"},
        BadCase{"duplicate_name", "suite: x\nscenarios:\n  - {name: a, cpg: vdp}\n  - {name: a, cpg: vdp}\n", "bad.yaml:4: scenarios[1].name: 'a' is used twice"},
        BadCase{"negative_seed", "suite: x\nscenarios:\n  - {name: a, cpg: vdp, seeds: [-1]}\n", "seeds[0]: expected a seed"},
        BadCase{"kick_too_long", "suite: x\nscenarios:\n  - name: a\n    cpg: vdp\n    events:\n      - {at: 5, kick: [1, 2, 3]}\n",
                "expected 1 to 2 numbers"},
        BadCase{"zero_tau_scale", "suite: x\nscenarios:\n  - name: a\n    cpg: matsuoka\n    events:\n      - {at: 5, scale: {tau1: 0}}\n",
                "scale.tau1: expected a number > 0, got 0"},
        BadCase{"duplicate_key", "suite: x\nscenarios:\n  - name: a\n    cpg: vdp\n    cpg: matsuoka\n",
                "bad.yaml:5: scenarios[0].cpg: given twice"},
        BadCase{"not_a_mapping", "- 1\n- 2\n", "(top level): expected a mapping"}),
    [](const ::testing::TestParamInfo<BadCase>& param_info) { return std::string(param_info.param.name); });

TEST(LoadSuite, MissingFileNamesThePath) {
  try {
    LoadSuite("/nonexistent/suite.yaml");
    FAIL() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/suite.yaml: cannot open"), std::string::npos) << e.what();
  }
}

TEST(LoadSuite, ShippedSuitesParse) {
  for (const char* name : {"default.yaml", "nightly.yaml"}) {
    const Suite s = LoadSuite(std::string(GAITGEN_SOURCE_DIR) + "/robustness/suites/" + name);
    EXPECT_FALSE(s.scenarios.empty()) << name;
  }
}

}  // namespace
}  // namespace gaitgen::robustness
