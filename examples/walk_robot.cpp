// Walk the robot: the Bullet hexapod (gaitgen::world) learns a tripod gait with a Matsuoka CPG,
// then walks 10 s on its lift-off triggers; prints the distance, speed and whether it fell.
//
//   walk_robot [URDF]
//
// URDF defaults to gaitgen::world::DefaultUrdfPath(): $GAITGEN_MODELS_DIR, else models/ in the
// share/gaitgen next to the running program (the installed layout; the build tree mirrors it).
// A program that lives elsewhere passes the installed file, <prefix>/share/gaitgen/models/
// phantomx/phantomx.urdf (CMake: ${gaitgen_DATA_DIR}/models/...).

#include <cstdio>
#include <exception>

#include "gaitgen/world/walker.hpp"

int main(int argc, char** argv) {
  gaitgen::world::WalkConfig config =
      gaitgen::world::MakeWalkConfig(gaitgen::CpgKind::kMatsuoka, gaitgen::Gait::kTripod, /*seed=*/1);
  config.duration_s = 10.0;
  if (argc > 1) config.urdf = argv[1];
  try {
    const gaitgen::world::WalkResult r = gaitgen::world::RunWalk(config);
    const gaitgen::world::WalkMeasures& m = r.measures;
    std::printf("walked %.1f s: %.2f m forward (%.3f m/s), drift %.2f m, %s\n", m.sim_time_s, m.distance_m, m.mean_speed_mps,
                m.lateral_drift_m, m.fell ? "FELL" : "did not fall");
    return m.fell || m.diverged || !(m.distance_m > 0.0) ? 1 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "walk_robot: %s\n", e.what());
    return 1;
  }
}
