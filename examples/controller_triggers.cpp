// Step a controller and read its triggers: a fixed-size Controller<Matsuoka> (no variant, no
// allocation per step, what a robot's control loop would hold) learns for 20000 steps, then runs
// two more gait periods while the lift-off triggers of the six legs are collected. Each trigger
// is the moment a leg's RBF output peaked (reported one step late); in a tripod gait legs
// 1, 3, 6 (left front, left hind, right middle) lift off together and half a period later 2, 4, 5. Uses gaitgen::core only.

#include <cstdint>
#include <cstdio>
#include <variant>
#include <vector>

#include "gaitgen/core/controller.hpp"

int main() {
  using Ctl = gaitgen::Controller<gaitgen::Matsuoka>;
  const gaitgen::ControllerConfig config =
      gaitgen::MakeConfig(gaitgen::CpgKind::kMatsuoka, gaitgen::Gait::kTripod, gaitgen::kDefaultPreset);
  // MakeController returns the variant; take the fixed-size controller out of it.
  Ctl c = std::get<Ctl>(gaitgen::MakeController(gaitgen::CpgKind::kMatsuoka, config, /*seed=*/1));
  constexpr double kDt = 0.01;
  for (int i = 0; i < 20000; ++i) c.Step(kDt);

  const double period = 1.0 / c.state.learner.frequency.a;  // CPG time units
  const int steps = static_cast<int>(2.0 * period / kDt);
  std::printf("learned period %.3f time units; lift-offs over the next two periods:\n", period);
  std::vector<int> lift_offs(gaitgen::kLegs, 0);
  for (int k = 0; k < steps; ++k) {
    c.Step(kDt);
    const std::uint8_t triggers = c.state.learner.triggers;  // bit i: leg i + 1 lifts off now
    if (triggers == 0) continue;
    std::printf("  t = %6.2f  legs", (k + 1) * kDt);
    for (int i = 0; i < gaitgen::kLegs; ++i)
      if (((triggers >> i) & 1u) != 0) {
        std::printf(" %d", i + 1);
        ++lift_offs[static_cast<std::size_t>(i)];
      }
    std::printf("\n");
  }
  // Over two periods every leg lifts off twice (once per period), give or take the window's edges.
  bool every_leg = true;
  for (int n : lift_offs) every_leg = every_leg && n >= 1 && n <= 3;
  std::printf("%s\n", every_leg ? "every leg lifts off once per period" : "some leg did not lift off as expected");
  return every_leg ? 0 : 1;
}
