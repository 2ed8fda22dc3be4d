#pragma once
/// \file controller_batch.hpp
/// `ControllerBatch<Cpg>`: N independent controllers of one CPG type (one seed each, shared
/// parameters) stepped together, for ensembles and parameter-free sweeps over seeds.
///
/// The batch stores the controllers structure-of-arrays in blocks of `kBatchLanes` controllers
/// ("array of structures of arrays"): every quantity of a block is an Eigen array with one entry
/// per controller, so each step of the data flow of controller.hpp becomes an Eigen array
/// expression over the block and is vectorised across controllers (exp, sqrt, selects included).
/// There is no branch per controller: every `if` of the scalar step is a select.
///
/// Semantics are those of `StepController` (controller.hpp) for each controller. Results agree
/// with the scalar `Controller<Cpg>` to rounding, not bit for bit: Eigen's vectorised exp differs
/// from std::exp by about one ulp, and the wrap of angles far outside [−2π, 4π) rounds
/// differently from std::fmod. tests/core/controller_batch_test.cpp states and checks the
/// tolerance. Construction allocates; `Step` does not.

#include <cstdint>
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "gaitgen/core/circle.hpp"
#include "gaitgen/core/controller.hpp"
#include "gaitgen/core/cpg.hpp"

namespace gaitgen {

/// Controllers per block of a ControllerBatch (the width of every array expression).
inline constexpr int kBatchLanes = 16;

namespace batch_detail {

/// One value per controller of a block.
using Lane = Eigen::Array<double, kBatchLanes, 1>;
/// A 0/1 (false/true) value per controller of a block.
using LaneMask = Eigen::Array<bool, kBatchLanes, 1>;

/// WrapTwoPi of circle.hpp, per controller: exact (identical to the scalar) for x in [−2π, 4π),
/// the range every phase of a running controller stays in; rounded differently (≈ 1 ulp of x)
/// outside it.
inline Lane WrapTwoPi(const Lane& x) {
  // x − 2π·round(x/2π) by the 1.5·2^52 trick (no call, vectorises), then into [0, 2π).
  constexpr double kRound = 0x1.8p52;
  const Lane q = (x * (1.0 / kTwoPi) + kRound) - kRound;
  Lane far = x - q * kTwoPi;
  far = (far < 0.0).select(far + kTwoPi, far);
  // In range: fmod(x, 2π) is x, or x − 2π exactly (Sterbenz), so these match the scalar bit for bit.
  Lane r = (x < 0.0).select(x + kTwoPi, (x >= kTwoPi).select(x - kTwoPi, x));
  r = (x >= -kTwoPi && x < 2.0 * kTwoPi).select(r, far);
  return (r >= kTwoPi).select(Lane::Zero(), r);
}

/// WrapPi of circle.hpp, per controller: into (−π, π].
inline Lane WrapPi(const Lane& x) { return kPi - WrapTwoPi(kPi - x); }

/// Squared Euclidean norm over D components, summed in component order.
template <int D>
Lane SquaredNorm(const std::array<Lane, D>& v) {
  Lane sum = v[0].square();
  for (int k = 1; k < D; ++k) sum += v[k].square();
  return sum;
}

/// A CPG's state as arrays over a block's controllers; specialised per CPG type.
template <class Cpg>
struct CpgLanes;

template <>
struct CpgLanes<Matsuoka> {
  /// y_k per controller (u1, u2, v1, v2).
  std::array<Lane, 4> y;
  void Set(int lane, const Matsuoka::State& s) {
    for (int k = 0; k < 4; ++k) y[k][lane] = s.y[k];
  }
  Matsuoka::State Get(int lane) const {
    Matsuoka::State s;
    for (int k = 0; k < 4; ++k) s.y[k] = y[k][lane];
    return s;
  }
  /// Eqs. 11–14 with ring drive (drive_u1, −drive_u1), one Euler step; as Matsuoka::Derivative.
  static void EulerStep(const MatsuokaParams& p, std::array<Lane, 4>& y, const Lane& drive, double dt) {
    const Lane h1 = y[0].max(0.0), h2 = y[1].max(0.0);
    const Lane d0 = (-y[0] - h2 * p.beta1 - y[2] * p.beta2 + p.tonic + drive) / p.tau2;
    const Lane d1 = (-y[1] - h1 * p.beta1 - y[3] * p.beta2 + p.tonic - drive) / p.tau2;
    const Lane d2 = (h1 - y[2]) / p.tau1;
    const Lane d3 = (h2 - y[3]) / p.tau1;
    y[0] += dt * d0;
    y[1] += dt * d1;
    y[2] += dt * d2;
    y[3] += dt * d3;
  }
  void Step(const MatsuokaParams& p, double dt) { EulerStep(p, y, Lane::Zero(), dt); }
  const std::array<Lane, 4>& Observe() const { return y; }
};

template <>
struct CpgLanes<VanDerPol> {
  /// (u, v) per controller.
  std::array<Lane, 2> y;
  void Set(int lane, const VanDerPol::State& s) {
    for (int k = 0; k < 2; ++k) y[k][lane] = s.y[k];
  }
  VanDerPol::State Get(int lane) const {
    VanDerPol::State s;
    for (int k = 0; k < 2; ++k) s.y[k] = y[k][lane];
    return s;
  }
  /// Eqs. 16–17, one Euler step; as VanDerPol::Derivative.
  void Step(const VanDerPolParams& p, double dt) {
    const Lane du = y[1];
    const Lane dv = p.zeta * (1.0 - y[0] * y[0]) * y[1] - y[0];
    y[0] += dt * du;
    y[1] += dt * dv;
  }
  const std::array<Lane, 2>& Observe() const { return y; }
};

template <>
struct CpgLanes<CoupledMatsuoka> {
  /// Every oscillator's (u1, u2, v1, v2) per controller; [0] is observed.
  std::array<std::array<Lane, 4>, kNetworkOscillators> y;
  void Set(int lane, const CoupledMatsuoka::State& s) {
    for (int o = 0; o < kNetworkOscillators; ++o)
      for (int k = 0; k < 4; ++k) y[o][k][lane] = s.y[o][k];
  }
  CoupledMatsuoka::State Get(int lane) const {
    CoupledMatsuoka::State s;
    for (int o = 0; o < kNetworkOscillators; ++o)
      for (int k = 0; k < 4; ++k) s.y[o][k] = y[o][k][lane];
    return s;
  }
  /// The ring of CoupledMatsuoka::Step: drives from the pre-step outputs, then every Euler step.
  void Step(const CoupledMatsuokaParams& p, double dt) {
    std::array<Lane, kNetworkOscillators> out;
    for (int o = 0; o < kNetworkOscillators; ++o) out[o] = y[o][0].max(0.0) - y[o][1].max(0.0);
    for (int o = 0; o < kNetworkOscillators; ++o) {
      const int prev = (o + kNetworkOscillators - 1) % kNetworkOscillators;
      const int next = (o + 1) % kNetworkOscillators;
      const Lane drive = p.coupling * (out[prev] + out[next]);
      CpgLanes<Matsuoka>::EulerStep(p.oscillators[o], y[o], drive, dt);
    }
  }
  const std::array<Lane, 4>& Observe() const { return y[0]; }
};

/// One relation (i, j) of the gait pattern with α_ij ≠ 0.
struct Relation {
  int i = 0, j = 0;
  double alpha = 0.0, delta = 0.0;
};

}  // namespace batch_detail

/// N independent controllers of CPG type `Cpg` sharing one `ControllerParams<Cpg>`, each with its
/// own state; `Step` advances every one by one controller step (StepController of controller.hpp).
template <class Cpg>
class ControllerBatch {
 public:
  static constexpr int kDim = Cpg::kDim;

