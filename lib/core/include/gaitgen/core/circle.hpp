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
  // Fast paths for the inputs a running controller produces, identical to the fmod path below:
  // on [0, 2π) fmod(x, 2π) is x; on [2π, 4π) it is x − 2π, which the subtraction gives exactly
  // (Sterbenz); on [−2π, 0) it is x, to which the fmod path then adds 2π (x = −2π gives 0 either
  // way, up to the sign of zero).
  if (x >= 0.0) {
    if (x < kTwoPi) return x;
    if (x < 2.0 * kTwoPi) return x - kTwoPi;
  } else if (x >= -kTwoPi) {
    const double r = x + kTwoPi;
    return r >= kTwoPi ? 0.0 : r;
  }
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
inline double CircleDistance(double phi, double phi_prime) { return std::abs(WrapPi(phi - phi_prime)); }

}  // namespace gaitgen
