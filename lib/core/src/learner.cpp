// StepLearner: the learning step of controller.hpp, compiled once per instruction set and
// chosen at run time (SetControllerIsa, simd.hpp), like ControllerBatch's step. The leg quantities run on
// vectors of legs of the path's width (simd::Legs): three SSE2 vectors, two AVX2 vectors or one
// AVX-512 vector hold the six legs.

#include "gaitgen/core/controller.hpp"
#include "gaitgen/core/lift_off.hpp"

namespace gaitgen {
namespace {

template <int D, class V>
GAITGEN_SIMD_INLINE void StepLearnerBody(const LearnerParams& p, LearnerState<D>& s, const Eigen::Matrix<double, D, 1>& y,
                                         double dt) {
  // Lift-off ordering (eq. 3) first: it needs only the phases, and the phases' dependency chain
  // from one step to the next is the step's longest, so it should start as early as it can.
  simd::Legs<V> phases = simd::LoadLegs<V>(s.phases.data());
  const simd::Legs<V> velocity = p.ordering.form == OrderingForm::kSine
                                     ? SinePhaseVelocity<V>(p.ordering, p.gait, phases)
                                     : simd::LoadLegs<V>(PhaseVelocity(p.ordering, p.gait, s.phases).data());
  AdvancePhases<V>(phases, velocity, dt);
  simd::StoreLegs<V>(s.phases.data(), phases);
  // Pivot neuron and its pulse (eqs. 4–7), frequency and phase estimate (eqs. 8–10).
  const double d2 = StepPivotNeuron(p.pivot, s.pivot, y, dt);
  s.pivot_activation = simd::ExpUpTo709<simd::Vec<2>>(simd::Splat<simd::Vec<2>>(-p.rbf.psi * d2))[0];
  s.pulse = StepFrequencyEstimator(p.frequency, s.frequency, s.pivot_activation, dt);
  // Pulses overdue by reanchor_periods: the pivot sits where the cycle no longer passes.
  if (s.frequency.s < 1.0 - p.pivot.reanchor_periods * s.frequency.reanchor_backoff && p.pivot.reanchor_periods > 0.0) {
    ReanchorPivot(s.pivot, s.frequency, y);
    s.pulse = false;
  }
  s.phase_estimate = EstimatedPhase(s.frequency);
  // Target signals (eq. 2) and Grossberg learning (eq. 1).
  const simd::Legs<V> targets = TargetSignalLanes<V>(p.rbf, s.phase_estimate, phases);
  simd::StoreLegs<V>(s.targets.data(), targets);
  CenterRows<V, D> rows = LoadCenterRows<V, D>(s.centers);
  GrossbergLanes<V, D>(p.rbf, rows, y, targets, dt);
  StoreCenterRows<V, D>(s.centers, rows);
  // Leg outputs and their peaks.
  LegVector out;
  simd::StoreLegs<V>(out.data(), LegOutputLanes<V, D>(p.rbf, rows, y));
  s.triggers =
      StepLiftOffTriggers(p.trigger_threshold, p.trigger_rearm, s.outputs, out, s.rising, s.armed, p.trigger_dominance);
  s.outputs = out;
}

template <int D>
__attribute__((noinline)) void StepLearnerGeneric(const LearnerParams& p, LearnerState<D>& s,
                                                  const Eigen::Matrix<double, D, 1>& y, double dt) {
  StepLearnerBody<D, simd::Vec<2>>(p, s, y, dt);
}
#if defined(__x86_64__) && defined(__GNUC__)
template <int D>
__attribute__((noinline, target("avx2,fma"))) void StepLearnerAvx2(const LearnerParams& p, LearnerState<D>& s,
                                                                   const Eigen::Matrix<double, D, 1>& y, double dt) {
  StepLearnerBody<D, simd::Vec<4>>(p, s, y, dt);
}
template <int D>
__attribute__((noinline, target("avx512f,avx512dq"))) void StepLearnerAvx512(const LearnerParams& p, LearnerState<D>& s,
                                                                             const Eigen::Matrix<double, D, 1>& y,
                                                                             double dt) {
  StepLearnerBody<D, simd::Vec<8>>(p, s, y, dt);
}
#endif

}  // namespace

template <int D>
void StepLearner(const LearnerParams& p, LearnerState<D>& s, const Eigen::Matrix<double, D, 1>& y, double dt) {
#if defined(__x86_64__) && defined(__GNUC__)
  switch (ControllerIsa()) {
    case SimdIsa::kAvx512: return StepLearnerAvx512<D>(p, s, y, dt);
    case SimdIsa::kAvx2: return StepLearnerAvx2<D>(p, s, y, dt);
    case SimdIsa::kGeneric: break;
  }
#endif
  StepLearnerGeneric<D>(p, s, y, dt);
}

template void StepLearner<2>(const LearnerParams&, LearnerState<2>&, const Eigen::Matrix<double, 2, 1>&, double);
template void StepLearner<4>(const LearnerParams&, LearnerState<4>&, const Eigen::Matrix<double, 4, 1>&, double);

}  // namespace gaitgen
