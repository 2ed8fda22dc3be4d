// The table of controller variants: names, and that each row's configuration is what its
// description says (the paper's values and forms, today's default, the hand-set reference).

#include "gaitgen/core/controller_variants.hpp"

#include "gaitgen/core/measures.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <set>
#include <string>

namespace gaitgen {
namespace {

constexpr CpgKind kKinds[] = {CpgKind::kMatsuoka, CpgKind::kVanDerPol, CpgKind::kCoupledMatsuoka};
constexpr Gait kGaits[] = {Gait::kTripod, Gait::kTransition, Gait::kWave};

TEST(ControllerVariants, NamesAreUniquePlainAndFound) {
  std::set<std::string> names;
  for (const ControllerVariant& v : ControllerVariants()) {
    EXPECT_TRUE(names.insert(std::string(v.name)).second) << v.name;
    EXPECT_FALSE(v.name.empty());
    EXPECT_EQ(v.name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789-"), std::string_view::npos) << v.name;
    EXPECT_FALSE(v.description.empty()) << v.name;
    EXPECT_FALSE(v.departures.empty()) << v.name;
    ASSERT_NE(v.config, nullptr) << v.name;
    EXPECT_EQ(FindControllerVariant(v.name), &v);
    EXPECT_NE(ControllerVariantNames().find(std::string(v.name)), std::string::npos);
  }
  for (const char* required : {"paper", "plain", "robust", "reference"}) EXPECT_TRUE(names.count(required)) << required;
  EXPECT_EQ(FindControllerVariant("no-such-variant"), nullptr);
  EXPECT_EQ(FindControllerVariant(""), nullptr);
}

TEST(ControllerVariants, PlainIsThePlainPresetsConfig) {
  EXPECT_EQ(FindControllerVariant("default"), nullptr);  // retired with the preset name (PresetRenameHint)
  const ControllerVariant& v = *FindControllerVariant("plain");
  EXPECT_EQ(v.method, ControllerMethod::kSelfOrganizing);
  for (CpgKind kind : kKinds)
    for (Gait gait : kGaits) {
      const ControllerConfig a = v.config(kind, gait), b = MakeConfig(kind, gait, Preset::kPlain);
      EXPECT_EQ(a.learner.ordering.form, b.learner.ordering.form);
      EXPECT_EQ(a.learner.frequency.kappa, b.learner.frequency.kappa);
      EXPECT_EQ(a.learner.frequency.reset, b.learner.frequency.reset);
      EXPECT_EQ(a.learner.frequency.pulse_release, b.learner.frequency.pulse_release);
      EXPECT_EQ(a.learner.pivot.sigma2, b.learner.pivot.sigma2);
      EXPECT_EQ(a.learner.rbf.psi, b.learner.rbf.psi);
      EXPECT_EQ(a.learner.trigger_rearm, b.learner.trigger_rearm);
      EXPECT_EQ(a.learner.gait.gait, gait);
      EXPECT_EQ(a.init.center_spread, b.init.center_spread);
    }
}

TEST(ControllerVariants, PaperHasThePapersValuesAndPrintedForms) {
  const ControllerVariant& v = *FindControllerVariant("paper");
  EXPECT_EQ(v.method, ControllerMethod::kSelfOrganizing);
  for (CpgKind kind : kKinds)
    for (Gait gait : kGaits) {
      const ControllerConfig p = v.config(kind, gait), d = MakeConfig(kind, gait, Preset::kPlain);
      // The paper's values (eq. 3 as printed, kappa, sigma1, sigma2, a0).
      EXPECT_EQ(p.learner.ordering.form, OrderingForm::kPaper);
      EXPECT_EQ(p.learner.frequency.kappa, 0.02);
      EXPECT_EQ(p.learner.pivot.sigma1, 80.0);
      EXPECT_EQ(p.learner.pivot.sigma2, 2.0);
      EXPECT_EQ(p.init.a, -0.4);
      EXPECT_EQ(p.learner.ordering.gain, 1.0);
      EXPECT_EQ(p.learner.rbf.learning_rate, 1.0);
      // The printed forms: eq. 8 level-wise, no pulse hysteresis, the weakest trigger re-arm.
      EXPECT_EQ(p.learner.frequency.reset, ResetMode::kLevel);
      EXPECT_EQ(p.learner.frequency.pulse_release, p.learner.frequency.pulse_threshold);
      EXPECT_EQ(p.learner.trigger_rearm, p.learner.trigger_threshold);
      // What the paper does not give stays at our choices.
      EXPECT_EQ(p.learner.rbf.psi, d.learner.rbf.psi);
      EXPECT_EQ(p.learner.rbf.psi_phase, d.learner.rbf.psi_phase);
      EXPECT_EQ(p.learner.frequency.xi, d.learner.frequency.xi);
      EXPECT_EQ(p.learner.frequency.pulse_threshold, d.learner.frequency.pulse_threshold);
      EXPECT_EQ(p.learner.trigger_threshold, d.learner.trigger_threshold);
      EXPECT_EQ(p.init.center_spread, d.init.center_spread);
      EXPECT_EQ(p.learner.gait.gait, gait);
    }
}

TEST(ControllerVariants, PaperSineDiffersFromPaperOnlyInEquation3) {
  const ControllerConfig p = FindControllerVariant("paper")->config(CpgKind::kVanDerPol, Gait::kWave);
  const ControllerConfig s = FindControllerVariant("paper-sine")->config(CpgKind::kVanDerPol, Gait::kWave);
  EXPECT_EQ(s.learner.ordering.form, OrderingForm::kSine);
  EXPECT_EQ(s.learner.frequency.kappa, p.learner.frequency.kappa);
  EXPECT_EQ(s.learner.pivot.sigma2, p.learner.pivot.sigma2);
  EXPECT_EQ(s.learner.frequency.reset, p.learner.frequency.reset);
  EXPECT_EQ(s.learner.frequency.pulse_release, p.learner.frequency.pulse_release);
  EXPECT_EQ(s.learner.trigger_rearm, p.learner.trigger_rearm);
}

// What keeps the paper-sine variant off the frequency: eq. 8 read as printed. With the sine form
// of eq. 3 and every other paper value, the level-wise reset leaves a about 10% off after 60000
// steps (it settles at 1/(T - pulse width)); the rising-edge reset alone brings it within 1%.
TEST(ControllerVariants, PaperSineIsOffTheFrequencyBecauseOfTheLevelWiseReset) {
  for (CpgKind kind : {CpgKind::kMatsuoka, CpgKind::kVanDerPol}) {
    ControllerConfig config = FindControllerVariant("paper-sine")->config(kind, Gait::kWave);
    double error[2] = {0, 0};
    for (int edge = 0; edge < 2; ++edge) {
      config.learner.frequency.reset = edge == 1 ? ResetMode::kEdge : ResetMode::kLevel;
      AnyController c = MakeController(kind, config, 1);
      for (int k = 0; k < 60000; ++k) StepController(c, 0.01);
      error[edge] = Evaluate(c, 0.01).frequency_error;
    }
    std::printf("%s paper-sine |aT - 1|: level-wise reset %.4f, rising-edge reset %.4f\n", std::string(CpgName(kind)).c_str(),
                error[0], error[1]);
    EXPECT_GT(error[0], 0.05) << CpgName(kind);
    EXPECT_LT(error[1], 0.01) << CpgName(kind);
  }
}

TEST(ControllerVariants, EveryConfigurationIsInsideTheParameterRanges) {
  for (const ControllerVariant& v : ControllerVariants())
    for (CpgKind kind : kKinds) {
      const AnyController c = MakeController(kind, v.config(kind, Gait::kTripod), 1);
      for (std::string_view name : ParameterNames(kind)) {
        const auto value = GetParameter(c, name);
        ASSERT_TRUE(value.has_value()) << v.name << " " << name;
        EXPECT_EQ(CheckParameter(kind, name, *value), ParameterCheck::kOk) << v.name << " " << name << " = " << *value;
      }
    }
}

TEST(ControllerVariants, HandSetRowsAreMarkedAndOnlyTheToldOneIsTold) {
  int hand_set = 0;
  for (const ControllerVariant& v : ControllerVariants()) {
    if (v.method == ControllerMethod::kHandSet) ++hand_set;
    if (v.told_of_events) {
      EXPECT_EQ(v.method, ControllerMethod::kHandSet) << v.name;
    }
  }
  EXPECT_GE(hand_set, 1);
  EXPECT_EQ(FindControllerVariant("reference")->method, ControllerMethod::kHandSet);
  EXPECT_FALSE(FindControllerVariant("reference")->told_of_events);
  EXPECT_EQ(ControllerMethodName(ControllerMethod::kHandSet), "hand-set");
}

TEST(ControllerVariants, RobustIsTheDefaultPresetsConfig) {
  const ControllerVariant& v = *FindControllerVariant("robust");
  for (CpgKind kind : kKinds)
    for (Gait gait : kGaits) {
      const ControllerConfig a = v.config(kind, gait), b = MakeConfig(kind, gait, kDefaultPreset);
      EXPECT_EQ(a.learner.trigger_dominance, b.learner.trigger_dominance);
      EXPECT_EQ(a.learner.pivot.reanchor_near_pass, b.learner.pivot.reanchor_near_pass);
      EXPECT_EQ(a.learner.fallback_lift_off, b.learner.fallback_lift_off);
      EXPECT_EQ(a.learner.trigger_confirm, b.learner.trigger_confirm);
      EXPECT_EQ(a.learner.frequency.kappa, b.learner.frequency.kappa);
      EXPECT_GT(a.learner.trigger_dominance, 0.0);  // the mechanisms are on
    }
}

}  // namespace
}  // namespace gaitgen
