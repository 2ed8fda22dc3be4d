// The walker's input checks and the measures of a walk shorter than the transient (the hostile
// review of the non-suite commands, findings 1 and 10).

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "gaitgen/world/walker.hpp"

namespace gaitgen::world {
namespace {

/// The message of the std::invalid_argument that constructing a walker with `c` throws ("" if none).
std::string Refusal(const WalkConfig& c) {
  try {
    Walker w(c);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return {};
}

// 1e300 used to loop for ever in the first physics step (the CPG time debt never drains).
TEST(WalkerInput, CpgTimePerSecondOutsideItsRangeIsRefused) {
  for (double cpt : {1e300, 1e5, 1e-300, 0.001}) {
    WalkConfig c = MakeWalkConfig(CpgKind::kMatsuoka, Gait::kTripod, 1);
    c.duration_s = 0.1;
    c.learn_iterations = 10;
    c.cpg_time_per_second = cpt;
    const std::string why = Refusal(c);
    EXPECT_NE(why.find("cpg_time_per_second"), std::string::npos) << cpt << ": " << why;
    EXPECT_NE(why.find("[0.01, 1000]"), std::string::npos) << why;
  }
}

TEST(WalkerInput, FrictionAboveTenIsRefused) {
  WalkConfig c = MakeWalkConfig(CpgKind::kMatsuoka, Gait::kTripod, 1);
  c.world.ground_friction = 11.0;
  EXPECT_NE(Refusal(c).find("world.ground_friction = 11"), std::string::npos) << Refusal(c);
}

// The maxima are measured after the transient, as the body height: a walk that ends within it
// reports NaN for all of them (it reported 0 rad).
TEST(WalkerInput, WalkWithinTheTransientHasNoMaxima) {
  WalkConfig c = MakeWalkConfig(CpgKind::kMatsuoka, Gait::kTripod, 1);
  c.duration_s = 1.0;
  ASSERT_LT(c.duration_s, c.world.monitor.transient_s);
  const WalkMeasures m = RunWalk(c).measures;
  EXPECT_TRUE(std::isnan(m.body_height_m));
  EXPECT_TRUE(std::isnan(m.max_roll_rad));
  EXPECT_TRUE(std::isnan(m.max_pitch_rad));
  // Past the transient they are measured.
  c.duration_s = c.world.monitor.transient_s + 1.0;
  const WalkMeasures longer = RunWalk(c).measures;
  EXPECT_TRUE(std::isfinite(longer.max_roll_rad));
  EXPECT_TRUE(std::isfinite(longer.max_pitch_rad));
}

}  // namespace
}  // namespace gaitgen::world
