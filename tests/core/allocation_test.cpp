// Proves the per-step path allocates nothing: this test binary counts every operator new
// (tests/common/allocation_counter.hpp).

#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "gaitgen/core/controller.hpp"
#include "gaitgen/core/convergence.hpp"
#include "gaitgen/core/measures.hpp"
#include "gaitgen/core/reference_controller.hpp"

namespace gaitgen {
namespace {

TEST(Allocation, ControllerStepsAllocateNothing) {
  for (CpgKind kind : {CpgKind::kMatsuoka, CpgKind::kVanDerPol, CpgKind::kCoupledMatsuoka}) {
    for (Preset preset : {Preset::kPlain, Preset::kRobust}) {
      AnyController x = MakeController(kind, MakeConfig(kind, Gait::kWave, preset), 1);
      // Van der Pol learns first and then drops ζ to 1, so the robust preset's pivot re-anchors
      // inside the counted steps (seed 3 strands its pivot; tests/core/robust_preset_test.cpp).
      const bool drop = kind == CpgKind::kVanDerPol;
      if (drop) {
        x = MakeController(kind, MakeConfig(kind, Gait::kWave, preset), 3);
        for (int k = 0; k < 60000; ++k) StepController(x, 0.01);
        SetParameter(x, "zeta", 1.0);
      }
      PeriodMeter meter;
      PeakTracker peaks;
      const long before = gaitgen::testing::AllocationCount();
      for (int k = 0; k < (drop ? 20000 : 5000); ++k) {
        StepController(x, 0.01, CpgVector::Constant(1e-3));
        const ControllerSnapshot s = Snapshot(x);
        meter.Update(PeriodSignal(s), k * 0.01);
        peaks.Update(s.triggers, k * 0.01, 0.01);
      }
      EXPECT_EQ(gaitgen::testing::AllocationCount() - before, 0) << CpgName(kind) << " " << PresetName(preset);
      if (drop && preset == Preset::kRobust) {
        EXPECT_GE(std::get<Controller<VanDerPol>>(x).state.learner.frequency.reanchors, 1);
      }
    }
  }
}

TEST(Allocation, NLegControllersAndLegMasksAllocateNothing) {
  // Four and eight legs, and a leg mask set and cleared between steps (what the world does when a
  // leg fails and comes back), with the convergence detector judging every step.
  for (const GaitPattern& pattern : {*MakeNamedGaitPattern(4, Gait::kWalk), *MakeNamedGaitPattern(8, Gait::kWave)}) {
    AnyController x = MakeController(CpgKind::kMatsuoka, MakeConfig(CpgKind::kMatsuoka, pattern, Preset::kPlain), 1);
    ConvergenceDetector d;
    const long before = gaitgen::testing::AllocationCount();
    for (int k = 0; k < 6000; ++k) {
      if (k == 2000) SetLegMask(x, static_cast<LegMask>(AllLegs(pattern.n_legs) & ~1u));
      if (k == 4000) SetLegMask(x, AllLegs(pattern.n_legs));
      StepController(x, 0.01);
      d.Update(Snapshot(x), LearnerParamsOf(x).gait, k * 0.01, 0.01);
    }
    EXPECT_EQ(gaitgen::testing::AllocationCount() - before, 0) << pattern.n_legs << " legs";
  }
}

TEST(Allocation, ReferenceControllerStepsAllocateNothing) {
  for (CpgKind kind : {CpgKind::kMatsuoka, CpgKind::kVanDerPol, CpgKind::kCoupledMatsuoka}) {
    ReferenceController r = MakeReferenceController(kind, MakeConfig(kind, Gait::kWave, Preset::kPlain), 1);
    const long before = gaitgen::testing::AllocationCount();
    // Through every stage: measuring, placing, placed, a gait switch and a recalibration.
    for (int k = 0; k < 12000; ++k) {
      if (k == 6000) SetGait(r.controller, Gait::kTripod);
      if (k == 8000) Recalibrate(r);
      StepReference(r, 0.01, CpgVector::Constant(1e-3));
    }
    EXPECT_EQ(gaitgen::testing::AllocationCount() - before, 0) << CpgName(kind);
    EXPECT_GE(r.state.placements, 2) << CpgName(kind);
  }
}

TEST(Allocation, TheCounterSeesAllocations) {
  // The proof above means something only if this binary's counter works.
  const long before = gaitgen::testing::AllocationCount();
  // Through a volatile pointer: the compiler may drop a new/delete pair it can see whole, now that
  // the counting operator new is in another translation unit (allocation_counter.cpp).
  std::vector<int>* volatile p = new std::vector<int>(100);
  delete p;
  EXPECT_GE(gaitgen::testing::AllocationCount() - before, 2);
}

}  // namespace
}  // namespace gaitgen
