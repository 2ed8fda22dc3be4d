#pragma once
/// \file controller_batch.hpp
/// `ControllerBatch<Cpg>`: N independent controllers of one CPG type (one seed each, shared
/// parameters) stepped together, for ensembles and parameter-free sweeps over seeds.
///
/// The batch stores the controllers structure-of-arrays in blocks of `kBatchLanes` controllers
/// ("array of structures of arrays"): every quantity of a block is an array with one entry per
/// controller, and the data flow of controller.hpp runs on SIMD vectors of controllers (GCC/Clang
/// vector extensions) with no call and no branch per controller: every `if` of the scalar step is
/// a select, exp and sin are call-free polynomials here.
///
/// Semantics are those of `StepController` (controller.hpp) for each controller. Results agree
/// with the scalar `Controller<Cpg>` to rounding, not bit for bit: the call-free exp and sin differ
/// from std::exp and std::sin within simd::kExpRelativeError and simd::kSinCosAbsoluteError, the
/// AVX2/AVX-512 paths (chosen at run time,
/// BestBatchIsa) use FMA, and the wrap of angles far outside [−2π, 4π) rounds differently from
/// std::fmod. tests/core/controller_batch_test.cpp states and checks the tolerance for every path.
/// Parameters are shared: change them with params() between steps. Construction allocates; `Step`
/// does not.

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "gaitgen/core/circle.hpp"
#include "gaitgen/core/controller.hpp"
#include "gaitgen/core/cpg.hpp"
#include "gaitgen/core/lift_off.hpp"
#include "gaitgen/core/simd.hpp"

namespace gaitgen {

/// Controllers per block of a ControllerBatch.
inline constexpr int kBatchLanes = 16;

namespace batch_detail {

// The vector helpers of simd.hpp, by their short names.
using namespace simd;  // NOLINT(google-build-using-namespace): a detail namespace

/// One value per controller of a block.
using Lane = std::array<double, kBatchLanes>;

/// The K arrays of `y` at lane l as vectors, and back.
template <class V, std::size_t K>
GAITGEN_SIMD_INLINE std::array<V, K> LoadAt(const std::array<Lane, K>& y, int l) {
  std::array<V, K> out;
  for (std::size_t k = 0; k < K; ++k) out[k] = Load<V>(&y[k][l]);
  return out;
}
template <class V, std::size_t K>
GAITGEN_SIMD_INLINE void StoreAt(std::array<Lane, K>& y, int l, const std::array<V, K>& v) {
  for (std::size_t k = 0; k < K; ++k) Store<V>(&y[k][l], v[k]);
}

/// A flag as a block stores it: one byte per controller, all bits set or clear (as an 8-byte
/// mask lane it made the robust block 30% larger, and 1024 controllers no longer fit in a 1 MB L2:
/// docs/performance-log.md, "The flags as bytes"). A step loads a flag by sign extension and
/// stores it by truncation, so the mask it computes with is the one it had as a lane.
using FlagBytes = std::array<std::int8_t, kBatchLanes>;
inline std::int8_t FlagByte(bool set) { return set ? std::int8_t{-1} : std::int8_t{0}; }
inline bool FlagIsSet(std::int8_t byte) { return byte != 0; }
/// The kWidthOf<V> flag bytes at p as a mask, and back. On AVX2 and AVX-512 the load is one
/// sign-extending load (vpmovsxbq; GCC 12 converts a byte vector lane by lane); the store is one
/// truncating store on AVX-512 (vpmovqb) and on AVX2, which has no such store, the mask's sign bits
/// (vmovmskpd) and the four bytes they stand for.
template <class V>
GAITGEN_SIMD_INLINE MaskOf<V> LoadFlags(const std::int8_t* p) {
  using VI = MaskOf<V>;
  constexpr int W = kWidthOf<V>;
  VI m;
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
  if constexpr (W == 4 || W == 8) {
    asm("vpmovsxbq %1, %0" : "=v"(m) : "m"(*reinterpret_cast<const std::int8_t(*)[W]>(p)));
    return m;
  }
#endif
  // Sign extension is the point: a set flag (all bits of its byte) becomes all bits of its lane.
  for (int k = 0; k < W; ++k) m[k] = p[k];  // NOLINT(bugprone-signed-char-misuse)
  return m;
}
/// The bytes of the four flags whose sign bits (vmovmskpd) are the index.
inline constexpr std::array<std::uint32_t, 16> kFlagBytesOfBits = [] {
  std::array<std::uint32_t, 16> t{};
  for (std::uint32_t bits = 0; bits < 16; ++bits)
    for (std::uint32_t k = 0; k < 4; ++k)
      if (((bits >> k) & 1u) != 0) t[bits] |= 0xFFu << (8 * k);
  return t;
}();
template <class V>
GAITGEN_SIMD_INLINE void StoreFlags(std::int8_t* p, MaskOf<V> m) {
  constexpr int W = kWidthOf<V>;
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
  if constexpr (W == 8) {
    asm("vpmovqb %1, %0" : "=m"(*reinterpret_cast<std::int8_t(*)[W]>(p)) : "v"(Materialised(m)));
    return;
  }
  if constexpr (W == 4) {
    unsigned bits;
    asm("vmovmskpd %1, %0" : "=r"(bits) : "x"(m));
    std::memcpy(p, &kFlagBytesOfBits[bits & 15u], 4);
    return;
  }
#endif
  for (int k = 0; k < W; ++k) p[k] = static_cast<std::int8_t>(m[k]);
}

/// A CPG's state as arrays over a block's controllers; specialised per CPG type.
template <class Cpg>
struct CpgLanes;

template <>
struct CpgLanes<Matsuoka> {
  /// y_k per controller (u1, u2, v1, v2).
  std::array<Lane, 4> y;
  void Set(int l, const Matsuoka::State& s) {
    for (int k = 0; k < 4; ++k) y[k][l] = s.y[k];
  }
  Matsuoka::State Get(int l) const {
    Matsuoka::State s;
    for (int k = 0; k < 4; ++k) s.y[k] = y[k][l];
    return s;
  }
  /// What Step needs of the parameters beyond them, computed once per batch step (Rates): 1/τ1
  /// and 1/τ2, the same divisions MatsuokaEuler's callers make (per vector they were two scalar
  /// divisions each time).
  struct Rates {
    double rate1, rate2;
  };
  static Rates RatesOf(const MatsuokaParams& p) { return {1.0 / p.tau1, 1.0 / p.tau2}; }
  /// Advances the controllers at l .. l + width − 1 (MatsuokaEuler, eqs. 11–14).
  template <class V>
  GAITGEN_SIMD_INLINE void Step(const MatsuokaParams& p, const Rates& r, int l, double dt) {
    std::array<V, 4> v = LoadAt<V>(y, l);
    MatsuokaEuler<V>(p, r.rate1, r.rate2, v, Splat<V>(0.0), dt);
    StoreAt<V>(y, l, v);
  }
  const std::array<Lane, 4>& Observe() const { return y; }
};

template <>
struct CpgLanes<VanDerPol> {
  /// (u, v) per controller.
  std::array<Lane, 2> y;
  void Set(int l, const VanDerPol::State& s) {
    for (int k = 0; k < 2; ++k) y[k][l] = s.y[k];
  }
  VanDerPol::State Get(int l) const {
    VanDerPol::State s;
    for (int k = 0; k < 2; ++k) s.y[k] = y[k][l];
    return s;
  }
  /// Nothing to compute once per batch step.
  struct Rates {};
  static Rates RatesOf(const VanDerPolParams& /*p*/) { return {}; }
  /// Eqs. 16–17, one Euler step (VanDerPolEuler).
  template <class V>
  GAITGEN_SIMD_INLINE void Step(const VanDerPolParams& p, const Rates& /*r*/, int l, double dt) {
    V u = Load<V>(&y[0][l]), v = Load<V>(&y[1][l]);
    VanDerPolEuler<V>(p, u, v, dt);
    Store<V>(&y[0][l], u);
    Store<V>(&y[1][l], v);
  }
  const std::array<Lane, 2>& Observe() const { return y; }
};

template <>
struct CpgLanes<CoupledMatsuoka> {
  /// Every oscillator's (u1, u2, v1, v2) per controller; [0] is observed.
  std::array<std::array<Lane, 4>, kNetworkOscillators> y;
  void Set(int l, const CoupledMatsuoka::State& s) {
    for (int o = 0; o < kNetworkOscillators; ++o)
      for (int k = 0; k < 4; ++k) y[o][k][l] = s.y[o][k];
  }
  CoupledMatsuoka::State Get(int l) const {
    CoupledMatsuoka::State s;
    for (int o = 0; o < kNetworkOscillators; ++o)
      for (int k = 0; k < 4; ++k) s.y[o][k] = y[o][k][l];
    return s;
  }
  /// The oscillators' 1/τ1 and 1/τ2 (RingRatesOf), once per batch step (per vector they were
  /// eight scalar divisions each time).
  using Rates = RingRates;
  static Rates RatesOf(const CoupledMatsuokaParams& p) { return RingRatesOf(p); }
  /// The ring of CoupledMatsuoka::Step (CoupledRingEuler).
  template <class V>
  GAITGEN_SIMD_INLINE void Step(const CoupledMatsuokaParams& p, const Rates& r, int l, double dt) {
    std::array<std::array<V, 4>, kNetworkOscillators> v;
    for (int o = 0; o < kNetworkOscillators; ++o) v[o] = LoadAt<V>(y[o], l);
    CoupledRingEuler<V>(p, r, v, dt);
    for (int o = 0; o < kNetworkOscillators; ++o) StoreAt<V>(y[o], l, v[o]);
  }
  const std::array<Lane, 4>& Observe() const { return y[0]; }
};

}  // namespace batch_detail

/// The code paths of ControllerBatch::Step: SimdIsa (simd.hpp), under the batch's names.
using BatchIsa = SimdIsa;
/// The widest BatchIsa this CPU supports (under valgrind, which hides AVX-512: kAvx2).
inline BatchIsa BestBatchIsa() { return BestSimdIsa(); }
/// "generic", "avx2", "avx512".
inline const char* BatchIsaName(BatchIsa isa) { return SimdIsaName(isa); }

/// N independent controllers of CPG type `Cpg` sharing one `ControllerParams<Cpg>`, each with its
/// own state; `Step` advances every one by one controller step (StepController of controller.hpp,
/// without observation offset). Every mechanism of every preset is in the batch, each by the law
/// the single controller calls (the robust preset's near-pass re-anchor and fallback lift-offs
/// included: ControllerBatchTest.RobustPresetMatchesThroughVanDerPolZeta3To1).
template <class Cpg>
class ControllerBatch {
 public:
  static constexpr int kDim = Cpg::kDim;

