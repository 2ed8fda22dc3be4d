#include "gaitgen/robustness/scenario.hpp"
#include "suite_error.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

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

using testing::SuiteErrorOf;

struct BadCase {
  const char* name;
  const char* text;
  const char* expected;  // substring of the message, which always starts with "bad.yaml:LINE:"
};

class BadSuite : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadSuite, ErrorNamesFileLineAndField) {
  const std::string msg = SuiteErrorOf(GetParam().text);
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
        BadCase{"unknown_parameter",
                "suite: x\nscenarios:\n  - name: a\n    cpg: vdp\n    events:\n      - {at: 5, set: {tau1: 1}}\n",
                "bad.yaml:6: scenarios[0](a).events[0].set.tau1: unknown parameter 'tau1' for the vdp CPG"},
        BadCase{"time_outside",
                "suite: x\nscenarios:\n  - name: a\n    cpg: vdp\n    duration: 100\n    events:\n      - {at: 700, set: {zeta: "
                "1}}\n",
                "bad.yaml:7: scenarios[0](a).events[0].at: 700 is outside the run"},
        BadCase{"negative_duration", "suite: x\nscenarios:\n  - name: a\n    cpg: vdp\n    duration: -5\n",
                "bad.yaml:5: scenarios[0](a).duration: expected a number > 0, got -5"},
        BadCase{"not_a_number", "suite: x\nscenarios:\n  - name: a\n    cpg: vdp\n    duration: long\n",
                "bad.yaml:5: scenarios[0](a).duration: expected a finite number, got 'long'"},
        BadCase{"unknown_cpg", "suite: x\nscenarios:\n  - name: a\n    cpg: hopf\n",
                "bad.yaml:4: scenarios[0](a).cpg: unknown CPG 'hopf'"},
        BadCase{"bad_switch",
                "suite: x\nscenarios:\n  - name: a\n    cpg: vdp\n    events:\n      - {at: 5, switch_cpg: matsuoka}\n",
                "cannot switch vdp to matsuoka"},
        BadCase{"world_event_alone",
                "suite: x\nscenarios:\n  - name: a\n    cpg: matsuoka\n    events:\n      - {at: 5, friction: 0.2}\n",
                "bad.yaml:6: scenarios[0](a).events[0].friction: is a world event"},
        BadCase{"two_actions",
                "suite: x\nscenarios:\n  - name: a\n    cpg: matsuoka\n    events:\n      - {at: 5, gait: wave, kick: [1]}\n",
                "expected exactly one action"},
        BadCase{"out_of_order",
                "suite: x\nscenarios:\n  - name: a\n    cpg: matsuoka\n    events:\n      - {at: 50, gait: wave}\n      - {at: "
                "10, gait: tripod}\n",
                "bad.yaml:7: scenarios[0](a).events[1].at: 10 is before the previous event"},
        BadCase{"missing_scenarios", "suite: x\n", "scenarios: expected a non-empty list"},
        BadCase{"unknown_top_level", "suite: x\nscenarioz: []\n", "bad.yaml:2: scenarioz: unknown field"},
        BadCase{"duplicate_name", "suite: x\nscenarios:\n  - {name: a, cpg: vdp}\n  - {name: a, cpg: vdp}\n",
                "bad.yaml:4: scenarios[1].name: 'a' is used twice"},
        BadCase{"negative_seed", "suite: x\nscenarios:\n  - {name: a, cpg: vdp, seeds: [-1]}\n", "seeds[0]: expected a seed"},
        BadCase{"kick_too_long",
                "suite: x\nscenarios:\n  - name: a\n    cpg: vdp\n    events:\n      - {at: 5, kick: [1, 2, 3]}\n",
                "expected 1 to 2 numbers"},
        BadCase{"zero_tau_scale",
                "suite: x\nscenarios:\n  - name: a\n    cpg: matsuoka\n    events:\n      - {at: 5, scale: {tau1: 0}}\n",
                "scale.tau1: expected a number > 0, got 0"},
        BadCase{"duplicate_key", "suite: x\nscenarios:\n  - name: a\n    cpg: vdp\n    cpg: matsuoka\n",
                "bad.yaml:5: scenarios[0].cpg: given twice"},
        BadCase{"not_a_mapping", "- 1\n- 2\n", "(top level): expected a mapping"}),
    [](const ::testing::TestParamInfo<BadCase>& param_info) { return std::string(param_info.param.name); });

