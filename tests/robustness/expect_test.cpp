// `expect: fail` marks and the `compare:` mapping of a suite file: parsed, and rejected with
// FILE:LINE: FIELD: problem when malformed.
#include <gtest/gtest.h>

#include "gaitgen/robustness/scenario.hpp"
#include "suite_error.hpp"

namespace gaitgen::robustness {
namespace {

const char* kMarked = R"(suite: x
compare: {alpha: 0.05, fraction_drop: 0.2, periods_increase_pct: 50, periods_increase: 3}
defaults:
  cpg: vdp
  thresholds: {min_converged_fraction: 0.5, max_reconvergence_periods: 50}
scenarios:
  - name: a
    thresholds: {min_reconverged_fraction: 0.9, max_diverged_fraction: 0.1, expect: fail, reason: "starts end twisted"}
    events:
      - {at: 5, set: {zeta: 1}, expect: fail, reason: "4 of 20 re-converge"}
      - {at: 7, set: {zeta: 3}, expect: pass}
  - name: b
)";

TEST(Expect, MarksAndThresholdsAreParsed) {
  const Suite s = ParseSuite(kMarked, "x.yaml");
  const Scenario& a = s.scenarios[0];
  EXPECT_TRUE(a.thresholds.convergence.fail);
  EXPECT_EQ(a.thresholds.convergence.reason, "starts end twisted");
  EXPECT_TRUE(a.events[0].expect.fail);
  EXPECT_EQ(a.events[0].expect.reason, "4 of 20 re-converge");
  EXPECT_FALSE(a.events[1].expect.fail);
  // Thresholds merge key by key: the defaults' two, the scenario's two.
  EXPECT_EQ(a.thresholds.min_converged_fraction, 0.5);
  EXPECT_EQ(a.thresholds.max_reconvergence_periods, 50.0);
  EXPECT_EQ(a.thresholds.min_reconverged_fraction, 0.9);
  EXPECT_EQ(a.thresholds.max_diverged_fraction, 0.1);
  // b has no marks and the defaults' thresholds.
  EXPECT_FALSE(s.scenarios[1].thresholds.convergence.fail);
  EXPECT_EQ(s.scenarios[1].thresholds.min_converged_fraction, 0.5);
  EXPECT_EQ(s.scenarios[1].thresholds.max_diverged_fraction, 0.0);
  EXPECT_EQ(s.compare.alpha, 0.05);
  EXPECT_EQ(s.compare.fraction_drop, 0.2);
  EXPECT_EQ(s.compare.periods_increase, 3.0);
  EXPECT_EQ(s.compare.distance_increase_m, CompareThresholds{}.distance_increase_m);
  EXPECT_EQ(ParseCompareThresholds(kMarked, "x.yaml").periods_increase_pct, 50.0);
  EXPECT_EQ(ParseCompareThresholds("suite: y\n", "y.yaml").alpha, CompareThresholds{}.alpha);
}

using testing::SuiteErrorOf;

struct Case {
  const char* name;
  const char* text;
  const char* message;  // the whole message
};

class BadExpect : public ::testing::TestWithParam<Case> {};

TEST_P(BadExpect, NamesFileLineAndField) { EXPECT_EQ(SuiteErrorOf(GetParam().text), GetParam().message); }

INSTANTIATE_TEST_SUITE_P(
    Cases, BadExpect,
    ::testing::Values(
        Case{"no_reason",
             "suite: x\nscenarios:\n  - name: a\n    cpg: vdp\n    events:\n      - {at: 5, set: {zeta: 1}, expect: fail}\n",
             "bad.yaml:6: scenarios[0](a).events[0].reason: missing: 'expect: fail' needs a reason (why it fails, with the "
             "measured figure)"},
        Case{"bad_value", "suite: x\nscenarios:\n  - name: a\n    cpg: vdp\n    thresholds: {expect: flaky, reason: r}\n",
             "bad.yaml:5: scenarios[0](a).thresholds.expect: expected pass or fail, got 'flaky'"},
        Case{
            "reason_alone",
            "suite: x\nscenarios:\n  - name: a\n    cpg: vdp\n    events:\n      - {at: 5, set: {zeta: 1}, reason: r}\n",
            "bad.yaml:6: scenarios[0](a).events[0].reason: given without 'expect: fail' (a reason explains an expected failure)"},
        Case{"empty_reason", "suite: x\nscenarios:\n  - name: a\n    cpg: vdp\n    thresholds: {expect: fail, reason: \" \"}\n",
             "bad.yaml:5: scenarios[0](a).thresholds.reason: is empty (say why the check is expected to fail, with the measured "
             "figure)"},
        Case{"in_defaults",
             "suite: x\ndefaults:\n  thresholds: {expect: fail, reason: r}\nscenarios:\n  - name: a\n    cpg: vdp\n",
             "bad.yaml:3: defaults.thresholds.expect: an expected failure belongs to one scenario's thresholds, not to the "
             "defaults"},
        Case{"diverged_fraction", "suite: x\nscenarios:\n  - name: a\n    cpg: vdp\n    thresholds: {max_diverged_fraction: 2}\n",
             "bad.yaml:5: scenarios[0](a).thresholds.max_diverged_fraction: expected a fraction in [0, 1], got 2"},
        Case{"compare_alpha", "suite: x\ncompare: {alpha: 0}\nscenarios:\n  - name: a\n    cpg: vdp\n",
             "bad.yaml:2: compare.alpha: expected a level in (0, 1), got 0"},
        Case{"compare_key", "suite: x\ncompare: {beta: 1}\nscenarios:\n  - name: a\n    cpg: vdp\n",
             "bad.yaml:2: compare.beta: unknown field (expected one of: alpha, fraction_drop, periods_increase_pct, "
             "periods_increase, "
             "distance_increase_pct, distance_increase_m, cycles_increase_pct, cycles_increase)"}),
    [](const ::testing::TestParamInfo<Case>& p) { return std::string(p.param.name); });

}  // namespace
}  // namespace gaitgen::robustness
