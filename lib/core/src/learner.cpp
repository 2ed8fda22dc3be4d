// StepLearner: the learning step of controller.hpp, compiled once per instruction set and
// chosen at run time (SetControllerIsa, simd.hpp), like ControllerBatch's step. The leg quantities run on
// vectors of legs of the path's width (simd::Legs): three SSE2 vectors, two AVX2 vectors or one
// AVX-512 vector hold six legs. Robots of up to six legs run the six-lane body, seven or eight
// legs the eight-lane one (four, two or one vectors): one predictable branch per step. The two
// mechanisms of the robust preset that act on the legs (learning_rate_relative, dominance_memory)
// run in a body of their own (kLegMechanisms), so that with both off the step is the code it was
// before they existed: checking them inside the one body cost 3–4% of the perf gate's learn
// workloads.

#include <array>

#include "gaitgen/core/controller.hpp"
#include "gaitgen/core/lift_off.hpp"

namespace gaitgen {
namespace {

template <int D, class V, int L, bool kLegMechanisms>
GAITGEN_SIMD_INLINE void StepLearnerBody(const LearnerParams& p, LearnerState<D>& s, const Eigen::Matrix<double, D, 1>& y,
                                         double dt) {
  // Lift-off ordering (eq. 3) first: it needs only the phases, and the phases' dependency chain
  // from one step to the next is the step's longest, so it should start as early as it can.
  simd::Legs<V, L> phases = simd::LoadLegs<V, L>(s.phases.data());
  const simd::Legs<V, L> velocity = p.ordering.form == OrderingForm::kSine
                                        ? SinePhaseVelocity<V, L>(p.ordering, p.gait, phases)
                                        : simd::LoadLegs<V, L>(PhaseVelocity(p.ordering, p.gait, s.phases).data());
  AdvancePhases<V>(phases, velocity, dt);
  simd::StoreLegs<V>(s.phases.data(), phases);
  // Pivot neuron and its pulse (eqs. 4–7), frequency and phase estimate (eqs. 8–10).
  const double d2 = StepPivotNeuron(p.pivot, s.pivot, y, dt);
  s.pivot_activation = RbfActivation<double>(p.rbf.psi, d2);
  s.pulse = StepFrequencyEstimator(p.frequency, s.frequency, s.pivot_activation, dt);
  // Pulses overdue by reanchor_periods: the pivot sits where the cycle no longer passes.
  if (ReanchorPivot(p.pivot, s.pivot, s.frequency, y)) s.pulse = false;
  s.phase_estimate = EstimatedPhase(s.frequency);
  // Target signals (eq. 2) and Grossberg learning (eq. 1).
  const simd::Legs<V, L> targets = TargetSignalLanes<V>(p.rbf, s.phase_estimate, phases);
  simd::StoreLegs<V>(s.targets.data(), targets);
  CenterRows<V, D, L> rows = LoadCenterRows<V, D, L>(s.centers);
  // At the rate GrossbergRate (learning_rate_relative); learning_rate alone when it is off.
  if constexpr (kLegMechanisms) GrossbergLanesAt<V, D>(GrossbergRate<double>(p.rbf, s.frequency.a), rows, y, targets, dt);
  else GrossbergLanes<V, D>(p.rbf, rows, y, targets, dt);
  StoreCenterRows<V, D>(s.centers, rows);
  // Leg outputs and their peaks.
  const simd::Legs<V, L> out_lanes = LegOutputLanes<V, D>(p.rbf, rows, y);
  std::array<double, kPaddedLegs> out;
  simd::StoreLegs<V>(out.data(), out_lanes);
  // The one lift-off rule (lift_off.hpp); legs outside the pattern's mask (lost, or past its leg
  // count) never trigger.
  // The dominance's memory (dominance_memory) where it and trigger_dominance are both on.
  std::uint8_t triggers;
  if constexpr (kLegMechanisms)
    triggers =
        p.trigger_dominance > 0.0 && p.dominance_memory > 0.0
            ? StepLiftOffTriggers<L>(p.trigger_threshold, p.trigger_rearm, s.outputs, out, s.rising, s.armed, p.trigger_dominance,
                                     &s.remembered_output, RememberedDecay<double>(p.dominance_memory, s.frequency.a, dt))
            : StepLiftOffTriggers<L>(p.trigger_threshold, p.trigger_rearm, s.outputs, out, s.rising, s.armed,
                                     p.trigger_dominance);
  else
    triggers =
        StepLiftOffTriggers<L>(p.trigger_threshold, p.trigger_rearm, s.outputs, out, s.rising, s.armed, p.trigger_dominance);
  s.triggers = static_cast<std::uint8_t>(triggers & p.gait.active);
  simd::StoreLegs<V>(s.outputs.data(), out_lanes);
}

// One function per instruction set and lane count, so the six-lane body is compiled on its own
// as it was before the eight-lane one existed.
template <int D, int L, bool M>
__attribute__((noinline)) void StepLearnerGeneric(const LearnerParams& p, LearnerState<D>& s,
                                                  const Eigen::Matrix<double, D, 1>& y, double dt) {
  StepLearnerBody<D, simd::Vec<2>, L, M>(p, s, y, dt);
}
#if defined(__x86_64__) && defined(__GNUC__)
template <int D, int L, bool M>
__attribute__((noinline, target("avx2,fma"))) void StepLearnerAvx2(const LearnerParams& p, LearnerState<D>& s,
                                                                   const Eigen::Matrix<double, D, 1>& y, double dt) {
  StepLearnerBody<D, simd::Vec<4>, L, M>(p, s, y, dt);
}
template <int D, int L, bool M>
__attribute__((noinline, target("avx512f,avx512dq"))) void StepLearnerAvx512(const LearnerParams& p, LearnerState<D>& s,
                                                                             const Eigen::Matrix<double, D, 1>& y, double dt) {
  StepLearnerBody<D, simd::Vec<8>, L, M>(p, s, y, dt);
}
#endif

template <int D, bool M>
void StepLearnerOn(const LearnerParams& p, LearnerState<D>& s, const Eigen::Matrix<double, D, 1>& y, double dt) {
  const bool six = p.gait.n_legs <= 6;
#if defined(__x86_64__) && defined(__GNUC__)
  switch (ControllerIsa()) {
    case SimdIsa::kAvx512: return six ? StepLearnerAvx512<D, 6, M>(p, s, y, dt) : StepLearnerAvx512<D, 8, M>(p, s, y, dt);
    case SimdIsa::kAvx2: return six ? StepLearnerAvx2<D, 6, M>(p, s, y, dt) : StepLearnerAvx2<D, 8, M>(p, s, y, dt);
    case SimdIsa::kGeneric: break;
  }
#endif
  if (six) StepLearnerGeneric<D, 6, M>(p, s, y, dt);
  else StepLearnerGeneric<D, 8, M>(p, s, y, dt);
}

}  // namespace

template <int D>
void StepLearner(const LearnerParams& p, LearnerState<D>& s, const Eigen::Matrix<double, D, 1>& y, double dt) {
  if (p.rbf.learning_rate_relative > 0.0 || p.dominance_memory > 0.0) StepLearnerOn<D, true>(p, s, y, dt);
  else StepLearnerOn<D, false>(p, s, y, dt);
}

template void StepLearner<2>(const LearnerParams&, LearnerState<2>&, const Eigen::Matrix<double, 2, 1>&, double);
template void StepLearner<4>(const LearnerParams&, LearnerState<4>&, const Eigen::Matrix<double, 4, 1>&, double);

}  // namespace gaitgen
