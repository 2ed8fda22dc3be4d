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

/// sin(x) without a library call, for the phase organizer's hot loop. Any finite x; exact
/// reduction to (−π, π] by WrapPi, then to [−π/2, π/2] by sin(x) = sin(±π − x), then the odd
/// Taylor polynomial to x¹⁹, whose truncation error on [−π/2, π/2] is below 3·10⁻¹⁶. Agrees with
/// std::sin to about 10⁻¹⁵ absolute (tests/core/circle_test.cpp).
inline double Sine(double x) {
  x = WrapPi(x);
  constexpr double kHalfPi = 0.5 * kPi;
  if (x > kHalfPi) x = kPi - x;
  else if (x < -kHalfPi) x = -kPi - x;
  const double x2 = x * x;
  // Horner in x² on 1/(2k+1)! with alternating signs, k = 9 … 1.
  double p = 1.0 / 121645100408832000.0;  // 1/19!
  p = p * x2 - 1.0 / 355687428096000.0;    // 1/17!
  p = p * x2 + 1.0 / 1307674368000.0;      // 1/15!
  p = p * x2 - 1.0 / 6227020800.0;         // 1/13!
  p = p * x2 + 1.0 / 39916800.0;           // 1/11!
  p = p * x2 - 1.0 / 362880.0;             // 1/9!
  p = p * x2 + 1.0 / 5040.0;               // 1/7!
  p = p * x2 - 1.0 / 120.0;                // 1/5!
  p = p * x2 + 1.0 / 6.0;                  // 1/3!
  return x - x * x2 * p;
}

/// Circle metric ‖φ − φ'‖ = min(|φ − φ'|, 2π − |φ − φ'|) of paper §4 (eq. 2), in [0, π].
/// Valid for any finite inputs; they need not be wrapped first.
inline double CircleDistance(double phi, double phi_prime) {
  return std::abs(WrapPi(phi - phi_prime));
}

}  // namespace gaitgen