// Numbers: seeds that are negative, padded or overflow, seed ranges that wrap, parameters outside
// the range table SetParameter and --set use, world event values and dt, all before anything runs.
INSTANTIATE_TEST_SUITE_P(
    Numbers, BadSuite,
    ::testing::Values(
        BadCase{"seed_padded_negative", "suite: x\nscenarios:\n  - {name: a, cpg: vdp, seeds: [\" -1\"]}\n",
                "bad.yaml:3: scenarios[0](a).seeds[0]: expected a seed (integer in [0, 18446744073709551615]), got ' -1'"},
        BadCase{"seed_overflow", "suite: x\nscenarios:\n  - {name: a, cpg: vdp, seeds: [18446744073709551616]}\n",
                "seeds[0]: expected a seed"},
        BadCase{"seed_first_negative", "suite: x\nscenarios:\n  - {name: a, cpg: vdp, seeds: {first: -1, count: 2}}\n",
                "seeds.first: expected a seed"},
        BadCase{"seed_range_wraps",
                "suite: x\nscenarios:\n  - {name: a, cpg: vdp, seeds: {first: 18446744073709551615, count: 2}}\n",
                "bad.yaml:3: scenarios[0](a).seeds: first 18446744073709551615 + count 2 runs past the largest seed"},
        BadCase{"zeta_zero", "suite: x\nscenarios:\n  - name: a\n    cpg: vdp\n    events:\n      - {at: 5, set: {zeta: 0}}\n",
                "bad.yaml:6: scenarios[0](a).events[0].set.zeta: 0 is out of range (expected zeta in (0, inf))"},
        BadCase{"tau1_negative", "suite: x\nscenarios:\n  - name: a\n    cpg: matsuoka\n    set: {tau1: -1}\n",
                "bad.yaml:5: scenarios[0](a).set.tau1: -1 is out of range (expected tau1 in (0, inf) time units)"},
        BadCase{"psi_zero", "suite: x\nscenarios:\n  - name: a\n    cpg: matsuoka\n    set: {psi: 0}\n",
                "set.psi: 0 is out of range (expected psi in (0, inf) 1/state^2)"},
        BadCase{"threshold_above_one",
                "suite: x\nscenarios:\n  - name: a\n    cpg: matsuoka\n    set: {trigger_threshold: 1.5}\n",
                "set.trigger_threshold: 1.5 is out of range (expected trigger_threshold in (0, 1))"},
        BadCase{
            "scale_leaves_range",
            "suite: x\nscenarios:\n  - name: a\n    cpg: matsuoka\n    events:\n      - {at: 5, scale: {pulse_threshold: 2}}\n",
            "bad.yaml:6: scenarios[0](a).events[0].scale.pulse_threshold: 0.9 × 2 = 1.8 is out of range (expected "
            "pulse_threshold in (0, 1))"},
        BadCase{"dt_above_duration", "suite: x\nscenarios:\n  - name: a\n    cpg: matsuoka\n    duration: 1\n    dt: 2\n",
                "bad.yaml:6: scenarios[0](a).dt: 2 is larger than the duration 1"},
        BadCase{"terrain_too_rough",
                "suite: x\nscenarios:\n  - name: a\n    cpg: matsuoka\n    mode: world\n    duration: 10\n    events:\n      - "
                "{at: 5, terrain: {roughness: 1000}}\n",
                "bad.yaml:8: scenarios[0](a).events[0].terrain.roughness: 1000 m is out of range (expected [0, 0.5] m)"},
        BadCase{"friction_absurd",
                "suite: x\nscenarios:\n  - name: a\n    cpg: matsuoka\n    mode: world\n    duration: 10\n    events:\n      - "
                "{at: 5, friction: 1e9}\n",
                "events[0].friction: 1000000000 is out of range"},
        BadCase{"push_longer_than_run",
                "suite: x\nscenarios:\n  - name: a\n    cpg: matsuoka\n    mode: world\n    duration: 10\n    events:\n      - "
                "{at: 5, push: {force: [1, 0, 0], duration: 50}}\n",
                "push.duration: 50 s is out of range"}),
    [](const ::testing::TestParamInfo<BadCase>& param_info) { return std::string(param_info.param.name); });

