#include "gaitgen/world/accuracy.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace gaitgen::world {
namespace {

/// Walking time of the cheap check, s: 10 s past the 5 s transient, about nine gait cycles.
/// `gaitgen world-accuracy` runs the whole comparison (60 s, every CPG x gait, seeds 1-3).
constexpr double kShortSeconds = 15.0;

TEST(Accuracy, AWalkAgainstItselfDiffersInNothing) {
  const AccuracyWalk a = MeasureAccuracyWalk(CpgKind::kMatsuoka, Gait::kTripod, 1, 8.0, WorldParams{});
  const AccuracyDifference d = Compare(a, a);
  EXPECT_EQ(d.distance_rel, 0.0);
  EXPECT_EQ(d.duty_abs, 0.0);
  EXPECT_EQ(d.height_abs_m, 0.0);
  EXPECT_EQ(d.roll_range_abs_rad, 0.0);
  EXPECT_EQ(d.pitch_range_abs_rad, 0.0);
  EXPECT_EQ(d.new_icr, 0);
  EXPECT_FALSE(d.new_fall);
  EXPECT_EQ(d.lift_off_mean_abs_s, 0.0);
  // Every leg lifted off several times in 8 s (a gait cycle is about 1.1 s).
  for (const auto& leg : a.lift_off_s) EXPECT_GE(leg.size(), 5u);
  EXPECT_GT(d.lift_offs_matched, 30);
  EXPECT_TRUE(WithinTolerances(d, AccuracyTolerances{}));
}

TEST(Accuracy, EachFigurePastItsBoundIsNamed) {
  const AccuracyTolerances tol;
  const auto why = [&](const AccuracyDifference& d) {
    std::string text;
    EXPECT_FALSE(WithinTolerances(d, tol, &text));
    return text;
  };
  AccuracyDifference d;
  d.distance_rel = -0.06;
  EXPECT_NE(why(d).find("distance"), std::string::npos);
  d = {};
  d.duty_abs = 0.021;
  EXPECT_NE(why(d).find("duty"), std::string::npos);
  d = {};
  d.duty_abs = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(why(d).find("duty"), std::string::npos);
  d = {};
  d.height_abs_m = 0.004;
  EXPECT_NE(why(d).find("height"), std::string::npos);
  d = {};
  d.pitch_range_abs_rad = 0.05;
  EXPECT_NE(why(d).find("pitch"), std::string::npos);
  d = {};
  d.new_icr = 1;
  EXPECT_NE(why(d).find("ICR"), std::string::npos);
  d = {};
  d.new_fall = true;
  EXPECT_NE(why(d).find("fell"), std::string::npos);
  d = {};
  d.lift_off_mean_abs_s = 0.03;
  EXPECT_NE(why(d).find("lift-off"), std::string::npos);
  d = {};
  d.distance_rel = 0.049;
  d.duty_abs = 0.019;
  d.new_icr = -2;  // fewer violations than the reference is no failure
  EXPECT_TRUE(WithinTolerances(d, tol));
}

TEST(Accuracy, WorldFieldsAreSetByNameAndCheckedForRange) {
  WorldParams w;
  SetWorldField(w, "physics_step_s", 0.005);
  SetWorldField(w, "solver_iterations", 7);
  EXPECT_EQ(w.physics_step_s, 0.005);
  EXPECT_EQ(w.solver_iterations, 7);
  EXPECT_THROW(SetWorldField(w, "physics_step_s", 0.0), std::invalid_argument);
  EXPECT_THROW(SetWorldField(w, "solver_iterations", 2.5), std::invalid_argument);
  EXPECT_THROW(SetWorldField(w, "no_such_field", 1.0), std::invalid_argument);
  SetWorldField(w, "joint_space_servo_response", 0);
  SetWorldField(w, "warm_start_factor", 1.0);
  SetWorldField(w, "joint_space_contact_response", 0);
  SetWorldField(w, "compact_solver_rows", 0);
  SetWorldField(w, "skip_distant_ground_pairs", 0);
  SetWorldField(w, "gravity_mps2", 9.8100098);
  SetWorldField(w, "servo_time_constant_s", 0.03);
  EXPECT_FALSE(w.joint_space_servo_response);
  EXPECT_FALSE(w.joint_space_contact_response);
  EXPECT_FALSE(w.compact_solver_rows);
  EXPECT_FALSE(w.skip_distant_ground_pairs);
  EXPECT_EQ(w.gravity_mps2, 9.8100098);
  EXPECT_EQ(w.servo_time_constant_s, 0.03);
  EXPECT_THROW(SetWorldField(w, "ground_friction", 0.0), std::invalid_argument);
  EXPECT_EQ(w.warm_start_factor, 1.0);
  EXPECT_THROW(SetWorldField(w, "one_sided_servo_rows", 2), std::invalid_argument);
  EXPECT_THROW(SetWorldField(w, "contact_erp", 0.0), std::invalid_argument);
  try {
    SetWorldField(w, "solver_iterations", 0);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("solver_iterations = 0"), std::string::npos) << e.what();
  }
}

TEST(Accuracy, EveryCpgAndGaitPerSeed) { EXPECT_EQ(AccuracyCases({1, 2, 3}).size(), 27u); }

/// The world's default settings (the fast ones) against the reference on short walks of two
/// CPGs and two gaits: every figure within the tolerances the README states. The same for the
/// world with Bullet's own contact rows (joint_space_contact_response off, the default before
/// the 10-seed check of README "World speed and accuracy").
class DefaultWorldAgainstReference : public ::testing::TestWithParam<AccuracyCase> {};

TEST_P(DefaultWorldAgainstReference, StaysWithinTolerances) {
  const AccuracyCase c = GetParam();
  const AccuracyWalk ref = MeasureAccuracyWalk(c.cpg, c.gait, c.seed, kShortSeconds, ReferenceSetting().world);
  ASSERT_FALSE(ref.fell);
  ASSERT_FALSE(ref.diverged);
  WorldParams bullet_contact_rows = DefaultSetting().world;
  bullet_contact_rows.joint_space_contact_response = false;
  ASSERT_TRUE(DefaultSetting().world.joint_space_contact_response);
  for (const WorldParams& world : {DefaultSetting().world, bullet_contact_rows}) {
    const AccuracyWalk now = MeasureAccuracyWalk(c.cpg, c.gait, c.seed, kShortSeconds, world);
    const AccuracyDifference d = Compare(now, ref);
    std::string why;
    EXPECT_TRUE(WithinTolerances(d, AccuracyTolerances{}, &why))
        << why << " (joint-space contact rows " << world.joint_space_contact_response << ")";
    EXPECT_GT(d.lift_offs_matched, 50);
  }
}

INSTANTIATE_TEST_SUITE_P(Walks, DefaultWorldAgainstReference,
                         ::testing::Values(AccuracyCase{CpgKind::kMatsuoka, Gait::kTripod, 1},
                                           AccuracyCase{CpgKind::kVanDerPol, Gait::kWave, 2}));

}  // namespace
}  // namespace gaitgen::world
