// bench_world: the Bullet world step (physics + controller + measures) and a whole 60 s walk.
//
// BM_WorldStep: one Walker::Step (one physics step of WorldParams::physics_step_s with the
// controller steps it maps to and the gait measures), on a walker built, taught and settled once
// outside the timing. Variants for side-by-side figures on the same load:
// /bullet-contact-rows with Bullet's own contact rows (joint_space_contact_response off; the
// default before the 10-seed accuracy check), /bullet-servo-rows with the
// iterations and the servos as Bullet's (compact_solver_rows and one_sided_servo_rows off: the
// world before issue 15's servo rows). BM_Walk60s: a whole RunWalk of 60 s walking, learning
// first (20000 controller steps) as `gaitgen walk` does, world construction included. Both
// report `realtime_x`: simulated walking seconds per wall-clock second (issue 15's target for
// the step: >= 300).

#include <benchmark/benchmark.h>

#include "bench_context.hpp"
#include "gaitgen/world/walker.hpp"

namespace gaitgen::bench {
namespace {

/// Walking time of BM_Walk60s, s.
constexpr double kWalkSeconds = 60.0;
/// Physics steps taken before BM_WorldStep times, so the gait is past its first cycles.
constexpr int kWarmupSteps = 240;

/// The solver parts of a BM_WorldStep variant.
enum class Rows { kWorld, kBulletContacts, kBulletServos };

void BM_WorldStep(benchmark::State& st, Rows rows) {
  world::WalkConfig config = world::MakeWalkConfig(CpgKind::kMatsuoka, Gait::kTripod, 1);
  if (rows == Rows::kBulletContacts) config.world.joint_space_contact_response = false;
  if (rows == Rows::kBulletServos) {
    config.world.compact_solver_rows = false;
    config.world.one_sided_servo_rows = false;
    config.world.joint_space_contact_response = false;
  }
  world::Walker walker(config);
  for (int k = 0; k < kWarmupSteps; ++k) walker.Step();
  const double step_s = walker.config().world.physics_step_s;
  for (auto _ : st) {
    walker.Step();
    benchmark::ClobberMemory();
  }
  if (walker.diverged()) st.SkipWithError("the walk diverged; the timing is of a stopped world");
  st.SetItemsProcessed(st.iterations());
  st.counters["realtime_x"] = benchmark::Counter(static_cast<double>(st.iterations()) * step_s, benchmark::Counter::kIsRate);
}

void BM_Walk60s(benchmark::State& st, CpgKind cpg) {
  world::WalkConfig config = world::MakeWalkConfig(cpg, Gait::kTripod, 1);
  config.duration_s = kWalkSeconds;
  double distance = 0.0;
  for (auto _ : st) {
    const world::WalkResult r = world::RunWalk(config);
    // (DoNotOptimize on the struct: benchmark 1.7.1's "+m,r" form on a double read afterwards
    // miscompiles with GCC 12.)
    benchmark::DoNotOptimize(r.measures);
    distance = r.measures.distance_m;
  }
  st.SetItemsProcessed(st.iterations());
  st.counters["realtime_x"] =
      benchmark::Counter(static_cast<double>(st.iterations()) * kWalkSeconds, benchmark::Counter::kIsRate);
  st.counters["distance_m"] = distance;
}

void RegisterAll() {
  benchmark::RegisterBenchmark("BM_WorldStep", BM_WorldStep, Rows::kWorld);
  benchmark::RegisterBenchmark("BM_WorldStep/bullet-contact-rows", BM_WorldStep, Rows::kBulletContacts);
  benchmark::RegisterBenchmark("BM_WorldStep/bullet-servo-rows", BM_WorldStep, Rows::kBulletServos);
  benchmark::RegisterBenchmark("BM_Walk60s", BM_Walk60s, CpgKind::kMatsuoka)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_Walk60s/vdp", BM_Walk60s, CpgKind::kVanDerPol)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_Walk60s/coupled-matsuoka", BM_Walk60s, CpgKind::kCoupledMatsuoka)
      ->Unit(benchmark::kMillisecond);
}

}  // namespace
}  // namespace gaitgen::bench

int main(int argc, char** argv) {
  gaitgen::bench::RegisterAll();
  return gaitgen::bench::RunRegisteredBenchmarks(argc, argv);
}