  /// `size` controllers (≥ 0; negative counts as 0) with parameters `params`, each in the default
  /// ControllerState<Cpg> until Set. Steps with BestBatchIsa().
  ControllerBatch(const ControllerParams<Cpg>& params, int size)
      : params_(params), size_(size < 0 ? 0 : size), blocks_((size_ + kBatchLanes - 1) / kBatchLanes) {
    const ControllerState<Cpg> initial{};
    for (Block& b : blocks_)
      for (int l = 0; l < kBatchLanes; ++l) SetLane(b, l, initial);
  }

  /// Number of controllers.
  int size() const { return size_; }
  /// The shared parameters. Mutable between steps, as a scalar controller's are.
  ControllerParams<Cpg>& params() { return params_; }
  const ControllerParams<Cpg>& params() const { return params_; }

  /// The code path Step uses.
  BatchIsa isa() const { return isa_; }
  /// Chooses the code path; one the CPU lacks falls back to the widest it has. Every path agrees
  /// with the scalar controller to rounding (tests/core/controller_batch_test.cpp).
  void set_isa(BatchIsa isa) {
    const BatchIsa best = BestBatchIsa();
    isa_ = static_cast<int>(isa) <= static_cast<int>(best) ? isa : best;
  }

  /// Loads controller `i` (0 ≤ i < size()) from a scalar controller's state.
  void Set(int i, const ControllerState<Cpg>& s) { SetLane(blocks_[i / kBatchLanes], i % kBatchLanes, s); }

