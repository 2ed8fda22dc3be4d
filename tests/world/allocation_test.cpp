// Proves a walking step allocates nothing once the world is warmed up: this test binary counts
// every operator new and, through Bullet's allocator hook, every Bullet allocation.

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <vector>

#include <LinearMath/btAlignedAllocator.h>

#include "gaitgen/world/walker.hpp"

namespace {
std::atomic<long> g_allocations{0};

void* CountedBulletAlloc(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(size);
}
void BulletFree(void* p) { std::free(p); }

/// Installs the Bullet hook before any Bullet object exists (a global constructor runs before main).
struct InstallBulletHook {
  InstallBulletHook() { btAlignedAllocSetCustom(CountedBulletAlloc, BulletFree); }
} g_install;
}  // namespace

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace gaitgen::world {
namespace {

/// Walking before counting, s: every contact configuration the gait uses has been seen once, so
/// Bullet's pools and arrays have reached their working size.
constexpr double kWarmUp = 8.0;
/// Walking while counting, s.
constexpr double kCounted = 10.0;

TEST(Allocation, WalkingStepsAllocateNothingAfterWarmUp) {
  for (Gait g : {Gait::kTripod, Gait::kWave}) {
    Walker w(MakeWalkConfig(CpgKind::kMatsuoka, g, 1));
    const double h = w.config().world.physics_step_s;
    for (long k = 0; k < std::lround(kWarmUp / h); ++k) w.Step();
    const long before = g_allocations.load();
    for (long k = 0; k < std::lround(kCounted / h); ++k) w.Step();
    EXPECT_EQ(g_allocations.load() - before, 0) << GaitName(g);
    EXPECT_FALSE(w.diverged());
  }
}

TEST(Allocation, WalkingOnFiveLegsAllocatesNothingToldOrDetected) {
  // A leg lost mid-walk: telling the controller (SetLegMask), the detector, the adapted stance and
  // the stability margin run in the per-step path.
  for (LegAdapt adapt : {LegAdapt::kTold, LegAdapt::kDetect}) {
    WalkConfig c = MakeWalkConfig(CpgKind::kMatsuoka, Gait::kTripod, 1);
    c.adapt = adapt;
    Walker w(c);
    const double h = w.config().world.physics_step_s;
    for (long k = 0; k < std::lround(4.0 / h); ++k) w.Step();
    w.SetLegEnabled(kMiddleLeft, false);
    // The limp leg's links meet the ground in new ways: Bullet's contact pools grow for a while.
    for (long k = 0; k < std::lround(3.0 * kWarmUp / h); ++k) w.Step();
    const long before = g_allocations.load();
    for (long k = 0; k < std::lround(kCounted / h); ++k) w.Step();
    EXPECT_EQ(g_allocations.load() - before, 0) << LegAdaptName(adapt);
    EXPECT_NE(w.load_mask(), kAllLegs) << LegAdaptName(adapt);
  }
}

TEST(Allocation, TheCountersSeeAllocations) {
  // The proof above means something only if this binary's counters work, for both kinds.
  long before = g_allocations.load();
  auto* p = new std::vector<int>(100);
  delete p;
  EXPECT_GE(g_allocations.load() - before, 2);
  before = g_allocations.load();
  void* b = btAlignedAlloc(64, 16);
  btAlignedFree(b);
  EXPECT_EQ(g_allocations.load() - before, 1);
}

}  // namespace
}  // namespace gaitgen::world
