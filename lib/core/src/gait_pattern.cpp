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
  for (int i = 0; i < kMaxLegs; ++i)
    for (int j = 0; j < kMaxLegs; ++j) {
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
    case Gait::kTrot: return kPi;
    case Gait::kWalk: return kPi / 2.0;
    case Gait::kCustom: return kPi;
  }
  return kPi;
}

std::optional<double> NamedDutyFactor(Gait gait, int n_legs) {
  if (!ValidLegCount(n_legs)) return std::nullopt;
  switch (gait) {
    case Gait::kTripod: return n_legs == 6 ? std::optional<double>(0.5) : std::nullopt;
    case Gait::kTransition: return n_legs == 6 ? std::optional<double>(2.0 / 3.0) : std::nullopt;
    case Gait::kWave: return 1.0 - 1.0 / n_legs;
    case Gait::kTrot: return n_legs == 4 ? std::optional<double>(0.5) : std::nullopt;
    case Gait::kWalk: return n_legs == 4 ? std::optional<double>(0.75) : std::nullopt;
    case Gait::kCustom: return std::nullopt;
  }
  return std::nullopt;
}

namespace {

// Δφ = 2π(1 − β), with Table 1's six-leg offsets exactly as PhaseOffset writes them (fractions
// of π: 2π(1 − 2/3) differs from 2π/3 in the last bit).
double OffsetOf(double beta) {
  if (beta == 0.5) return kPi;
  if (beta == 2.0 / 3.0) return 2.0 * kPi / 3.0;
  if (beta == 1.0 - 1.0 / 6.0) return kPi / 3.0;
  if (beta == 0.75) return kPi / 2.0;
  return kTwoPi * (1.0 - beta);
}

// The legs of one side of `active`, front to back.
struct Side {
  std::array<int, kMaxLegs / 2> legs{};
  int count = 0;
};
Side SideOf(int n_legs, LegMask active, bool left) {
  Side s;
  for (int p = 0; p < n_legs / 2; ++p) {
    const int leg = LegAt(n_legs, left, p);
    if (HasLeg(active, leg)) s.legs[static_cast<std::size_t>(s.count++)] = leg;
  }
  return s;
}

// Target phase θ of each active leg and the relations between them.
//  rank[leg]: the leg's place along its side in the pattern being built (for the intact robot
//  and the restriction, its chain position; for a smaller robot, its place among the active legs).
GaitPattern Build(int n_legs, LegMask active, double phase_offset, const std::array<int, kMaxLegs>& rank, int side_len,
                  Gait name) {
  GaitPattern g;
  g.gait = name;
  g.n_legs = n_legs;
  g.active = active;
  g.phase_offset = phase_offset;
  auto relate = [&g](int i, int j, double delta) {
    g.delta(i, j) = delta;
    g.alpha(i, j) = 1.0;
  };
  // Contralateral pairs in antiphase, where both legs of a pair (same rank) are active.
  for (int p = 0; p < side_len; ++p) {
    int left = -1, right = -1;
    for (int leg = 0; leg < n_legs; ++leg) {
      if (!HasLeg(active, leg) || rank[static_cast<std::size_t>(leg)] != p) continue;
      (IsLeftLeg(leg) ? left : right) = leg;
    }
    if (left < 0 || right < 0) continue;
    relate(left, right, kPi);
    relate(right, left, -kPi);
  }
  // Along each side: each active leg related to its active neighbour one step nearer the
  // reference rank (side_len − 1)/2, Δ = (rank of neighbour − own rank)·Δφ, wrapped.
  const int reference = (side_len - 1) / 2;
  for (bool left : {true, false}) {
    const Side s = SideOf(n_legs, active, left);
    if (s.count == 0) continue;
    // The side's root: the active leg whose rank is nearest the reference (ties: the front one).
    int root = 0;
    for (int k = 1; k < s.count; ++k)
      if (std::abs(rank[static_cast<std::size_t>(s.legs[static_cast<std::size_t>(k)])] - reference) <
          std::abs(rank[static_cast<std::size_t>(s.legs[static_cast<std::size_t>(root)])] - reference))
        root = k;
    for (int k = 0; k < s.count; ++k) {
      if (k == root) continue;
      const int leg = s.legs[static_cast<std::size_t>(k)];
      const int next = s.legs[static_cast<std::size_t>(k < root ? k + 1 : k - 1)];
      const int steps = rank[static_cast<std::size_t>(next)] - rank[static_cast<std::size_t>(leg)];
      const double d = steps * phase_offset;
      relate(leg, next, std::abs(d) <= kPi ? d : WrapPi(d));
    }
  }
  // Sides that share no complete pair are tied by their front-most active legs.
  const Side l = SideOf(n_legs, active, true), r = SideOf(n_legs, active, false);
  bool tied = false;
  for (int i = 0; i < n_legs; ++i)
    for (int j = 0; j < n_legs; ++j)
      if (IsLeftLeg(i) && !IsLeftLeg(j) && g.alpha(i, j) > 0.0) tied = true;
  if (!tied && l.count > 0 && r.count > 0) {
    const int a = l.legs[0], b = r.legs[0];
    const double d = WrapPi(kPi - (rank[static_cast<std::size_t>(a)] - rank[static_cast<std::size_t>(b)]) * phase_offset);
    relate(a, b, d);
    relate(b, a, -d);
  }
  // ICR pairs among the active legs.
  for (int p = 0; p < n_legs / 2; ++p) {
    const int a = LegAt(n_legs, true, p), b = LegAt(n_legs, false, p);
    if (HasLeg(active, a) && HasLeg(active, b)) g.contralateral_pairs[static_cast<std::size_t>(g.contralateral_count++)] = {a, b};
  }
  // Consecutive ipsilateral pairs, listed hind-ward leg first as icr.hpp always had them.
  for (const Side& s : {l, r})
    for (int k = s.count - 1; k > 0; --k)
      g.ipsilateral_pairs[static_cast<std::size_t>(g.ipsilateral_count++)] = {s.legs[static_cast<std::size_t>(k)],
                                                                              s.legs[static_cast<std::size_t>(k - 1)]};
  g.UpdateRelations();
  return g;
}

std::array<int, kMaxLegs> ChainRanks(int n_legs) {
  std::array<int, kMaxLegs> rank{};
  for (int leg = 0; leg < n_legs; ++leg) rank[static_cast<std::size_t>(leg)] = ChainPosition(n_legs, leg);
  return rank;
}

}  // namespace