  /// `size` controllers (≥ 0) with parameters `params`, all in the default state of
  /// ControllerState<Cpg> until Set.
  ControllerBatch(const ControllerParams<Cpg>& params, int size)
      : params_(params), size_(size < 0 ? 0 : size), blocks_((size_ + kBatchLanes - 1) / kBatchLanes) {
    const ControllerState<Cpg> initial{};
    for (int b = 0; b < static_cast<int>(blocks_.size()); ++b)
      for (int l = 0; l < kBatchLanes; ++l) SetLane(blocks_[b], l, initial);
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
        if (lp.gait.alpha(i, j) != 0.0) relations[count++] = {i, j, lp.gait.alpha(i, j), lp.gait.delta(i, j)};
    for (Block& b : blocks_) StepBlock(b, dt, relations, count);
  }

 private:
  using Lane = batch_detail::Lane;
  using LaneMask = batch_detail::LaneMask;

  /// kBatchLanes controllers, every quantity one array over them.
  struct Block {
    batch_detail::CpgLanes<Cpg> cpg;
    std::array<Lane, kDim> w;                           // w_sig
    Lane epsilon, s, a, in_pulse, pulses, pivot_activation, phase_estimate, pulse;
    std::array<Lane, kLegs> phases, targets, outputs, rising, triggers;
    std::array<std::array<Lane, kDim>, kLegs> centers;  // w_i, [leg][component]
    Eigen::Array<std::int64_t, kBatchLanes, 1> steps;
    EIGEN_MAKE_ALIGNED_OPERATOR_NEW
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
      b.rising[i][l] = (x.rising >> i) & 1u ? 1.0 : 0.0;
      b.triggers[i][l] = (x.triggers >> i) & 1u ? 1.0 : 0.0;
    }
  }

  static Lane Select(const LaneMask& m, const Lane& yes, const Lane& no) { return m.select(yes, no); }