  /// Controller `i`'s state (0 ≤ i < size()), as a scalar Controller<Cpg> would hold it.
  ControllerState<Cpg> Get(int i) const {
    const Block& b = blocks_[i / kBatchLanes];
    const int l = i % kBatchLanes;
    ControllerState<Cpg> s;
    s.cpg = b.cpg.Get(l);
    s.steps =
        static_cast<std::int64_t>(static_cast<std::uint64_t>(b.set_steps[l]) + static_cast<std::uint64_t>(steps_ - b.set_at[l]));
    auto& x = s.learner;
    for (int k = 0; k < kDim; ++k) x.pivot.w[k] = b.w[k][l];
    x.pivot.epsilon = b.epsilon[l];
    for (int k = 0; k < kDim; ++k) x.pivot.near_w[k] = b.near_w[k][l];
    x.pivot.near_s = b.near_s[l];
    x.pivot.near_pass = batch_detail::FlagIsSet(b.near_pass[l]);
    x.pivot.rising = batch_detail::FlagIsSet(b.pivot_rising[l]);
    x.pivot.reanchored_on_near_pass = batch_detail::FlagIsSet(b.reanchored_on_near_pass[l]);
    x.fallback_left = b.fallback_left[l];
    x.frequency.s = b.s[l];
    x.frequency.a = b.a[l];
    x.frequency.in_pulse = batch_detail::FlagIsSet(b.in_pulse[l]);
    x.frequency.pulses = static_cast<long>(b.pulses[l]);
    x.frequency.reanchors = static_cast<long>(b.reanchors[l]);
    x.frequency.reanchor_backoff = b.reanchor_backoff[l];
    x.frequency.last_s_minus = b.last_s_minus[l];
    x.remembered_output = b.remembered_output[l];
    x.pivot_activation = b.pivot_activation[l];
    x.phase_estimate = b.phase_estimate[l];
    x.pulse = batch_detail::FlagIsSet(b.pulse[l]);
    // p_i of eq. 2 from the stored φ̂ and φ_i, by the scalar controller's formula (its generic path).
    if (steps_ == b.set_at[l]) {
      for (int i_leg = 0; i_leg < kMaxLegs; ++i_leg) x.targets[i_leg] = b.set_targets[i_leg][l];
    } else {
      x.targets = TargetSignals(params_.learner.rbf, x.phase_estimate, PhasesOf(b, l));
      // Legs the step does not run keep the targets they were set with, as in the scalar state.
      for (int i_leg = LegLanes(); i_leg < kMaxLegs; ++i_leg) x.targets[i_leg] = b.set_targets[i_leg][l];
    }
    x.rising = 0;
    x.triggers = 0;
    x.armed = 0;
    for (int i_leg = 0; i_leg < kMaxLegs; ++i_leg) {
      x.phases[i_leg] = b.phases[i_leg][l];
      x.outputs[i_leg] = b.outputs[i_leg][l];
      x.since_lift[i_leg] = b.since_lift[i_leg][l];
      x.pending_peak[i_leg] = b.pending_peak[i_leg][l];
      x.since_pending[i_leg] = b.since_pending[i_leg][l];
      for (int k = 0; k < kDim; ++k) x.centers(k, i_leg) = b.centers[i_leg][k][l];
      const auto bit = static_cast<std::uint8_t>(1u << i_leg);
      if (batch_detail::FlagIsSet(b.leg_flags[i_leg].rising[l])) x.rising |= bit;
      if (batch_detail::FlagIsSet(b.leg_flags[i_leg].triggers[l])) x.triggers |= bit;
      if (batch_detail::FlagIsSet(b.leg_flags[i_leg].armed[l])) x.armed |= bit;
      if (batch_detail::FlagIsSet(b.leg_flags[i_leg].pending[l])) x.pending |= bit;
    }
    // Bits of legs the step does not run (past the pattern's lanes) stay set, as in a freshly
    // made scalar state; legs outside the pattern's mask never trigger (as StepLearner).
    if (LegLanes() < kMaxLegs) x.armed |= static_cast<std::uint8_t>(0xFFu << LegLanes());
    x.triggers = static_cast<std::uint8_t>(x.triggers & params_.learner.gait.active);
    return s;
  }

  /// One controller step of dt (time units, > 0) for every controller. No allocation.
  void Step(double dt) {
    ++steps_;
#if defined(__x86_64__) && defined(__GNUC__)
    if (isa_ == BatchIsa::kAvx512) return StepAvx512(dt);
    if (isa_ == BatchIsa::kAvx2) return StepAvx2(dt);
#endif
    StepGeneric(dt);
  }

 private:
  using Lane = batch_detail::Lane;
  static constexpr int L = kBatchLanes;
  /// What the CPG's step computes from its parameters once per batch step.
  using CpgRates = typename batch_detail::CpgLanes<Cpg>::Rates;

  /// Legs the step runs: six for robots of up to six legs (the six-leg code of before the leg count
  /// became a run-time value), eight otherwise.
  int LegLanes() const { return params_.learner.gait.n_legs <= 6 ? 6 : kMaxLegs; }

  /// One leg's flags (FlagBytes): whether its output rose, its lift-off this step, whether it is
  /// armed, and (trigger_confirm) whether a candidate peak waits. 64 bytes, one cache line, read
  /// and written together by the leg's lift-off rule.
  struct alignas(64) LegFlags {
    batch_detail::FlagBytes rising, triggers, armed, pending;
  };
  static_assert(sizeof(LegFlags) == 64, "a leg's flags fill one cache line");

  /// kBatchLanes controllers; every quantity an array over them (flags one byte per controller,
  /// FlagBytes, after the lanes of doubles so that every lane stays on its own two cache lines).
  struct alignas(64) Block {
    batch_detail::CpgLanes<Cpg> cpg;
    std::array<Lane, kDim> w;  // w_sig
    Lane epsilon, s, a, pulses, reanchors, reanchor_backoff, last_s_minus, remembered_output, pivot_activation, phase_estimate;
    // No targets p_i per step: they are a function of φ̂ and the updated φ_i, recomputed by Get.
    // Until a controller is stepped after Set, Get returns the targets it was set with.
    std::array<Lane, kMaxLegs> phases, outputs, set_targets;
    std::array<std::array<Lane, kDim>, kMaxLegs> centers;  // w_i, [leg][component]
    // The controller's step count when it was Set, and the batch's (steps_) then: its count now is
    // the first plus the batch's steps since (not a lane every step adds to).
    std::array<std::int64_t, kBatchLanes> set_steps, set_at;
    // The robust mechanisms' state, read and written only with them on (reanchor_near_pass:
    // the near pass on record and whether p_sig rose; fallback_lift_off: the learned periods left
    // and the time since each leg's lift-off).
    std::array<Lane, kDim> near_w;
    Lane near_s, fallback_left;
    std::array<Lane, kMaxLegs> since_lift;
    // trigger_confirm's state (StepConfirm): a waiting candidate's output and the time since it
    // (whether one waits: LegFlags::pending).
    std::array<Lane, kMaxLegs> pending_peak, since_pending;
    // The flags: the frequency estimator's pulse state and this step's pulse, the near-pass
    // record's, then each leg's (legs past LegLanes() last, never touched).
    batch_detail::FlagBytes in_pulse, pulse, near_pass, pivot_rising, reanchored_on_near_pass;
    // Whether fallback_left > 0 (kept with it), so that a step where no controller of a vector is
    // armed for fallback lift-offs does not load it.
    batch_detail::FlagBytes fallback_armed;
    std::array<LegFlags, kMaxLegs> leg_flags;
  };

  static LegVector PhasesOf(const Block& b, int l) {
    LegVector phases;
    for (int i = 0; i < kMaxLegs; ++i) phases[i] = b.phases[i][l];
    return phases;
  }

