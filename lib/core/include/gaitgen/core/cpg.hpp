#pragma once
/// \file cpg.hpp
/// Central pattern generators of §5: Matsuoka (eqs. 11–15), Van der Pol (eqs. 16–17) and a
/// Matsuoka oscillator synchronised with four other coupled Matsuoka oscillators (scenario 2).
///
/// Each CPG is a type with `kDim` (the dimension D of the state y the RBF neurons see), plain
/// `Params` (no update law; assign to them between steps to perturb a run) and `State`, and a
/// static `Step(params, state, dt)` that advances the state by one explicit Euler step, as the
/// paper integrates. `Observe(state)` returns y ∈ R^D; `kKind` names the type's CpgKind.

#include <array>
#include <Eigen/Core>
#include <optional>
#include <string_view>

#include "gaitgen/core/simd.hpp"

namespace gaitgen {

/// The closed set of CPG kinds.
enum class CpgKind { kMatsuoka, kVanDerPol, kCoupledMatsuoka };

/// "matsuoka", "vdp", "coupled-matsuoka".
std::string_view CpgName(CpgKind kind);
/// Inverse of CpgName; std::nullopt for an unknown name.
std::optional<CpgKind> ParseCpg(std::string_view name);

/// h(x) = max(x, 0), eq. 15.
inline double Rectify(double x) { return x > 0.0 ? x : 0.0; }

/// Parameters of the Matsuoka oscillator, eqs. 11–14. Defaults are the paper's.
struct MatsuokaParams {
  /// τ1: adaptation time constant (eqs. 11–12), time units, > 0.
  double tau1 = 0.5;
  /// τ2: membrane time constant (eqs. 13–14), time units, > 0.
  double tau2 = 0.25;
  /// β1: mutual inhibition weight (eqs. 13–14), dimensionless, ≥ 0.
  double beta1 = 2.5;
  /// β2: self-adaptation weight (eqs. 13–14), dimensionless, ≥ 0.
  double beta2 = 2.5;
  /// Tonic input (the constant 1 of eqs. 13–14), dimensionless.
  double tonic = 1.0;
};

/// ẏ of eqs. 11–14 (with h of eq. 15):
///   τ2 u̇1 = −u1 − β1 h(u2) − β2 v1 + tonic + drive,   τ1 v̇1 = h(u1) − v1,
///   τ2 u̇2 = −u2 − β1 h(u1) − β2 v2 + tonic − drive,   τ1 v̇2 = h(u2) − v2.
/// The one Matsuoka law of the library: the oscillator, each oscillator of the coupled ring and
/// the batch (ControllerBatch) call it, through MatsuokaEuler. T: `double` (one oscillator) or a
/// simd::Vec (one oscillator per lane); `y` holds (u1, u2, v1, v2) as y[0..3] of type T (an Eigen
/// vector or a std::array), dimensionless. rate1 = 1/τ1 and rate2 = 1/τ2, 1/time (passed in: the
/// divisions are off the state's dependency chain, and the ring hoists them). drive: the coupling
/// input to u1's equation, its negative to u2's, dimensionless (0 for the plain oscillator).
/// Returns ẏ, 1/time.
template <class T, class Y>
GAITGEN_SIMD_INLINE std::array<T, 4> MatsuokaDerivative(const MatsuokaParams& p, double rate1, double rate2, const Y& y,
                                                        T drive) {
  const T u1 = y[0], u2 = y[1], v1 = y[2], v2 = y[3];
  const T h1 = simd::Max0<T>(u1), h2 = simd::Max0<T>(u2);
  return {(-u1 - h2 * p.beta1 - v1 * p.beta2 + p.tonic + drive) * rate2,
          (-u2 - h1 * p.beta1 - v2 * p.beta2 + p.tonic - drive) * rate2, (h1 - v1) * rate1, (h2 - v2) * rate1};
}

/// One explicit Euler step of eqs. 11–14 in place: y ← y + dt·ẏ (MatsuokaDerivative; the same
/// element type, units and arguments), dt in time units.
template <class T, class Y>
GAITGEN_SIMD_INLINE void MatsuokaEuler(const MatsuokaParams& p, double rate1, double rate2, Y& y, T drive, double dt) {
  const std::array<T, 4> dy = MatsuokaDerivative<T>(p, rate1, rate2, y, drive);
  for (int k = 0; k < 4; ++k) y[k] = T(y[k]) + dt * dy[k];
}

/// Matsuoka oscillator, y = (u1, u2, v1, v2).
struct Matsuoka {
  static constexpr CpgKind kKind = CpgKind::kMatsuoka;
  static constexpr int kDim = 4;
  using Vector = Eigen::Matrix<double, kDim, 1>;
  using Params = MatsuokaParams;
  struct State {
    /// y = (u1, u2, v1, v2): membrane potentials u and adaptation v.
    Vector y = Vector(0.1, 0.0, 0.0, 0.0);
  };
  /// ẏ of eqs. 11–14 (MatsuokaDerivative without drive).
  static Vector Derivative(const Params& p, const Vector& y) {
    const std::array<double, 4> dy = MatsuokaDerivative<double>(p, 1.0 / p.tau1, 1.0 / p.tau2, y, 0.0);
    return Vector(dy[0], dy[1], dy[2], dy[3]);
  }
  /// One Euler step of eqs. 11–14 (MatsuokaEuler).
  static void Step(const Params& p, State& s, double dt) { MatsuokaEuler<double>(p, 1.0 / p.tau1, 1.0 / p.tau2, s.y, 0.0, dt); }
  static const Vector& Observe(const State& s) { return s.y; }
};

/// Parameters of the Van der Pol oscillator, eqs. 16–17.
struct VanDerPolParams {
  /// ζ: damping strength (eq. 17), dimensionless, > 0. Paper: 3, then 1.
  double zeta = 3.0;
};

/// v̇ of eq. 17, v̇ = ζ(1 − u²)v − u (eq. 16 is u̇ = v). The one Van der Pol law (the oscillator
/// and the batch call it, through VanDerPolEuler). T: `double` or a simd::Vec (one oscillator per
/// lane); u, v dimensionless; returns 1/time.
template <class T>
GAITGEN_SIMD_INLINE T VanDerPolAcceleration(const VanDerPolParams& p, T u, T v) {
  return p.zeta * (1.0 - u * u) * v - u;
}

/// One explicit Euler step of eqs. 16–17 in place: u ← u + dt·v, v ← v + dt·v̇. dt: time units.
template <class T>
GAITGEN_SIMD_INLINE void VanDerPolEuler(const VanDerPolParams& p, T& u, T& v, double dt) {
  const T dv = VanDerPolAcceleration<T>(p, u, v);
  u = u + dt * v;
  v = v + dt * dv;
}

/// Van der Pol oscillator, y = (u, v).
struct VanDerPol {
  static constexpr CpgKind kKind = CpgKind::kVanDerPol;
  static constexpr int kDim = 2;
  using Vector = Eigen::Matrix<double, kDim, 1>;
  using Params = VanDerPolParams;
  struct State {
    /// y = (u, v).
    Vector y = Vector(2.0, 0.0);
  };
  /// ẏ of eqs. 16–17.
  static Vector Derivative(const Params& p, const Vector& y) {
    return Vector(y[1], VanDerPolAcceleration<double>(p, y[0], y[1]));
  }
  /// One Euler step of eqs. 16–17 (VanDerPolEuler).
  static void Step(const Params& p, State& s, double dt) { VanDerPolEuler<double>(p, s.y[0], s.y[1], dt); }
  static const Vector& Observe(const State& s) { return s.y; }
};

/// Number of oscillators in the coupled network: the observed one and four others (scenario 2).
inline constexpr int kNetworkOscillators = 5;

/// Parameters of the coupled Matsuoka network. The paper does not give topology or weights; ours:
/// five Matsuoka oscillators on a bidirectional ring, oscillator 0 the one the RBF neurons see.
/// Oscillator k receives c·(h(u1_j) − h(u2_j)) on its u1 equation and the negative on its u2
/// equation from each ring neighbour j (a symmetric, excitatory in-phase coupling between the
/// flexor/extensor halves). The four others run at time constants scaled by `detune[k]`, so the
/// synchronised rhythm differs from the unperturbed oscillator in waveform and frequency: the
/// "small perturbation" of scenario 2.
struct CoupledMatsuokaParams {
  /// Each oscillator's own parameters (oscillator 0 keeps the paper's values).
  std::array<MatsuokaParams, kNetworkOscillators> oscillators{};
  /// c: coupling weight between ring neighbours, dimensionless, ≥ 0. Default 0.1: the smallest of
  /// 0.05, 0.1, 0.15, 0.25 that phase-locks all five (at 0.05 they drift); the locked rhythm runs
  /// about 10% slower than the unperturbed oscillator. 0 decouples the network and
  /// oscillator 0 is then exactly the plain Matsuoka oscillator.
  double coupling = 0.1;
  /// The ring's tempo: every oscillator's τ1 and τ2 are multiplied by this, dimensionless, > 0.
  /// Default 1 (each oscillator's own time constants). Scaling every time constant of the ring by
  /// k scales time in its equations (the coupling is instantaneous), so the locked rhythm keeps its
  /// waveform and its period becomes k times as long (to the Euler step's error): the network's
  /// "τ × k", the event that changes the gait's speed. A suite's `scale: {tau1: k}` on the network
  /// scales oscillator 0's τ1 alone (ParameterField::oscillator), which detunes the ring instead:
  /// beyond the ring's locking range (below × 0.77 of τ at c = 0.1) oscillator 0 no longer locks
  /// and the rhythm is not periodic (tests/core/cpg_test.cpp).
  double tau_scale = 1.0;
  CoupledMatsuokaParams();
};

/// The rates 1/τ1 and 1/τ2 of every oscillator of the ring, 1/time: ten divisions, computed once
/// per step (or once per batch step) off the state's dependency chain.
struct RingRates {
  std::array<double, kNetworkOscillators> rate1, rate2;
};
/// RingRates of `p`, with its tempo (tau_scale; at 1 the rates are 1/τ of each oscillator, bit for bit).
inline RingRates RingRatesOf(const CoupledMatsuokaParams& p) {
  RingRates r;
  for (int k = 0; k < kNetworkOscillators; ++k) r.rate1[k] = 1.0 / (p.tau_scale * p.oscillators[k].tau1);
  for (int k = 0; k < kNetworkOscillators; ++k) r.rate2[k] = 1.0 / (p.tau_scale * p.oscillators[k].tau2);
  return r;
}

/// One explicit Euler step of the coupled ring (our topology; CoupledMatsuokaParams): oscillator k
/// gets the drive c·(o_{k−1} + o_{k+1}), o_j = h(u1_j) − h(u2_j) of the pre-step states, then
/// every oscillator takes its MatsuokaEuler step. The one ring law (CoupledMatsuoka::Step and the
/// batch call it). T: `double` or a simd::Vec (one network per lane); `y[k]` is oscillator k's
/// (u1, u2, v1, v2) of type T, dimensionless; dt time units.
template <class T, class Oscillators>
GAITGEN_SIMD_INLINE void CoupledRingEuler(const CoupledMatsuokaParams& p, const RingRates& rates, Oscillators& y, double dt) {
  constexpr int n = kNetworkOscillators;
  std::array<T, n> out;
  for (int k = 0; k < n; ++k) out[k] = simd::Max0<T>(T(y[k][0])) - simd::Max0<T>(T(y[k][1]));
  for (int k = 0; k < n; ++k) {
    const T drive = p.coupling * (out[(k + n - 1) % n] + out[(k + 1) % n]);
    MatsuokaEuler<T>(p.oscillators[k], rates.rate1[k], rates.rate2[k], y[k], drive, dt);
  }
}

/// Matsuoka oscillator 0 synchronised with four others; y = oscillator 0's (u1, u2, v1, v2).
struct CoupledMatsuoka {
  static constexpr CpgKind kKind = CpgKind::kCoupledMatsuoka;
  static constexpr int kDim = 4;
  using Vector = Matsuoka::Vector;
  using Params = CoupledMatsuokaParams;
  struct State {
    /// Every oscillator's (u1, u2, v1, v2); [0] is observed.
    std::array<Vector, kNetworkOscillators> y;
    State();
  };
  static void Step(const Params& p, State& s, double dt);
  static const Vector& Observe(const State& s) { return s.y[0]; }
};

}  // namespace gaitgen