  void StepBlock(Block& b, double dt, const std::array<batch_detail::Relation, kLegs * kLegs>& relations,
                 int count) const {
    using batch_detail::SquaredNorm;
    const LearnerParams& lp = params_.learner;
    // CPG, then the observed state y (no observation offset in a batch).
    b.cpg.Step(params_.cpg, dt);
    const std::array<Lane, kDim>& y = b.cpg.Observe();

    // Pivot neuron, eqs. 4–7 (StepPivotNeuron).
    std::array<Lane, kDim> diff;
    for (int k = 0; k < kDim; ++k) diff[k] = y[k] - b.w[k];
    const Lane d2 = SquaredNorm<kDim>(diff);
    const Lane eps2 = b.epsilon * b.epsilon;
    const Lane r = (d2.sqrt() / b.epsilon).max(0.0).min(1.0);
    const LaneMask inside = d2 < eps2;
    const Lane pull = dt * (1.0 - d2 / eps2);
    for (int k = 0; k < kDim; ++k) b.w[k] = Select(inside, b.w[k] + pull * diff[k], b.w[k]);
    const Lane gamma = Select(r < 0.5, Lane::Constant(lp.pivot.sigma1), lp.pivot.sigma2 * eps2);
    const Lane x = r - 0.5;
    b.epsilon += dt * x * x * x * gamma;
    b.epsilon = b.epsilon.max(lp.pivot.epsilon_min);
    b.pivot_activation = (-lp.rbf.psi * d2).exp();

    // Frequency estimator, eqs. 8–9, and the phase estimate, eq. 10.
    const FrequencyEstimatorParams& fp = lp.frequency;
    const LaneMask pulse = b.pivot_activation >= fp.pulse_threshold;
    const LaneMask rising = pulse && (b.in_pulse == 0.0);
    b.in_pulse = Select(pulse, Lane::Ones(), Lane::Zero());
    b.a = Select(rising, b.a + fp.kappa * b.s, b.a);
    b.pulses += Select(rising, Lane::Ones(), Lane::Zero());
    const LaneMask reset = fp.reset == ResetMode::kLevel ? pulse : rising;
    b.s = Select(reset, b.s + dt * (1.0 - b.s) * fp.xi, b.s - dt * b.a);
    b.pulse = Select(rising, Lane::Ones(), Lane::Zero());
    b.phase_estimate = batch_detail::WrapTwoPi(kTwoPi * (1.0 - b.s));

    // Phase organizer, eq. 3 (StepPhaseOrganizer).
    std::array<Lane, kLegs> sum;
    for (auto& v : sum) v.setZero();
    const bool paper = lp.ordering.form == OrderingForm::kPaper;
    for (int q = 0; q < count; ++q) {
      const batch_detail::Relation& rel = relations[q];
      const Lane phase_diff = b.phases[rel.i] - b.phases[rel.j];
      if (paper) {
        const Lane sign = Select(phase_diff > 0.0, Lane::Ones(), Select(phase_diff < 0.0, -Lane::Ones(), Lane::Zero()));
        sum[rel.i] += rel.alpha * (rel.delta + sign * batch_detail::WrapPi(phase_diff).abs());
      } else {
        sum[rel.i] += rel.alpha * (rel.delta - batch_detail::WrapPi(phase_diff));
      }
    }
    for (int i = 0; i < kLegs; ++i) b.phases[i] = batch_detail::WrapTwoPi(b.phases[i] + dt * (lp.ordering.gain * sum[i]));

    // Targets (eq. 2), Grossberg learning (eq. 1), leg outputs and their peaks.
    const RbfLayerParams& rp = lp.rbf;
    for (int i = 0; i < kLegs; ++i) {
      const Lane d = batch_detail::WrapPi(b.phase_estimate - b.phases[i]).abs();
      b.targets[i] = (-rp.psi_phase * d * d).exp();
      const Lane rate = (dt * rp.learning_rate) * b.targets[i];
      std::array<Lane, kDim> off;
      for (int k = 0; k < kDim; ++k) {
        b.centers[i][k] += rate * (y[k] - b.centers[i][k]);
        off[k] = y[k] - b.centers[i][k];
      }
      const Lane out = (-rp.psi * SquaredNorm<kDim>(off)).exp();
      const LaneMask up = out > b.outputs[i];
      const LaneMask peaked = !up && (b.rising[i] != 0.0) && (b.outputs[i] >= lp.trigger_threshold);
      b.rising[i] = Select(up, Lane::Ones(), Lane::Zero());
      b.triggers[i] = Select(peaked, Lane::Ones(), Lane::Zero());
      b.outputs[i] = out;
    }
    b.steps += 1;
  }

  ControllerParams<Cpg> params_;
  int size_;
  std::vector<Block, Eigen::aligned_allocator<Block>> blocks_;
};

}  // namespace gaitgen
