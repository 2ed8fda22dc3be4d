// StepLearner: the learning step of controller.hpp, compiled once per instruction set and
// chosen at run time (SetControllerIsa, simd.hpp), like ControllerBatch's step. The leg quantities run on
// vectors of legs of the path's width (simd::Legs): three SSE2 vectors, two AVX2 vectors or one
// AVX-512 vector hold six legs. Robots of up to six legs run the six-lane body, seven or eight
// legs the eight-lane one (four, two or one vectors): one predictable branch per step. The four
// mechanisms of the robust preset that act on the legs (learning_rate_relative, dominance_memory,
// fallback_lift_off, trigger_confirm) run in a body of their own (kLegMechanisms), so that with all off the step
// is the code it was before they existed: checking them inside the one body cost 3–4% of the perf
// gate's learn workloads.

#include <array>

#include "gaitgen/core/controller.hpp"
#include "gaitgen/core/lift_off.hpp"

namespace gaitgen {
namespace {

// The lift-off rule of StepLiftOffTriggers (lift_off.hpp) on vectors of legs: LiftOffTrigger, the
// rule on masks, applied to every leg at once, its three comparisons made bits (bit i: leg i's
// output rose; the last output reached the floor; the output is below the re-arm level). On
// AVX-512 each comparison is one compare into a mask register (simd::LaneBits); on the narrower
// paths the three are gathered into one integer (bits 0-7, 8-15, 16-23) by one horizontal or.
// Bit for bit the same triggers and rule state as the per-leg loop of StepLiftOffTriggers, which
// took about a sixth of the AVX-512 step's instructions in data-dependent branches; bits at or
// above L of `armed` keep their value there and here (`rising` has none). The floor is computed
// as there, with the remembered largest output where `remembered` is given (dominance_memory).
template <class V, int L>
GAITGEN_SIMD_INLINE std::uint8_t StepLiftOffTriggerLanes(const LearnerParams& p, const LegVector& previous_outputs,
                                                         const simd::Legs<V, L>& out, std::uint8_t& rising, std::uint8_t& armed,
                                                         double* remembered = nullptr, double decay = 0.0) {
  using VI = simd::MaskOf<V>;
  using Legs = simd::Legs<V, L>;
  constexpr int W = Legs::kWidth;
  double largest = previous_outputs[0];
  for (int i = 1; i < L; ++i) largest = previous_outputs[i] > largest ? previous_outputs[i] : largest;
  if (remembered != nullptr) {
    largest = RememberedLargest<double>(largest, *remembered, decay);
    *remembered = largest;
  }
  const double dominant = p.trigger_dominance * largest;
  const V floor = simd::Splat<V>(p.trigger_threshold > dominant ? p.trigger_threshold : dominant);
  const Legs previous = simd::LoadLegs<V, L>(previous_outputs.data());
  constexpr std::uint32_t kLanes = (1u << L) - 1u;
  std::uint32_t up, reached, low;
  if constexpr (W == 8) {
    using simd::Compare;
    up = simd::LaneBits<Compare::kGreater>(out.chunk[0], previous.chunk[0]) & kLanes;
    reached = simd::LaneBits<Compare::kGreaterEqual>(previous.chunk[0], floor) & kLanes;
    low = simd::LaneBits<Compare::kLess>(out.chunk[0], simd::Splat<V>(p.trigger_rearm)) & kLanes;
  } else {
    VI gathered{};
    for (int c = 0; c < Legs::kChunks; ++c) {
      VI weight;
      for (int k = 0; k < W; ++k) weight[k] = std::int64_t{1} << (c * W + k);
      const VI rose = simd::Materialised(out.chunk[c] > previous.chunk[c]);
      const VI at_floor = simd::Materialised(previous.chunk[c] >= floor);
      const VI below = simd::Materialised(out.chunk[c] < p.trigger_rearm);
      gathered |= (rose & weight) | (at_floor & (weight << 8)) | (below & (weight << 16));
    }
    std::int64_t bits;
    if constexpr (W == 4) {
      const VI h2 = gathered | __builtin_shufflevector(gathered, gathered, 2, 3, 2, 3);
      bits = h2[0] | h2[1];
    } else {
      bits = gathered[0] | gathered[1];
    }
    const auto all = static_cast<std::uint32_t>(bits);
    up = all & kLanes, reached = (all >> 8) & kLanes, low = (all >> 16) & kLanes;
  }
  // LiftOffTrigger on the bits: a trigger where the output was rising and armed, reached the
  // floor and no longer rises; disarm on it, re-arm below the re-arm level.
  const std::uint32_t triggers = rising & armed & reached & ~up;
  armed = static_cast<std::uint8_t>((armed & ~triggers) | low);
  rising = static_cast<std::uint8_t>(up);
  return static_cast<std::uint8_t>(triggers);
}

// The confirmation of trigger_confirm (ConfirmLiftOff, lift_off.hpp) on vectors of legs: the
// rule's triggers `candidates` (bits) become masks, the law runs on each chunk of legs, and the
// confirmed triggers, pending and armed bits go back to bits (bits at or above L of `armed` keep
// their value, as in StepLiftOffTriggerLanes). Returns the confirmed triggers.
template <class V, int L, int D>
GAITGEN_SIMD_INLINE std::uint8_t StepConfirmLanes(double confirm, LearnerState<D>& s, const simd::Legs<V, L>& out,
                                                  std::uint8_t candidates, double dt) {
  using Legs = simd::Legs<V, L>;
  constexpr int W = Legs::kWidth;
  constexpr std::uint32_t kLanes = (1u << L) - 1u;
  const Legs previous = simd::LoadLegs<V, L>(s.outputs.data());
  Legs peak = simd::LoadLegs<V, L>(s.pending_peak.data()), since = simd::LoadLegs<V, L>(s.since_pending.data());
  const V a = simd::Splat<V>(s.frequency.a);
  std::uint32_t confirmed = 0, pending = 0, armed = 0;
  for (int c = 0; c < Legs::kChunks; ++c) {
    simd::MaskOf<V> pending_c = simd::LaneMask<V>(s.pending, c * W), armed_c = simd::LaneMask<V>(s.armed, c * W);
    const simd::MaskOf<V> confirmed_c = ConfirmLiftOff<V>(simd::LaneMask<V>(candidates, c * W), out.chunk[c], previous.chunk[c],
                                                          a, dt, confirm, pending_c, peak.chunk[c], since.chunk[c], armed_c);
    // A mask as bits: its lanes as 1.0 / 0.0, compared with 0.
    const V zero = simd::Splat<V>(0.0);
    confirmed |= simd::LaneBits<simd::Compare::kGreater>(simd::Flag<V>(confirmed_c), zero) << (c * W);
    pending |= simd::LaneBits<simd::Compare::kGreater>(simd::Flag<V>(pending_c), zero) << (c * W);
    armed |= simd::LaneBits<simd::Compare::kGreater>(simd::Flag<V>(armed_c), zero) << (c * W);
  }
  simd::StoreLegs<V>(s.pending_peak.data(), peak);
  simd::StoreLegs<V>(s.since_pending.data(), since);
  s.pending = static_cast<std::uint8_t>(pending & kLanes);
  s.armed = static_cast<std::uint8_t>((s.armed & ~kLanes) | (armed & kLanes));
  return static_cast<std::uint8_t>(confirmed & kLanes);
}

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
  [[maybe_unused]] const double previous_estimate = s.phase_estimate;
  const double d2 = StepPivotNeuron(p.pivot, s.pivot, y, dt);
  const double previous_p_sig = s.pivot_activation;
  s.pivot_activation = RbfActivation<double>(p.rbf.psi, d2);
  // StepFrequencyEstimator's two lines, with its law always inlined: as a plain inline function
  // GCC inlined it into some of the bodies below and called it (compiled without FMA) from others,
  // as its size budget for this whole file allowed, so whether s(t−) = s − dt·a was contracted to
  // one FMA on a wide path depended on unrelated code (a smaller AVX-512 body moved the AVX2
  // eight-leg Van der Pol body from the one to the other).
  s.pulse = FrequencyEstimatorEuler<double>(p.frequency, s.frequency.s, s.frequency.a, s.frequency.in_pulse,
                                            s.frequency.reanchor_backoff, s.frequency.last_s_minus, s.pivot_activation, dt);
  s.frequency.pulses += s.pulse ? 1 : 0;
  // Pulses overdue by reanchor_periods: the pivot sits where the cycle no longer passes.
  if (ReanchorPivot(p.pivot, s.pivot, s.frequency, y, previous_p_sig, s.pivot_activation, s.pulse)) s.pulse = false;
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
  // The one lift-off rule (lift_off.hpp); legs outside the pattern's mask (lost, or past its leg
  // count) never trigger. The dominance's memory (dominance_memory) where it and
  // trigger_dominance are both on; without the leg mechanisms the rule on vectors of legs.
  std::uint8_t triggers;
  if constexpr (kLegMechanisms) {
    triggers = p.trigger_dominance > 0.0 && p.dominance_memory > 0.0
                   ? StepLiftOffTriggerLanes<V, L>(p, s.outputs, out_lanes, s.rising, s.armed, &s.remembered_output,
                                                   RememberedDecay<double>(p.dominance_memory, s.frequency.a, dt))
                   : StepLiftOffTriggerLanes<V, L>(p, s.outputs, out_lanes, s.rising, s.armed);
    // The rule's peaks are candidates, confirmed once no larger output followed for
    // trigger_confirm learned periods (StepConfirmLanes); a step without a candidate or one
    // pending (most steps) leaves every leg's state as it is.
    if (p.trigger_confirm > 0.0 && (triggers | s.pending) != 0)
      triggers = StepConfirmLanes<V, L>(p.trigger_confirm, s, out_lanes, triggers, dt);
    // Phase-timed fallback lift-offs for a while after a re-anchor on a near pass
    // (fallback_lift_off): legs that missed their lift-off of this cycle lift off by φ̂.
    if (p.fallback_lift_off > 0.0) {
      if (s.pivot.reanchored_on_near_pass) s.fallback_left = p.fallback_lift_off;
      if (s.fallback_left > 0.0) {
        const std::uint8_t fallback = FallbackLiftOffs<L>(s.phases, previous_estimate, s.phase_estimate, s.since_lift,
                                                          s.frequency.a, static_cast<std::uint8_t>(triggers & p.gait.active));
        triggers |= fallback;
        s.armed = static_cast<std::uint8_t>(s.armed & ~fallback);
        // A leg that lifted off by φ̂ drops the candidate it had pending (trigger_confirm).
        if (p.trigger_confirm > 0.0 && (s.pending & fallback) != 0) {
          s.pending = static_cast<std::uint8_t>(s.pending & ~fallback);
          for (int i = 0; i < L; ++i)
            if ((fallback >> i) & 1u) s.pending_peak[i] = s.since_pending[i] = 0.0;
        }
        s.fallback_left -= dt * s.frequency.a;
      }
      // Each leg's time since its last lift-off: 0 where it lifted off, dt more elsewhere.
      simd::Legs<V, L> since = simd::LoadLegs<V, L>(s.since_lift.data());
      for (int c = 0; c < simd::Legs<V, L>::kChunks; ++c)
        since.chunk[c] =
            simd::Select<V>(simd::LaneMask<V>(triggers, c * simd::kWidthOf<V>), simd::Splat<V>(0.0), since.chunk[c] + dt);
      simd::StoreLegs<V>(s.since_lift.data(), since);
    }
  } else {
    triggers = StepLiftOffTriggerLanes<V, L>(p, s.outputs, out_lanes, s.rising, s.armed);
  }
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

/// The body of instruction set `isa` (a SimdIsa), six or eight lanes (`eight`), with or without
/// the leg mechanisms (`m`): direct jumps (tail calls).
template <int D>
GAITGEN_SIMD_INLINE void StepLearnerOn(int isa, bool eight, bool m, const LearnerParams& p, LearnerState<D>& s,
                                       const Eigen::Matrix<double, D, 1>& y, double dt) {
#if defined(__x86_64__) && defined(__GNUC__)
  if (isa == static_cast<int>(SimdIsa::kAvx512)) {
    if (eight) return m ? StepLearnerAvx512<D, 8, true>(p, s, y, dt) : StepLearnerAvx512<D, 8, false>(p, s, y, dt);
    return m ? StepLearnerAvx512<D, 6, true>(p, s, y, dt) : StepLearnerAvx512<D, 6, false>(p, s, y, dt);
  }
  if (isa == static_cast<int>(SimdIsa::kAvx2)) {
    if (eight) return m ? StepLearnerAvx2<D, 8, true>(p, s, y, dt) : StepLearnerAvx2<D, 8, false>(p, s, y, dt);
    return m ? StepLearnerAvx2<D, 6, true>(p, s, y, dt) : StepLearnerAvx2<D, 6, false>(p, s, y, dt);
  }
#endif
  if (eight) return m ? StepLearnerGeneric<D, 8, true>(p, s, y, dt) : StepLearnerGeneric<D, 8, false>(p, s, y, dt);
  return m ? StepLearnerGeneric<D, 6, true>(p, s, y, dt) : StepLearnerGeneric<D, 6, false>(p, s, y, dt);
}

/// The first step of a process, before SetControllerIsa: ControllerIsa then checks the CPU once.
/// A function of its own, so that StepLearner, once the path is known, is a jump without a frame
/// (its saved registers and stack frame, there only for this call, cost about ten instructions
/// per step).
template <int D>
__attribute__((noinline, cold)) void StepLearnerFirst(bool eight, bool m, const LearnerParams& p, LearnerState<D>& s,
                                                      const Eigen::Matrix<double, D, 1>& y, double dt) {
  StepLearnerOn<D>(static_cast<int>(ControllerIsa()), eight, m, p, s, y, dt);
}

}  // namespace

template <int D>
void StepLearner(const LearnerParams& p, LearnerState<D>& s, const Eigen::Matrix<double, D, 1>& y, double dt) {
  // The four are ≥ 0 (their registry ranges), so their sum is positive where any is on: one
  // comparison per step instead of two (the perf gate's learn workloads, then on the plain preset, ran one
  // instruction per step fewer; their results were the same bit for bit).
  const bool m = p.rbf.learning_rate_relative + p.dominance_memory + p.fallback_lift_off + p.trigger_confirm > 0.0;
  // Robots of up to six legs run the six-lane body, seven or eight legs the eight-lane one.
  const bool eight = p.gait.n_legs > 6;
  // The path ControllerIsa names; negative until it is first known (simd.hpp).
  const int isa = simd_detail::controller_isa.load(std::memory_order_relaxed);
  if (isa < 0) [[unlikely]]
    return StepLearnerFirst<D>(eight, m, p, s, y, dt);
  StepLearnerOn<D>(isa, eight, m, p, s, y, dt);
}

template void StepLearner<2>(const LearnerParams&, LearnerState<2>&, const Eigen::Matrix<double, 2, 1>&, double);
template void StepLearner<4>(const LearnerParams&, LearnerState<4>&, const Eigen::Matrix<double, 4, 1>&, double);

}  // namespace gaitgen
