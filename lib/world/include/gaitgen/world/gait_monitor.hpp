#pragma once
/// \file gait_monitor.hpp
/// Gait measures from the feet's real contacts: per-leg duty factor and the inter-leg coordination
/// rule (ICR, paper §3) violations, counted per gait cycle. Pure computation on a stream of
/// contact bitmasks; no Bullet.
///
/// Definitions (all after `transient_s`):
/// - Contacts are debounced: a foot changes between stance and air only after the raw contact
///   has held the new value for `debounce_s`; the change is dated to when the raw value changed.
/// - A gait cycle is one measured CPG period (gaitgen/core/icr.hpp): the caller passes
///   `cycle_end` at each upward crossing of the CPG signal that PeriodMeter reports.
/// - (iii) contralateral: a pair (0,1), (2,3), (4,5) both in the air for longer than
///   `overlap_tolerance_s` at a stretch; at most one count per pair and cycle.
/// - (i) ipsilateral: the same for consecutive legs on a side, (2,4), (4,0), (3,5), (5,1).
/// - (ii) order: at each cycle end, gaitgen::OrderViolations on the 7 relations above with the
///   legs' latest (debounced) lift-offs: a phase difference more than Δφ/2 from Δ_ij, or a leg that
///   has not lifted off within the last 1.5 cycles.

#include <array>
#include <cstdint>

#include "gaitgen/core/gait_pattern.hpp"
#include "gaitgen/core/icr.hpp"

namespace gaitgen::world {

/// Tolerances and transient of the gait measures.
struct GaitMonitorParams {
  /// Time a raw contact change must hold before it counts, s, ≥ 0. Filters contact chatter: the
  /// stance on six rigid feet under stiff position servos is statically indeterminate, and a
  /// lightly loaded foot loses contact for up to 30 ms (measured: wave gait, Matsuoka, seed 7),
  /// while the shortest real swing (wave) is ≥ 150 ms in the air.
  double debounce_s = 0.04;
  /// Both legs of a pair may be in the air together this long without a violation, s, ≥ 0 (the
  /// stated contact-timing tolerance).
  double overlap_tolerance_s = 0.04;
  /// Walking time before anything is counted, s, ≥ 0.
  double transient_s = 5.0;
};

/// The one ICR count type of the library (gaitgen/core/icr.hpp); the leg pairs are the gait
/// pattern's (GaitPattern::contralateral_pairs, ipsilateral_pairs).
using gaitgen::IcrViolations;

/// Streaming gait measures. Fixed size; no allocation.
class GaitMonitor {
 public:
  explicit GaitMonitor(const GaitMonitorParams& params = {});

  /// Feeds one sample: walking time `t` (s) at the end of a step of `h` s, the raw contact bitmask
  /// (bit i = foot i touches the ground), whether a gait cycle ended in this step, and the
  /// gait pattern in force (its Δ_ij and Δφ judge the order).
  void Update(double t, double h, std::uint8_t raw_contacts, bool cycle_end, const GaitPattern& pattern);

  /// Debounced contacts (bit i = leg i in stance).
  std::uint8_t stance() const { return stance_; }
  /// Lift-offs of leg i seen so far (debounced, whole walk).
  long lift_offs(int leg) const { return lift_offs_[static_cast<std::size_t>(leg)]; }
  /// Fraction of the counted time leg i was in stance; NaN before the transient ends.
  double DutyFactor(int leg) const;
  const IcrViolations& violations() const { return violations_; }
  /// Complete gait cycles counted after the transient.
  long cycles() const { return cycles_; }
  /// Time counted after the transient, s.
  double counted_time() const { return counted_time_; }

 private:
  void LiftOff(int leg, double time);
  GaitMonitorParams params_;
  std::uint8_t stance_ = 0x3F;
  std::array<double, 6> pending_since_{};  // raw value differs from stance_ since then (NaN: not)
  std::array<double, 6> last_lift_off_{};
  std::array<long, 6> lift_offs_{};
  std::array<double, 6> stance_time_{};
  std::array<double, 3> contra_air_{};  // current both-in-air stretch per pair, s
  std::array<double, 4> ipsi_air_{};
  std::array<bool, 3> contra_flagged_{};  // already counted in this cycle
  std::array<bool, 4> ipsi_flagged_{};
  IcrViolations violations_;
  long cycles_ = 0;
  double counted_time_ = 0.0;
  double cycle_start_ = -1.0;  // time of the last cycle end (after the transient), s
};

}  // namespace gaitgen::world
