#include "gaitgen/world/leg_loss.hpp"

#include <algorithm>
#include <cmath>

namespace gaitgen::world {

std::string_view LegAdaptName(LegAdapt adapt) {
  switch (adapt) {
    case LegAdapt::kOff: return "off";
    case LegAdapt::kTold: return "told";
    case LegAdapt::kDetect: return "detect";
  }
  return "off";
}

std::optional<LegAdapt> ParseLegAdapt(std::string_view name) {
  if (name == "off") return LegAdapt::kOff;
  if (name == "told") return LegAdapt::kTold;
  if (name == "detect") return LegAdapt::kDetect;
  return std::nullopt;
}

std::uint8_t LegLossDetector::Update(double h, const std::array<double, kLegs>& tracking_error) {
  for (int i = 0; i < kLegs; ++i) {
    const auto idx = static_cast<std::size_t>(i);
    const std::uint8_t bit = static_cast<std::uint8_t>(1u << i);
    const double e = tracking_error[idx];
    if ((mask_ & bit) != 0) {
      // Carrying load: evidence of a failure accumulates above the threshold and drains below it.
      evidence_[idx] = std::max(0.0, evidence_[idx] + (e > params_.lost_error_rad ? h : -h));
      if (evidence_[idx] >= params_.lost_after_s) {
        mask_ = static_cast<std::uint8_t>(mask_ & ~bit);
        evidence_[idx] = 0.0;
        healthy_[idx] = 0.0;
      }
    } else {
      // Lost: back once it tracks its (lifted) target closely for a while without a break.
      healthy_[idx] = e < params_.recovered_error_rad ? healthy_[idx] + h : 0.0;
      if (healthy_[idx] >= params_.recovered_after_s) {
        mask_ = static_cast<std::uint8_t>(mask_ | bit);
        healthy_[idx] = 0.0;
      }
    }
  }
  return mask_;
}

namespace {

/// The legs next to leg `i` on its side (gait_pattern.hpp's numbering: 0/1 front, 4/5 middle,
/// 2/3 hind); −1 for none.
std::array<int, 2> SideNeighbours(int i) {
  const int side = i % 2;  // 0 left, 1 right
  const int front = kFrontLeft + side, middle = kMiddleLeft + side, hind = kHindLeft + side;
  if (i == middle) return {front, hind};
  return {middle, -1};
}

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

double SegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + s * ab)).norm();
}

}  // namespace

std::array<Eigen::Vector3d, kLegs> AdaptedNeutral(const std::array<Eigen::Vector3d, kLegs>& neutral, std::uint8_t load_mask,
                                                  const LegLossParams& params) {
  std::array<Eigen::Vector3d, kLegs> out = neutral;
  Eigen::Vector2d body_shift = Eigen::Vector2d::Zero();
  for (int lost = 0; lost < kLegs; ++lost) {
    if ((load_mask & (1u << lost)) != 0) continue;
    const Eigen::Vector3d& gap = neutral[static_cast<std::size_t>(lost)];
    for (int n : SideNeighbours(lost)) {
      if (n < 0 || (load_mask & (1u << n)) == 0) continue;
      auto& p = out[static_cast<std::size_t>(n)];
      p.x() += params.neighbour_shift * (gap.x() - neutral[static_cast<std::size_t>(n)].x());
    }
    const Eigen::Vector2d towards = gap.head<2>();
    if (towards.norm() > 0.0) body_shift += params.body_shift_m * towards.normalized();
  }
  for (int i = 0; i < kLegs; ++i)
    if ((load_mask & (1u << i)) != 0) out[static_cast<std::size_t>(i)].head<2>() += body_shift;
  return out;
}

double StabilityMargin(const Eigen::Vector2d& com, const std::array<Eigen::Vector2d, kLegs>& feet, std::uint8_t support) {
  // At most six points: an edge of the support polygon is a pair (a, b) with every other support
  // point on its left or on it (counter-clockwise), so no hull needs building.
  constexpr double kOnLine = 1e-12;  // m², cross products this small count as collinear
  double nearest = std::numeric_limits<double>::infinity();
  bool has_area = false, inside = true;
  int count = 0;
  for (int a = 0; a < kLegs; ++a) {
    if ((support & (1u << a)) == 0) continue;
    ++count;
    const Eigen::Vector2d& pa = feet[static_cast<std::size_t>(a)];
    nearest = std::min(nearest, (com - pa).norm());
    for (int b = 0; b < kLegs; ++b) {
      if (b == a || (support & (1u << b)) == 0) continue;
      const Eigen::Vector2d& pb = feet[static_cast<std::size_t>(b)];
      bool edge = true, strict = false;
      for (int c = 0; c < kLegs && edge; ++c) {
        if (c == a || c == b || (support & (1u << c)) == 0) continue;
        const double side = Cross(pb - pa, feet[static_cast<std::size_t>(c)] - pa);
        if (side < -kOnLine) edge = false;
        if (side > kOnLine) strict = true;
      }
      if (!edge) continue;
      nearest = std::min(nearest, SegmentDistance(com, pa, pb));
      if (strict) {
        has_area = true;
        if (Cross(pb - pa, com - pa) < 0.0) inside = false;
      }
    }
  }
  if (count == 0) return std::numeric_limits<double>::quiet_NaN();
  return has_area && inside ? nearest : -nearest;
}

void StabilityTally::Add(double margin) {
  ++steps;
  if (margin > 0.0) ++positive;
  if (std::isfinite(margin)) {
    min_m = std::min(min_m, margin);
    sum_m += margin;
    ++finite;
  }
}

double StabilityTally::PositiveFraction() const {
  return steps > 0 ? static_cast<double>(positive) / static_cast<double>(steps) : std::numeric_limits<double>::quiet_NaN();
}

double StabilityTally::Min() const { return finite > 0 ? min_m : std::numeric_limits<double>::quiet_NaN(); }

double StabilityTally::Mean() const {
  return finite > 0 ? sum_m / static_cast<double>(finite) : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace gaitgen::world