GaitPattern MakeGaitPattern(int n_legs, double beta, Gait name) {
  GaitPattern g = Build(n_legs, AllLegs(n_legs), OffsetOf(beta), ChainRanks(n_legs), n_legs / 2, name);
  g.intact_duty_factor = beta;
  g.min_feet_down = SupportOf(g).min_feet_down;
  return g;
}

GaitPattern MakeGaitPattern(Gait gait) {
  return MakeGaitPattern(kLegs, NamedDutyFactor(gait, kLegs).value_or(0.5), NamedDutyFactor(gait, kLegs) ? gait : Gait::kTripod);
}

const GaitPattern& TripodPattern() {
  static const GaitPattern tripod = MakeGaitPattern(Gait::kTripod);
  return tripod;
}

std::optional<GaitPattern> MakeNamedGaitPattern(int n_legs, Gait gait) {
  const auto beta = NamedDutyFactor(gait, n_legs);
  if (!beta) return std::nullopt;
  return MakeGaitPattern(n_legs, *beta, gait);
}

LegVector TargetPhases(const GaitPattern& g) {
  // Walk the relations outward from the lowest active leg (breadth first over α in either
  // direction); the relations of a pattern are consistent, so any spanning walk gives a solution.
  LegVector theta = LegVector::Zero();
  std::array<bool, kMaxLegs> known{};
  int first = -1;
  for (int i = 0; i < g.n_legs && first < 0; ++i)
    if (HasLeg(g.active, i)) first = i;
  if (first < 0) return theta;
  known[static_cast<std::size_t>(first)] = true;
  for (bool grew = true; grew;) {
    grew = false;
    for (int r = 0; r < g.relation_count; ++r) {
      const PhaseRelation& rel = g.relations[r];
      const bool ki = known[static_cast<std::size_t>(rel.i)], kj = known[static_cast<std::size_t>(rel.j)];
      if (ki == kj) continue;
      if (kj) theta[rel.i] = theta[rel.j] + rel.delta;
      else theta[rel.j] = theta[rel.i] - rel.delta;
      known[static_cast<std::size_t>(ki ? rel.j : rel.i)] = true;
      grew = true;
    }
  }
  for (int i = 0; i < kMaxLegs; ++i) theta[i] = known[static_cast<std::size_t>(i)] ? WrapTwoPi(theta[i]) : 0.0;
  return theta;
}

