#include "gaitgen/core/random.hpp"

#include <cmath>

#include "gaitgen/core/circle.hpp"

namespace gaitgen {

double Rng::Normal() {
  // 1 − U avoids log(0).
  const double u1 = 1.0 - Uniform01();
  const double u2 = Uniform01();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(kTwoPi * u2);
}

}  // namespace gaitgen
