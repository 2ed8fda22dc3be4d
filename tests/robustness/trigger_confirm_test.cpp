// The nightly's vdp-transition-noise and vdp-wave-noise at the scenario level (issue 10): with the
// default (robust) preset, Van der Pol transition and wave re-converge under observation noise
// σ = 0.01 because a lift-off peak is confirmed (trigger_confirm 0.025), and do not without it
// (`set: {trigger_confirm: 0}`): the hind legs then lift off on the first of the noise's local
// maxima, about 1.15 rad early.

#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "gaitgen/robustness/run.hpp"

namespace gaitgen::robustness {
namespace {

/// The nightly's noise scenario for `gait` with `set` added, shortened to the noise event (500
/// time units of learning, 300 under the noise).
Scenario NoiseScenario(const std::string& gait, const std::string& set) {
  const std::string text = "suite: t\nscenarios:\n  - {name: a, cpg: vdp, gait: " + gait + ", duration: 800" + set +
                           ", events: [{at: 500, noise: {sigma: 0.01}}]}\n";
  return ParseSuite(text, "test.yaml").scenarios.at(0);
}

TEST(TriggerConfirm, VanDerPolTransitionAndWaveReconvergeUnderNoiseOnlyWithAConfirmedPeak) {
  for (const std::string gait : {"transition", "wave"}) {
    const Scenario with = NoiseScenario(gait, "");
    const Scenario without = NoiseScenario(gait, ", set: {trigger_confirm: 0}");
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      const RunResult r = RunScenario(with, seed, 0, "", "");
      ASSERT_EQ(r.status, "ok") << r.reason;
      ASSERT_TRUE(r.events[0].converged_before) << gait << " seed " << seed;
      EXPECT_TRUE(r.events[0].reconverged) << gait << " seed " << seed;
      EXPECT_LE(r.events[0].timing_error_after, with.tolerances.timing) << gait << " seed " << seed;
      const RunResult n = RunScenario(without, seed, 0, "", "");
      ASSERT_EQ(n.status, "ok") << n.reason;
      ASSERT_TRUE(n.events[0].converged_before) << gait << " seed " << seed;
      EXPECT_FALSE(n.events[0].reconverged) << gait << " seed " << seed;
      EXPECT_GT(n.events[0].timing_error_after, without.tolerances.timing) << gait << " seed " << seed;
    }
  }
}

}  // namespace
}  // namespace gaitgen::robustness