Support SupportOf(const GaitPattern& g) {
  // A leg lifting off at θ is in the air for phases [θ, θ + Δφ). The count of feet down changes
  // only at lift-offs and touch-downs, so checking just after each of those events covers the cycle.
  const LegVector theta = TargetPhases(g);
  const double swing = g.phase_offset;
  Support out{kMaxLegs + 1, true};
  auto in_air = [&](int leg, double x) {
    const double since = WrapTwoPi(x - theta[leg]);
    return since < swing;
  };
  int events = 0;
  std::array<double, static_cast<std::size_t>(2) * kMaxLegs> at{};
  for (int i = 0; i < g.n_legs; ++i)
    if (HasLeg(g.active, i)) {
      at[static_cast<std::size_t>(events++)] = theta[i];
      at[static_cast<std::size_t>(events++)] = WrapTwoPi(theta[i] + swing);
    }
  if (events == 0) return {0, false};
  for (int e = 0; e < events; ++e) {
    // Just after the event, and mid-way to be safe with coinciding events (1e-9 rad is far below
    // any phase spacing a pattern has and far above round-off).
    const double x = at[static_cast<std::size_t>(e)] + 1e-9;
    int down = 0, left = 0, right = 0;
    for (int i = 0; i < g.n_legs; ++i) {
      if (!HasLeg(g.active, i) || in_air(i, x)) continue;
      ++down;
      ++(IsLeftLeg(i) ? left : right);
    }
    out.min_feet_down = std::min(out.min_feet_down, down);
    out.both_sides = out.both_sides && left > 0 && right > 0;
  }
  return out;
}

GaitPattern MaskGaitPattern(const GaitPattern& intact, LegMask active) {
  const int n = intact.n_legs;
  active = static_cast<LegMask>(active & AllLegs(n));
  const double beta0 = intact.intact_duty_factor;
  if (active == AllLegs(n)) {
    const auto named = NamedDutyFactor(intact.gait, n);
    return MakeGaitPattern(n, beta0, named && *named == beta0 ? intact.gait : Gait::kCustom);
  }
  // Whole contralateral pairs: the active legs make a smaller robot of their own.
  const Side l = SideOf(n, active, true), r = SideOf(n, active, false);
  bool pairs = l.count == r.count && l.count >= 2;
  for (int k = 0; pairs && k < l.count; ++k)
    pairs = l.legs[static_cast<std::size_t>(k)] / 2 == r.legs[static_cast<std::size_t>(k)] / 2;
  std::array<int, kMaxLegs> compact{};
  for (const Side& s : {l, r})
    for (int k = 0; k < s.count; ++k) compact[static_cast<std::size_t>(s.legs[static_cast<std::size_t>(k)])] = k;
  // The ladder: the intact β, then β = 1 − k/N above it (k = N/2 .. 1) and, when the active legs
  // make a smaller robot of M legs, its own rungs 1 − k/M too; ascending, without repeats.
  std::array<double, kMaxLegs + 1> ladder{};
  int rungs = 0;
  ladder[static_cast<std::size_t>(rungs++)] = beta0;
  auto add_rungs = [&](int legs) {
    for (int k = legs / 2; k >= 1; --k) {
      const double b = 1.0 - static_cast<double>(k) / legs;
      bool known = false;
      for (int q = 0; q < rungs; ++q) known = known || std::abs(ladder[static_cast<std::size_t>(q)] - b) < 1e-12;
      if (b > beta0 + 1e-12 && !known) ladder[static_cast<std::size_t>(rungs++)] = b;
    }
  };
  add_rungs(n);
  if (pairs) add_rungs(2 * l.count);
  std::sort(ladder.begin() + 1, ladder.begin() + rungs);
  GaitPattern fallback;
  for (int k = 0; k < rungs; ++k) {
    const double beta = ladder[static_cast<std::size_t>(k)];
    const double offset = OffsetOf(beta);
    for (int candidate = 0; candidate < 2; ++candidate) {
      if (candidate == 0 && !pairs) continue;
      GaitPattern g = candidate == 0 ? Build(n, active, offset, compact, l.count, Gait::kCustom)
                                     : Build(n, active, offset, ChainRanks(n), n / 2, Gait::kCustom);
      g.intact_duty_factor = beta0;
      g.gait = intact.gait;  // the gait the robot walks when whole; DutyFactor() is this one's
      const Support s = SupportOf(g);
      g.min_feet_down = s.min_feet_down;
      if (s.min_feet_down >= 3 && s.both_sides) return g;
      fallback = g;  // the last one tried: the restriction at the top of the ladder (the wave)
    }
  }
  return fallback;
}

std::string_view GaitName(Gait gait) {
  switch (gait) {
    case Gait::kTripod: return "tripod";
    case Gait::kTransition: return "transition";
    case Gait::kWave: return "wave";
    case Gait::kTrot: return "trot";
    case Gait::kWalk: return "walk";
    case Gait::kCustom: return "custom";
  }
  return "tripod";
}

std::optional<Gait> ParseGait(std::string_view name) {
  for (Gait g : {Gait::kTripod, Gait::kTransition, Gait::kWave, Gait::kTrot, Gait::kWalk})
    if (GaitName(g) == name) return g;
  return std::nullopt;
}

double OrderError(const GaitPattern& pattern, const LegVector& phases) {
  double worst = 0.0;
  for (int r = 0; r < pattern.relation_count; ++r) {
    const PhaseRelation& rel = pattern.relations[r];
    worst = std::max(worst, std::abs(WrapPi(phases[rel.i] - phases[rel.j] - rel.delta)));
  }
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