  void SetLane(Block& b, int l, const ControllerState<Cpg>& s) const {
    b.cpg.Set(l, s.cpg);
    b.set_steps[l] = s.steps;
    b.set_at[l] = steps_;
    const auto& x = s.learner;
    for (int k = 0; k < kDim; ++k) b.w[k][l] = x.pivot.w[k];
    b.epsilon[l] = x.pivot.epsilon;
    for (int k = 0; k < kDim; ++k) b.near_w[k][l] = x.pivot.near_w[k];
    b.near_s[l] = x.pivot.near_s;
    b.near_pass[l] = batch_detail::FlagByte(x.pivot.near_pass);
    b.pivot_rising[l] = batch_detail::FlagByte(x.pivot.rising);
    b.reanchored_on_near_pass[l] = batch_detail::FlagByte(x.pivot.reanchored_on_near_pass);
    b.fallback_left[l] = x.fallback_left;
    b.fallback_armed[l] = batch_detail::FlagByte(x.fallback_left > 0.0);
    b.s[l] = x.frequency.s;
    b.a[l] = x.frequency.a;
    b.in_pulse[l] = batch_detail::FlagByte(x.frequency.in_pulse);
    b.pulses[l] = static_cast<double>(x.frequency.pulses);
    b.reanchors[l] = static_cast<double>(x.frequency.reanchors);
    b.reanchor_backoff[l] = x.frequency.reanchor_backoff;
    b.last_s_minus[l] = x.frequency.last_s_minus;
    b.remembered_output[l] = x.remembered_output;
    b.pivot_activation[l] = x.pivot_activation;
    b.phase_estimate[l] = x.phase_estimate;
    b.pulse[l] = batch_detail::FlagByte(x.pulse);
    for (int i = 0; i < kMaxLegs; ++i) {
      b.phases[i][l] = x.phases[i];
      b.outputs[i][l] = x.outputs[i];
      b.set_targets[i][l] = x.targets[i];
      b.since_lift[i][l] = x.since_lift[i];
      b.pending_peak[i][l] = x.pending_peak[i];
      b.since_pending[i][l] = x.since_pending[i];
      b.leg_flags[i].pending[l] = batch_detail::FlagByte(((x.pending >> i) & 1u) != 0);
      for (int k = 0; k < kDim; ++k) b.centers[i][k][l] = x.centers(k, i);
      b.leg_flags[i].rising[l] = batch_detail::FlagByte(((x.rising >> i) & 1u) != 0);
      b.leg_flags[i].triggers[l] = batch_detail::FlagByte(((x.triggers >> i) & 1u) != 0);
      b.leg_flags[i].armed[l] = batch_detail::FlagByte(((x.armed >> i) & 1u) != 0);
    }
  }

  // One function per code path and leg lane count; each inlines the whole step for its vector
  // width, so the compiler generates it for that instruction set, and the six-leg body is
  // compiled on its own as it was before the eight-leg one existed. The bodies are defined in
  // src/controller_batch.cpp (the AVX-512 ones in src/controller_batch_avx512.cpp, compiled for
  // AVX-512 as a whole) for the three CPGs (explicit instantiations there): the 32- and
  // 64-byte vector code is compiled once, in the library, with the library's flags, and never in
  // a program that includes this header (whose compiler would otherwise note, under -Wpsabi, that
  // such vectors changed ABI in GCC 4.6). M: the near-pass re-anchor or the fallback lift-offs
  // are on (NearPassOrFallback): they run in bodies of their own, so that with both off the step
  // is the code it was before they existed (checked inside the one body, with both off, they cost
  // the perf gate's batch workload 4.4% more instructions).
  void StepGeneric(double dt) {
    const bool m = NearPassOrFallback();
    if (LegLanes() == 6) m ? StepGenericLegs<6, true>(dt) : StepGenericLegs<6, false>(dt);
    else m ? StepGenericLegs<kMaxLegs, true>(dt) : StepGenericLegs<kMaxLegs, false>(dt);
  }
  template <int NL, bool M>
  __attribute__((noinline)) void StepGenericLegs(double dt);
#if defined(__x86_64__) && defined(__GNUC__)
  void StepAvx2(double dt) {
    const bool m = NearPassOrFallback();
    if (LegLanes() == 6) m ? StepAvx2Legs<6, true>(dt) : StepAvx2Legs<6, false>(dt);
    else m ? StepAvx2Legs<kMaxLegs, true>(dt) : StepAvx2Legs<kMaxLegs, false>(dt);
  }
  void StepAvx512(double dt) {
    const bool m = NearPassOrFallback();
    if (LegLanes() == 6) m ? StepAvx512Legs<6, true>(dt) : StepAvx512Legs<6, false>(dt);
    else m ? StepAvx512Legs<kMaxLegs, true>(dt) : StepAvx512Legs<kMaxLegs, false>(dt);
  }
  template <int NL, bool M>
  __attribute__((noinline, target("avx2,fma"))) void StepAvx2Legs(double dt);
  template <int NL, bool M>
  __attribute__((noinline, target("avx512f,avx512dq"))) void StepAvx512Legs(double dt);
#endif

  /// Whether reanchor_near_pass (where re-anchoring is on, as ReanchorPivot), fallback_lift_off
  /// or trigger_confirm is on: the mechanisms with state of their own in the block.
  bool NearPassOrFallback() const {
    const LearnerParams& p = params_.learner;
    return (p.pivot.reanchor_periods > 0.0 && p.pivot.reanchor_near_pass > 0.0) || p.fallback_lift_off > 0.0 ||
           p.trigger_confirm > 0.0;
  }

  /// Copies of the parameters the pivot and frequency stage reads, made once per Step.
  struct PivotStageParams {
    PivotNeuronParams pivot;
    FrequencyEstimatorParams frequency;
    double psi;
    bool near_pass_on, fallback_on;
  };
  PivotStageParams PivotStageParamsOf() const {
    const LearnerParams& lp = params_.learner;
    return {lp.pivot, lp.frequency, lp.rbf.psi, lp.pivot.reanchor_periods > 0.0 && lp.pivot.reanchor_near_pass > 0.0,
            lp.fallback_lift_off > 0.0};
  }

  /// Copies of the parameters the leg stage (StepLegs, TriggerFloor, StepFallback) reads, made
  /// once per Step.
  struct LegStageParams {
    RbfLayerParams rbf;
    double rearm, fallback_lift_off, trigger_threshold, trigger_dominance, dominance_memory, trigger_confirm;
    LegMask active;
  };
  LegStageParams LegStageParamsOf() const {
    const LearnerParams& lp = params_.learner;
    return {lp.rbf,
            lp.trigger_rearm,
            lp.fallback_lift_off,
            lp.trigger_threshold,
            lp.trigger_dominance,
            lp.dominance_memory,
            lp.trigger_confirm,
            lp.gait.active};
  }

  template <class V, int NL, bool M>
  GAITGEN_SIMD_INLINE void StepAll(double dt) {
    const OrderingRows rows = OrderingRowsOf(params_.learner, NL);
    const CpgRates rates = batch_detail::CpgLanes<Cpg>::RatesOf(params_.cpg);
    const PivotStageParams k = PivotStageParamsOf();
    const LegStageParams legs = LegStageParamsOf();
    for (Block& b : blocks_)
      for (int l = 0; l < L; l += batch_detail::kWidthOf<V>) StepControllers<V, NL, M>(b, l, dt, rows, rates, k, legs);
  }

