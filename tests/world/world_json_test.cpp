#include "gaitgen/world/world_json.hpp"

#include <gtest/gtest.h>

namespace gaitgen::world {
namespace {

TEST(WorldJson, MeasuresCarryEveryFieldTheWalkCommandPromises) {
  WalkMeasures m;
  m.distance_m = 3.5;
  m.duty_factor = {0.5, 0.51, 0.52, 0.53, 0.54, 0.55};
  m.icr_violations.contralateral = 1;
  m.icr_violations.ipsilateral = 2;
  m.icr_violations.order = 3;
  const Json j = WalkMeasuresJson(m);
  for (const char* key : {"distance_m", "mean_speed_mps", "lateral_drift_m", "heading_change_rad", "fell", "max_roll_rad",
                          "max_pitch_rad", "duty_factor", "icr_violations", "cost_of_transport", "sim_time_s", "wall_time_s"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_DOUBLE_EQ(j["distance_m"].get<double>(), 3.5);
  ASSERT_EQ(j["duty_factor"].size(), 6u);
  EXPECT_DOUBLE_EQ(j["duty_factor"][5].get<double>(), 0.55);
  EXPECT_EQ(j["icr_violations"]["contralateral"].get<long>(), 1);
  EXPECT_EQ(j["icr_violations"]["ipsilateral"].get<long>(), 2);
  EXPECT_EQ(j["icr_violations"]["order"].get<long>(), 3);
  EXPECT_EQ(j["icr_violations"]["total"].get<long>(), 6);
  // NaN (no forward motion: cost of transport undefined) is null, never an invalid number.
  EXPECT_TRUE(j["cost_of_transport"].is_null());
}

TEST(WorldJson, ResultHasConfigAndMeasuresAtTheTop) {
  const WalkConfig c = MakeWalkConfig(CpgKind::kVanDerPol, Gait::kWave, 9);
  WalkResult r;
  r.measures.distance_m = 1.0;
  const Json j = WalkResultJson(c, r);
  EXPECT_DOUBLE_EQ(j["distance_m"].get<double>(), 1.0);
  EXPECT_EQ(j["config"]["cpg"].get<std::string>(), "vdp");
  EXPECT_EQ(j["config"]["gait"].get<std::string>(), "wave");
  EXPECT_EQ(j["config"]["seed"].get<std::uint64_t>(), 9u);
  EXPECT_DOUBLE_EQ(j["config"]["cpg_time_per_second"].get<double>(), world::DefaultCpgTimePerSecond(CpgKind::kVanDerPol));
  EXPECT_TRUE(j.contains("controller_config"));
}

}  // namespace
}  // namespace gaitgen::world
