// The parameter registry (parameters.hpp): every row reaches its field through SetParameter and
// GetParameter, the presets are the registry's columns, the ranges and messages are one, and the
// README's table is the registry's.

#include "gaitgen/core/parameters.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include "gaitgen/core/controller.hpp"

namespace gaitgen {
namespace {

constexpr CpgKind kKinds[] = {CpgKind::kMatsuoka, CpgKind::kVanDerPol, CpgKind::kCoupledMatsuoka};
constexpr double kInf = std::numeric_limits<double>::infinity();

// A value inside p's range, different for each row and from every preset's value (asserted), so
// a round trip that lands on another row's field, or writes nothing, shows.
double InsideValue(const Parameter& p) {
  const auto row = static_cast<double>(&p - Parameters().data());
  const double lo = std::isinf(p.lo) ? -1.0 : p.lo, hi = std::isinf(p.hi) ? lo + 2.0 : p.hi;
  return lo + (0.1 + 0.03 * row) * (hi - lo);
}

TEST(Parameters, EveryRegisteredParameterRoundTripsThroughSetAndGet) {
  for (CpgKind kind : kKinds) {
    AnyController c = MakeController(kind, MakeConfig(kind, Gait::kTripod, Preset::kPlain), 1);
    std::size_t applied = 0;
    for (const Parameter& p : Parameters()) {
      if (!AppliesTo(p, kind)) {
        EXPECT_FALSE(SetParameter(c, p.name, InsideValue(p))) << p.name << " on " << CpgName(kind);
        EXPECT_FALSE(GetParameter(c, p.name).has_value()) << p.name << " on " << CpgName(kind);
        continue;
      }
      ++applied;
      const double v = InsideValue(p);
      for (Preset preset : Presets()) ASSERT_NE(v, PresetValue(p, preset, kind)) << p.name;
      ASSERT_TRUE(SetParameter(c, p.name, v)) << p.name << " = " << v;
      EXPECT_EQ(*GetParameter(c, p.name), v) << p.name;
    }
    EXPECT_EQ(applied, ParameterNames(kind).size());
    // Every value set above is still there: no two names share a field.
    for (const Parameter& p : Parameters())
      if (AppliesTo(p, kind)) {
        EXPECT_EQ(*GetParameter(c, p.name), InsideValue(p)) << p.name << " on " << CpgName(kind);
      }
  }
}

TEST(Parameters, SetParameterWritesTheFieldTheRegistryNames) {
  // A few fields read directly, so the registry's locators are checked against the structs.
  AnyController m =
      MakeController(CpgKind::kCoupledMatsuoka, MakeConfig(CpgKind::kCoupledMatsuoka, Gait::kTripod, Preset::kPlain), 1);
  ASSERT_TRUE(SetParameter(m, "tau1", 0.7));
  ASSERT_TRUE(SetParameter(m, "coupling", 0.2));
  ASSERT_TRUE(SetParameter(m, "kappa", 0.03));
  ASSERT_TRUE(SetParameter(m, "epsilon_min", 1e-5));
  const auto& x = std::get<Controller<CoupledMatsuoka>>(m);
  EXPECT_EQ(x.params.cpg.oscillators[0].tau1, 0.7);   // the observed oscillator
  EXPECT_EQ(x.params.cpg.oscillators[1].tau1, 0.45);  // the others keep their detuning
  EXPECT_EQ(x.params.cpg.coupling, 0.2);
  EXPECT_EQ(x.params.learner.frequency.kappa, 0.03);
  EXPECT_EQ(x.params.learner.pivot.epsilon_min, 1e-5);
}

TEST(Parameters, ConfigFieldsAreTheControllersFields) {
  // FieldIn (the JSON writer's view) and GetParameter (the controller's) read the same value.
  for (CpgKind kind : kKinds) {
    ControllerConfig config = MakeConfig(kind, Gait::kWave, Preset::kRobust);
    for (const Parameter& p : Parameters())
      if (double* f = FieldIn(p, config, kind)) *f = InsideValue(p);
    const AnyController c = MakeController(kind, config, 1);
    for (const Parameter& p : Parameters()) {
      if (!AppliesTo(p, kind)) {
        EXPECT_EQ(FieldIn(p, config, kind), nullptr) << p.name;
        continue;
      }
      EXPECT_EQ(*GetParameter(c, p.name), InsideValue(p)) << p.name << " on " << CpgName(kind);
    }
  }
}

TEST(Parameters, ValuesOutsideTheRangeAreRefusedAndLeaveTheParameterAsItWas) {
  for (CpgKind kind : kKinds) {
    AnyController c = MakeController(kind, MakeConfig(kind, Gait::kTripod, Preset::kPlain), 1);
    for (const Parameter& p : Parameters()) {
      if (!AppliesTo(p, kind)) continue;
      const double before = *GetParameter(c, p.name);
      std::vector<double> bad = {std::nan(""), kInf, -kInf};
      if (!std::isinf(p.lo)) bad.push_back(p.lo_open ? p.lo : std::nextafter(p.lo, -kInf));
      if (!std::isinf(p.hi)) bad.push_back(p.hi_open ? p.hi : std::nextafter(p.hi, kInf));
      for (double v : bad) {
        EXPECT_FALSE(SetParameter(c, p.name, v)) << p.name << " = " << v;
        EXPECT_EQ(CheckParameter(kind, p.name, v), ParameterCheck::kOutOfRange) << p.name << " = " << v;
        EXPECT_EQ(ParameterProblem(kind, p.name, v), OutOfRangeMessage(p, v));
        EXPECT_EQ(*GetParameter(c, p.name), before) << p.name;
      }
      // The closed bounds themselves are accepted.
      if (!p.lo_open) {
        EXPECT_TRUE(SetParameter(c, p.name, p.lo)) << p.name;
      }
      if (!p.hi_open) {
        EXPECT_TRUE(SetParameter(c, p.name, p.hi)) << p.name;
      }
    }
  }
}

TEST(Parameters, MessagesNameTheParameterTheValueAndTheRange) {
  EXPECT_EQ(ParameterProblem(CpgKind::kVanDerPol, "zeta", 0.0), "0 is out of range (expected zeta in (0, inf))");
  EXPECT_EQ(ParameterProblem(CpgKind::kMatsuoka, "tau1", -1.0), "-1 is out of range (expected tau1 in (0, inf) time units)");
  EXPECT_EQ(ParameterProblem(CpgKind::kMatsuoka, "kappa", 0.0), "0 is out of range (expected kappa in (0, inf) 1/time)");
  EXPECT_EQ(ParameterProblem(CpgKind::kMatsuoka, "trigger_dominance", 1.5),
            "1.5 is out of range (expected trigger_dominance in [0, 1])");
  EXPECT_EQ(ParameterProblem(CpgKind::kMatsuoka, "kappa", 0.05), "");
  const std::string unknown = ParameterProblem(CpgKind::kVanDerPol, "tau1", 1.0);
  EXPECT_EQ(unknown.rfind("unknown parameter 'tau1' for the vdp CPG (expected one of: zeta, ordering_gain, psi,", 0), 0u)
      << unknown;
  EXPECT_EQ(unknown, UnknownParameterMessage(CpgKind::kVanDerPol, "tau1"));
  EXPECT_EQ(RangeText(*FindParameterRange("trigger_rearm")), "[0, 1)");
  EXPECT_EQ(RangeText(*FindParameter("sigma2")), "(0, inf) 1/(state time)");
  EXPECT_EQ(FindParameter("no_such_parameter"), nullptr);
}

TEST(Parameters, EachPresetGivesEveryParameterTheRegistrysValue) {
  for (Preset preset : Presets())
    for (CpgKind kind : kKinds)
      for (Gait gait : {Gait::kTripod, Gait::kWave}) {
        const AnyController c = MakeController(kind, MakeConfig(kind, gait, preset), 1);
        for (std::string_view name : ParameterNames(kind))
          EXPECT_EQ(*GetParameter(c, name), PresetValue(*FindParameter(name), preset, kind))
              << name << ", " << PresetName(preset) << ", " << CpgName(kind);
      }
}

TEST(Parameters, ThePresetsDifferWhereTheDocumentationSaysAndNowhereElse) {
  // The numbers docs/choices.md and the README give: the paper's κ and σ2 against the project's,
  // ψ by CPG, and the robust preset's three mechanisms.
  for (CpgKind kind : kKinds)
    for (const Parameter& p : Parameters()) {
      if (!AppliesTo(p, kind)) continue;
      const double project = PresetValue(p, Preset::kPlain, kind), paper = PresetValue(p, Preset::kPaper, kind),
                   robust = PresetValue(p, Preset::kRobust, kind);
      const std::string_view n = p.name;
      if (n == "kappa") {
        EXPECT_EQ(paper, 0.02);
        EXPECT_EQ(project, 0.05);
      } else if (n == "sigma2") {
        EXPECT_EQ(paper, 2.0);
        EXPECT_EQ(project, 0.2);
      } else {
        EXPECT_EQ(paper, project) << n;
      }
      if (n == "trigger_dominance") {
        EXPECT_EQ(robust, 0.8);
      } else if (n == "reanchor_periods") {
        EXPECT_EQ(robust, 1.5);
      } else if (n == "reanchor_near_pass") {
        EXPECT_EQ(robust, 0.5);
      } else if (n == "period_jump") {
        EXPECT_EQ(robust, 0.05);
      } else if (n == "period_drift") {
        EXPECT_EQ(robust, 0.01);
      } else if (n == "kappa_relative") {
        EXPECT_EQ(robust, 0.6);
      } else if (n == "learning_rate_relative") {
        EXPECT_EQ(robust, kind == CpgKind::kVanDerPol ? 36.0 : 12.0);
      } else if (n == "psi_phase") {
        EXPECT_EQ(robust, kind == CpgKind::kVanDerPol ? 80.0 : project);
      } else if (n == "dominance_memory") {
        EXPECT_EQ(robust, 8.0);
      } else if (n == "fallback_lift_off") {
        EXPECT_EQ(robust, 2.0);
      } else if (n == "trigger_confirm") {
        EXPECT_EQ(robust, kind == CpgKind::kVanDerPol ? 0.025 : 0.05);
      } else {
        EXPECT_EQ(robust, project) << n;
      }
      if (n == "psi") {
        EXPECT_EQ(project, kind == CpgKind::kVanDerPol ? 1.0 : 10.0);
      }
    }
  // The forms: eq. 3 as printed for the paper's preset only; eq. 8 on the rising edge in all.
  EXPECT_EQ(MakeConfig(CpgKind::kMatsuoka, Gait::kTripod, Preset::kPaper).learner.ordering.form, OrderingForm::kPaper);
  EXPECT_EQ(MakeConfig(CpgKind::kMatsuoka, Gait::kTripod, Preset::kPlain).learner.ordering.form, OrderingForm::kSine);
  EXPECT_EQ(MakeConfig(CpgKind::kMatsuoka, Gait::kTripod, Preset::kRobust).learner.ordering.form, OrderingForm::kSine);
  for (Preset preset : Presets())
    EXPECT_EQ(MakeConfig(CpgKind::kVanDerPol, Gait::kTripod, preset).learner.frequency.reset, ResetMode::kEdge);
}

TEST(Parameters, TheParamsStructsOwnInitialisersAreNotAPreset) {
  // Why configurations come from MakeConfig: the member initialisers hold the paper's κ but the
  // project's σ2 and eq. 3 form. Every other registered value is the project's.
  const ControllerConfig structs;  // the member initialisers only
  for (const Parameter& p : Parameters()) {
    // A kind that has p (the network has every oscillator parameter, as oscillator 0's).
    const CpgKind kind = p.field.vdp != nullptr ? CpgKind::kVanDerPol : CpgKind::kCoupledMatsuoka;
    const double own = *FieldIn(p, structs, kind);
    if (p.name == "kappa") {
      EXPECT_EQ(own, PresetValue(p, Preset::kPaper, kind));
      EXPECT_NE(own, PresetValue(p, Preset::kPlain, kind));
    } else {
      EXPECT_EQ(own, PresetValue(p, Preset::kPlain, kind)) << p.name;
    }
  }
  EXPECT_NE(structs.learner.pivot.sigma2, PresetValue(*FindParameter("sigma2"), Preset::kPaper, CpgKind::kMatsuoka));
  EXPECT_EQ(structs.learner.ordering.form, OrderingForm::kSine);
}

TEST(Parameters, EveryPresetValueIsInsideItsRange) {
  for (Preset preset : Presets())
    for (CpgKind kind : kKinds)
      for (std::string_view name : ParameterNames(kind)) {
        const Parameter& p = *FindParameter(name);
        EXPECT_TRUE(InRange(p, PresetValue(p, preset, kind))) << name;
      }
}

TEST(Parameters, PresetNamesRoundTrip) {
  for (Preset preset : Presets()) EXPECT_EQ(ParsePreset(PresetName(preset)), preset);
  EXPECT_EQ(PresetName(Preset::kPlain), "plain");
  EXPECT_EQ(PresetNames(), "robust (the default), plain, paper");
  EXPECT_FALSE(ParsePreset("project").has_value());
}

// The name "default" meant plain until 2026-12-24 and would mean robust after: it is refused, with a
// hint, so a suite or script written for either meaning fails loudly instead of silently changing.
TEST(Parameters, DefaultIsRobustAndTheRetiredNameDefaultIsRefusedWithAHint) {
  EXPECT_EQ(kDefaultPreset, Preset::kRobust);
  EXPECT_FALSE(ParsePreset("default").has_value());
  EXPECT_NE(PresetRenameHint("default").find("the default is now 'robust'"), std::string::npos);
  EXPECT_NE(PresetRenameHint("default").find("former default is 'plain'"), std::string::npos);
  EXPECT_EQ(PresetRenameHint("plain"), "");
  EXPECT_EQ(PresetRenameHint("defaults"), "");
}

TEST(Parameters, TheSetHelpListsEveryNameWithItsRange) {
  const std::string help = SetFlagHelp();
  for (const Parameter& p : Parameters())
    EXPECT_NE(help.find(std::string(p.name) + " in " + RangeText(p)), std::string::npos) << p.name;
}

// The README's table between its two markers is the registry's (`gaitgen parameters` prints it).
TEST(Parameters, TheReadmeTableIsTheRegistrys) {
  std::ifstream in(std::string(GAITGEN_SOURCE_DIR) + "/README.md");
  ASSERT_TRUE(in) << "cannot read README.md";
  std::stringstream text;
  text << in.rdbuf();
  const std::string readme = text.str();
  const std::string begin = "<!-- parameters: begin (gaitgen parameters) -->\n", end = "<!-- parameters: end -->";
  const std::size_t a = readme.find(begin), b = readme.find(end);
  ASSERT_NE(a, std::string::npos) << "README.md has no line " << begin;
  ASSERT_NE(b, std::string::npos) << "README.md has no line " << end;
  EXPECT_EQ(readme.substr(a + begin.size(), b - a - begin.size()), ParameterTableMarkdown())
      << "README.md's parameter table is not the registry's: replace the lines between the markers with the "
         "output of `build/release/bin/gaitgen parameters`";
}

}  // namespace
}  // namespace gaitgen
