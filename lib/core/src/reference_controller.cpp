#include "gaitgen/core/reference_controller.hpp"

#include <array>
#include <cmath>
#include <type_traits>

#include "gaitgen/core/circle.hpp"
#include "gaitgen/core/lift_off.hpp"

namespace gaitgen {

namespace {

constexpr std::uint8_t kAllLegs = static_cast<std::uint8_t>((1u << kLegs) - 1u);

/// Sets the gait's hand-set phases and starts placing every centre over the cycle that begins
/// next (at or after `now`) on the known period.
template <int D>
void StartPlacing(ReferenceState& st, LearnerState<D>& l, const GaitPattern& gait, double now) {
  l.phases = HandSetPhases(gait);
  st.gait = gait.gait;
  st.phase_offset = gait.phase_offset;
  const double cycles = std::ceil((now - st.origin) / st.period);
  st.place_from = st.origin + cycles * st.period;
  st.pending = kAllLegs;
  st.stage = ReferenceStage::kPlacing;
}

template <int D>
void StepRule(const ReferenceParams& p, ReferenceState& st, const LearnerParams& lp, LearnerState<D>& l,
              const Eigen::Matrix<double, D, 1>& y, double dt) {
  st.time += dt;
  const double t = st.time;
  const double before = st.time - dt;
  l.pulse = false;

  // 1. Measure: the period is known once two consecutive periods agree.
  if (st.meter.Update(y[0], t) && st.stage == ReferenceStage::kMeasuring) {
    const double now = st.meter.period;
    if (std::isfinite(st.previous_period) && std::abs(now - st.previous_period) <= p.period_agreement * now) {
      st.period = now;
      st.origin = st.meter.last_crossing;
      ++st.measurements;
      l.frequency.a = 1.0 / st.period;
      // 2. Phases, and 3. place over the cycle that starts at this crossing.
      StartPlacing(st, l, lp.gait, st.origin);
    }
    st.previous_period = now;
  }
  // A gait switch is a command: the new gait's phases, placed over the next cycle.
  if (st.stage != ReferenceStage::kMeasuring && (lp.gait.gait != st.gait || lp.gait.phase_offset != st.phase_offset))
    StartPlacing(st, l, lp.gait, t);

  // 3. Place: leg i's centre is the CPG state φ_i/2π · T into the placing cycle.
  if (st.stage == ReferenceStage::kPlacing) {
    const double elapsed = t - st.place_from;
    for (int i = 0; i < kLegs; ++i) {
      const auto bit = static_cast<std::uint8_t>(1u << i);
      if ((st.pending & bit) != 0 && elapsed >= l.phases[i] / kTwoPi * st.period) {
        l.centers.col(i) = y;
        st.pending = static_cast<std::uint8_t>(st.pending & ~bit);
        st.placed |= bit;
      }
    }
    if (st.pending == 0) {
      st.stage = ReferenceStage::kPlaced;
      ++st.placements;
    }
  }

  // The phase estimate follows the known period from phase 0 (what s and φ̂ mean for a learner).
  if (std::isfinite(st.period)) {
    const double cycles = (t - st.origin) / st.period;
    const double fraction = cycles - std::floor(cycles);
    l.frequency.s = 1.0 - fraction;
    l.phase_estimate = WrapTwoPi(kTwoPi * fraction);
    // A "pulse" marks phase 0, as the pivot's pulse marks the start of a learner's cycle.
    if (std::floor((before - st.origin) / st.period) != std::floor(cycles)) {
      l.pulse = true;
      ++l.frequency.pulses;
    }
  }

  // 4. Drive: outputs of the placed legs, and the one lift-off rule.
  LegVector out = LegOutputs<D>(lp.rbf, l.centers, y);
  // Legs not placed yet, and lanes past the hexapod's six (LegVector holds kMaxLegs), stay silent.
  for (int i = 0; i < kMaxLegs; ++i)
    if (i >= kLegs || (st.placed & (1u << i)) == 0) out[i] = 0.0;
  l.triggers = StepLiftOffTriggers(lp.trigger_threshold, lp.trigger_rearm, l.outputs, out, l.rising, l.armed);
  l.outputs = out;
}

}  // namespace

LegVector HandSetPhases(const GaitPattern& gait) {
  LegVector phi = LegVector::Zero();
  std::array<bool, kLegs> known{};
  std::array<int, kLegs> queue{};
  int head = 0, tail = 0;
  known[0] = true;
  queue[tail++] = 0;
  while (head < tail) {
    const int i = queue[head++];
    for (int j = 0; j < kLegs; ++j) {
      if (known[j]) continue;
      // φ_i − φ_j = Δ_ij, or seen from j: φ_j − φ_i = Δ_ji.
      if (gait.alpha(i, j) > 0.0) phi[j] = phi[i] - gait.delta(i, j);
      else if (gait.alpha(j, i) > 0.0) phi[j] = phi[i] + gait.delta(j, i);
      else continue;
      known[j] = true;
      queue[tail++] = j;
    }
  }
  for (int i = 0; i < kLegs; ++i) phi[i] = WrapTwoPi(phi[i]);
  return phi;
}

ReferenceController AdoptAsReference(AnyController start) {
  ReferenceController r{std::move(start), {}, {}};
  const GaitPattern& gait = LearnerParamsOf(r.controller).gait;
  std::visit(
      [&](auto& x) {
        auto& l = x.state.learner;
        l.phases = HandSetPhases(gait);
        l.targets = LegVector::Zero();
        l.outputs = LegVector::Zero();
        l.rising = 0;
        l.armed = 0xFF;
        l.triggers = 0;
        l.pulse = false;
      },
      r.controller);
  r.state.gait = gait.gait;
  r.state.phase_offset = gait.phase_offset;
  return r;
}

ReferenceController MakeReferenceController(CpgKind kind, const ControllerConfig& config, std::uint64_t seed) {
  return AdoptAsReference(MakeController(kind, config, seed));
}

void StepReference(ReferenceController& r, double dt, const CpgVector& observation_offset) {
  std::visit(
      [&](auto& x) {
        using C = std::decay_t<decltype(x)>;
        constexpr int D = C::kDim;
        C::CpgType::Step(x.params.cpg, x.state.cpg, dt);
        ++x.state.steps;
        const Eigen::Matrix<double, D, 1> y = C::CpgType::Observe(x.state.cpg) + observation_offset.template head<D>();
        StepRule<D>(r.params, r.state, x.params.learner, x.state.learner, y, dt);
      },
      r.controller);
}

void Recalibrate(ReferenceController& r) {
  r.state.stage = ReferenceStage::kMeasuring;
  r.state.meter = PeriodMeter{};
  r.state.previous_period = std::numeric_limits<double>::quiet_NaN();
  r.state.pending = 0;
}

}  // namespace gaitgen