  /// One relation of eq. 3 as the phase organizer of the batch reads it: the other leg j, its
  /// weights of the sine form (GaitPattern::sin_weight and cos_weight at [j][i]) and its index in
  /// GaitPattern::relations.
  struct OrderingEntry {
    int j, n;
    double sin_weight, cos_weight;
  };
  /// The pattern's relations grouped by the leg i they act on: those of leg i are
  /// entry[start[i]] .. entry[start[i + 1] − 1], in their order in GaitPattern::relations, so each
  /// leg's sum adds the same terms in the same order as the walk over the relations does, bit for
  /// bit. Built once per Step (not per vector), so the leg's sums stay in registers: with
  /// `sum[rn.i] += ...` over the relations the sums lived on the stack, each term waiting for the
  /// store of the last one.
  /// With them, eq. 3's form and gain (PhaseOrganizerParams), copied once per Step like the rows.
  struct OrderingRows {
    std::array<int, kMaxLegs + 1> start;
    std::array<OrderingEntry, static_cast<std::size_t>(kMaxLegs) * kMaxLegs> entry;
    OrderingForm form;
    double gain;
  };
  static OrderingRows OrderingRowsOf(const LearnerParams& lp, int legs) {
    const GaitPattern& g = lp.gait;
    // A counting sort by leg, stable: one pass to count, one to place (the batch workload of the
    // perf gate steps only 16 vectors per Step, so this is not negligible there).
    OrderingRows rows;
    rows.form = lp.ordering.form;
    rows.gain = lp.ordering.gain;
    std::array<int, kMaxLegs + 1> next{};
    for (int n = 0; n < g.relation_count; ++n) {
      const int i = g.relations[n].i;
      if (i >= 0 && i < legs) ++next[i + 1];
    }
    for (int i = 0; i < kMaxLegs; ++i) next[i + 1] += next[i];
    rows.start = next;
    for (int n = 0; n < g.relation_count; ++n) {
      const PhaseRelation& rn = g.relations[n];
      if (rn.i >= 0 && rn.i < legs)
        rows.entry[next[rn.i]++] = OrderingEntry{rn.j, n, g.sin_weight[rn.j][rn.i], g.cos_weight[rn.j][rn.i]};
    }
    return rows;
  }

  /// One controller step of the controllers at l .. l + width − 1 of block b, in the order of
  /// StepController (controller.hpp), each stage the library's one update law on vectors of
  /// controllers; each `if` of a single controller is a select here. NL: the legs run (LegLanes).
  template <class V, int NL, bool M>
  GAITGEN_SIMD_INLINE void StepControllers(Block& b, int l, double dt, const OrderingRows& rows, const CpgRates& rates,
                                           const PivotStageParams& k, const LegStageParams& legs) const {
    b.cpg.template Step<V>(params_.cpg, rates, l, dt);
    const std::array<V, kDim> y = batch_detail::LoadAt<V>(b.cpg.Observe(), l);
    const PivotOutcome<V> pivot = StepPivotAndFrequency<V, M>(b, l, y, dt, k);
    const std::array<V, NL> phi = StepPhases<V, NL>(b, l, dt, rows);
    StepLegs<V, NL, M>(b, l, y, pivot, phi, dt, legs);
  }

  /// What the pivot and frequency stage passes on to the legs.
  template <class V>
  struct PivotOutcome {
    /// φ̂ of this step and of the last one (the last only with fallback_lift_off on), rad.
    V phase_estimate, previous_estimate;
  };

  /// Pivot neuron (eqs. 4–7, PivotNeuronEuler), its activation p_sig, the frequency estimator
  /// (eqs. 8–9, FrequencyEstimatorEuler), re-anchoring (StepReanchor) and the phase estimate
  /// (eq. 10), for the observed states y.
  template <class V, bool M>
  GAITGEN_SIMD_INLINE PivotOutcome<V> StepPivotAndFrequency(Block& b, int l, const std::array<V, kDim>& y, double dt,
                                                            const PivotStageParams& k) const {
    using batch_detail::Flag;
    using batch_detail::Load;
    using batch_detail::Store;
    using VI = batch_detail::MaskOf<V>;
    // Copies of the parameters this stage reads, not references: the compiler cannot tell that
    // the stores into the block leave params_ alone, so through a reference it reloads (and
    // re-broadcasts) each parameter after every store. Same values, same operations.
    // Those copies are made once per Step (PivotStageParams), so the loop over the vectors keeps
    // them rather than copying them again for every vector.
    const PivotNeuronParams& pivot = k.pivot;
    const FrequencyEstimatorParams& frequency = k.frequency;
    const double psi = k.psi;
    // The robust mechanisms' switches: the near pass acts only where re-anchoring is on, as in
    // ReanchorPivot; the fallback on its own (it reads the stored near-pass flag otherwise).
    const bool near_pass_on = M && k.near_pass_on;
    const bool fallback_on = M && k.fallback_on;
    PivotOutcome<V> out;
    out.previous_estimate = fallback_on ? Load<V>(&b.phase_estimate[l]) : simd::Splat<V>(0.0);
    std::array<V, kDim> w = batch_detail::LoadAt<V>(b.w, l);
    V eps = Load<V>(&b.epsilon[l]);
    const V d2 = PivotNeuronEuler<V, kDim>(pivot, w, eps, y, dt);
    Store<V>(&b.epsilon[l], eps);
    const V p_sig = RbfActivation<V>(psi, d2);
    const V previous_p_sig = near_pass_on ? Load<V>(&b.pivot_activation[l]) : simd::Splat<V>(0.0);
    Store<V>(&b.pivot_activation[l], p_sig);

    V s = Load<V>(&b.s[l]), a = Load<V>(&b.a[l]), backoff = Load<V>(&b.reanchor_backoff[l]);
    VI in_pulse = batch_detail::LoadFlags<V>(&b.in_pulse[l]);
    // A pulse rises in few steps (once a period per controller). Where none rises in the vector,
    // the law reads and changes neither s(t−) at the last pulse (period_drift) nor the pulse count,
    // so their lanes are not touched: the same values, less memory. s(t−) is read and written
    // only with period_drift on (a step with it off, as the plain preset has it, never loads it).
    const bool any_rise = batch_detail::AnyLane<V>(PulseRises<V>(frequency, in_pulse, p_sig));
    const bool drift = frequency.period_drift > 0.0 && any_rise;
    V last_s_minus = drift ? Load<V>(&b.last_s_minus[l]) : simd::Splat<V>(0.0);
    const VI rising = FrequencyEstimatorEuler<V>(frequency, s, a, in_pulse, backoff, last_s_minus, p_sig, dt);
    if (drift) Store<V>(&b.last_s_minus[l], last_s_minus);
    VI pulse = rising;
    if (pivot.reanchor_periods > 0.0)
      pulse = StepReanchor<V>(b, l, pivot, near_pass_on, y, w, s, in_pulse, backoff, rising, any_rise, previous_p_sig, p_sig);
    batch_detail::StoreAt<V>(b.w, l, w);
    // a changes only where a pulse rises (eq. 9): stored only then, so its lane is not rewritten.
    if (any_rise) Store<V>(&b.a[l], a);
    Store<V>(&b.s[l], s);
    batch_detail::StoreFlags<V>(&b.in_pulse[l], in_pulse);
    batch_detail::StoreFlags<V>(&b.pulse[l], pulse);
    if (any_rise) Store<V>(&b.pulses[l], Load<V>(&b.pulses[l]) + Flag<V>(rising));
    out.phase_estimate = PhaseEstimate<V>(s);
    Store<V>(&b.phase_estimate[l], out.phase_estimate);
    return out;
  }

