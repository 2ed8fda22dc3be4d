// Learn a gait: a Matsuoka CPG drives the self-organizing RBF layer for the paper's 20000 Euler
// steps of dt = 0.01, then the learned frequency and leg phases are printed with the measures the
// README's table uses (gaitgen::Evaluate). Uses gaitgen::core only.
//
//   learn_gait [tripod|transition|wave]

#include <cstdio>
#include <string_view>

#include "gaitgen/core/controller.hpp"
#include "gaitgen/core/measures.hpp"
#include "gaitgen/version.hpp"

int main(int argc, char** argv) {
  const std::string_view name = argc > 1 ? argv[1] : "tripod";
  const auto gait = gaitgen::ParseGait(name);
  if (!gait) {
    std::fprintf(stderr, "learn_gait: gait '%.*s': expected tripod, transition or wave\n", static_cast<int>(name.size()),
                 name.data());
    return 2;
  }
  const gaitgen::CpgKind cpg = gaitgen::CpgKind::kMatsuoka;
  gaitgen::AnyController controller =
      gaitgen::MakeController(cpg, gaitgen::MakeConfig(cpg, *gait, gaitgen::kDefaultPreset), /*seed=*/1);
  constexpr double kDt = 0.01;
  for (int i = 0; i < 20000; ++i) gaitgen::StepController(controller, kDt);

  const gaitgen::ControllerSnapshot s = gaitgen::Snapshot(controller);
  const gaitgen::LearningEvaluation e = gaitgen::Evaluate(controller, kDt);
  std::printf("gaitgen %s: Matsuoka CPG, %.*s gait, 20000 steps\n", gaitgen::kVersion, static_cast<int>(name.size()),
              name.data());
  std::printf("  learned a = %.4f, measured period T = %.4f, |aT - 1| = %.3f%%\n", s.a, e.period_measured,
              100.0 * e.frequency_error);
  std::printf("  phases (rad):");
  for (int i = 0; i < gaitgen::kLegs; ++i) std::printf(" %.3f", s.phases[i]);
  std::printf("\n  order error %.2e rad, timing error %.3f rad, min peak %.3f\n", e.order_error, e.timing_error,
              e.min_peak_activation);
  // Learned when the frequency is within 1% and the leg outputs peak in the gait's order.
  const bool learned = !e.diverged && e.frequency_error < 0.01 && e.order_error < 1e-3;
  std::printf("  %s\n", learned ? "learned" : "NOT learned");
  return learned ? 0 : 1;
}
