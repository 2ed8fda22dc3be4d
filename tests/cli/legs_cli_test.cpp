// gaitgen learn --legs / --gait / --duty / --legs-lost: the six-leg JSON generalised to N legs and
// leg masks, and bad values refused with the flag, the value and what was expected (exit 2).

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "spawn.hpp"

namespace gaitgen::testing {
namespace {

nlohmann::json Learn(const std::vector<std::string>& args) {
  std::vector<std::string> all = {"learn", "--cpg", "matsuoka"};
  all.insert(all.end(), args.begin(), args.end());
  all.insert(all.end(), {"--json", "-"});
  const ProgramResult r = RunGaitgen(all);
  EXPECT_EQ(r.exit_code, 0) << ::testing::PrintToString(args) << "\n" << r.err;
  return nlohmann::json::parse(r.out);
}

// The checks of LearnCli's six-leg JSON test, for any leg count: one value per leg, a learned
// frequency, order and timing, and one lift-off per period for every leg the pattern uses.
void ExpectLearned(const nlohmann::json& j, std::size_t legs, std::size_t lost) {
  EXPECT_EQ(j["config"]["legs"], legs);
  EXPECT_EQ(j["config"]["legs_lost"].size(), lost);
  EXPECT_EQ(j["learned"]["phases"].size(), legs);
  EXPECT_EQ(j["learned"]["centers"].size(), legs);
  EXPECT_EQ(j["metrics"]["peak_phases"].size(), legs);
  const double a = j["learned"]["a"], period = j["metrics"]["period_measured"];
  EXPECT_NEAR(a * period, 1.0, 0.01);
  EXPECT_LT(j["metrics"]["order_error"].get<double>(), 1e-3);
  EXPECT_LT(j["metrics"]["timing_error"].get<double>(), 0.25);
  EXPECT_GT(j["metrics"]["min_peak_activation"].get<double>(), 0.5);
  std::size_t counted = 0;
  for (const auto& x : j["metrics"]["lift_offs_per_period"])
    if (!x.is_null()) {
      EXPECT_EQ(x.get<double>(), 1.0);
      ++counted;
    }
  EXPECT_EQ(counted, legs - lost);
}

TEST(LegsCli, FourLegsTrotAndWalk) {
  const auto trot = Learn({"--legs", "4", "--gait", "trot"});
  ExpectLearned(trot, 4, 0);
  EXPECT_EQ(trot["config"]["gait"], "trot");
  EXPECT_EQ(trot["config"]["duty_factor"], 0.5);
  EXPECT_EQ(trot["config"]["min_feet_down"], 2);
  const auto walk = Learn({"--legs", "4", "--gait", "walk"});
  ExpectLearned(walk, 4, 0);
  EXPECT_EQ(walk["config"]["duty_factor"], 0.75);
  EXPECT_EQ(walk["config"]["min_feet_down"], 3);
}

TEST(LegsCli, EightLegsFromADutyFactor) {
  const auto j = Learn({"--legs", "8", "--duty", "0.75"});
  ExpectLearned(j, 8, 0);
  EXPECT_EQ(j["config"]["gait"], "custom");
  EXPECT_NEAR(j["config"]["phase_offset"].get<double>(), 3.141592653589793 / 2.0, 1e-15);
}

TEST(LegsCli, SixLegsByDefaultAndTheDutyFactorOfTheNamedGait) {
  const auto j = Learn({"--gait", "wave"});
  ExpectLearned(j, 6, 0);
  EXPECT_NEAR(j["config"]["duty_factor"].get<double>(), 5.0 / 6.0, 1e-15);
}

TEST(LegsCli, ALostLegGivesTheFiveLegPatternAndNoLiftOffs) {
  const auto j = Learn({"--gait", "tripod", "--legs-lost", "4"});
  ExpectLearned(j, 6, 1);
  EXPECT_EQ(j["config"]["legs_lost"][0], 4);
  EXPECT_NEAR(j["config"]["duty_factor"].get<double>(), 2.0 / 3.0, 1e-15);
  EXPECT_EQ(j["config"]["intact_duty_factor"], 0.5);
  EXPECT_EQ(j["config"]["min_feet_down"], 3);
  EXPECT_TRUE(j["metrics"]["lift_offs_per_period"][4].is_null());
  const auto both = Learn({"--legs-lost", "4,5"});
  ExpectLearned(both, 6, 2);
  EXPECT_EQ(both["config"]["duty_factor"], 0.75);
}

// The summary line says "—" for the lost leg, as the JSON says null (review: it printed "nan").
TEST(LegsCli, TheSummaryShowsNoFigureForALostLeg) {
  const ProgramResult r = RunGaitgen({"learn", "--cpg", "matsuoka", "--legs-lost", "3", "--iterations", "10"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::size_t at = r.out.find("lift-offs/period");
  ASSERT_NE(at, std::string::npos) << r.out;
  const std::string line = r.out.substr(at, r.out.find('\n', at) - at);
  EXPECT_EQ(line.find("nan"), std::string::npos) << line;
  // Six entries, the fourth (leg 3) without a figure.
  std::vector<std::string> fields;
  for (std::size_t p = line.find_first_not_of(' ', std::string("lift-offs/period").size()); p != std::string::npos;) {
    const std::size_t end = line.find(' ', p);
    fields.push_back(line.substr(p, end == std::string::npos ? std::string::npos : end - p));
    p = end == std::string::npos ? end : line.find_first_not_of(' ', end);
  }
  ASSERT_EQ(fields.size(), 6u) << line;
  EXPECT_EQ(fields[3], "—") << line;
}

TEST(LegsCli, BadValuesNameTheFlagTheValueAndWhatWasExpected) {
  struct Bad {
    std::vector<std::string> args;
    std::string flag, value, expected;
  };
  for (const Bad& b : {Bad{{"--legs", "5"}, "--legs", "5", "even number of legs from 4 to 8"},
                       Bad{{"--legs", "10"}, "--legs", "10", "even number of legs from 4 to 8"},
                       Bad{{"--legs", "4", "--gait", "tripod"}, "--gait", "tripod", "trot, walk, wave for 4 legs"},
                       Bad{{"--duty", "0.3"}, "--duty", "0.3", "[0.5, 1)"}, Bad{{"--duty", "1"}, "--duty", "1", "[0.5, 1)"},
                       Bad{{"--gait", "wave", "--duty", "0.7"}, "--duty", "0.7", "give one of them"},
                       Bad{{"--legs-lost", "6"}, "--legs-lost", "6", "0..5"},
                       Bad{{"--legs", "8", "--legs-lost", "8"}, "--legs-lost", "8", "0..7"},
                       Bad{{"--legs-lost", "1,1"}, "--legs-lost", "1,1", "listed twice"},
                       Bad{{"--legs-lost", "1,"}, "--legs-lost", "1,", "not a leg index"},
                       Bad{{"--legs-lost", "-1"}, "--legs-lost", "-1", "not a leg index"},
                       Bad{{"--legs", "4", "--legs-lost", "0,1,2,3"}, "--legs-lost", "0,1,2,3", "no leg would be left"}}) {
    std::vector<std::string> all = {"learn", "--iterations", "10"};
    all.insert(all.end(), b.args.begin(), b.args.end());
    const ProgramResult r = RunGaitgen(all);
    const std::string args = ::testing::PrintToString(b.args);
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_NE(r.err.find(b.flag), std::string::npos) << args << ": " << r.err;
    EXPECT_NE(r.err.find(b.value), std::string::npos) << args << ": " << r.err;
    EXPECT_NE(r.err.find(b.expected), std::string::npos) << args << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << args;
  }
}

}  // namespace
}  // namespace gaitgen::testing
