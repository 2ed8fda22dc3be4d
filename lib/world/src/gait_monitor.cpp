#include "gaitgen/world/gait_monitor.hpp"

#include <cmath>
#include <limits>

#include "gaitgen/core/circle.hpp"

namespace gaitgen::world {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool InAir(std::uint8_t stance, int leg) { return ((stance >> leg) & 1u) == 0u; }
}  // namespace

GaitMonitor::GaitMonitor(const GaitMonitorParams& params) : params_(params) {
  pending_since_.fill(kNaN);
  last_lift_off_.fill(kNaN);
}

void GaitMonitor::LiftOff(int leg, double time) {
  last_lift_off_[static_cast<std::size_t>(leg)] = time;
  ++lift_offs_[static_cast<std::size_t>(leg)];
}

void GaitMonitor::Update(double t, double h, std::uint8_t raw, bool cycle_end, const GaitPattern& pattern) {
  // Debounce: flip a leg once the raw contact has disagreed with it for debounce_s.
  for (int i = 0; i < kLegs; ++i) {
    const auto idx = static_cast<std::size_t>(i);
    const bool raw_stance = ((raw >> i) & 1u) != 0u, stance = !InAir(stance_, i);
    if (raw_stance == stance) {
      pending_since_[idx] = kNaN;
      continue;
    }
    if (std::isnan(pending_since_[idx])) pending_since_[idx] = t - h;
    if (t - pending_since_[idx] >= params_.debounce_s - 1e-12) {
      stance_ = static_cast<std::uint8_t>(stance_ ^ (1u << i));
      if (!raw_stance) LiftOff(i, pending_since_[idx]);
      pending_since_[idx] = kNaN;
    }
  }
  if (t <= params_.transient_s) return;
  counted_time_ += h;
  for (int i = 0; i < kLegs; ++i)
    if (!InAir(stance_, i)) stance_time_[static_cast<std::size_t>(i)] += h;
  // (iii) and (i): both legs of a pair in the air for longer than the tolerance.
  auto overlap = [&](const auto& pairs, int n_pairs, auto& air, auto& flagged, long& count) {
    for (std::size_t k = 0; k < static_cast<std::size_t>(n_pairs) && k < air.size(); ++k) {
      if (InAir(stance_, pairs[k][0]) && InAir(stance_, pairs[k][1])) {
        air[k] += h;
        if (air[k] > params_.overlap_tolerance_s && !flagged[k]) {
          flagged[k] = true;
          ++count;
        }
      } else {
        air[k] = 0.0;
      }
    }
  };
  // The pairs of the six-legged robot with every leg (any six-leg pattern without a leg mask
  // lists them): a limp leg's foot still touches and leaves the ground, so its pairs still count.
  const GaitPattern& whole = TripodPattern();
  overlap(whole.contralateral_pairs, whole.contralateral_count, contra_air_, contra_flagged_, violations_.contralateral);
  overlap(whole.ipsilateral_pairs, whole.ipsilateral_count, ipsi_air_, ipsi_flagged_, violations_.ipsilateral);
  if (!cycle_end) return;
  if (cycle_start_ >= 0.0) {
    // (ii) order, judged on the cycle that just ended.
    ++cycles_;
    const double period = t - cycle_start_;
    violations_.order += OrderViolations(pattern, last_lift_off_, t, period);
  }
  cycle_start_ = t;
  contra_flagged_.fill(false);
  ipsi_flagged_.fill(false);
}

double GaitMonitor::DutyFactor(int leg) const {
  if (!(counted_time_ > 0.0)) return kNaN;
  return stance_time_[static_cast<std::size_t>(leg)] / counted_time_;
}

}  // namespace gaitgen::world
