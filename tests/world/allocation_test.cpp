// Proves a walking step allocates nothing once the world is warmed up: this test binary counts
// every operator new and, through Bullet's allocator hook, every Bullet allocation.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <vector>

#include <LinearMath/btAlignedAllocator.h>

#include "allocation_counter.hpp"
#include "gaitgen/world/walker.hpp"

namespace {
void* CountedBulletAlloc(std::size_t size) {
  gaitgen::testing::CountAllocation();
  return std::malloc(size);
}
void BulletFree(void* p) { std::free(p); }

/// Installs the Bullet hook before any Bullet object exists (a global constructor runs before main).
struct InstallBulletHook {
  InstallBulletHook() { btAlignedAllocSetCustom(CountedBulletAlloc, BulletFree); }
} g_install;
}  // namespace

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
    const long before = gaitgen::testing::AllocationCount();
    for (long k = 0; k < std::lround(kCounted / h); ++k) w.Step();
    EXPECT_EQ(gaitgen::testing::AllocationCount() - before, 0) << GaitName(g);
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
    const long before = gaitgen::testing::AllocationCount();
    for (long k = 0; k < std::lround(kCounted / h); ++k) w.Step();
    EXPECT_EQ(gaitgen::testing::AllocationCount() - before, 0) << LegAdaptName(adapt);
    EXPECT_NE(w.load_mask(), kAllLegs) << LegAdaptName(adapt);
  }
}

TEST(Allocation, TheCountersSeeAllocations) {
  // The proof above means something only if this binary's counters work, for both kinds.
  long before = gaitgen::testing::AllocationCount();
  // Through a volatile pointer: the compiler may drop a new/delete pair it can see whole, now that
  // the counting operator new is in another translation unit (allocation_counter.cpp).
  std::vector<int>* volatile p = new std::vector<int>(100);
  delete p;
  EXPECT_GE(gaitgen::testing::AllocationCount() - before, 2);
  before = gaitgen::testing::AllocationCount();
  void* b = btAlignedAlloc(64, 16);
  btAlignedFree(b);
  EXPECT_EQ(gaitgen::testing::AllocationCount() - before, 1);
}

}  // namespace
}  // namespace gaitgen::world