  /// Re-anchoring a lost pivot (PivotNeuronParams::reanchor_periods > 0; the caller checks), as
  /// ReanchorPivot: ReanchorLostPivot, and where near_pass_on (reanchor_near_pass) first the
  /// near-pass record (RecordNearPass) and the move to it (PivotLost, MoveToNearPass); counts the
  /// re-anchors. w, s, in_pulse and backoff as the frequency stage left them, updated in place;
  /// pulse_rose: where a pulse rose (any_pulse_rose: in some lane); previous_p_sig, p_sig: the last step's and this step's
  /// p_sig. Returns where a pulse began (pulse_rose, without the lanes that re-anchored).
  template <class V>
  GAITGEN_SIMD_INLINE batch_detail::MaskOf<V> StepReanchor(Block& b, int l, const PivotNeuronParams& pivot, bool near_pass_on,
                                                           const std::array<V, kDim>& y, std::array<V, kDim>& w, V& s,
                                                           batch_detail::MaskOf<V>& in_pulse, V& backoff,
                                                           batch_detail::MaskOf<V> pulse_rose, bool any_pulse_rose,
                                                           V previous_p_sig, V p_sig) const {
    using batch_detail::Flag;
    using batch_detail::Load;
    using batch_detail::Store;
    using VI = batch_detail::MaskOf<V>;
    VI pulse = pulse_rose;
    // The back-off is stored only here, so with re-anchoring off it keeps the value it was set
    // with (a single controller's is 1 then: reset by every pulse, never doubled).
    if (near_pass_on) {
      VI near_pass = batch_detail::LoadFlags<V>(&b.near_pass[l]), p_sig_rose = batch_detail::LoadFlags<V>(&b.pivot_rising[l]);
      // RecordNearPass in its parts: a vector records in few steps (a controller at most once a
      // period), and in the others its record's lanes are neither loaded nor stored.
      const VI record = NearPassRecorded<V>(pivot, p_sig_rose, in_pulse, previous_p_sig, p_sig);
      if (batch_detail::AnyLane<V>(record)) {
        std::array<V, kDim> near_w = batch_detail::LoadAt<V>(b.near_w, l);
        V near_s = Load<V>(&b.near_s[l]);
        KeepNearPass<V, kDim>(record, near_w, near_s, y, s);
        batch_detail::StoreAt<V>(b.near_w, l, near_w);
        Store<V>(&b.near_s[l], near_s);
      }
      NearPassFlags<V>(record, near_pass, p_sig_rose, pulse_rose, previous_p_sig, p_sig);
      batch_detail::StoreFlags<V>(&b.near_pass[l], near_pass);
      batch_detail::StoreFlags<V>(&b.pivot_rising[l], p_sig_rose);
      // Set below where the pivot re-anchors on its near pass.
      batch_detail::StoreFlags<V>(&b.reanchored_on_near_pass[l], VI{});
    }
    // A vector with no lane lost (nearly every step) re-anchors nowhere: the moves below would
    // keep every value, so they are skipped (and what they need is reloaded from the block, so
    // it is not kept in registers across the step).
    const bool any_lost = batch_detail::AnyLane<V>(PivotLost<V>(pivot, s, backoff));
    if (any_lost) {
      VI lost;
      if (near_pass_on) {
        // As ReanchorPivot: a lost pivot with a near pass on record moves to it, one without
        // re-anchors on the state. The state's re-anchor sees s = 1 in the lanes with a record,
        // which is never lost, and leaves them to the near pass's.
        VI near_pass = batch_detail::LoadFlags<V>(&b.near_pass[l]);
        V s_state = batch_detail::Select<V>(near_pass, simd::Splat<V>(1.0), s);
        lost = ReanchorLostPivot<V, kDim>(pivot, w, s_state, in_pulse, backoff, y);
        s = batch_detail::Select<V>(near_pass, s, s_state);
        const VI on_near_pass = batch_detail::And<V>(near_pass, PivotLost<V>(pivot, s, backoff));
        MoveToNearPass<V, kDim>(on_near_pass, w, s, near_pass, batch_detail::LoadAt<V>(b.near_w, l), Load<V>(&b.near_s[l]));
        lost = batch_detail::Or<V>(lost, on_near_pass);
        batch_detail::StoreFlags<V>(&b.near_pass[l], near_pass);
        batch_detail::StoreFlags<V>(&b.reanchored_on_near_pass[l], on_near_pass);
      } else {
        lost = ReanchorLostPivot<V, kDim>(pivot, w, s, in_pulse, backoff, y);
      }
      pulse = batch_detail::AndNot<V>(pulse_rose, lost);
      Store<V>(&b.reanchors[l], Load<V>(&b.reanchors[l]) + Flag<V>(lost));
    }
    // The back-off changes only where a pulse rose (reset to 1) or a pivot re-anchored (doubled).
    if (any_pulse_rose || any_lost) Store<V>(&b.reanchor_backoff[l], backoff);
    return pulse;
  }

  /// The phase organizer, one Euler step of eq. 3 (the sine form's SineOrderingPair summed over
  /// the relations and SineOrderingVelocity, or OrderingTerm over the relations; each leg's
  /// relations from `rows`, OrderingRowsOf), phases wrapped into [0, 2π). Returns the new phases.
  template <class V, int NL>
  GAITGEN_SIMD_INLINE std::array<V, NL> StepPhases(Block& b, int l, double dt, const OrderingRows& rows) const {
    const GaitPattern& g = params_.learner.gait;
    std::array<V, NL> phi, velocity;
    for (int i = 0; i < NL; ++i) phi[i] = batch_detail::Load<V>(&b.phases[i][l]);
    if (rows.form == OrderingForm::kSine) {
      std::array<V, NL> sin_phi, cos_phi;
      for (int i = 0; i < NL; ++i) batch_detail::SinCos<V>(phi[i], sin_phi[i], cos_phi[i]);
      const double gain = rows.gain;
#pragma GCC unroll 8
      for (int i = 0; i < NL; ++i) {
        V u = batch_detail::Splat<V>(0.0), v = batch_detail::Splat<V>(0.0);
        for (int r = rows.start[i]; r < rows.start[i + 1]; ++r) {
          const OrderingEntry& e = rows.entry[r];
          V du, dv;
          SineOrderingPair<V, double>(e.sin_weight, e.cos_weight, sin_phi[e.j], cos_phi[e.j], du, dv);
          u += du;
          v += dv;
        }
        velocity[i] = SineOrderingVelocity<V>(gain, sin_phi[i], cos_phi[i], u, v);
      }
    } else {
      for (int i = 0; i < NL; ++i) {
        V sum = batch_detail::Splat<V>(0.0);
        for (int r = rows.start[i]; r < rows.start[i + 1]; ++r) {
          const OrderingEntry& e = rows.entry[r];
          sum += OrderingTerm<V>(rows.form, g.relations[e.n], phi[i], phi[e.j]);
        }
        velocity[i] = rows.gain * sum;
      }
    }
    for (int i = 0; i < NL; ++i) {
      phi[i] = batch_detail::WrapTwoPi<V>(phi[i] + dt * velocity[i]);
      batch_detail::Store<V>(&b.phases[i][l], phi[i]);
    }
    return phi;
  }