// Leg loss: adapt and the per-event targets, each message naming the field, the value and what
// was expected.
INSTANTIATE_TEST_SUITE_P(
    LegLoss, BadSuite,
    ::testing::Values(
        BadCase{"adapt_unknown", "suite: x\nscenarios:\n  - name: a\n    cpg: matsuoka\n    mode: world\n    adapt: sometimes\n",
                "bad.yaml:6: scenarios[0](a).adapt: unknown value 'sometimes' (expected off, told or detect)"},
        BadCase{"adapt_controller_only", "suite: x\nscenarios:\n  - name: a\n    cpg: matsuoka\n    adapt: told\n",
                "bad.yaml:5: scenarios[0](a).adapt: 'told' applies to world runs"},
        BadCase{"speed_fraction_zero",
                "suite: x\nscenarios:\n  - name: a\n    cpg: matsuoka\n    mode: world\n    duration: 10\n    events:\n"
                "      - {at: 5, disable_leg: 4, speed_target: {fraction: 0}}\n",
                "bad.yaml:8: scenarios[0](a).events[0].speed_target.fraction: expected a number > 0, got 0"},
        BadCase{"speed_cycles_zero",
                "suite: x\nscenarios:\n  - name: a\n    cpg: matsuoka\n    mode: world\n    duration: 10\n    events:\n"
                "      - {at: 5, disable_leg: 4, speed_target: {cycles: 0}}\n",
                "events[0].speed_target.cycles"},
        BadCase{"speed_target_unknown_key",
                "suite: x\nscenarios:\n  - name: a\n    cpg: matsuoka\n    mode: world\n    duration: 10\n    events:\n"
                "      - {at: 5, disable_leg: 4, speed_target: {fraktion: 0.6}}\n",
                "events[0].speed_target.fraktion: unknown field"},
        BadCase{"speed_target_fail_without_reason",
                "suite: x\nscenarios:\n  - name: a\n    cpg: matsuoka\n    mode: world\n    duration: 10\n    events:\n"
                "      - {at: 5, disable_leg: 4, speed_target: {expect: fail}}\n",
                "events[0].speed_target.reason: missing"},
        BadCase{"cycles_lost_controller_only",
                "suite: x\nscenarios:\n  - name: a\n    cpg: matsuoka\n    duration: 10\n    events:\n"
                "      - {at: 5, gait: wave, cycles_lost: {max: 1}}\n",
                "bad.yaml:7: scenarios[0](a).events[0].cycles_lost: is a world target; this scenario runs the controller "
                "alone (set mode: world)"},
        BadCase{"cycles_lost_negative",
                "suite: x\nscenarios:\n  - name: a\n    cpg: matsuoka\n    mode: world\n    duration: 10\n    events:\n"
                "      - {at: 5, gait: wave, cycles_lost: {max: -1}}\n",
                "bad.yaml:8: scenarios[0](a).events[0].cycles_lost.max: -1 is out of range (expected gait cycles of the "
                "target walk in [0, 1000])"},
        BadCase{"cycles_lost_unknown_key",
                "suite: x\nscenarios:\n  - name: a\n    cpg: matsuoka\n    mode: world\n    duration: 10\n    events:\n"
                "      - {at: 5, gait: wave, cycles_lost: {median: 1}}\n",
                "events[0].cycles_lost.median: unknown field"},
        BadCase{"cycles_lost_after_a_leg_loss",
                "suite: x\nscenarios:\n  - name: a\n    cpg: matsuoka\n    mode: world\n    duration: 10\n    events:\n"
                "      - {at: 3, disable_leg: 4}\n      - {at: 5, gait: wave, cycles_lost: {max: 1}}\n",
                "bad.yaml:9: scenarios[0](a).events[1].cycles_lost: is not defined at or after a disable_leg / enable_leg "
                "event (the target walk is a walk of the intact robot); judge a leg's loss with speed_target"},
        BadCase{"no_fall_controller_only",
                "suite: x\nscenarios:\n  - name: a\n    cpg: matsuoka\n    duration: 10\n    events:\n"
                "      - {at: 5, gait: wave, no_fall: true}\n",
                "events[0].no_fall: is a world target"},
        BadCase{"no_fall_not_bool",
                "suite: x\nscenarios:\n  - name: a\n    cpg: matsuoka\n    mode: world\n    duration: 10\n    events:\n"
                "      - {at: 5, disable_leg: 4, no_fall: maybe}\n",
                "events[0].no_fall: expected true or false, got 'maybe'"}),
    [](const ::testing::TestParamInfo<BadCase>& param_info) { return std::string(param_info.param.name); });

