// The walk workload of the perf gate (ci/perf/workload.cpp): a short learn-first walk in the
// Bullet world, world construction, URDF loading, learning and settling included.

#include "gaitgen/world/walker.hpp"

/// Walking time of the gate's walk, s: long enough for a few gait cycles, short enough that
/// valgrind runs it in seconds.
constexpr double kShortWalkSeconds = 2.0;

/// Forward distance of the walk, m (the workload's checksum).
double ShortWalk() {
  gaitgen::world::WalkConfig config = gaitgen::world::MakeWalkConfig(gaitgen::CpgKind::kMatsuoka, gaitgen::Gait::kTripod, 1);
  config.duration_s = kShortWalkSeconds;
  return gaitgen::world::RunWalk(config).measures.distance_m;
}