  /// Per leg: the target p_i (eq. 2, TargetSignal), the Grossberg step of w_i (eq. 1,
  /// GrossbergEuler), the output φ(y; w_i) (LegOutput) and its lift-off trigger; then, in the
  /// body with the robust mechanisms (M), the fallback lift-offs (StepFallback).
  template <class V, int NL, bool M>
  GAITGEN_SIMD_INLINE void StepLegs(Block& b, int l, const std::array<V, kDim>& y, const PivotOutcome<V>& pivot,
                                    const std::array<V, NL>& phi, double dt, const LegStageParams& legs) const {
    using batch_detail::Load;
    using batch_detail::Select;
    using batch_detail::Splat;
    // Copies made once per Step (LegStageParams; StepPivotAndFrequency says why).
    const RbfLayerParams& rp = legs.rbf;
    const double rearm = legs.rearm;
    const double fallback_lift_off = M ? legs.fallback_lift_off : 0.0;
    // a as the pivot and frequency stage left it this step, as the single controller reads it.
    const V a = Load<V>(&b.a[l]);
    const V floor = TriggerFloor<V, NL>(b, l, a, dt, legs);
    const V rate = GrossbergRate<V>(rp, a);
    // trigger_confirm: the leg loop with the confirmation is a body of its own, chosen once per
    // step, so that with it off the loop is the one it was (with a test of it per leg the perf
    // gate's batch-matsuoka, robust with it off, ran 1.8% more instructions than before the
    // mechanism; with the choice 0.66%).
    if constexpr (M) {
      const double confirm = legs.trigger_confirm;
      if (confirm > 0.0) StepLegLoop<V, NL, true>(b, l, y, pivot, phi, a, floor, rate, rp, rearm, dt, confirm);
      else StepLegLoop<V, NL, false>(b, l, y, pivot, phi, a, floor, rate, rp, rearm, dt, 0.0);
    } else {
      StepLegLoop<V, NL, false>(b, l, y, pivot, phi, a, floor, rate, rp, rearm, dt, 0.0);
    }
    if (M && fallback_lift_off > 0.0) StepFallback<V, NL>(b, l, pivot, a, dt, legs);
  }

  /// StepLegs' loop over the legs: target, Grossberg step, output and lift-off (StepLiftOff; with
  /// the confirmation of trigger_confirm where C, `confirm` learned periods).
  ///
  /// In three passes over the legs, each stage of every leg before the next stage: the targets,
  /// then the centres and outputs, then the lift-offs. Each leg's chain (an exp, the Grossberg
  /// step, a second exp, the lift-off rule and its confirmation) is long and the legs are
  /// independent; in one pass per leg the processor's window held the dependent tail of one leg
  /// while the next leg's exps waited to enter it. Every lane sees the same operations in the same
  /// order as in one pass: the same bits (bench_batch_hash). Measured: the robust AVX-512 batch
  /// from 33.9 to 26.0 µs per step of 1024 controllers, best of alternated runs.
  template <class V, int NL, bool C>
  GAITGEN_SIMD_INLINE void StepLegLoop(Block& b, int l, const std::array<V, kDim>& y, const PivotOutcome<V>& pivot,
                                       const std::array<V, NL>& phi, V a, V floor, V rate, const RbfLayerParams& rp, double rearm,
                                       double dt, double confirm) const {
    std::array<V, NL> targets, outs;
    for (int i = 0; i < NL; ++i) targets[i] = TargetSignal<V>(rp, pivot.phase_estimate, phi[i]);
    for (int i = 0; i < NL; ++i) {
      std::array<V, kDim> w = batch_detail::LoadAt<V>(b.centers[i], l);
      for (int k = 0; k < kDim; ++k) w[k] = GrossbergEulerAt<V>(rate, targets[i], w[k], y[k], dt);
      batch_detail::StoreAt<V>(b.centers[i], l, w);
      outs[i] = LegOutput<V, kDim>(rp, w, y);
    }
    for (int i = 0; i < NL; ++i) StepLiftOff<V, C>(b, l, i, outs[i], floor, rearm, a, dt, confirm);
  }

  /// The fallback lift-offs of LearnerParams::fallback_lift_off after the legs' own triggers, as
  /// the single controller's learner: armed for fallback_lift_off learned periods by a near-pass
  /// re-anchor (counted down by dt·a), a leg lifts off by FallbackLiftOff, which disarms it as its
  /// own trigger does; then every leg's time since its last lift-off advances by dt or restarts.
  /// A pass of its own after the leg loop (inside the loop its loads, stores and branches cost
  /// the robust batch twice the instructions; φ_i are read back from the block). a: the learned
  /// frequency, 1/time.
  template <class V, int NL>
  GAITGEN_SIMD_INLINE void StepFallback(Block& b, int l, const PivotOutcome<V>& pivot, V a, double dt,
                                        const LegStageParams& legs) const {
    using batch_detail::Load;
    using batch_detail::LoadFlags;
    using batch_detail::Select;
    using batch_detail::Store;
    using batch_detail::StoreFlags;
    using VI = batch_detail::MaskOf<V>;
    const double fallback_lift_off = legs.fallback_lift_off;
    const LegMask active = legs.active;
    // Re-armed by a re-anchor on a near pass (this step's, or the stored flag where
    // reanchor_near_pass is off, as the single controller reads it). Armed nowhere in the vector
    // and re-armed nowhere (nearly every step): nothing to count down, no lift-off by φ̂, and the
    // periods left (not > 0 in any lane, as the flag fallback_armed records) are not loaded.
    const VI renewed = LoadFlags<V>(&b.reanchored_on_near_pass[l]);
    if (batch_detail::AnyLane<V>(batch_detail::Or<V>(renewed, LoadFlags<V>(&b.fallback_armed[l])))) {
      const V left = Select<V>(renewed, batch_detail::Splat<V>(fallback_lift_off), Load<V>(&b.fallback_left[l]));
      const VI armed = left > 0.0;
      const V left_after = Select<V>(armed, left - dt * a, left);
      Store<V>(&b.fallback_left[l], left_after);
      StoreFlags<V>(&b.fallback_armed[l], left_after > 0.0);
      const V advance = batch_detail::WrapPi<V>(pivot.phase_estimate - pivot.previous_estimate);
      const VI go = batch_detail::And<V>(armed, advance > 0.0);
      if (batch_detail::AnyLane<V>(go)) {
        const bool confirm = legs.trigger_confirm > 0.0;
        for (int i = 0; i < NL; ++i) {
          // A leg outside the pattern's mask is not excluded by its own trigger (the single
          // controller passes the mask's triggers); its triggers are never reported.
          const VI trigger = LoadFlags<V>(&b.leg_flags[i].triggers[l]);
          const VI lifts =
              batch_detail::And<V>(go, FallbackLiftOff<V>(Load<V>(&b.phases[i][l]), pivot.previous_estimate, advance,
                                                          Load<V>(&b.since_lift[i][l]), a, HasLeg(active, i) ? trigger : VI{}));
          StoreFlags<V>(&b.leg_flags[i].triggers[l], batch_detail::Or<V>(trigger, lifts));
          StoreFlags<V>(&b.leg_flags[i].armed[l], batch_detail::AndNot<V>(LoadFlags<V>(&b.leg_flags[i].armed[l]), lifts));
          // trigger_confirm: a leg that lifts off by φ̂ drops the candidate it had pending.
          if (confirm) {
            StoreFlags<V>(&b.leg_flags[i].pending[l], batch_detail::AndNot<V>(LoadFlags<V>(&b.leg_flags[i].pending[l]), lifts));
            Store<V>(&b.pending_peak[i][l], Select<V>(lifts, batch_detail::Splat<V>(0.0), Load<V>(&b.pending_peak[i][l])));
            Store<V>(&b.since_pending[i][l], Select<V>(lifts, batch_detail::Splat<V>(0.0), Load<V>(&b.since_pending[i][l])));
          }
        }
      }
    }
    for (int i = 0; i < NL; ++i) {
      const V since = Load<V>(&b.since_lift[i][l]);
      Store<V>(&b.since_lift[i][l],
               Select<V>(LoadFlags<V>(&b.leg_flags[i].triggers[l]), batch_detail::Splat<V>(0.0), since + dt));
    }
  }

