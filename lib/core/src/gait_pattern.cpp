#include "gaitgen/core/gait_pattern.hpp"

#include <algorithm>
#include <cmath>

#include "gaitgen/core/circle.hpp"
#include "gaitgen/core/phase_organizer.hpp"

namespace gaitgen {

double GaitPattern::SwingFraction() const { return phase_offset / kTwoPi; }

void GaitPattern::UpdateRelations() {
  relation_count = 0;
  sin_weight = {};
  cos_weight = {};
  for (int i = 0; i < kLegs; ++i)
    for (int j = 0; j < kLegs; ++j) {
      if (!(alpha(i, j) > 0.0)) continue;
      const double d = delta(i, j);
      relations[relation_count++] = PhaseRelation{i, j, alpha(i, j), d, std::sin(d), std::cos(d)};
      sin_weight[j][i] = alpha(i, j) * std::sin(d);
      cos_weight[j][i] = alpha(i, j) * std::cos(d);
    }
}

double PhaseOffset(Gait gait) {
  switch (gait) {
    case Gait::kTripod: return kPi;
    case Gait::kTransition: return 2.0 * kPi / 3.0;
    case Gait::kWave: return kPi / 3.0;
  }
  return kPi;
}

GaitPattern MakeGaitPattern(Gait gait) {
  GaitPattern g;
  g.gait = gait;
  g.phase_offset = PhaseOffset(gait);
  auto relate = [&g](int i, int j, double delta) {
    g.delta(i, j) = delta;
    g.alpha(i, j) = 1.0;
  };
  // Contralateral legs in anti-phase: Δ_{1,2} = Δ_{3,4} = Δ_{5,6} = π and the reverse −π.
  for (int left : {kFrontLeft, kHindLeft, kMiddleLeft}) {
    relate(left, left + 1, kPi);
    relate(left + 1, left, -kPi);
  }
  // Front and hind legs offset from the ipsilateral middle leg: Δ_{1,5} = Δ_{2,6} = Δφ,
  // Δ_{3,5} = Δ_{4,6} = −Δφ.
  relate(kFrontLeft, kMiddleLeft, g.phase_offset);
  relate(kFrontRight, kMiddleRight, g.phase_offset);
  relate(kHindLeft, kMiddleLeft, -g.phase_offset);
  relate(kHindRight, kMiddleRight, -g.phase_offset);
  g.UpdateRelations();
  return g;
}

std::string_view GaitName(Gait gait) {
  switch (gait) {
    case Gait::kTripod: return "tripod";
    case Gait::kTransition: return "transition";
    case Gait::kWave: return "wave";
  }
  return "tripod";
}

std::optional<Gait> ParseGait(std::string_view name) {
  for (Gait g : {Gait::kTripod, Gait::kTransition, Gait::kWave})
    if (GaitName(g) == name) return g;
  return std::nullopt;
}

double OrderError(const GaitPattern& pattern, const LegVector& phases) {
  double worst = 0.0;
  for (int i = 0; i < kLegs; ++i)
    for (int j = 0; j < kLegs; ++j)
      if (pattern.alpha(i, j) > 0.0)
        worst = std::max(worst, std::abs(WrapPi(phases[i] - phases[j] - pattern.delta(i, j))));
  return worst;
}

std::string_view OrderingName(OrderingForm form) {
  switch (form) {
    case OrderingForm::kPaper: return "paper";
    case OrderingForm::kWrapped: return "wrapped";
    case OrderingForm::kSine: return "sine";
  }
  return "sine";
}

std::optional<OrderingForm> ParseOrdering(std::string_view name) {
  for (OrderingForm f : {OrderingForm::kPaper, OrderingForm::kWrapped, OrderingForm::kSine})
    if (OrderingName(f) == name) return f;
  return std::nullopt;
}

}  // namespace gaitgen
