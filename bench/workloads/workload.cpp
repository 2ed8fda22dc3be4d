// bench_perf_workload: the fixed workloads of the CI performance gate (ci/perf-gate).
//
//   bench_perf_workload <workload>      runs one workload, prints "<workload> checksum <value>"
//   bench_perf_workload --list          prints the workload names, one a line
//
// Each workload is deterministic (fixed seed, no clock, no threads), so the number of instructions
// valgrind counts inside gaitgen_perf_measured_region is a function of the code and the toolchain only. The gate
// counts only that region (callgrind --toggle-collect=gaitgen_perf_measured_region): process
// start-up, argument parsing and printing are not part of a workload.
//
// Built a second time by tests/ci with GAITGEN_PERF_INJECTED_SLOWDOWN defined: every controller
// step then also takes a full Snapshot of the controller (a realistic regression, a copy of every
// quantity per step), which the gate must catch.

#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <string_view>
#include <vector>

#include "gaitgen/core/controller.hpp"
#include "gaitgen/core/controller_batch.hpp"

#ifdef GAITGEN_PERF_HAVE_WORLD
#include "gaitgen/world/walker.hpp"
#endif

namespace {

/// The paper's Euler step, CPG time units.
constexpr double kDt = 0.01;
/// The paper's learning run.
constexpr int kLearningIterations = 20000;
/// Controllers and steps of the batch workload.
constexpr int kBatchControllers = 64;
constexpr int kBatchSteps = 1000;
/// Fixed seed of every workload.
constexpr std::uint64_t kSeed = 1;

/// One controller step as the workloads take it; the slowed build adds the injected regression.
void StepOnce(gaitgen::AnyController& c) {
  gaitgen::StepController(c, kDt);
#ifdef GAITGEN_PERF_INJECTED_SLOWDOWN
  volatile double sink = gaitgen::Snapshot(c).a;
  (void)sink;
#endif
}

/// A whole learning run of `kind` (the computation of `gaitgen learn` without evaluation or I/O).
double LearningRun(gaitgen::CpgKind kind) {
  gaitgen::AnyController c =
      gaitgen::MakeController(kind, gaitgen::MakeConfig(kind, gaitgen::Gait::kTripod, gaitgen::kDefaultPreset), kSeed);
  for (int k = 0; k < kLearningIterations; ++k) StepOnce(c);
  return gaitgen::Snapshot(c).a;
}

/// kBatchControllers Matsuoka controllers (seeds 1..N) stepped together kBatchSteps times.
double BatchRun() {
  using gaitgen::Controller;
  using gaitgen::Matsuoka;
  const auto config = gaitgen::MakeConfig(gaitgen::CpgKind::kMatsuoka, gaitgen::Gait::kTripod, gaitgen::kDefaultPreset);
  auto make = [&](std::uint64_t seed) {
    return std::get<Controller<Matsuoka>>(gaitgen::MakeController(gaitgen::CpgKind::kMatsuoka, config, seed));
  };
  gaitgen::ControllerBatch<Matsuoka> batch(make(kSeed).params, kBatchControllers);
  for (int i = 0; i < kBatchControllers; ++i) batch.Set(i, make(kSeed + static_cast<std::uint64_t>(i)).state);
  for (int k = 0; k < kBatchSteps; ++k) {
    batch.Step(kDt);
#ifdef GAITGEN_PERF_INJECTED_SLOWDOWN
    volatile double sink = batch.Get(k % kBatchControllers).learner.frequency.a;
    (void)sink;
#endif
  }
  double sum = 0.0;
  for (int i = 0; i < kBatchControllers; ++i) sum += batch.Get(i).learner.frequency.a;
  return sum;
}

}  // namespace

#ifdef GAITGEN_PERF_HAVE_WORLD
/// A short walk in the Bullet world (bench/workloads/walk_workload.cpp).
double ShortWalk();
#endif

namespace {

struct Workload {
  std::string_view name;
  std::function<double()> run;
};

std::vector<Workload> Workloads() {
  std::vector<Workload> w = {
      {"learn-matsuoka", [] { return LearningRun(gaitgen::CpgKind::kMatsuoka); }},
      {"learn-vdp", [] { return LearningRun(gaitgen::CpgKind::kVanDerPol); }},
      {"learn-coupled-matsuoka", [] { return LearningRun(gaitgen::CpgKind::kCoupledMatsuoka); }},
      {"batch-matsuoka", BatchRun},
  };
#ifdef GAITGEN_PERF_HAVE_WORLD
  w.push_back({"walk-short", ShortWalk});
#endif
  return w;
}

}  // namespace

/// The region the gate counts. extern "C" and never inlined, so callgrind finds it by name.
extern "C" __attribute__((noinline)) double gaitgen_perf_measured_region(const void* workload) {
  return static_cast<const Workload*>(workload)->run();
}

int main(int argc, char** argv) {
  const std::vector<Workload> all = Workloads();
  if (argc == 2 && std::strcmp(argv[1], "--list") == 0) {
    for (const Workload& w : all) std::printf("%.*s\n", static_cast<int>(w.name.size()), w.name.data());
    return 0;
  }
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <workload> | --list\n", argv[0]);
    return 2;
  }
  for (const Workload& w : all) {
    if (w.name != argv[1]) continue;
    const double checksum = gaitgen_perf_measured_region(&w);
    std::printf("%s checksum %.17g\n", argv[1], checksum);
    return std::isfinite(checksum) ? 0 : 1;
  }
  std::fprintf(stderr, "%s: unknown workload '%s' (expected one of:", argv[0], argv[1]);
  for (const Workload& w : all) std::fprintf(stderr, " %.*s", static_cast<int>(w.name.size()), w.name.data());
  std::fprintf(stderr, ")\n");
  return 2;
}