TEST(ParseSuite, ReadsAdaptAndTheLegLossTargets) {
  const Suite s = ParseSuite(R"(suite: t
defaults:
  adapt: detect
scenarios:
  - name: w
    cpg: matsuoka
    mode: world
    duration: 30
    events:
      - {at: 10, disable_leg: 4, speed_target: {fraction: 0.6, cycles: 5}, no_fall: true}
      - at: 20
        enable_leg: 4
        speed_target: {fraction: 0.9, cycles: 3, expect: fail, reason: measured 0.5}
        no_fall: {expect: fail, reason: measured 1 fall}
  - name: c
    cpg: matsuoka
    duration: 30
)",
                             "t.yaml");
  const Scenario& w = s.scenarios[0];
  EXPECT_EQ(w.adapt, "detect");
  EXPECT_EQ(s.scenarios[1].adapt, "off");  // the suite's default applies to world scenarios only
  ASSERT_EQ(w.events.size(), 2u);
  EXPECT_TRUE(w.events[0].speed_target.set);
  EXPECT_EQ(w.events[0].speed_target.fraction, 0.6);
  EXPECT_EQ(w.events[0].speed_target.cycles, 5);
  EXPECT_FALSE(w.events[0].speed_target.expect.fail);
  EXPECT_TRUE(w.events[0].no_fall.set);
  EXPECT_TRUE(w.events[1].speed_target.expect.fail);
  EXPECT_EQ(w.events[1].speed_target.expect.reason, "measured 0.5");
  EXPECT_TRUE(w.events[1].no_fall.expect.fail);
  EXPECT_FALSE(w.events[1].expect.fail);  // the re-convergence check keeps its own expectation
}

