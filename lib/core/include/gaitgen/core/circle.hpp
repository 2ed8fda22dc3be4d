#pragma once
/// \file circle.hpp
/// Phase arithmetic on the circle S^1 (paper §4, eq. 2's circle metric).

#include <cmath>
#include <numbers>

namespace gaitgen {

inline constexpr double kTwoPi = 2.0 * std::numbers::pi;
inline constexpr double kPi = std::numbers::pi;

/// Wraps an angle into [0, 2π). Input in radians, any finite value.
inline double WrapTwoPi(double x) {
  double r = std::fmod(x, kTwoPi);
  if (r < 0.0) r += kTwoPi;
  // fmod of a tiny negative number plus 2π rounds to exactly 2π; keep the half-open range.
  return r >= kTwoPi ? 0.0 : r;
}

/// Wraps an angle into (−π, π]: the signed difference used by the `wrapped` phase organizer.
inline double WrapPi(double x) {
  double r = kPi - WrapTwoPi(kPi - x);  // maps to (−π, π]
  return r;
}

/// Circle metric ‖φ − φ'‖ = min(|φ − φ'|, 2π − |φ − φ'|) of paper §4 (eq. 2), in [0, π].
/// Valid for any finite inputs; they need not be wrapped first.
inline double CircleDistance(double phi, double phi_prime) {
  return std::abs(WrapPi(phi - phi_prime));
}

}  // namespace gaitgen
