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
/// from std::exp and std::sin by an ulp or two, and the wrap of angles far outside [−2π, 4π)
/// rounds differently from std::fmod. tests/core/controller_batch_test.cpp states and checks the
/// tolerance. Construction allocates; `Step` does not.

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

namespace gaitgen {

/// Controllers per block of a ControllerBatch.
inline constexpr int kBatchLanes = 16;

namespace batch_detail {

// Explicit SIMD with GCC/Clang vector extensions: V holds kWidth controllers' values of one
// quantity; arithmetic, comparisons (giving VI masks of all-ones/zero) and `mask ? a : b` act per
// controller. This needs no compiler flag and does not depend on the auto-vectoriser (which will
// not if-convert floating-point selects under the default -ftrapping-math). The 16-byte width is
// the x86-64 baseline (SSE2); wider ISAs then run two or more in parallel.

/// Controllers per vector.
inline constexpr int kWidth = 2;
using V = double __attribute__((vector_size(8 * kWidth)));
using VI = std::int64_t __attribute__((vector_size(8 * kWidth)));
static_assert(kBatchLanes % kWidth == 0);

inline V Splat(double x) {
  V v;
  for (int k = 0; k < kWidth; ++k) v[k] = x;
  return v;
}
inline V Load(const double* p) {
  V v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void Store(double* p, V v) { std::memcpy(p, &v, sizeof v); }
/// Per controller: m ? a : b.
inline V Select(VI m, V a, V b) { return m ? a : b; }
/// 1.0 where m is set, 0.0 elsewhere.
inline V Flag(VI m) { return Select(m, Splat(1.0), Splat(0.0)); }
inline V Max0(V x) { return Select(x > Splat(0.0), x, Splat(0.0)); }
inline V Abs(V x) { return Select(x < Splat(0.0), -x, x); }
/// Correctly rounded, so identical to std::sqrt.
inline V Sqrt(V x) {
  V r;
  for (int k = 0; k < kWidth; ++k) r[k] = std::sqrt(x[k]);
  return r;
}

/// Round to nearest integer (ties to even) by the 1.5·2^52 trick, |x| < 2^51.
inline V RoundToInt(V x) {
  constexpr double kRound = 0x1.8p52;
  return (x + Splat(kRound)) - Splat(kRound);
}

/// exp(x): 2^k·e^r with k = round(x/ln 2), |r| ≤ ln2/2 (Cody–Waite), e^r by its Taylor series to
/// r^13 (truncation < 1e-17). Within 2 ulp of std::exp for x in [−708, 709]; 0 below −708 (where
/// std::exp is below 3e-308), +∞ above 709; NaN in, NaN out.
inline V Exp(V x) {
  constexpr double kLog2e = 1.4426950408889634074;
  constexpr double kLn2Hi = 6.93147180369123816490e-01;  // 32 trailing zero bits: k·kLn2Hi exact
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
  constexpr double kRound = 0x1.8p52;
  const V lo = Select(x < Splat(-708.0), Splat(-708.0), x);
  const V xc = Select(lo > Splat(709.0), Splat(709.0), lo);
  const V t = xc * kLog2e + kRound;
  const V k = t - kRound;
  const V r = (xc - k * kLn2Hi) - k * kLn2Lo;
  V p = Splat(1.0 / 6227020800.0);  // 1/13!
  p = p * r + 1.0 / 479001600.0;
  p = p * r + 1.0 / 39916800.0;
  p = p * r + 1.0 / 3628800.0;
  p = p * r + 1.0 / 362880.0;
  p = p * r + 1.0 / 40320.0;
  p = p * r + 1.0 / 5040.0;
  p = p * r + 1.0 / 720.0;
  p = p * r + 1.0 / 120.0;
  p = p * r + 1.0 / 24.0;
  p = p * r + 1.0 / 6.0;
  p = p * r + 0.5;
  p = p * r + 1.0;
  p = p * r + 1.0;
  // 2^k from the low bits of t, which hold k.
  const VI ki = std::bit_cast<VI>(t) - std::bit_cast<VI>(Splat(kRound));
  const VI bits = (ki + 1023) << 52;
  const V e = p * std::bit_cast<V>(bits);
  const V capped = Select(x > Splat(709.0), Splat(std::numeric_limits<double>::infinity()), e);
  return Select(x < Splat(-708.0), Splat(0.0), capped);
}

/// sin(x) and cos(x) for |x| ≤ 1e6: x = q·π/2 + r with |r| ≤ π/4 (three-part Cody–Waite), then
/// fdlibm's minimax sine and cosine kernels of r, swapped and negated by q mod 4. Within 2 ulp of
/// std::sin and std::cos on |x| ≤ 8π.
inline void SinCos(V x, V& sin_x, V& cos_x) {
  constexpr double kTwoOverPi = 6.36619772367581382433e-01;
  constexpr double kPio2_1 = 1.57079632673412561417e+00;  // first 33 bits of π/2
  constexpr double kPio2_2 = 6.07710050630396597660e-11;  // next 33 bits
  constexpr double kPio2_3 = 2.02226624879595063154e-21;  // the rest
  const V q = RoundToInt(x * kTwoOverPi);
  const V r = ((x - q * kPio2_1) - q * kPio2_2) - q * kPio2_3;
  const V z = r * r;
  const V sin_r =
      r + r * z *
              (-1.66666666666666324348e-01 +
               z * (8.33333333332248946124e-03 +
                    z * (-1.98412698298579493134e-04 +
                         z * (2.75573137070700676789e-06 +
                              z * (-2.50507602534068634195e-08 + z * 1.58969099521155010221e-10)))));
  const V cos_r =
      1.0 - 0.5 * z +
      z * z *
          (4.16666666666666019037e-02 +
           z * (-1.38888888888741095749e-03 +
                z * (2.48015872894767294178e-05 +
                     z * (-2.75573143513906633035e-07 +
                          z * (2.08757232129817482790e-09 + z * -1.13596475577881948265e-11)))));
  // m = q mod 4 in {−2, …, 2}. sin x: sin r, cos r, −sin r, −cos r for m ≡ 0, 1, 2, 3;
  // cos x: cos r, −sin r, −cos r, sin r.
  const V m = q - 4.0 * RoundToInt(q * 0.25);
  const VI odd = (m == Splat(1.0)) | (m == Splat(-1.0));
  const V s = Select(odd, cos_r, sin_r);
  const V c = Select(odd, sin_r, cos_r);
  const VI two = (m == Splat(2.0)) | (m == Splat(-2.0));
  sin_x = Select(two | (m == Splat(-1.0)), -s, s);
  cos_x = Select(two | (m == Splat(1.0)), -c, c);
}

/// WrapTwoPi of circle.hpp without its fmod: identical to it on [−2π, 4π) (the range every
/// phase of a running controller stays in), within an ulp of x elsewhere (|x| < 2^50).
inline V WrapTwoPi(V x) {
  const V far0 = x - RoundToInt(x * (1.0 / kTwoPi)) * kTwoPi;
  const V far = Select(far0 < Splat(0.0), far0 + kTwoPi, far0);
  const V high = Select(x >= Splat(kTwoPi), x - kTwoPi, x);
  const V near = Select(x < Splat(0.0), x + kTwoPi, high);
  const V r = Select((x >= Splat(-kTwoPi)) & (x < Splat(2.0 * kTwoPi)), near, far);
  return Select(r >= Splat(kTwoPi), Splat(0.0), r);
}

/// WrapPi of circle.hpp: into (−π, π].
inline V WrapPi(V x) { return kPi - WrapTwoPi(kPi - x); }

/// One value per controller of a block.
using Lane = std::array<double, kBatchLanes>;

/// Eqs. 11–14 for kWidth controllers with drive (d, −d), one Euler step; as Matsuoka::Derivative.
inline void MatsuokaEuler(const MatsuokaParams& p, std::array<Lane, 4>& y, int l, V drive, double dt) {
  const V u1 = Load(&y[0][l]), u2 = Load(&y[1][l]), v1 = Load(&y[2][l]), v2 = Load(&y[3][l]);
  const V h1 = Max0(u1), h2 = Max0(u2);
  const V d0 = (-u1 - h2 * p.beta1 - v1 * p.beta2 + p.tonic + drive) / p.tau2;
  const V d1 = (-u2 - h1 * p.beta1 - v2 * p.beta2 + p.tonic + -drive) / p.tau2;
  const V d2 = (h1 - v1) / p.tau1;
  const V d3 = (h2 - v2) / p.tau1;
  Store(&y[0][l], u1 + dt * d0);
  Store(&y[1][l], u2 + dt * d1);
  Store(&y[2][l], v1 + dt * d2);
  Store(&y[3][l], v2 + dt * d3);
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
  /// Advances controllers l .. l + kWidth − 1.
  void Step(const MatsuokaParams& p, int l, double dt) { MatsuokaEuler(p, y, l, Splat(0.0), dt); }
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
  void Step(const VanDerPolParams& p, int l, double dt) {
    const V u = Load(&y[0][l]), v = Load(&y[1][l]);
    const V dv = p.zeta * (1.0 - u * u) * v - u;
    Store(&y[0][l], u + dt * v);
    Store(&y[1][l], v + dt * dv);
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
  void Step(const CoupledMatsuokaParams& p, int l, double dt) {
    std::array<V, kNetworkOscillators> out;
    for (int o = 0; o < kNetworkOscillators; ++o) out[o] = Max0(Load(&y[o][0][l])) - Max0(Load(&y[o][1][l]));
    for (int o = 0; o < kNetworkOscillators; ++o) {
      const int prev = (o + kNetworkOscillators - 1) % kNetworkOscillators;
      const int next = (o + 1) % kNetworkOscillators;
      MatsuokaEuler(p.oscillators[o], y[o], l, p.coupling * (out[prev] + out[next]), dt);
    }
  }
  const std::array<Lane, 4>& Observe() const { return y[0]; }
};

/// One relation (i, j) of the gait pattern with α_ij ≠ 0.
struct Relation {
  int i = 0, j = 0;
  double alpha = 0.0, delta = 0.0;
  /// sin Δ_ij and cos Δ_ij, for the sine form.
  double sin_delta = 0.0, cos_delta = 1.0;
};

}  // namespace batch_detail

/// N independent controllers of CPG type `Cpg` sharing one `ControllerParams<Cpg>`, each with its
/// own state; `Step` advances every one by one controller step (StepController of controller.hpp,
/// without observation offset).
template <class Cpg>
class ControllerBatch {
 public:
  static constexpr int kDim = Cpg::kDim;

  /// `size` controllers (≥ 0; negative counts as 0) with parameters `params`, each in the default
  /// ControllerState<Cpg> until Set.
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
    x.pivot_activation = b.pivot_activation[l];
    x.phase_estimate = b.phase_estimate[l];
    x.pulse = b.pulse[l] != 0.0;
    x.rising = 0;
    x.triggers = 0;
    for (int i_leg = 0; i_leg < kLegs; ++i_leg) {
      x.phases[i_leg] = b.phases[i_leg][l];
      x.targets[i_leg] = b.targets[i_leg][l];
      x.outputs[i_leg] = b.outputs[i_leg][l];
      for (int k = 0; k < kDim; ++k) x.centers(k, i_leg) = b.centers[i_leg][k][l];
      const auto bit = static_cast<std::uint8_t>(1u << i_leg);
      if (b.rising[i_leg][l] != 0.0) x.rising |= bit;
      if (b.triggers[i_leg][l] != 0.0) x.triggers |= bit;
    }
    return s;
  }

  /// One controller step of dt (time units, > 0) for every controller. No allocation.
  void Step(double dt) {
    const LearnerParams& lp = params_.learner;
    // The gait's active relations, in the scalar's summation order (i, then j).
    std::array<batch_detail::Relation, kLegs * kLegs> relations;
    int count = 0;
    for (int i = 0; i < kLegs; ++i)
      for (int j = 0; j < kLegs; ++j)
        if (lp.gait.alpha(i, j) != 0.0) {
          const double delta = lp.gait.delta(i, j);
          relations[count++] = {i, j, lp.gait.alpha(i, j), delta, std::sin(delta), std::cos(delta)};
        }
    for (Block& b : blocks_) StepBlock(b, dt, relations, count);
  }

 private:
  using Lane = batch_detail::Lane;
  static constexpr int L = kBatchLanes;

  /// kBatchLanes controllers; every quantity an array over them (flags are 0.0 or 1.0).
  struct alignas(64) Block {
    batch_detail::CpgLanes<Cpg> cpg;
    std::array<Lane, kDim> w;  // w_sig
    Lane epsilon, s, a, in_pulse, pulses, pivot_activation, phase_estimate, pulse;
    std::array<Lane, kLegs> phases, targets, outputs, rising, triggers;
    std::array<std::array<Lane, kDim>, kLegs> centers;  // w_i, [leg][component]
    std::array<std::int64_t, kBatchLanes> steps;
  };

  static void SetLane(Block& b, int l, const ControllerState<Cpg>& s) {
    b.cpg.Set(l, s.cpg);
    b.steps[l] = s.steps;
    const auto& x = s.learner;
    for (int k = 0; k < kDim; ++k) b.w[k][l] = x.pivot.w[k];
    b.epsilon[l] = x.pivot.epsilon;
    b.s[l] = x.frequency.s;
    b.a[l] = x.frequency.a;
    b.in_pulse[l] = x.frequency.in_pulse ? 1.0 : 0.0;
    b.pulses[l] = static_cast<double>(x.frequency.pulses);
    b.pivot_activation[l] = x.pivot_activation;
    b.phase_estimate[l] = x.phase_estimate;
    b.pulse[l] = x.pulse ? 1.0 : 0.0;
    for (int i = 0; i < kLegs; ++i) {
      b.phases[i][l] = x.phases[i];
      b.targets[i][l] = x.targets[i];
      b.outputs[i][l] = x.outputs[i];
      for (int k = 0; k < kDim; ++k) b.centers[i][k][l] = x.centers(k, i);
      b.rising[i][l] = ((x.rising >> i) & 1u) ? 1.0 : 0.0;
      b.triggers[i][l] = ((x.triggers >> i) & 1u) ? 1.0 : 0.0;
    }
  }

  void StepBlock(Block& b, double dt, const std::array<batch_detail::Relation, kLegs * kLegs>& relations,
                 int count) const {
    for (int l = 0; l < L; l += batch_detail::kWidth) StepControllers(b, l, dt, relations, count);
  }

  /// One controller step of controllers l .. l + kWidth − 1 of block b, in the order of
  /// StepController (controller.hpp); each `if` of the scalar code is a Select here.
  void StepControllers(Block& b, int l, double dt,
                       const std::array<batch_detail::Relation, kLegs * kLegs>& relations, int count) const {
    using batch_detail::Exp;
    using batch_detail::Flag;
    using batch_detail::Load;
    using batch_detail::Select;
    using batch_detail::Splat;
    using batch_detail::Store;
    using batch_detail::V;
    using batch_detail::VI;
    const LearnerParams& lp = params_.learner;

    // CPG, then the observed state y.
    b.cpg.Step(params_.cpg, l, dt);
    std::array<V, kDim> y;
    for (int k = 0; k < kDim; ++k) y[k] = Load(&b.cpg.Observe()[k][l]);

    // Pivot neuron, eqs. 4–7 (StepPivotNeuron).
    const PivotNeuronParams& pp = lp.pivot;
    std::array<V, kDim> w, diff;
    V d2 = Splat(0.0);
    for (int k = 0; k < kDim; ++k) {
      w[k] = Load(&b.w[k][l]);
      diff[k] = y[k] - w[k];
      d2 = k == 0 ? diff[k] * diff[k] : d2 + diff[k] * diff[k];
    }
    const V eps = Load(&b.epsilon[l]);
    const V eps2 = eps * eps;
    const V q = batch_detail::Sqrt(d2) / eps;
    const V q0 = Select(q < Splat(0.0), Splat(0.0), q);
    const V r = Select(q0 > Splat(1.0), Splat(1.0), q0);
    const VI inside = d2 < eps2;
    const V pull = dt * (1.0 - d2 / eps2);
    for (int k = 0; k < kDim; ++k) Store(&b.w[k][l], Select(inside, w[k] + pull * diff[k], w[k]));
    const V gamma = Select(r < Splat(0.5), Splat(pp.sigma1), pp.sigma2 * eps2);
    const V x = r - 0.5;
    const V eps_next = eps + dt * x * x * x * gamma;
    Store(&b.epsilon[l], Select(eps_next < Splat(pp.epsilon_min), Splat(pp.epsilon_min), eps_next));
    const V p_sig = Exp(-lp.rbf.psi * d2);
    Store(&b.pivot_activation[l], p_sig);

    // Frequency estimator, eqs. 8–9 (StepFrequencyEstimator), and the phase estimate, eq. 10.
    const FrequencyEstimatorParams& fp = lp.frequency;
    const VI pulse = p_sig >= Splat(fp.pulse_threshold);
    const VI rising = pulse & (Load(&b.in_pulse[l]) == Splat(0.0));
    const V s0 = Load(&b.s[l]), a0 = Load(&b.a[l]);
    V s1, a1;
    if (fp.reset == ResetMode::kEdge) {
      // s(t−) first; eq. 9 reads it on the rising edge, then eq. 8 resets.
      const V s_minus = s0 - dt * a0;
      a1 = Select(rising, a0 + fp.kappa * s_minus, a0);
      s1 = Select(rising, s_minus + dt * (1.0 - s_minus) * fp.xi, s_minus);
    } else {
      a1 = Select(rising, a0 + fp.kappa * s0, a0);
      s1 = Select(pulse, s0 + dt * (1.0 - s0) * fp.xi, s0 - dt * a1);
    }
    Store(&b.a[l], a1);
    Store(&b.s[l], s1);
    Store(&b.in_pulse[l], Flag(pulse));
    Store(&b.pulse[l], Flag(rising));
    Store(&b.pulses[l], Load(&b.pulses[l]) + Flag(rising));
    const V phase_estimate = batch_detail::WrapTwoPi(kTwoPi * (1.0 - s1));
    Store(&b.phase_estimate[l], phase_estimate);

    // Phase organizer, eq. 3 (PhaseVelocity, StepPhaseOrganizer).
    std::array<V, kLegs> phi, sum, sin_phi, cos_phi;
    for (int i = 0; i < kLegs; ++i) {
      phi[i] = Load(&b.phases[i][l]);
      sum[i] = Splat(0.0);
    }
    const OrderingForm form = lp.ordering.form;
    if (form == OrderingForm::kSine)
      for (int i = 0; i < kLegs; ++i) batch_detail::SinCos(phi[i], sin_phi[i], cos_phi[i]);
    for (int n = 0; n < count; ++n) {
      const batch_detail::Relation& rel = relations[n];
      switch (form) {
        case OrderingForm::kPaper: {
          const V phase_diff = phi[rel.i] - phi[rel.j];
          const V sign = Select(phase_diff > Splat(0.0), Splat(1.0),
                                Select(phase_diff < Splat(0.0), Splat(-1.0), Splat(0.0)));
          sum[rel.i] += rel.alpha * (rel.delta + sign * batch_detail::Abs(batch_detail::WrapPi(phase_diff)));
          break;
        }
        case OrderingForm::kWrapped:
          sum[rel.i] += rel.alpha * batch_detail::WrapPi(rel.delta - (phi[rel.i] - phi[rel.j]));
          break;
        case OrderingForm::kSine: {
          // sin(Δ − (φi − φj)) by the angle-difference identities from sin φ and cos φ of each
          // leg: six sin/cos pairs per step instead of one sine per relation.
          const V cos_d = cos_phi[rel.i] * cos_phi[rel.j] + sin_phi[rel.i] * sin_phi[rel.j];
          const V sin_d = sin_phi[rel.i] * cos_phi[rel.j] - cos_phi[rel.i] * sin_phi[rel.j];
          sum[rel.i] += rel.alpha * (rel.sin_delta * cos_d - rel.cos_delta * sin_d);
          break;
        }
      }
    }
    const double gain = lp.ordering.gain;
    for (int i = 0; i < kLegs; ++i) {
      phi[i] = batch_detail::WrapTwoPi(phi[i] + dt * (gain * sum[i]));
      Store(&b.phases[i][l], phi[i]);
    }

    // Targets (eq. 2), Grossberg learning (eq. 1), leg outputs and their peaks.
    const RbfLayerParams& rp = lp.rbf;
    const double rate0 = dt * rp.learning_rate;
    for (int i = 0; i < kLegs; ++i) {
      const V d = batch_detail::Abs(batch_detail::WrapPi(phase_estimate - phi[i]));
      const V target = Exp(-rp.psi_phase * d * d);
      Store(&b.targets[i][l], target);
      const V rate = rate0 * target;
      V norm2 = Splat(0.0);
      for (int k = 0; k < kDim; ++k) {
        const V wk = Load(&b.centers[i][k][l]);
        const V wk_next = wk + rate * (y[k] - wk);
        Store(&b.centers[i][k][l], wk_next);
        const V off = y[k] - wk_next;
        norm2 = k == 0 ? off * off : norm2 + off * off;
      }
      const V out = Exp(-rp.psi * norm2);
      const V previous = Load(&b.outputs[i][l]);
      const VI up = out > previous;
      const VI peaked = ~up & (Load(&b.rising[i][l]) != Splat(0.0)) & (previous >= Splat(lp.trigger_threshold));
      Store(&b.rising[i][l], Flag(up));
      Store(&b.triggers[i][l], Flag(peaked));
      Store(&b.outputs[i][l], out);
    }
    for (int k = 0; k < batch_detail::kWidth; ++k) ++b.steps[l + k];
  }

  ControllerParams<Cpg> params_;
  int size_;
  std::vector<Block> blocks_;
};

}  // namespace gaitgen
