// The call-free vector functions of simd.hpp against the C library, on every code path this CPU
// has: each path evaluates the same template in a function compiled for its instruction set
// (FMA contraction included), as ControllerBatch and StepLearner do.

#include "gaitgen/core/simd.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <utility>
#include <vector>

namespace gaitgen {
namespace {

struct Results {
  std::vector<double> exp, sin, cos;
};

/// Defines Name##Generic, Name##Avx2 and Name##Avx512, each `Impl<V> ARGS` (Impl always
/// inlined) in a function compiled for that instruction set with its vector V (2, 4 with FMA, 8
/// doubles), as the library's ISA-specific step functions are, and `Name(isa)`: the one of them
/// for `isa` (elsewhere than x86-64 with GCC or clang, always the generic one).
// Result, Name and Impl are a type, a name and a template name, which cannot be parenthesised.
// NOLINTBEGIN(bugprone-macro-parentheses)
#if defined(__x86_64__) && defined(__GNUC__)
#define GAITGEN_DEFINE_PER_ISA(Result, Name, Impl, PARAMS, ARGS)                                                       \
  __attribute__((noinline)) Result Name##Generic PARAMS { return Impl<simd::Vec<2>> ARGS; }                            \
  __attribute__((noinline, target("avx2,fma"))) Result Name##Avx2 PARAMS { return Impl<simd::Vec<4>> ARGS; }           \
  __attribute__((noinline, target("avx512f,avx512dq"))) Result Name##Avx512 PARAMS { return Impl<simd::Vec<8>> ARGS; } \
  auto Name(SimdIsa isa) {                                                                                             \
    return isa == SimdIsa::kAvx512 ? &Name##Avx512 : isa == SimdIsa::kAvx2 ? &Name##Avx2 : &Name##Generic;             \
  }
#else
#define GAITGEN_DEFINE_PER_ISA(Result, Name, Impl, PARAMS, ARGS)                            \
  __attribute__((noinline)) Result Name##Generic PARAMS { return Impl<simd::Vec<2>> ARGS; } \
  auto Name(SimdIsa) { return &Name##Generic; }
#endif
// NOLINTEND(bugprone-macro-parentheses)

/// Lanes of a vector on the path of `isa`.
int WidthOf(SimdIsa isa) { return isa == SimdIsa::kAvx512 ? 8 : isa == SimdIsa::kAvx2 ? 4 : 2; }

/// Exp of xs and SinCos of angles in vectors V (sizes multiples of 8), results in order. No
/// lambda or call in between: every vector stays inside the ISA-specific caller.
template <class V>
inline __attribute__((always_inline)) Results EvaluateAll(const std::vector<double>& xs, const std::vector<double>& angles) {
  constexpr std::size_t W = simd::kWidthOf<V>;
  Results r;
  r.exp.assign(xs.size(), 0.0);
  r.sin.assign(angles.size(), 0.0);
  r.cos.assign(angles.size(), 0.0);
  for (std::size_t i = 0; i + W <= xs.size(); i += W) simd::Store<V>(&r.exp[i], simd::Exp<V>(simd::Load<V>(&xs[i])));
  for (std::size_t i = 0; i + W <= angles.size(); i += W) {
    V s, c;
    simd::SinCos<V>(simd::Load<V>(&angles[i]), s, c);
    simd::Store<V>(&r.sin[i], s);
    simd::Store<V>(&r.cos[i], c);
  }
  return r;
}
GAITGEN_DEFINE_PER_ISA(Results, EvaluateOn, EvaluateAll, (const std::vector<double>& xs, const std::vector<double>& a), (xs, a))
Results Evaluate(SimdIsa isa, const std::vector<double>& xs, const std::vector<double>& angles) {
  return EvaluateOn(isa)(xs, angles);
}

/// The ISAs this machine can run, the generic one always.
std::vector<SimdIsa> AvailableIsas() {
  std::vector<SimdIsa> out;
  for (SimdIsa isa : {SimdIsa::kGeneric, SimdIsa::kAvx2, SimdIsa::kAvx512})
    if (SupportedSimdIsa(isa) == isa) out.push_back(isa);
  return out;
}

/// Every ordered pair (x, y) of `values` as a[i], b[i], padded with (1, 1) to a multiple of 8 so
/// every vector width divides it; pair (values[m], values[n]) at index m·values.size() + n.
std::pair<std::vector<double>, std::vector<double>> EveryPair(const std::vector<double>& values) {
  std::vector<double> a, b;
  for (double x : values)
    for (double y : values) a.push_back(x), b.push_back(y);
  while (a.size() % 8 != 0) a.push_back(1.0), b.push_back(1.0);
  return {a, b};
}

/// A grid of n points on [lo, hi], n a multiple of 8 so every vector width divides it.
std::vector<double> Grid(double lo, double hi, int n) {
  std::vector<double> xs(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) xs[static_cast<std::size_t>(i)] = lo + (hi - lo) * i / (n - 1);
  return xs;
}

TEST(Simd, ExpIsWithinItsStatedRelativeErrorOfStdExpOnEveryPath) {
  // Every exponent the controller forms is −ψ·d² ≤ 0; the range also covers the positive side.
  // The bound is simd::kExpRelativeError (2e-13; measured on 4 million points: 1.5e-13 on the generic
  // path, 9.7e-14 on AVX2 and AVX-512); a wrong coefficient or a lost bit of ln 2 exceeds it.
  std::vector<double> xs = Grid(-708.0, 709.0, 200000);
  // And densely where the controller's arguments live: [−50, 0].
  const std::vector<double> near = Grid(-50.0, 0.0, 200000);
  xs.insert(xs.end(), near.begin(), near.end());
  const std::vector<double> angles = Grid(-8.0 * kPi, 8.0 * kPi, 8);
  for (SimdIsa isa : AvailableIsas()) {
    const Results r = Evaluate(isa, xs, angles);
    double worst = 0.0;
    for (std::size_t i = 0; i < xs.size(); ++i) worst = std::max(worst, std::abs(r.exp[i] / std::exp(xs[i]) - 1.0));
    EXPECT_LE(worst, simd::kExpRelativeError) << SimdIsaName(isa);
    // Not so loose that it hides the polynomial: its error is the fit's, about 7e-14.
    EXPECT_GT(worst, 1e-15) << SimdIsaName(isa);
  }
}

TEST(Simd, ExpClampsFarArgumentsAndPassesNaN) {
  const std::vector<double> xs = {-1e300, -800.0, 0.0, 800.0, std::nan(""), -0.0, -708.0, -745.0};
  for (SimdIsa isa : AvailableIsas()) {
    const Results r = Evaluate(isa, xs, std::vector<double>(8, 0.0));
    // e^−708 (correctly rounded) stands in for every smaller value; the polynomial at −708 is
    // within its bound of it.
    EXPECT_EQ(simd::kExpOfMinus708, std::exp(-708.0));
    EXPECT_NEAR(r.exp[6] / simd::kExpOfMinus708, 1.0, simd::kExpRelativeError) << SimdIsaName(isa);
    EXPECT_EQ(r.exp[0], simd::kExpOfMinus708) << SimdIsaName(isa);
    EXPECT_EQ(r.exp[1], simd::kExpOfMinus708) << SimdIsaName(isa);
    EXPECT_EQ(r.exp[7], simd::kExpOfMinus708) << SimdIsaName(isa);
    EXPECT_EQ(r.exp[2], 1.0) << SimdIsaName(isa);
    EXPECT_TRUE(std::isfinite(r.exp[3])) << SimdIsaName(isa);
    EXPECT_TRUE(std::isnan(r.exp[4])) << SimdIsaName(isa);
    EXPECT_EQ(r.exp[5], 1.0) << SimdIsaName(isa);
  }
}

TEST(Simd, SinCosAreWithinTheirStatedErrorOfTheLibrary) {
  // Phases lie in [0, 2π); the test covers ±8π and the quadrant boundaries on it, and a sparse
  // grid out to the stated range. The bound is simd::kSinCosAbsoluteError (2e-14; measured on 4
  // million points: 1.35e-14 on ±8π, 1.43e-14 on ±1e6, every path).
  std::vector<double> angles = Grid(-8.0 * kPi, 8.0 * kPi, 160000);
  for (int q = -16; q <= 16; ++q)
    for (double eps : {0.0, 1e-12, -1e-12}) angles.push_back(q * 0.5 * kPi + eps);
  const std::vector<double> far = Grid(-1e6, 1e6, 8000);
  angles.insert(angles.end(), far.begin(), far.end());
  angles.push_back(0.0);  // the last angle is 0 (padding too)
  while (angles.size() % 8 != 0) angles.push_back(0.0);
  const std::vector<double> xs(angles.size(), 0.0);
  for (SimdIsa isa : AvailableIsas()) {
    const Results r = Evaluate(isa, xs, angles);
    double worst = 0.0;
    for (std::size_t i = 0; i < angles.size(); ++i) {
      worst = std::max(worst, std::abs(r.sin[i] - std::sin(angles[i])));
      worst = std::max(worst, std::abs(r.cos[i] - std::cos(angles[i])));
    }
    EXPECT_LE(worst, simd::kSinCosAbsoluteError) << SimdIsaName(isa);
    // Not so loose that it hides the kernels: their error is the fits', about 1.3e-14.
    EXPECT_GT(worst, 1e-15) << SimdIsaName(isa);
    // Exact where the kernels are: sin 0 = 0 and cos 0 = 1.
    EXPECT_EQ(r.sin.back(), 0.0) << SimdIsaName(isa);
    EXPECT_EQ(r.cos.back(), 1.0) << SimdIsaName(isa);
  }
}

TEST(Simd, WrapTwoPiMatchesTheScalarAndStaysHalfOpen) {
  // Dense grid over [−2π, 4π) (every phase update lands there) plus the values within an ulp
  // of the multiples of 2π, where a rounding up to 2π must come back to 0.
  std::vector<double> xs;
  for (int i = 0; i < 60000; ++i) xs.push_back(-kTwoPi + 3.0 * kTwoPi * i / 60000.0);
  for (double m : {-kTwoPi, 0.0, kTwoPi, 2.0 * kTwoPi})
    for (double x = m, k = 0; k < 4; ++k, x = std::nextafter(x, -10.0)) xs.push_back(x);
  xs.push_back(-1e-18);
  xs.push_back(1e-18);
  while (xs.size() % 2 != 0) xs.push_back(0.0);
  for (std::size_t i = 0; i < xs.size(); i += 2) {
    const simd::Vec<2> w = simd::WrapTwoPi<simd::Vec<2>>(simd::Vec<2>{xs[i], xs[i + 1]});
    for (int k = 0; k < 2; ++k) {
      EXPECT_GE(w[k], 0.0) << xs[i + k];
      EXPECT_LT(w[k], kTwoPi) << xs[i + k];
      EXPECT_EQ(w[k], WrapTwoPi(xs[i + k])) << xs[i + k];
    }
  }
}

/// Buffer for LegsLoadAndStoreTouchOnlyTheSixLegs: six legs between guard values.
using GuardedLegs = std::array<double, kLegs + 2>;
/// The loaded lanes (padding included) and the buffer after a store of twice the legs.
struct LoadStoreResult {
  std::array<double, 8> lanes{};
  GuardedLegs after{};
};

/// LoadLegs and StoreLegs of six legs on vectors V, in the caller's instruction set.
template <class V>
inline __attribute__((always_inline)) LoadStoreResult LoadAndStoreAll(GuardedLegs buffer) {
  LoadStoreResult r;
  simd::Legs<V> legs = simd::LoadLegs<V>(buffer.data() + 1);
  constexpr int W = simd::kWidthOf<V>;
  for (int lane = 0; lane < simd::Legs<V>::kChunks * W; ++lane) r.lanes[lane] = legs.chunk[lane / W][lane % W];
  for (auto& c : legs.chunk) c = c * 2.0;
  simd::StoreLegs<V>(buffer.data() + 1, legs);
  r.after = buffer;
  return r;
}
// The eight-lane vectors exist only in AVX-512 code: their load and store are masked moves.
GAITGEN_DEFINE_PER_ISA(LoadStoreResult, LoadAndStore, LoadAndStoreAll, (const GuardedLegs& b), (b))

TEST(Simd, LegsLoadAndStoreTouchOnlyTheSixLegs) {
  // Guard values around six legs: loads pad with zeros, stores write nothing past the legs.
  GuardedLegs buffer;
  buffer.fill(-7.0);
  for (int i = 0; i < kLegs; ++i) buffer[1 + i] = i + 1.0;
  for (SimdIsa isa : AvailableIsas()) {
    const LoadStoreResult r = LoadAndStore(isa)(buffer);
    const int width = WidthOf(isa);
    const int lanes = (kLegs + width - 1) / width * width;
    for (int lane = 0; lane < lanes; ++lane)
      EXPECT_EQ(r.lanes[lane], lane < kLegs ? lane + 1.0 : 0.0) << SimdIsaName(isa) << " lane " << lane;
    EXPECT_EQ(r.after.front(), -7.0) << SimdIsaName(isa);
    EXPECT_EQ(r.after.back(), -7.0) << SimdIsaName(isa);
    for (int i = 0; i < kLegs; ++i) EXPECT_EQ(r.after[1 + i], 2.0 * (i + 1.0)) << SimdIsaName(isa) << " leg " << i;
  }
}

/// LaneBits of every comparison and LaneMask of every bit pattern for the values a[i], b[i] in
/// vectors V, in the caller's instruction set: bits[4·v + c] for vector v and comparison c, masks
/// as 0/1 per lane of pattern p (lanes from bit `first` = 0 and 3).
struct LaneBitsResult {
  std::vector<std::uint32_t> bits;
  std::vector<int> masks;
};
template <class V>
inline __attribute__((always_inline)) LaneBitsResult LaneBitsAll(const std::vector<double>& a, const std::vector<double>& b) {
  using simd::Compare;
  constexpr int W = simd::kWidthOf<V>;
  LaneBitsResult r;
  for (std::size_t i = 0; i + W <= a.size(); i += W) {
    const V x = simd::Load<V>(&a[i]), y = simd::Load<V>(&b[i]);
    r.bits.push_back(simd::LaneBits<Compare::kLess>(x, y));
    r.bits.push_back(simd::LaneBits<Compare::kLessEqual>(x, y));
    r.bits.push_back(simd::LaneBits<Compare::kGreater>(x, y));
    r.bits.push_back(simd::LaneBits<Compare::kGreaterEqual>(x, y));
  }
  for (std::uint32_t pattern = 0; pattern < 256; ++pattern)
    for (int first : {0, 3}) {
      const simd::MaskOf<V> m = simd::LaneMask<V>(pattern, first);
      for (int k = 0; k < W; ++k) r.masks.push_back(m[k] == -1 ? 1 : m[k] == 0 ? 0 : 2);
    }
  return r;
}
GAITGEN_DEFINE_PER_ISA(LaneBitsResult, LaneBitsOn, LaneBitsAll, (const std::vector<double>& a, const std::vector<double>& b),
                       (a, b))

TEST(Simd, LaneBitsAreTheLanesComparisonsAndLaneMaskTheBits) {
  // Pairs below, equal, above, with a NaN on either side, infinities and signed zeros.
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const std::vector<double> values = {-1.0, 0.0, -0.0, 0.5, 0.5000000000000001, 2.0, nan, inf, -inf};
  const auto [a, b] = EveryPair(values);
  for (SimdIsa isa : AvailableIsas()) {
    const LaneBitsResult r = LaneBitsOn(isa)(a, b);
    const int width = WidthOf(isa);
    ASSERT_EQ(r.bits.size(), 4 * a.size() / width) << SimdIsaName(isa);
    for (std::size_t i = 0; i < a.size(); ++i) {
      const std::size_t v = i / width, k = i % width;
      const bool expected[4] = {a[i]<b[i], a[i] <= b[i], a[i]> b[i], a[i] >= b[i]};
      for (int c = 0; c < 4; ++c)
        EXPECT_EQ((r.bits[4 * v + c] >> k) & 1u, expected[c] ? 1u : 0u)
            << SimdIsaName(isa) << " comparison " << c << " of " << a[i] << " and " << b[i];
    }
    for (std::size_t v = 0; v < r.bits.size(); ++v) EXPECT_EQ(r.bits[v] >> width, 0u) << SimdIsaName(isa) << " lanes past W";
    std::size_t at = 0;
    for (std::uint32_t pattern = 0; pattern < 256; ++pattern)
      for (int first : {0, 3})
        for (int k = 0; k < width; ++k, ++at)
          EXPECT_EQ(r.masks[at], static_cast<int>((pattern >> (first + k)) & 1u))
              << SimdIsaName(isa) << " pattern " << pattern << " from bit " << first << " lane " << k;
  }
}

/// Larger(a, b), Smaller(a, b) and the Selects they stand for, Select(a > b, a, b) and
/// Select(a < b, a, b), lane by lane as bits, for every pair of `a` and `b` (sizes a multiple
/// of 8).
struct LargerSmallerResult {
  std::vector<std::uint64_t> larger, smaller, select_greater, select_less;
};
template <class V>
inline __attribute__((always_inline)) LargerSmallerResult LargerSmallerAll(const std::vector<double>& a,
                                                                           const std::vector<double>& b) {
  constexpr int W = simd::kWidthOf<V>;
  LargerSmallerResult r;
  const auto bits = [](std::vector<std::uint64_t>& out, V v) {
    for (int k = 0; k < W; ++k) out.push_back(std::bit_cast<std::uint64_t>(v[k]));
  };
  for (std::size_t i = 0; i + W <= a.size(); i += W) {
    const V x = simd::Load<V>(&a[i]), y = simd::Load<V>(&b[i]);
    bits(r.larger, simd::Larger<V>(x, y));
    bits(r.smaller, simd::Smaller<V>(x, y));
    bits(r.select_greater, simd::Select<V>(x > y, x, y));
    bits(r.select_less, simd::Select<V>(x < y, x, y));
  }
  return r;
}
GAITGEN_DEFINE_PER_ISA(LargerSmallerResult, LargerSmallerOn, LargerSmallerAll,
                       (const std::vector<double>& a, const std::vector<double>& b), (a, b))

// Larger and Smaller replace Selects of the larger or smaller of two in the controller's laws
// (maxpd and minpd on x86), so every result must be the Select's bit for bit, NaNs and signed
// zeros included: which operand a tie or a NaN gives is what makes maxpd differ from fmax.
TEST(Simd, LargerAndSmallerAreTheirSelectsBitForBit) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const std::vector<double> values = {-1.0, 0.0, -0.0, 0.5, 0.5000000000000001, 2.0, nan, -nan, inf, -inf, 4.9e-324};
  const auto [a, b] = EveryPair(values);
  for (SimdIsa isa : AvailableIsas()) {
    const LargerSmallerResult r = LargerSmallerOn(isa)(a, b);
    ASSERT_EQ(r.larger.size(), a.size()) << SimdIsaName(isa);
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(r.larger[i], r.select_greater[i]) << SimdIsaName(isa) << " Larger(" << a[i] << ", " << b[i] << ")";
      EXPECT_EQ(r.smaller[i], r.select_less[i]) << SimdIsaName(isa) << " Smaller(" << a[i] << ", " << b[i] << ")";
      // And the scalar forms, which the single controller's scalar laws use.
      EXPECT_EQ(std::bit_cast<std::uint64_t>(simd::Larger<double>(a[i], b[i])),
                std::bit_cast<std::uint64_t>(a[i] > b[i] ? a[i] : b[i]));
      EXPECT_EQ(std::bit_cast<std::uint64_t>(simd::Smaller<double>(a[i], b[i])),
                std::bit_cast<std::uint64_t>(a[i] < b[i] ? a[i] : b[i]));
    }
    // The pairs that tell the operand order apart: zeros of either sign and NaN on either side.
    const std::size_t zero_then_minus_zero = 1 * values.size() + 2, nan_then_minus_one = 6 * values.size() + 0;
    EXPECT_EQ(r.larger[zero_then_minus_zero], std::bit_cast<std::uint64_t>(-0.0)) << SimdIsaName(isa);
    EXPECT_EQ(r.larger[nan_then_minus_one], std::bit_cast<std::uint64_t>(-1.0)) << SimdIsaName(isa);
  }
}

}  // namespace
}  // namespace gaitgen
