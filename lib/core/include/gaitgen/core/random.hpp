#pragma once
/// \file random.hpp
/// The one random engine of a run. Its draws are defined bit for bit here (not by a standard
/// library's distributions), so a seed gives the same run on every platform and thread layout.

#include <cstdint>
#include <random>

namespace gaitgen {

/// A seeded 64-bit Mersenne Twister with portable uniform draws.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  /// Uniform in [0, 1) with 53 random bits.
  double Uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform01(); }
  /// Standard normal (Box–Muller on two portable uniforms).
  double Normal();
  /// A seed for a sub-stream, derived from this engine (e.g. one per run of a sweep).
  std::uint64_t NextSeed() { return engine_(); }

 private:
  std::mt19937_64 engine_;
};

}  // namespace gaitgen