// `variants:` runs one scenario per controller variant; expected failures are per variant.
INSTANTIATE_TEST_SUITE_P(
    Variants, BadSuite,
    ::testing::Values(
        BadCase{"unknown_variant", "suite: x\nscenarios:\n  - name: a\n    cpg: vdp\n    variants: [plain, hopf]\n",
                "bad.yaml:5: scenarios[0](a).variants[1]: unknown controller variant 'hopf' (expected one of: paper, "},
        BadCase{"variant_twice", "suite: x\nscenarios:\n  - name: a\n    cpg: vdp\n    variants: [plain, plain]\n",
                "scenarios[0](a).variants[1]: 'plain' is listed twice"},
        BadCase{"variants_empty", "suite: x\nscenarios:\n  - name: a\n    cpg: vdp\n    variants: []\n",
                "scenarios[0](a).variants: expected a non-empty list of controller variants"},
        BadCase{"variants_not_a_list", "suite: x\nscenarios:\n  - name: a\n    cpg: vdp\n    variants: plain\n",
                "scenarios[0](a).variants: expected a non-empty list of controller variants (paper, "},
        BadCase{"variants_and_preset",
                "suite: x\nscenarios:\n  - name: a\n    cpg: vdp\n    preset: paper\n    variants: [plain]\n",
                "bad.yaml:5: scenarios[0](a).preset: cannot be combined with 'variants'"},
        BadCase{
            "hand_set_in_the_world",
            "suite: x\nscenarios:\n  - name: a\n    cpg: vdp\n    mode: world\n    duration: 10\n    variants: [plain, "
            "reference]\n",
            "bad.yaml:7: scenarios[0](a).variants: variant 'reference' is the hand-set reference, which runs controller-only"},
        BadCase{"mark_on_the_shared_event",
                "suite: x\nscenarios:\n  - name: a\n    cpg: vdp\n    variants: [paper, plain]\n    events:\n      - {at: 5, "
                "set: {zeta: 1}, expect: fail, reason: r}\n",
                "bad.yaml:7: scenarios[0](a).events[0].expect: with 'variants', mark an expected failure for one variant under "
                "variant_expect.VARIANT"},
        BadCase{
            "mark_on_the_shared_thresholds",
            "suite: x\nscenarios:\n  - name: a\n    cpg: vdp\n    variants: [paper]\n    thresholds: {expect: fail, reason: r}\n",
            "scenarios[0](a).thresholds.expect: with 'variants'"},
        BadCase{"expect_for_an_unlisted_variant",
                "suite: x\nscenarios:\n  - name: a\n    cpg: vdp\n    variants: [paper, plain]\n    variant_expect:\n      "
                "reference: {convergence: {expect: fail, reason: r}}\n",
                "bad.yaml:7: scenarios[0](a).variant_expect.reference: 'reference' is not one of this scenario's variants "
                "(expected one of: paper, plain)"},
        BadCase{"expect_without_variants", "suite: x\nscenarios:\n  - name: a\n    cpg: vdp\n    variant_expect: {paper: {}}\n",
                "scenarios[0](a).variant_expect: given without 'variants'"},
        BadCase{"expect_event_out_of_range",
                "suite: x\nscenarios:\n  - name: a\n    cpg: vdp\n    variants: [paper]\n    events:\n      - {at: 5, set: "
                "{zeta: 1}}\n    variant_expect:\n      paper: {events: {2: {expect: fail, reason: r}}}\n",
                "bad.yaml:9: scenarios[0](a).variant_expect.paper.events.2: expected an integer in [1, 1], got 2"},
        BadCase{"expect_without_reason",
                "suite: x\nscenarios:\n  - name: a\n    cpg: vdp\n    variants: [paper]\n    variant_expect:\n      paper: "
                "{convergence: {expect: fail}}\n",
                "scenarios[0](a).variant_expect.paper.convergence.reason: missing"},
        BadCase{"expect_unknown_check",
                "suite: x\nscenarios:\n  - name: a\n    cpg: vdp\n    variants: [paper]\n    variant_expect:\n      paper: "
                "{divergence: {expect: fail, reason: r}}\n",
                "scenarios[0](a).variant_expect.paper.divergence: unknown field (expected one of: convergence, events)"},
        BadCase{"shared_mark_on_a_target",
                "suite: x\nscenarios:\n  - name: a\n    cpg: vdp\n    mode: world\n    duration: 10\n    variants: [plain, "
                "robust]\n    events:\n      - {at: 5, set: {zeta: 1}, cycles_lost: {expect: fail, reason: r}}\n",
                "bad.yaml:9: scenarios[0](a).events[0].cycles_lost.expect: with 'variants', mark an expected failure for one "
                "variant under variant_expect.VARIANT"},
        BadCase{"mark_on_a_target_the_event_lacks",
                "suite: x\nscenarios:\n  - name: a\n    cpg: vdp\n    mode: world\n    duration: 10\n    variants: [plain, "
                "robust]\n    events:\n      - {at: 5, set: {zeta: 1}}\n    variant_expect:\n      plain: {events: {1: "
                "{cycles_lost: {expect: fail, reason: r}}}}\n",
                "bad.yaml:11: scenarios[0](a).variant_expect.plain.events.1.cycles_lost: event 1 has no cycles_lost target "
                "to mark"},
        BadCase{"expanded_name_clash",
                "suite: x\nscenarios:\n  - {name: a.paper, cpg: vdp}\n  - {name: a, cpg: vdp, variants: [paper]}\n",
                "bad.yaml:4: scenarios[1].variants: 'a.paper' (scenario 'a' with variant 'paper') is used twice"}),
    [](const ::testing::TestParamInfo<BadCase>& param_info) { return std::string(param_info.param.name); });

