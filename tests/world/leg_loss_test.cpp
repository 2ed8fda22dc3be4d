#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "gaitgen/world/leg_loss.hpp"
#include "gaitgen/world/walker.hpp"

namespace gaitgen::world {
namespace {

TEST(LegLossExplore, DISABLED_Series) {
  const char* g = std::getenv("G");
  const Gait gait = g ? *ParseGait(g) : Gait::kTripod;
  const int leg = std::getenv("LEG") ? std::atoi(std::getenv("LEG")) : 4;
  const int leg2 = std::getenv("LEG2") ? std::atoi(std::getenv("LEG2")) : -1;
  for (LegAdapt adapt : {LegAdapt::kOff, LegAdapt::kTold}) {
    WalkConfig c = MakeWalkConfig(CpgKind::kMatsuoka, gait, std::getenv("SEED") ? std::atoi(std::getenv("SEED")) : 1);
    c.adapt = adapt;
    if (std::getenv("NS")) c.world.loss.neighbour_shift = std::atof(std::getenv("NS"));
    if (std::getenv("BS")) c.world.loss.body_shift_m = std::atof(std::getenv("BS"));
    Walker w(c);
    const double h = w.config().world.physics_step_s;
    double last = 0;
    std::array<long, 6> trig{};
    std::printf("%s:", std::string(LegAdaptName(adapt)).c_str());
    for (long k = 0; k < std::lround(30.0 / h); ++k) {
      if (k == std::lround(10.0 / h)) { w.SetLegEnabled(leg, false); if (leg2 >= 0) w.SetLegEnabled(leg2, false); }
      w.Step();
      for (int i = 0; i < 6; ++i) trig[i] += (w.triggers() >> i) & 1;
      if (adapt == LegAdapt::kTold && k > std::lround(9.5 / h) && k < std::lround(18 / h) && k % 50 == 0)
        std::printf("\n   t %.1f order %.3f", w.time(), OrderError(LearnerParamsOf(w.controller()).gait, Snapshot(w.controller()).phases));
      if ((k + 1) % 200 == 0) {
        const double d = w.Measures().distance_m;
        std::printf(" %.3f", (d - last) / 2.0);
        last = d;
      }
    }
    const WalkMeasures m = w.Measures();
    std::printf("\n  heading %.3f lateral %.3f body_h %.3f", m.heading_change_rad, m.lateral_drift_m, m.body_height_m);
    std::printf("\n  fell %d margin min %.3f pos %.3f swingfrac %.3f trig %ld %ld %ld %ld %ld %ld\n", m.fell, m.stability_margin_min_m,
                m.stability_positive_fraction, LearnerParamsOf(w.controller()).gait.SwingFraction(), trig[0], trig[1], trig[2], trig[3], trig[4], trig[5]);
  }
}

TEST(LegLossExplore, DISABLED_Errors) {
  for (LegAdapt adapt : {LegAdapt::kOff, LegAdapt::kTold, LegAdapt::kDetect}) {
    WalkConfig c = MakeWalkConfig(CpgKind::kMatsuoka, Gait::kTripod, 1);
    c.adapt = adapt;
    Walker w(c);
    const double h = w.config().world.physics_step_s;
    double max_intact = 0.0;
    double d0 = 0, t0 = 0;
    for (long k = 0; k < std::lround(30.0 / h); ++k) {
      if (k == std::lround(10.0 / h)) { w.SetLegEnabled(4, false); d0 = w.Measures().distance_m; t0 = w.time(); }
      w.Step();
      if (k < std::lround(10.0 / h) && k > 100) for (double e : w.tracking_errors()) max_intact = std::max(max_intact, e);
      if (k % 20 == 0 && k > std::lround(9.5 / h) && k < std::lround(12.0 / h))
        std::printf("t %.2f e4 %.3f mask %x margin %.4f\n", w.time(), w.tracking_errors()[4], w.load_mask(), w.stability_margin());
    }
    const WalkMeasures m = w.Measures();
    std::printf("%s: max intact err %.3f, speed after %.4f before %.4f, fell %d, margin min %.4f pos %.3f drops %ld false %ld\n",
                std::string(LegAdaptName(adapt)).c_str(), max_intact, (m.distance_m - d0) / (w.time() - t0), d0 / t0, m.fell,
                m.stability_margin_min_m, m.stability_positive_fraction, m.legs_dropped, m.false_drops);
  }
}

}  // namespace
}  // namespace gaitgen::world
