#pragma once
/// \file icr.hpp
/// The inter-leg coordination rules (ICR) a hexapod gait must keep, as counts. One definition for
/// every counter: the world's real foot contacts (gaitgen::world::GaitMonitor) and the virtual feet
/// of controller-only robustness runs. The leg pairs the rules are judged on are the gait pattern's
/// (GaitPattern::contralateral_pairs, ipsilateral_pairs: for six legs with every leg (0,1), (4,5),
/// (2,3) and (2,4), (4,0), (3,5), (5,1)), the one list every counter reads.
///
/// The rules: (i) two consecutive ipsilateral legs are not in the air together; (iii) the two legs
/// of a contralateral pair are not in the air together; (ii) the legs lift off in the gait's order.
///
/// A gait cycle, everywhere ICR violations are counted or divided by cycles, is one period of the
/// CPG signal as PeriodMeter measures it (upward crossings of the mid-range of the first state
/// component, period_meter.hpp): the same period the convergence detector checks once per cycle and
/// re-convergence times are expressed in. It does not depend on what the controller has learned
/// (a lost pivot neuron that no longer pulses still leaves the cycles counted).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

#include "gaitgen/core/circle.hpp"
#include "gaitgen/core/gait_pattern.hpp"

namespace gaitgen {

/// Counts of ICR violations.
struct IcrViolations {
  /// (iii) contralateral pair in the air together.
  long contralateral = 0;
  /// (i) consecutive ipsilateral legs in the air together.
  long ipsilateral = 0;
  /// (ii) lift-offs out of the gait's order.
  long order = 0;
  long Total() const { return contralateral + ipsilateral + order; }
  IcrViolations operator-(const IcrViolations& o) const {
    return {contralateral - o.contralateral, ipsilateral - o.ipsilateral, order - o.order};
  }
  IcrViolations& operator+=(const IcrViolations& o) {
    contralateral += o.contralateral;
    ipsilateral += o.ipsilateral;
    order += o.order;
    return *this;
  }
};

/// Violations over a stretch of a run and the gait cycles (measured CPG periods) it held.
struct IcrTally {
  IcrViolations violations;
  long cycles = 0;
  /// Violations per gait cycle; NaN when the stretch held no whole cycle.
  double PerCycle() const {
    return cycles > 0 ? static_cast<double>(violations.Total()) / static_cast<double>(cycles) : std::nan("");
  }
  IcrTally& operator+=(const IcrTally& o) {
    violations += o.violations;
    cycles += o.cycles;
    return *this;
  }
};

/// A leg that has not lifted off within this many cycles breaks every order relation it is in.
inline constexpr double kIcrStaleCycles = 1.5;

/// Rule (ii) on one relation at the end of a cycle at time `now` of length `period`: the phase
/// difference 2π (t_i − t_j) / period of the two legs' latest lift-offs `last_lift_off` (same time
/// unit; NaN = never) is more than Δφ/2, half a slot, away from the gait's Δ_ij, or one of the legs
/// has not lifted off within kIcrStaleCycles cycles. The relation is judged in the direction the
/// pattern defines it (α_ij > 0); a pair the pattern does not relate is never violated.
template <std::size_t N>
inline bool OrderViolated(const GaitPattern& pattern, int a, int b, const std::array<double, N>& last_lift_off, double now,
                          double period) {
  const bool forward = pattern.alpha(a, b) > 0.0;
  if (!forward && !(pattern.alpha(b, a) > 0.0)) return false;
  const int i = forward ? a : b, j = forward ? b : a;
  const double ti = last_lift_off[static_cast<std::size_t>(i)], tj = last_lift_off[static_cast<std::size_t>(j)];
  const double stale = now - kIcrStaleCycles * period;
  if (std::isnan(ti) || std::isnan(tj) || ti < stale || tj < stale) return true;
  const double measured = kTwoPi * (ti - tj) / period;
  return std::abs(WrapPi(measured - pattern.delta(i, j))) > 0.5 * pattern.phase_offset;
}

/// Rule (ii) on the pattern's pairs (seven for six legs: three contralateral, four ipsilateral):
/// the number violated. `last_lift_off` holds at least the pattern's n_legs legs.
template <std::size_t N>
inline long OrderViolations(const GaitPattern& pattern, const std::array<double, N>& last_lift_off, double now, double period) {
  long n = 0;
  for (int k = 0; k < pattern.contralateral_count; ++k) {
    const auto& p = pattern.contralateral_pairs[static_cast<std::size_t>(k)];
    if (static_cast<std::size_t>(std::max(p[0], p[1])) < N) n += OrderViolated(pattern, p[0], p[1], last_lift_off, now, period);
  }
  for (int k = 0; k < pattern.ipsilateral_count; ++k) {
    const auto& p = pattern.ipsilateral_pairs[static_cast<std::size_t>(k)];
    if (static_cast<std::size_t>(std::max(p[0], p[1])) < N) n += OrderViolated(pattern, p[0], p[1], last_lift_off, now, period);
  }
  return n;
}

}  // namespace gaitgen