/// A world event's cycles-lost target, and a variant's mark on it alone: the re-convergence check
/// of that event keeps expecting a pass.
TEST(ParseSuite, CyclesLostTargetsAndTheirPerVariantMarks) {
  const Suite s = ParseSuite(R"(suite: x
scenarios:
  - name: switch
    cpg: matsuoka
    mode: world
    duration: 60
    variants: [plain, robust]
    events:
      - {at: 20, gait: wave, cycles_lost: {max: 1}, no_fall: true}
      - {at: 40, gait: tripod, cycles_lost: {max: 2.5}}
    variant_expect:
      plain:
        events: {1: {cycles_lost: {expect: fail, reason: "median 5.5 cycles lost"}}}
)",
                             "ok.yaml");
  ASSERT_EQ(s.scenarios.size(), 2u);
  const Event& marked = s.scenarios[0].events[0];
  EXPECT_TRUE(marked.cycles_lost.set);
  EXPECT_EQ(marked.cycles_lost.max, 1.0);
  EXPECT_TRUE(marked.cycles_lost.expect.fail);
  EXPECT_EQ(marked.cycles_lost.expect.reason, "median 5.5 cycles lost");
  EXPECT_FALSE(marked.expect.fail);
  EXPECT_FALSE(marked.no_fall.expect.fail);
  EXPECT_EQ(s.scenarios[0].events[1].cycles_lost.max, 2.5);
  EXPECT_FALSE(s.scenarios[1].events[0].cycles_lost.expect.fail);
  EXPECT_FALSE(s.scenarios[0].events[1].cycles_lost.expect.fail);
}

TEST(ParseSuite, AWorldScenariosCpgTimeMapHasTheWalkersBounds) {
  if (!HaveWorld()) GTEST_SKIP() << "the bounds are the walker's; a build without the world does not check them";
  try {
    ParseSuite("suite: x\nscenarios:\n  - {name: w, mode: world, cpg: matsuoka, duration: 10, cpg_time_per_second: 1e300}\n",
               "w.yaml");
    ADD_FAILURE() << "accepted cpg_time_per_second 1e300";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("cpg_time_per_second: 1e+300 is out of range (expected a world scenario's value in "
                                         "[0.01, 1000])"),
              std::string::npos)
        << e.what();
  }
  // A controller-only scenario only scales its reported seconds by it.
  EXPECT_NO_THROW(
      ParseSuite("suite: x\nscenarios:\n  - {name: c, cpg: matsuoka, duration: 10, cpg_time_per_second: 5000}\n", "c.yaml"));
}

