// The parameter registry on every path in and out: a value outside its range fails with the
// registry's one message on the command line (`--set`), in a suite file (`set:`) and through the
// C++ API (SetParameter + ParameterProblem); every registered parameter reaches the JSON's
// `config` under its name, written by io::ConfigJson and by `gaitgen learn --json`.

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "gaitgen/core/controller.hpp"
#include "gaitgen/core/parameters.hpp"
#include "gaitgen/io/json.hpp"
#include "gaitgen/robustness/scenario.hpp"
#include "spawn.hpp"

namespace gaitgen::testing {
namespace {

constexpr CpgKind kKinds[] = {CpgKind::kMatsuoka, CpgKind::kVanDerPol, CpgKind::kCoupledMatsuoka};

// A value inside p's range, one per row, none a preset's.
double InsideValue(const Parameter& p) {
  const auto row = static_cast<double>(&p - Parameters().data());
  const double lo = std::isinf(p.lo) ? -1.0 : p.lo, hi = std::isinf(p.hi) ? lo + 2.0 : p.hi;
  return lo + (0.1 + 0.03 * row) * (hi - lo);
}

// Where ConfigJson puts a parameter: the CPG's under cpg_params (oscillator 0's on the network),
// the learner's at the top of `config`.
double JsonValue(const nlohmann::json& config, const Parameter& p, CpgKind kind) {
  if (p.field.learner != nullptr) return config.at(std::string(p.name)).get<double>();
  const nlohmann::json& cpg = config.at("cpg_params");
  if (p.field.oscillator != nullptr && kind == CpgKind::kCoupledMatsuoka)
    return cpg.at("oscillators").at(0).at(std::string(p.name)).get<double>();
  return cpg.at(std::string(p.name)).get<double>();
}

struct Bad {
  CpgKind kind;
  std::string name;
  std::string value;  // as typed on the command line and in the suite file
};

class OneMessage : public ::testing::TestWithParam<Bad> {};

TEST_P(OneMessage, OnTheCommandLineInASuiteAndThroughTheApi) {
  const Bad& b = GetParam();
  const double value = std::stod(b.value);
  // The API: refused, the controller unchanged, and the registry says why.
  AnyController c = MakeController(b.kind, MakeConfig(b.kind, Gait::kTripod, Preset::kPlain), 1);
  const auto before = GetParameter(c, b.name);
  EXPECT_FALSE(SetParameter(c, b.name, value));
  EXPECT_EQ(GetParameter(c, b.name), before);
  const std::string message = ParameterProblem(b.kind, b.name, value);
  ASSERT_FALSE(message.empty());
  EXPECT_NE(message.find(b.name), std::string::npos) << message;
  // The command line: exit 2 before anything runs, the flag and then the same message.
  const ProgramResult r = RunGaitgen({"learn", "--cpg", std::string(CpgName(b.kind)), "--set", b.name + "=" + b.value});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--set " + b.name + "=" + b.value + ": " + message + "\n"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  // A suite file: the file, line and field, and then the same message.
  const std::string suite = "suite: x\nscenarios:\n  - name: a\n    cpg: " + std::string(CpgName(b.kind)) + "\n    set: {" +
                            b.name + ": " + b.value + "}\n";
  try {
    robustness::ParseSuite(suite, "bad.yaml");
    ADD_FAILURE() << "the suite parsed";
  } catch (const robustness::ScenarioError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("scenarios[0](a).set." + b.name + ": " + message), std::string::npos) << what;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Registry, OneMessage,
    ::testing::Values(Bad{CpgKind::kVanDerPol, "zeta", "0"}, Bad{CpgKind::kMatsuoka, "tau1", "-1"},
                      Bad{CpgKind::kMatsuoka, "kappa", "0"}, Bad{CpgKind::kCoupledMatsuoka, "coupling", "-0.5"},
                      Bad{CpgKind::kMatsuoka, "trigger_dominance", "1.5"}, Bad{CpgKind::kVanDerPol, "pulse_threshold", "1"},
                      Bad{CpgKind::kMatsuoka, "epsilon_min", "0"},
                      // Names another kind has, and none has.
                      Bad{CpgKind::kVanDerPol, "tau1", "0.5"}, Bad{CpgKind::kMatsuoka, "zeta", "1"},
                      Bad{CpgKind::kMatsuoka, "nosuch", "1"}),
    [](const ::testing::TestParamInfo<Bad>& row) {
      return std::string(CpgName(row.param.kind) == "coupled-matsuoka" ? "coupled" : CpgName(row.param.kind)) + "_" +
             row.param.name;
    });

TEST(ParametersJson, EveryRegisteredParameterIsWrittenUnderItsName) {
  for (CpgKind kind : kKinds) {
    ControllerConfig config = MakeConfig(kind, Gait::kTripod, Preset::kPlain);
    for (const Parameter& p : Parameters())
      if (double* f = FieldIn(p, config, kind)) *f = InsideValue(p);
    const nlohmann::json j = nlohmann::json::parse(io::ConfigJson(config, kind).dump());
    for (const Parameter& p : Parameters())
      if (AppliesTo(p, kind)) {
        EXPECT_EQ(JsonValue(j, p, kind), InsideValue(p)) << p.name << " on " << CpgName(kind);
      }
  }
}

TEST(ParametersJson, EverySetFlagReachesTheLearnJson) {
  // One run per kind with every parameter of that kind set on the command line, one step.
  for (CpgKind kind : kKinds) {
    std::vector<std::string> args = {"learn", "--cpg", std::string(CpgName(kind)), "--iterations", "1", "--json", "-"};
    for (const Parameter& p : Parameters())
      if (AppliesTo(p, kind)) args.insert(args.end(), {"--set", std::string(p.name) + "=" + ValueText(InsideValue(p))});
    const ProgramResult r = RunGaitgen(args);
    ASSERT_EQ(r.exit_code == 0 || r.exit_code == 3, true) << r.err;  // 3: one step of odd values may diverge
    const nlohmann::json j = nlohmann::json::parse(r.out);
    for (const Parameter& p : Parameters())
      if (AppliesTo(p, kind)) {
        EXPECT_EQ(JsonValue(j.at("config"), p, kind), InsideValue(p)) << p.name << " on " << CpgName(kind);
      }
  }
}

TEST(ParametersCli, TheSetHelpIsTheRegistrys) {
  const ProgramResult r = RunGaitgen({"learn", "--help"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  for (const Parameter& p : Parameters())
    EXPECT_NE(r.out.find(std::string(p.name) + " in " + RangeText(p)), std::string::npos) << p.name;
}

TEST(ParametersCli, TheParametersCommandPrintsTheRegistrysTable) {
  const ProgramResult r = RunGaitgen({"parameters"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, ParameterTableMarkdown());
}

}  // namespace
}  // namespace gaitgen::testing
