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
  /// ẏ of eqs. 11–14 with the rates 1/τ1 and 1/τ2 given, and an extra input `drive_u` added to
  /// the right-hand side of τ2 u̇ (zero for the plain oscillator; the coupled network uses it).
  static inline __attribute__((always_inline)) Vector Derivative(const Params& p, double rate1, double rate2,
                                                                 const Vector& y, double drive_u1, double drive_u2) {
    const double h1 = Rectify(y[0]), h2 = Rectify(y[1]);
    Vector dy;
    dy[0] = (-y[0] - h2 * p.beta1 - y[2] * p.beta2 + p.tonic + drive_u1) * rate2;
    dy[1] = (-y[1] - h1 * p.beta1 - y[3] * p.beta2 + p.tonic + drive_u2) * rate2;
    dy[2] = (h1 - y[2]) * rate1;
    dy[3] = (h2 - y[3]) * rate1;
    return dy;
  }
  /// ẏ of eqs. 11–14. Multiplies by the rates 1/τ: two divisions per step, off the state's
  /// dependency chain, instead of four on it.
  static Vector Derivative(const Params& p, const Vector& y) { return Derivative(p, 1.0 / p.tau1, 1.0 / p.tau2, y, 0.0, 0.0); }
  static void Step(const Params& p, State& s, double dt) { s.y += dt * Derivative(p, s.y); }
  static const Vector& Observe(const State& s) { return s.y; }
};

/// Parameters of the Van der Pol oscillator, eqs. 16–17.
struct VanDerPolParams {
  /// ζ: damping strength (eq. 17), dimensionless, > 0. Paper: 3, then 1.
  double zeta = 3.0;
};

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
  static Vector Derivative(const Params& p, const Vector& y) {
    return Vector(y[1], p.zeta * (1.0 - y[0] * y[0]) * y[1] - y[0]);
  }
  static void Step(const Params& p, State& s, double dt) { s.y += dt * Derivative(p, s.y); }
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
  CoupledMatsuokaParams();
};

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