/// The suite's random_cpg_state has the bound of --random-cpg-state and Python's (input_limits.hpp).
TEST(ParseSuite, RandomCpgStateHasTheCommandLinesBound) {
  EXPECT_NO_THROW(
      ParseSuite("suite: x\nscenarios:\n  - {name: c, cpg: matsuoka, duration: 10, random_cpg_state: 1e6}\n", "c.yaml"));
  try {
    ParseSuite("suite: x\nscenarios:\n  - {name: c, cpg: matsuoka, duration: 10, random_cpg_state: 1e308}\n", "c.yaml");
    ADD_FAILURE() << "1e308 accepted";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("random_cpg_state: expected a number in [0, 1e+06], got 1e+308"), std::string::npos)
        << e.what();
  }
}

TEST(KeepScenarios, KeepsTheMatchingScenariosByFullNameAndRefusesAPatternThatMatchesNone) {
  const std::string text = R"(suite: x
scenarios:
  - {name: goal-zeta, cpg: vdp, duration: 50, variants: [plain, robust]}
  - {name: goal-tau, cpg: matsuoka, duration: 50}
  - {name: reach, cpg: matsuoka, duration: 50}
)";
  Suite s = ParseSuite(text, "x.yaml");
  KeepScenarios(s, {"goal-*.robust", "reach"});
  ASSERT_EQ(s.scenarios.size(), 2u);
  EXPECT_EQ(s.scenarios[0].name, "goal-zeta.robust");
  EXPECT_EQ(s.scenarios[1].name, "reach");
  EXPECT_EQ(s.only, (std::vector<std::string>{"goal-*.robust", "reach"}));
  // No patterns: the whole suite, nothing recorded.
  Suite all = ParseSuite(text, "x.yaml");
  KeepScenarios(all, {});
  EXPECT_EQ(all.scenarios.size(), 4u);
  EXPECT_TRUE(all.only.empty());
  // A pattern that matches nothing (a typo) or an empty one is an error naming it; the suite is
  // not run half-chosen.
  for (const std::string bad : {"goal-zeta", "", "goal-*.paper"}) {
    Suite t = ParseSuite(text, "x.yaml");
    try {
      KeepScenarios(t, {"reach", bad});
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find("--only '" + bad + "'"), std::string::npos) << e.what();
    }
  }
  // The name of a group of variants says how its scenarios are named (review: "--only gamma"
  // said "matches none of the 4 scenarios" of a file listing 3); any other miss lists the names;
  // control characters of the argument are not echoed raw.
  const auto error_of = [&](const std::string& pattern) {
    Suite t = ParseSuite(text, "x.yaml");
    try {
      KeepScenarios(t, {pattern});
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error_of("goal-zeta").find("'goal-zeta' is a scenario with variants, run as goal-zeta.plain, goal-zeta.robust"),
            std::string::npos)
      << error_of("goal-zeta");
  EXPECT_NE(error_of("gaol").find("they are: goal-zeta.plain, goal-zeta.robust, goal-tau, reach"), std::string::npos)
      << error_of("gaol");
  const std::string escaped = error_of("x\x1b[2J");
  EXPECT_EQ(escaped.find('\x1b'), std::string::npos) << escaped;
  EXPECT_NE(escaped.find("--only 'x\\x1b[2J'"), std::string::npos) << escaped;
}

