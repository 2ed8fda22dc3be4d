// gaitgen walk --adapt / --legs-lost / --lost-at / --restored-at: a leg lost mid-walk from the
// command line, its JSON, and bad values refused with the flag, the value and what was expected.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "spawn.hpp"

namespace gaitgen::testing {
namespace {

#if GAITGEN_CLI_HAS_WALK

TEST(WalkLossCli, ToldLossDropsTheLegAndTheJsonSaysWhichAndWhen) {
  const ProgramResult r =
      RunGaitgen({"walk", "--duration", "4", "--adapt", "told", "--legs-lost", "4", "--lost-at", "2", "--json", "-"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["config"]["adapt"], "told");
  EXPECT_EQ(j["legs_lost"]["legs"], nlohmann::json::array({4}));
  EXPECT_EQ(j["legs_lost"]["at_s"], 2.0);
  EXPECT_EQ(j["load_mask"], 0x2f);  // every leg but 4
  EXPECT_EQ(j["legs_dropped"], 1);
  EXPECT_EQ(j["false_drops"], 0);
  EXPECT_FALSE(j["fell"].get<bool>());
}

TEST(WalkLossCli, OffKeepsEveryLegInTheMaskAndRestoredLegsComeBack) {
  const ProgramResult off = RunGaitgen({"walk", "--duration", "3", "--legs-lost", "4", "--lost-at", "1", "--json", "-"});
  ASSERT_EQ(off.exit_code, 0) << off.err;
  EXPECT_EQ(nlohmann::json::parse(off.out)["load_mask"], 0x3f);
  EXPECT_EQ(nlohmann::json::parse(off.out)["config"]["adapt"], "off");
  const ProgramResult back = RunGaitgen({"walk", "--duration", "4", "--adapt", "told", "--legs-lost", "4,5", "--lost-at", "1",
                                         "--restored-at", "2", "--json", "-"});
  ASSERT_EQ(back.exit_code, 0) << back.err;
  const nlohmann::json j = nlohmann::json::parse(back.out);
  EXPECT_EQ(j["load_mask"], 0x3f);
  EXPECT_EQ(j["legs_dropped"], 2);
  EXPECT_EQ(j["legs_lost"]["restored_at_s"], 2.0);
}

TEST(WalkLossCli, BadValuesNameTheFlagTheValueAndWhatWasExpected) {
  struct Bad {
    std::vector<std::string> args;
    std::string flag, value, expected;
  };
  for (const Bad& b : {Bad{{"--adapt", "sometimes"}, "--adapt", "sometimes", "off, told or detect"},
                       Bad{{"--legs-lost", "6"}, "--legs-lost", "6", "does not exist on 6 legs"},
                       Bad{{"--legs-lost", "1,1"}, "--legs-lost", "1,1", "listed twice"},
                       Bad{{"--legs-lost", "1", "--lost-at", "9"}, "--lost-at", "9", "within the walk"},
                       Bad{{"--legs-lost", "1", "--lost-at", "1", "--restored-at", "0.5"}, "--restored-at", "0.5", "after"},
                       Bad{{"--restored-at", "1"}, "--restored-at", "", "needs --legs-lost"}}) {
    std::vector<std::string> args = {"walk", "--duration", "2"};
    args.insert(args.end(), b.args.begin(), b.args.end());
    const ProgramResult r = RunGaitgen(args);
    EXPECT_EQ(r.exit_code, 2) << ::testing::PrintToString(b.args);
    for (const std::string& part : {b.flag, b.value, b.expected})
      EXPECT_NE(r.err.find(part), std::string::npos) << ::testing::PrintToString(b.args) << ": '" << part << "' in " << r.err;
  }
}

#endif

}  // namespace
}  // namespace gaitgen::testing
