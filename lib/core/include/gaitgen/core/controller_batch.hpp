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
/// from std::exp and std::sin by an ulp or two, the AVX2/AVX-512 paths (chosen at run time,
/// BestBatchIsa) use FMA, and the wrap of angles far outside [−2π, 4π) rounds differently from
/// std::fmod. tests/core/controller_batch_test.cpp states and checks the tolerance for every path.
/// Parameters are shared: change them with params() between steps. Construction allocates; `Step`
/// does not.

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "gaitgen/core/circle.hpp"
#include "gaitgen/core/controller.hpp"
#include "gaitgen/core/cpg.hpp"
#include "gaitgen/core/simd.hpp"

namespace gaitgen {

/// Controllers per block of a ControllerBatch.
inline constexpr int kBatchLanes = 16;

namespace batch_detail {

// The vector helpers of simd.hpp, by their short names.
using namespace simd;  // NOLINT(google-build-using-namespace): a detail namespace

/// One value per controller of a block.
using Lane = std::array<double, kBatchLanes>;

/// Eqs. 11–14 for the controllers at l with drive (d, −d), one Euler step; as Matsuoka::Derivative.
template <class V>
GAITGEN_SIMD_INLINE void MatsuokaEuler(const MatsuokaParams& p, std::array<Lane, 4>& y, int l, V drive, double dt) {
  const V u1 = Load<V>(&y[0][l]), u2 = Load<V>(&y[1][l]), v1 = Load<V>(&y[2][l]), v2 = Load<V>(&y[3][l]);
  const V h1 = Max0<V>(u1), h2 = Max0<V>(u2);
  const double rate1 = 1.0 / p.tau1, rate2 = 1.0 / p.tau2;
  const V d0 = (-u1 - h2 * p.beta1 - v1 * p.beta2 + p.tonic + drive) * rate2;
  const V d1 = (-u2 - h1 * p.beta1 - v2 * p.beta2 + p.tonic + -drive) * rate2;
  const V d2 = (h1 - v1) * rate1;
  const V d3 = (h2 - v2) * rate1;
  Store<V>(&y[0][l], u1 + dt * d0);
  Store<V>(&y[1][l], u2 + dt * d1);
  Store<V>(&y[2][l], v1 + dt * d2);
  Store<V>(&y[3][l], v2 + dt * d3);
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
  /// Advances the controllers at l .. l + width − 1.
  template <class V>
  GAITGEN_SIMD_INLINE void Step(const MatsuokaParams& p, int l, double dt) {
    MatsuokaEuler<V>(p, y, l, Splat<V>(0.0), dt);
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
  /// Eqs. 16–17, one Euler step; as VanDerPol::Derivative.
  template <class V>
  GAITGEN_SIMD_INLINE void Step(const VanDerPolParams& p, int l, double dt) {
    const V u = Load<V>(&y[0][l]), v = Load<V>(&y[1][l]);
    const V dv = p.zeta * (1.0 - u * u) * v - u;
    Store<V>(&y[0][l], u + dt * v);
    Store<V>(&y[1][l], v + dt * dv);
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
  /// The ring of CoupledMatsuoka::Step: drives from the pre-step outputs, then every Euler step.
  template <class V>
  GAITGEN_SIMD_INLINE void Step(const CoupledMatsuokaParams& p, int l, double dt) {
    std::array<V, kNetworkOscillators> out;
    for (int o = 0; o < kNetworkOscillators; ++o)
      out[o] = Max0<V>(Load<V>(&y[o][0][l])) - Max0<V>(Load<V>(&y[o][1][l]));
    for (int o = 0; o < kNetworkOscillators; ++o) {
      const int prev = (o + kNetworkOscillators - 1) % kNetworkOscillators;
      const int next = (o + 1) % kNetworkOscillators;
      MatsuokaEuler<V>(p.oscillators[o], y[o], l, p.coupling * (out[prev] + out[next]), dt);
    }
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
/// without observation offset).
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
    s.steps = b.steps[l];
    auto& x = s.learner;
    for (int k = 0; k < kDim; ++k) x.pivot.w[k] = b.w[k][l];
    x.pivot.epsilon = b.epsilon[l];
    x.frequency.s = b.s[l];
    x.frequency.a = b.a[l];
    x.frequency.in_pulse = b.in_pulse[l] != 0.0;
    x.frequency.pulses = static_cast<long>(b.pulses[l]);
    x.frequency.reanchors = static_cast<long>(b.reanchors[l]);
    x.frequency.reanchor_backoff = b.reanchor_backoff[l];
    x.pivot_activation = b.pivot_activation[l];
    x.phase_estimate = b.phase_estimate[l];
    x.pulse = b.pulse[l] != 0.0;
    // p_i of eq. 2 from the stored φ̂ and φ_i, by the scalar controller's formula (its generic path).
    if (b.steps[l] == b.set_steps[l]) {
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
      for (int k = 0; k < kDim; ++k) x.centers(k, i_leg) = b.centers[i_leg][k][l];
      const auto bit = static_cast<std::uint8_t>(1u << i_leg);
      if (b.rising[i_leg][l] != 0.0) x.rising |= bit;
      if (b.triggers[i_leg][l] != 0.0) x.triggers |= bit;
      if (b.armed[i_leg][l] != 0.0) x.armed |= bit;
    }
    // Bits of legs the step does not run (past the pattern's lanes) stay set, as in a freshly
    // made scalar state; legs outside the pattern's mask never trigger (as StepLearner).
    if (LegLanes() < kMaxLegs) x.armed |= static_cast<std::uint8_t>(0xFFu << LegLanes());
    x.triggers = static_cast<std::uint8_t>(x.triggers & params_.learner.gait.active);
    return s;
  }

  /// One controller step of dt (time units, > 0) for every controller. No allocation.
  void Step(double dt) {
#if defined(__x86_64__) && defined(__GNUC__)
    if (isa_ == BatchIsa::kAvx512) return StepAvx512(dt);
    if (isa_ == BatchIsa::kAvx2) return StepAvx2(dt);
#endif
    StepGeneric(dt);
  }

 private:
  using Lane = batch_detail::Lane;
  static constexpr int L = kBatchLanes;

  /// Legs the step runs: six for robots of up to six legs (the six-leg code of before the leg count
  /// became a run-time value), eight otherwise.
  int LegLanes() const { return params_.learner.gait.n_legs <= 6 ? 6 : kMaxLegs; }

  /// kBatchLanes controllers; every quantity an array over them (flags are 0.0 or 1.0).
  struct alignas(64) Block {
    batch_detail::CpgLanes<Cpg> cpg;
    std::array<Lane, kDim> w;  // w_sig
    Lane epsilon, s, a, in_pulse, pulses, reanchors, reanchor_backoff, pivot_activation, phase_estimate, pulse;
    // No targets p_i per step: they are a function of φ̂ and the updated φ_i, recomputed by Get.
    // Until a controller is stepped after Set, Get returns the targets it was set with.
    std::array<Lane, kMaxLegs> phases, outputs, rising, triggers, armed, set_targets;
    std::array<std::array<Lane, kDim>, kMaxLegs> centers;  // w_i, [leg][component]
    std::array<std::int64_t, kBatchLanes> steps, set_steps;
  };

  static LegVector PhasesOf(const Block& b, int l) {
    LegVector phases;
    for (int i = 0; i < kMaxLegs; ++i) phases[i] = b.phases[i][l];
    return phases;
  }

  static void SetLane(Block& b, int l, const ControllerState<Cpg>& s) {
    b.cpg.Set(l, s.cpg);
    b.steps[l] = s.steps;
    b.set_steps[l] = s.steps;
    const auto& x = s.learner;
    for (int k = 0; k < kDim; ++k) b.w[k][l] = x.pivot.w[k];
    b.epsilon[l] = x.pivot.epsilon;
    b.s[l] = x.frequency.s;
    b.a[l] = x.frequency.a;
    b.in_pulse[l] = x.frequency.in_pulse ? 1.0 : 0.0;
    b.pulses[l] = static_cast<double>(x.frequency.pulses);
    b.reanchors[l] = static_cast<double>(x.frequency.reanchors);
    b.reanchor_backoff[l] = x.frequency.reanchor_backoff;
    b.pivot_activation[l] = x.pivot_activation;
    b.phase_estimate[l] = x.phase_estimate;
    b.pulse[l] = x.pulse ? 1.0 : 0.0;
    for (int i = 0; i < kMaxLegs; ++i) {
      b.phases[i][l] = x.phases[i];
      b.outputs[i][l] = x.outputs[i];
      b.set_targets[i][l] = x.targets[i];
      for (int k = 0; k < kDim; ++k) b.centers[i][k][l] = x.centers(k, i);
      b.rising[i][l] = ((x.rising >> i) & 1u) ? 1.0 : 0.0;
      b.triggers[i][l] = ((x.triggers >> i) & 1u) ? 1.0 : 0.0;
      b.armed[i][l] = ((x.armed >> i) & 1u) ? 1.0 : 0.0;
    }
  }

  // One function per code path and leg lane count; each inlines the whole step for its vector
  // width, so the compiler generates it for that instruction set, and the six-leg body is
  // compiled on its own as it was before the eight-leg one existed. The bodies are defined in
  // src/controller_batch.cpp for the three CPGs (explicit instantiations there): the 32- and
  // 64-byte vector code is compiled once, in the library, with the library's flags, and never in
  // a program that includes this header (whose compiler would otherwise note, under -Wpsabi, that
  // such vectors changed ABI in GCC 4.6).
  void StepGeneric(double dt) { LegLanes() == 6 ? StepGenericLegs<6>(dt) : StepGenericLegs<kMaxLegs>(dt); }
  template <int NL>
  __attribute__((noinline)) void StepGenericLegs(double dt);
#if defined(__x86_64__) && defined(__GNUC__)
  void StepAvx2(double dt) { LegLanes() == 6 ? StepAvx2Legs<6>(dt) : StepAvx2Legs<kMaxLegs>(dt); }
  void StepAvx512(double dt) { LegLanes() == 6 ? StepAvx512Legs<6>(dt) : StepAvx512Legs<kMaxLegs>(dt); }
  template <int NL>
  __attribute__((noinline, target("avx2,fma"))) void StepAvx2Legs(double dt);
  template <int NL>
  __attribute__((noinline, target("avx512f,avx512dq"))) void StepAvx512Legs(double dt);
#endif

  template <class V, int NL>
  GAITGEN_SIMD_INLINE void StepAll(double dt) {
    for (Block& b : blocks_)
      for (int l = 0; l < L; l += batch_detail::kWidthOf<V>) StepControllers<V, NL>(b, l, dt);
  }

  /// One controller step of the controllers at l .. l + width − 1 of block b, in the order of
  /// StepController (controller.hpp); each `if` of the scalar code is a Select here. NL: the legs
  /// run (LegLanes).
  template <class V, int NL>
  GAITGEN_SIMD_INLINE void StepControllers(Block& b, int l, double dt) const {
    using batch_detail::ExpUpTo709;  // every exponent here is −ψ·d² ≤ 0
    using batch_detail::Flag;
    using batch_detail::Load;
    using batch_detail::Select;
    using batch_detail::Splat;
    using batch_detail::Store;
    using VI = batch_detail::MaskOf<V>;
    const LearnerParams& lp = params_.learner;

    // CPG, then the observed state y.
    b.cpg.template Step<V>(params_.cpg, l, dt);
    std::array<V, kDim> y;
    for (int k = 0; k < kDim; ++k) y[k] = Load<V>(&b.cpg.Observe()[k][l]);

    // Pivot neuron, eqs. 4–7 (StepPivotNeuron).
    const PivotNeuronParams& pp = lp.pivot;
    std::array<V, kDim> w, diff;
    V d2 = Splat<V>(0.0);
    for (int k = 0; k < kDim; ++k) {
      w[k] = Load<V>(&b.w[k][l]);
      diff[k] = y[k] - w[k];
      d2 = k == 0 ? diff[k] * diff[k] : d2 + diff[k] * diff[k];
    }
    const V eps = Load<V>(&b.epsilon[l]);
    const V eps2 = eps * eps;
    const V inv_eps = 1.0 / eps;
    const V q = batch_detail::Sqrt<V>(d2) * inv_eps;
    const V q0 = Select<V>(q < 0.0, Splat<V>(0.0), q);
    const V r = Select<V>(q0 > 1.0, Splat<V>(1.0), q0);
    const VI inside = d2 < eps2;
    const V pull = dt * (1.0 - d2 * inv_eps * inv_eps);
    for (int k = 0; k < kDim; ++k) Store<V>(&b.w[k][l], Select<V>(inside, w[k] + pull * diff[k], w[k]));
    const V gamma = Select<V>(r < 0.5, Splat<V>(pp.sigma1), pp.sigma2 * eps2);
    const V x = r - 0.5;
    const V eps_next = eps + dt * x * x * x * gamma;
    Store<V>(&b.epsilon[l], Select<V>(eps_next < pp.epsilon_min, Splat<V>(pp.epsilon_min), eps_next));
    const V p_sig = ExpUpTo709<V>(-lp.rbf.psi * d2);
    Store<V>(&b.pivot_activation[l], p_sig);

    // Frequency estimator, eqs. 8–9 (StepFrequencyEstimator), and the phase estimate, eq. 10.
    const FrequencyEstimatorParams& fp = lp.frequency;
    // Flags as 0/1 values. A pulse starts at θ and ends below the release level (hysteresis).
    const V in_before = Load<V>(&b.in_pulse[l]);
    const V above = Select<V>(p_sig >= fp.pulse_threshold, Splat<V>(1.0), Splat<V>(0.0));
    const V rising_flag = (1.0 - in_before) * above;
    const VI rising = rising_flag > 0.0;
    const V pulse_flag = Select<V>(rising, Splat<V>(1.0), Select<V>(p_sig < fp.pulse_release, Splat<V>(0.0), in_before));
    const VI pulse = pulse_flag > 0.0;
    const V s0 = Load<V>(&b.s[l]), a0 = Load<V>(&b.a[l]);
    // Eq. 9 (LearnedSlope): a + κ s(t−), or its relative form while g·a > κ.
    const double g = fp.kappa_relative;
    const auto slope = [&](const V& s_at_pulse) {
      const V additive = a0 + fp.kappa * s_at_pulse;
      if (g == 0.0) return additive;
      const V gs = g * s_at_pulse;
      const V relative = Select<V>(gs >= 0.0, a0 * (1.0 + gs), a0 / (1.0 - Select<V>(gs >= 0.0, Splat<V>(0.0), gs)));
      return Select<V>(g * a0 > fp.kappa, relative, additive);
    };
    V s1, a1;
    if (fp.reset == ResetMode::kEdge) {
      // s(t−) first; eq. 9 reads it on the rising edge, then eq. 8 resets.
      const V s_minus = s0 - dt * a0;
      a1 = Select<V>(rising, slope(s_minus), a0);
      s1 = Select<V>(rising, s_minus + dt * (1.0 - s_minus) * fp.xi, s_minus);
    } else {
      a1 = Select<V>(rising, slope(s0), a0);
      s1 = Select<V>(pulse, s0 + dt * (1.0 - s0) * fp.xi, s0 - dt * a1);
    }
    V pulse_out = pulse_flag;
    V rising_out = Flag<V>(rising);
    if (pp.reanchor_periods > 0.0) {
      // Pulses overdue: re-anchor the pivot on the state (ReanchorPivot). The back-off is read
      // only here, so with re-anchoring off it is left as it was set (the scalar's stays 1).
      V backoff = Select<V>(rising, Splat<V>(1.0), Load<V>(&b.reanchor_backoff[l]));
      const VI lost = s1 < 1.0 - pp.reanchor_periods * backoff;
      backoff = Select<V>(lost, 2.0 * backoff, backoff);
      for (int k = 0; k < kDim; ++k) Store<V>(&b.w[k][l], Select<V>(lost, y[k], Load<V>(&b.w[k][l])));
      s1 = Select<V>(lost, Splat<V>(1.0), s1);
      pulse_out = Select<V>(lost, Splat<V>(1.0), pulse_out);
      rising_out = Select<V>(lost, Splat<V>(0.0), rising_out);
      Store<V>(&b.reanchors[l], Load<V>(&b.reanchors[l]) + Flag<V>(lost));
      Store<V>(&b.reanchor_backoff[l], backoff);
    }
    Store<V>(&b.a[l], a1);
    Store<V>(&b.s[l], s1);
    Store<V>(&b.in_pulse[l], pulse_out);
    Store<V>(&b.pulse[l], rising_out);
    Store<V>(&b.pulses[l], Load<V>(&b.pulses[l]) + Flag<V>(rising));
    const V phase_estimate = batch_detail::WrapTwoPi<V>(kTwoPi * (1.0 - s1));
    Store<V>(&b.phase_estimate[l], phase_estimate);

    // Phase organizer, eq. 3 (PhaseVelocity, StepPhaseOrganizer).
    std::array<V, NL> phi, sum, sin_phi, cos_phi;
    for (int i = 0; i < NL; ++i) {
      phi[i] = Load<V>(&b.phases[i][l]);
      sum[i] = Splat<V>(0.0);
    }
    const OrderingForm form = lp.ordering.form;
    if (form == OrderingForm::kSine)
      for (int i = 0; i < NL; ++i) batch_detail::SinCos<V>(phi[i], sin_phi[i], cos_phi[i]);
    for (int n = 0; n < lp.gait.relation_count; ++n) {
      const PhaseRelation& rn = lp.gait.relations[n];
      switch (form) {
        case OrderingForm::kPaper: {
          const V phase_diff = phi[rn.i] - phi[rn.j];
          const V sign = Select<V>(phase_diff > 0.0, Splat<V>(1.0), Select<V>(phase_diff < 0.0, Splat<V>(-1.0), Splat<V>(0.0)));
          sum[rn.i] += rn.alpha * (rn.delta + sign * batch_detail::Abs<V>(batch_detail::WrapPi<V>(phase_diff)));
          break;
        }
        case OrderingForm::kWrapped:
          sum[rn.i] += rn.alpha * batch_detail::WrapPi<V>(rn.delta - (phi[rn.i] - phi[rn.j]));
          break;
        case OrderingForm::kSine: {
          // sin(Δ − (φi − φj)) by the angle-difference identities from sin φ and cos φ of each
          // leg: six sin/cos pairs per step instead of one sine per relation.
          const V cos_d = cos_phi[rn.i] * cos_phi[rn.j] + sin_phi[rn.i] * sin_phi[rn.j];
          const V sin_d = sin_phi[rn.i] * cos_phi[rn.j] - cos_phi[rn.i] * sin_phi[rn.j];
          sum[rn.i] += rn.alpha * (rn.sin_delta * cos_d - rn.cos_delta * sin_d);
          break;
        }
      }
    }
    const double gain = lp.ordering.gain;
    for (int i = 0; i < NL; ++i) {
      phi[i] = batch_detail::WrapTwoPi<V>(phi[i] + dt * (gain * sum[i]));
      Store<V>(&b.phases[i][l], phi[i]);
    }

    // Targets (eq. 2), Grossberg learning (eq. 1), leg outputs and their peaks.
    const RbfLayerParams& rp = lp.rbf;
    const double rate0 = dt * rp.learning_rate;
    // The trigger floor: the threshold, or trigger_dominance times the largest output of the last
    // step if that is higher (StepLiftOffTriggers).
    V floor = Splat<V>(lp.trigger_threshold);
    if (lp.trigger_dominance > 0.0) {
      V largest = Load<V>(&b.outputs[0][l]);
      for (int i = 1; i < NL; ++i) {
        const V o = Load<V>(&b.outputs[i][l]);
        largest = Select<V>(o > largest, o, largest);
      }
      const V dominant = lp.trigger_dominance * largest;
      floor = Select<V>(dominant > floor, dominant, floor);
    }
    for (int i = 0; i < NL; ++i) {
      const V d = batch_detail::SignedArc<V>(phase_estimate, phi[i]);  // squared below: no |·| needed
      const V target = ExpUpTo709<V>(-rp.psi_phase * d * d);
      const V rate = rate0 * target;
      V norm2 = Splat<V>(0.0);
      for (int k = 0; k < kDim; ++k) {
        const V wk = Load<V>(&b.centers[i][k][l]);
        const V wk_next = wk + rate * (y[k] - wk);
        Store<V>(&b.centers[i][k][l], wk_next);
        const V off = y[k] - wk_next;
        norm2 = k == 0 ? off * off : norm2 + off * off;
      }
      const V out = ExpUpTo709<V>(-rp.psi * norm2);
      const V previous = Load<V>(&b.outputs[i][l]);
      // Rising now; a trigger where it was rising, is not any more, peaked high enough and was
      // armed; it re-arms once the output falls below trigger_rearm (Schmitt trigger).
      const V up = Select<V>(out > previous, Splat<V>(1.0), Splat<V>(0.0));
      const V high = Select<V>(previous >= floor, Splat<V>(1.0), Splat<V>(0.0));
      const V armed = Load<V>(&b.armed[i][l]);
      const V peaked = (1.0 - up) * Load<V>(&b.rising[i][l]) * high * armed;  // products of 0/1 flags
      Store<V>(&b.rising[i][l], up);
      Store<V>(&b.triggers[i][l], peaked);
      Store<V>(&b.armed[i][l], Select<V>(out < lp.trigger_rearm, Splat<V>(1.0), armed * (1.0 - peaked)));
      Store<V>(&b.outputs[i][l], out);
    }
    for (int k = 0; k < batch_detail::kWidthOf<V>; ++k) ++b.steps[l + k];
  }

  ControllerParams<Cpg> params_;
  int size_;
  std::vector<Block> blocks_;
  BatchIsa isa_ = BestBatchIsa();
};

// The step functions exist for these CPGs (src/controller_batch.cpp).
extern template class ControllerBatch<Matsuoka>;
extern template class ControllerBatch<VanDerPol>;
extern template class ControllerBatch<CoupledMatsuoka>;

}  // namespace gaitgen