TEST(ParseSuite, VariantsMakeOneScenarioPerVariantWithItsOwnExpectations) {
  const Suite s = ParseSuite(R"(suite: x
scenarios:
  - name: zeta
    cpg: vdp
    set: {zeta: 3}
    duration: 100
    variants: [paper, plain, reference]
    events:
      - {at: 20, set: {zeta: 1}}
      - {at: 40, set: {zeta: 3}}
    variant_expect:
      paper:
        convergence: {expect: fail, reason: eq. 3 as printed}
      reference:
        events: {1: {expect: fail, reason: keeps a}}
  - {name: plain, cpg: matsuoka, preset: paper}
)",
                             "ok.yaml");
  ASSERT_EQ(s.scenarios.size(), 4u);
  const char* names[] = {"zeta.paper", "zeta.plain", "zeta.reference", "plain"};
  const char* variants[] = {"paper", "plain", "reference", ""};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(s.scenarios[i].name, names[i]);
    EXPECT_EQ(s.scenarios[i].variant, variants[i]);
    EXPECT_EQ(s.scenarios[i].group, i < 3 ? "zeta" : "plain");
  }
  EXPECT_TRUE(s.scenarios[0].thresholds.convergence.fail);
  EXPECT_EQ(s.scenarios[0].thresholds.convergence.reason, "eq. 3 as printed");
  EXPECT_FALSE(s.scenarios[0].events[0].expect.fail);
  EXPECT_FALSE(s.scenarios[1].thresholds.convergence.fail);
  EXPECT_FALSE(s.scenarios[1].events[0].expect.fail);
  EXPECT_TRUE(s.scenarios[2].events[0].expect.fail);
  EXPECT_FALSE(s.scenarios[2].events[1].expect.fail);
  // Each variant starts from its own configuration; without variants, the preset's.
  EXPECT_EQ(ScenarioConfig(s.scenarios[0]).learner.ordering.form, OrderingForm::kPaper);
  EXPECT_EQ(ScenarioConfig(s.scenarios[0]).learner.frequency.reset, ResetMode::kLevel);
  EXPECT_EQ(ScenarioConfig(s.scenarios[1]).learner.ordering.form, OrderingForm::kSine);
  EXPECT_EQ(ScenarioConfig(s.scenarios[3]).learner.ordering.form, OrderingForm::kPaper);
  EXPECT_EQ(ScenarioConfig(s.scenarios[3]).learner.frequency.reset, ResetMode::kEdge);  // the preset's values only
  // The CPG's own scale still sets the initial spread.
  EXPECT_EQ(s.scenarios[0].init.center_spread, 1.0);
}

TEST(ParseSuite, ParameterRangesAreTheControllersRanges) {
  // What the parser accepts, SetParameter accepts: the boundary values of the one table.
  const Suite s = ParseSuite(
      "suite: x\nscenarios:\n  - {name: a, cpg: coupled-matsuoka, set: {beta1: 0, coupling: 0, tonic: 0}}\n", "ok.yaml");
  ASSERT_EQ(s.scenarios[0].initial_parameters.size(), 3u);
  AnyController c =
      MakeController(CpgKind::kCoupledMatsuoka, MakeConfig(CpgKind::kCoupledMatsuoka, Gait::kTripod, Preset::kPlain), 1);
  for (const auto& [name, value] : s.scenarios[0].initial_parameters) EXPECT_TRUE(SetParameter(c, name, value)) << name;
}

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
    // Both shipped suites have world scenarios: a build without the world sets them aside.
    EXPECT_EQ(s.skipped_world_scenarios.empty(), HaveWorld()) << name;
  }
}

TEST(ParseSuite, WorldScenariosAreCheckedAndSetAsideWithoutTheWorld) {
  const std::string head = "suite: s\nscenarios:\n  - {name: c, cpg: matsuoka, duration: 10}\n";
  const Suite s = ParseSuite(head + "  - {name: w, cpg: matsuoka, mode: world, duration: 12}\n", "s.yaml");
  if (HaveWorld()) {
    ASSERT_EQ(s.scenarios.size(), 2u);
    EXPECT_TRUE(s.skipped_world_scenarios.empty());
  } else {
    ASSERT_EQ(s.scenarios.size(), 1u);
    EXPECT_EQ(s.skipped_world_scenarios, std::vector<std::string>{"w"});
  }
  // A world scenario's fields are checked either way.
  EXPECT_THROW(ParseSuite(head + "  - {name: w, cpg: matsuoka, mode: world, duration: -1}\n", "s.yaml"), ScenarioError);
  if (!HaveWorld()) {
    try {
      ParseSuite("suite: s\nscenarios:\n  - {name: w, cpg: matsuoka, mode: world, duration: 12}\n", "s.yaml");
      FAIL() << "a suite of world scenarios only parsed without the world";
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find("GAITGEN_BUILD_WORLD=OFF"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace gaitgen::robustness