  /// The trigger floor: the threshold, or trigger_dominance times the largest output of the last
  /// step (remembered over dominance_memory periods: RememberedLargest) if that is higher (as
  /// StepLiftOffTriggers, lift_off.hpp). a: the learned frequency, 1/time.
  template <class V, int NL>
  GAITGEN_SIMD_INLINE V TriggerFloor(Block& b, int l, V a, double dt, const LegStageParams& legs) const {
    using batch_detail::Load;
    using batch_detail::Select;
    V floor = batch_detail::Splat<V>(legs.trigger_threshold);
    if (legs.trigger_dominance > 0.0) {
      V largest = Load<V>(&b.outputs[0][l]);
      for (int i = 1; i < NL; ++i) {
        const V o = Load<V>(&b.outputs[i][l]);
        largest = batch_detail::Larger<V>(o, largest);
      }
      if (legs.dominance_memory > 0.0) {
        largest =
            RememberedLargest<V>(largest, Load<V>(&b.remembered_output[l]), RememberedDecay<V>(legs.dominance_memory, a, dt));
        batch_detail::Store<V>(&b.remembered_output[l], largest);
      }
      const V dominant = legs.trigger_dominance * largest;
      floor = batch_detail::Larger<V>(dominant, floor);
    }
    return floor;
  }

  /// The lift-off rule (LiftOffTrigger, lift_off.hpp) for leg i; its flags are stored as masks.
  /// rearm: LearnerParams::trigger_rearm. With the confirmation (C: LearnerParams::trigger_confirm,
  /// `confirm` > 0) the rule's peak is a candidate StepConfirm confirms; a: the learned frequency,
  /// 1/time.
  template <class V, bool C = false>
  GAITGEN_SIMD_INLINE void StepLiftOff(Block& b, int l, int i, V out, V floor, double rearm, V a = {}, double dt = 0.0,
                                       double confirm = 0.0) const {
    using batch_detail::Load;
    using batch_detail::Store;
    using VI = batch_detail::MaskOf<V>;
    VI rising = batch_detail::LoadFlags<V>(&b.leg_flags[i].rising[l]),
       armed = batch_detail::LoadFlags<V>(&b.leg_flags[i].armed[l]);
    const V previous = Load<V>(&b.outputs[i][l]);
    VI trigger = LiftOffTrigger<V>(out, previous, floor, rearm, rising, armed);
    if constexpr (C) trigger = StepConfirm<V>(b, l, i, trigger, out, previous, a, dt, confirm, armed);
    batch_detail::StoreFlags<V>(&b.leg_flags[i].rising[l], rising);
    batch_detail::StoreFlags<V>(&b.leg_flags[i].triggers[l], trigger);
    batch_detail::StoreFlags<V>(&b.leg_flags[i].armed[l], armed);
    Store<V>(&b.outputs[i][l], out);
  }

  /// trigger_confirm (> 0; the caller checks) for leg i: the lift-off rule's peak `candidate` is
  /// confirmed by ConfirmLiftOff (lift_off.hpp), the single controller's law; returns the
  /// confirmed triggers and re-arms `armed` where a pending candidate was passed. out, previous:
  /// the leg's output this step and the last; a: the learned frequency, 1/time.
  template <class V>
  GAITGEN_SIMD_INLINE batch_detail::MaskOf<V> StepConfirm(Block& b, int l, int i, batch_detail::MaskOf<V> candidate, V out,
                                                          V previous, V a, double dt, double confirm,
                                                          batch_detail::MaskOf<V>& armed) const {
    using batch_detail::Load;
    using batch_detail::Store;
    using VI = batch_detail::MaskOf<V>;
    VI pending = batch_detail::LoadFlags<V>(&b.leg_flags[i].pending[l]);
    // No lane with a candidate or one pending: the law would leave every lane's state as it is (0
    // where none is pending) and confirm nothing; the single controller skips the same steps.
    // (Without the skip the AVX2 batch runs 6.2% more instructions, perf gate batch-matsuoka, and
    // no faster.) Not on 8 lanes: there a vector has a lane with a candidate or one pending in 77%
    // of its leg steps (robust tripod, counted in a trace of the step), so the test seldom saves
    // the law's work (on mask registers, since the AVX-512 paths are compiled for AVX-512) and its
    // branch follows the data; without it the robust AVX-512 batch of 256 controllers ran 2.3%
    // faster (alternated with the build that had it).
    if (batch_detail::kWidthOf<V> != 8 && !batch_detail::AnyLane<V>(batch_detail::Or<V>(candidate, pending))) return candidate;
    V peak = Load<V>(&b.pending_peak[i][l]), since = Load<V>(&b.since_pending[i][l]);
    const VI confirmed = ConfirmLiftOff<V>(candidate, out, previous, a, dt, confirm, pending, peak, since, armed);
    batch_detail::StoreFlags<V>(&b.leg_flags[i].pending[l], pending);
    Store<V>(&b.pending_peak[i][l], peak);
    Store<V>(&b.since_pending[i][l], since);
    return confirmed;
  }

  ControllerParams<Cpg> params_;
  int size_;
  std::vector<Block> blocks_;
  BatchIsa isa_ = BestBatchIsa();
  /// Steps since construction (each controller's own count: Block::set_steps, set_at).
  std::int64_t steps_ = 0;
};

// The step functions exist for these CPGs (src/controller_batch.cpp, src/controller_batch_avx512.cpp).
extern template class ControllerBatch<Matsuoka>;
extern template class ControllerBatch<VanDerPol>;
extern template class ControllerBatch<CoupledMatsuoka>;

}  // namespace gaitgen
