#pragma once
/// \file lift_off.hpp
/// The lift-off rule of the project, shared by every controller that drives legs (the
/// self-organising learner and the hand-set reference), so a trigger means the same thing for both:
/// a leg lifts off at a local maximum of its output that reaches `threshold`, reported one step
/// late (a peak is known only once it has passed); after a trigger the leg triggers again only once
/// its output has fallen below `rearm` (a Schmitt trigger). The reasons for both values are at
/// LearnerParams::trigger_threshold and trigger_rearm (controller.hpp).

#include <cstdint>

#include "gaitgen/core/circle.hpp"

#include "gaitgen/core/gait_pattern.hpp"
#include "gaitgen/core/simd.hpp"

namespace gaitgen {

/// The rule for one leg: a trigger where the output was rising (`rising`), is not any more
/// (out ≤ previous), peaked at least `floor` and was `armed`; the leg disarms on its trigger and
/// re-arms once its output is below `rearm`. Updates `rising` and `armed`, returns the trigger.
/// The lift-off law on masks: the batch calls it on vectors of controllers; StepLiftOffTriggers
/// applies the same rule to bit sets of legs. Outputs, floor and rearm are output levels in (0, 1].
template <class T>
GAITGEN_SIMD_INLINE simd::MaskOf<T> LiftOffTrigger(T out, T previous, T floor, double rearm, simd::MaskOf<T>& rising,
                                                   simd::MaskOf<T>& armed) {
  const simd::MaskOf<T> up = out > previous;
  const simd::MaskOf<T> trigger = simd::AndNot<T>(simd::And<T>(simd::And<T>(rising, armed), previous >= floor), up);
  armed = simd::Or<T>(out < rearm, simd::AndNot<T>(armed, trigger));
  rising = up;
  return trigger;
}

/// The confirmation of a lift-off peak (LearnerParams::trigger_confirm) for one leg: the peak the
/// lift-off rule found (`candidate`, LiftOffTrigger's trigger this step: the output peaked one
/// step ago at `previous`) lifts the leg off only once no larger output has followed for
/// `confirm` learned periods, and is reported then. State: `pending` (a candidate waits), `peak`
/// (its output) and `since` (time since it peaked, time units; 0 while none waits). One step, in
/// this order: a pending candidate that the output `out` now exceeds is dropped and the leg is
/// re-armed (LiftOffTrigger disarmed it on the candidate), so the next, higher peak becomes the
/// candidate; the time since a pending peak advances by `dt`; this step's candidate replaces a
/// pending one (its peak was one step ago: since = dt); a pending candidate is confirmed — the
/// returned trigger, the leg stays disarmed as on a trigger without confirmation — once
/// since·a ≥ `confirm` (a: the learned frequency, 1/time; while a ≤ 0, at once). With
/// `confirm` = 0 every candidate is confirmed on its own step: the rule without confirmation. The
/// one confirmation law: the single controller's learner and the batch call it. T: `double` or a
/// simd::Vec; outputs in (0, 1], confirm in learned periods ≥ 0.
template <class T>
GAITGEN_SIMD_INLINE simd::MaskOf<T> ConfirmLiftOff(simd::MaskOf<T> candidate, T out, T previous, T a, double dt, double confirm,
                                                   simd::MaskOf<T>& pending, T& peak, T& since, simd::MaskOf<T>& armed) {
  const simd::MaskOf<T> passed = simd::And<T>(pending, out > peak);
  armed = simd::Or<T>(armed, passed);
  pending = simd::AndNot<T>(pending, passed);
  since = simd::Select<T>(pending, since + dt, simd::Splat<T>(0.0));
  peak = simd::Select<T>(candidate, previous, simd::Select<T>(pending, peak, simd::Splat<T>(0.0)));
  since = simd::Select<T>(candidate, simd::Splat<T>(dt), since);
  pending = simd::Or<T>(pending, candidate);
  const simd::MaskOf<T> confirmed = simd::And<T>(pending, simd::Or<T>(since * a >= confirm, a <= 0.0));
  pending = simd::AndNot<T>(pending, confirmed);
  since = simd::Select<T>(confirmed, simd::Splat<T>(0.0), since);
  peak = simd::Select<T>(confirmed, simd::Splat<T>(0.0), peak);
  return confirmed;
}

/// The largest output the dominance rule compares a peak with, when it remembers
/// (LearnerParams::dominance_memory): the larger of this step's largest output and the remembered
/// one decayed by `decay` (in [0, 1]; 0 = no memory, the largest output of this step alone). The
/// one memory law: the single controller and the batch call it. T: `double` or a simd::Vec;
/// outputs in (0, 1].
template <class T>
GAITGEN_SIMD_INLINE T RememberedLargest(T largest, T remembered, T decay) {
  const T kept = remembered * decay;
  return simd::Larger<T>(kept, largest);
}

/// The per-step decay of the remembered largest output: 1 − dt·a/memory, clamped into [0, 1]
/// (memory in learned periods 1/a, so the memory fades by e in `memory` periods whatever the CPG's
/// period; a ≤ 0, before the frequency is learned, does not fade it); 0 when memory is 0 (off).
/// T: `double` or a simd::Vec; a in 1/time, dt in time units.
template <class T>
GAITGEN_SIMD_INLINE T RememberedDecay(double memory, T a, double dt) {
  if (!(memory > 0.0)) return simd::Splat<T>(0.0);
  const T d = 1.0 - (dt / memory) * a;
  const T upper = simd::Smaller<T>(simd::Splat<T>(1.0), d);  // d > 1 ? 1 : d
  return simd::Larger<T>(simd::Splat<T>(0.0), upper);        // upper < 0 ? 0 : upper
}

/// How late after its phase a fallback lift-off comes (LearnerParams::fallback_lift_off), rad: φ̂
/// must pass φ_i + kFallbackLateness. Beyond the timing tolerance of a learned gait (0.3 rad), so
/// a leg whose own peak is in time always lifts off on that peak first.
inline constexpr double kFallbackLateness = 0.5;
/// A leg takes a fallback lift-off only if its last lift-off is more than this many learned periods
/// old: it has missed its lift-off of this cycle (a leg that lifted off on its own near φ_i did so
/// kFallbackLateness/2π ≈ 0.08 periods earlier).
inline constexpr double kFallbackMissed = 0.5;

/// The fallback rule for one leg (FallbackLiftOffs): whether the phase estimate, advancing by
/// `advance` from `previous_estimate` this step, passed the leg's `phase` plus kFallbackLateness,
/// the leg's last lift-off is more than kFallbackMissed learned periods old (`since_lift` time
/// units times the learned frequency `a`, 1/time), and the leg did not lift off on its own this
/// step (`triggered`). `advance` > 0 (WrapPi of the step's change of φ̂; the caller checks),
/// phases and estimates in [0, 2π), rad. The one fallback law: FallbackLiftOffs (a single
/// controller) and the batch call it. T: `double` or a simd::Vec (one controller per lane).
template <class T>
GAITGEN_SIMD_INLINE simd::MaskOf<T> FallbackLiftOff(T phase, T previous_estimate, T advance, T since_lift, T a,
                                                    simd::MaskOf<T> triggered) {
  // How far ahead of φ̂ the target was, wrapped into [0, 2π). The argument lies in (−2π, 4π) for
  // phases in [0, 2π), where the vector wrap without a multiple is circle.hpp's, bit for bit.
  const T ahead = phase + kFallbackLateness - previous_estimate;
  T before;
  if constexpr (simd::kIsScalar<T>) before = WrapTwoPi(ahead);
  else before = simd::WrapTwoPiNear<T>(ahead);
  const simd::MaskOf<T> passed = simd::And<T>(before > 0.0, before <= advance);
  return simd::AndNot<T>(simd::And<T>(passed, since_lift * a > kFallbackMissed), triggered);
}

/// The phase-timed fallback lift-offs of LearnerParams::fallback_lift_off for one step: the legs
/// 0 .. L − 1 whose phase plus kFallbackLateness the phase estimate passed this step, moving
/// forward from `previous_estimate` to `estimate` (rad), and whose last lift-off is more than
/// kFallbackMissed learned periods old (`since_lift` time units, times the learned frequency `a`,
/// 1/time), among the legs not in `triggers` (this step's own lift-offs): FallbackLiftOff per leg.
/// A forward jump of φ̂ (a pulse or the re-anchor itself starts the new cycle) passes every phase
/// it jumps over: by the new cycle's timing those legs are already late, and they lift off at
/// once. A backward jump (a pulse later than `a` says) passes none. The caller arms it
/// (fallback_lift_off learned periods after a near-pass re-anchor).
template <int L = kLegs>
inline std::uint8_t FallbackLiftOffs(const LegVector& phases, double previous_estimate, double estimate,
                                     const LegVector& since_lift, double a, std::uint8_t triggers) {
  static_assert(L <= kMaxLegs, "more lanes than legs");
  const double advance = WrapPi(estimate - previous_estimate);
  if (!(advance > 0.0)) return 0;
  std::uint8_t fallback = 0;
  for (int i = 0; i < L; ++i) {
    const auto bit = static_cast<std::uint8_t>(1u << i);
    if (FallbackLiftOff<double>(phases[i], previous_estimate, advance, since_lift[i], a, (triggers & bit) != 0)) fallback |= bit;
  }
  return fallback;
}

/// One step of the rule for the outputs `out` (this step) after `previous` (the last step).
/// `rising` (bit i: leg i's output rose on the last step) and `armed` (bit i: leg i may trigger)
/// are the rule's state and are updated. Returns the trigger bits of legs 0 .. L − 1 (`L`: the
/// lanes the caller computes, 6 or kMaxLegs; `out` holds at least L values).
/// `dominance` in [0, 1] (LearnerParams::trigger_dominance): a peak triggers only if it is at least
/// `dominance` times the largest of the L outputs at that step (0: every peak may trigger).
/// `remembered` (optional): the remembered largest output (RememberedLargest with `decay`), which
/// the rule compares with instead and updates; without it, the largest output of the step alone.
template <int L = kLegs, class Outputs = LegVector>
inline std::uint8_t StepLiftOffTriggers(double threshold, double rearm, const LegVector& previous, const Outputs& out,
                                        std::uint8_t& rising, std::uint8_t& armed, double dominance = 0.0,
                                        double* remembered = nullptr, double decay = 0.0) {
  static_assert(L <= kMaxLegs, "more lanes than legs");
  double largest = previous[0];
  for (int i = 1; i < L; ++i) largest = previous[i] > largest ? previous[i] : largest;
  if (remembered != nullptr) {
    largest = RememberedLargest<double>(largest, *remembered, decay);
    *remembered = largest;
  }
  const double floor = threshold > dominance * largest ? threshold : dominance * largest;
  // LiftOffTrigger on bit sets, one leg per bit: the same rule (the batch agreement tests compare
  // every trigger), written on bits because converting each leg's bits to masks and back cost
  // 13–17% of the learning run's instructions (the perf gate's learn workloads).
  std::uint8_t now_rising = 0, triggers = 0;
  for (int i = 0; i < L; ++i) {
    const auto bit = static_cast<std::uint8_t>(1u << i);
    if (out[i] > previous[i]) now_rising |= bit;
    else if ((rising & bit) != 0 && (armed & bit) != 0 && previous[i] >= floor) {
      triggers |= bit;
      armed = static_cast<std::uint8_t>(armed & ~bit);
    }
    if (out[i] < rearm) armed |= bit;
  }
  rising = now_rising;
  return triggers;
}

}  // namespace gaitgen
