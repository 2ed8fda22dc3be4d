#pragma once
/// \file simd.hpp
/// Explicit SIMD for the per-step hot paths: GCC/Clang vector extensions, call-free exp and
/// sin/cos, angle wraps, and the instruction-set choice at run time.
///
/// A `Vec<W>` holds W doubles; arithmetic, comparisons (giving masks of all-ones/zero integers,
/// `MaskOf<V>`) and `mask ? a : b` act lane by lane. This needs no compiler flag and does not
/// depend on the auto-vectoriser (which will not if-convert floating-point selects under the
/// default -ftrapping-math). Every helper is a template over V and always inlined, so the same
/// source is compiled, per caller, for the instruction set of that caller: the ISA-specific step
/// functions of `ControllerBatch` (lanes = controllers) and of the scalar controller's learner
/// (lanes = legs, `Legs<V>`: each path uses vectors of its own width, so no operation is split).
/// Where the caller's target has FMA the compiler contracts a·b + c into it, so the AVX2 and
/// AVX-512 paths differ from the generic path in the last bits; the tests state the tolerance.

#include <array>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

#include "gaitgen/core/circle.hpp"
#include "gaitgen/core/gait_pattern.hpp"

// Vectors wider than 16 bytes pass between the always-inlined helpers below only inside
// ISA-specific functions, never across a call boundary, so GCC's warning that their ABI changed in
// GCC 4.6 does not apply. It is silenced here, for this header only, so a program that includes
// it needs no flag; the pragma covers the helpers defined below, and the templates over wide
// vectors are instantiated only in the library (src/learner.cpp, src/controller_batch.cpp).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

#define GAITGEN_SIMD_INLINE inline __attribute__((always_inline))

namespace gaitgen {

/// Instruction sets the vectorised hot paths have a code path for (x86-64; elsewhere only
/// kGeneric).
enum class SimdIsa {
  /// Vectors of 2 doubles: SSE2 on x86-64, the compiler's generic vectors elsewhere.
  kGeneric,
  /// Vectors of 4 doubles, with FMA.
  kAvx2,
  /// Vectors of 8 doubles (AVX-512 F + DQ), with FMA.
  kAvx512,
};

/// The widest SimdIsa this CPU supports (under valgrind, which hides AVX-512: kAvx2).
inline SimdIsa BestSimdIsa() {
#if defined(__x86_64__) && defined(__GNUC__)
  static const SimdIsa best = [] {
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq")) return SimdIsa::kAvx512;
    if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return SimdIsa::kAvx2;
    return SimdIsa::kGeneric;
  }();
  return best;
#else
  return SimdIsa::kGeneric;
#endif
}

/// `isa` if this CPU has it, else the widest it has.
inline SimdIsa SupportedSimdIsa(SimdIsa isa) {
  const SimdIsa best = BestSimdIsa();
  return static_cast<int>(isa) <= static_cast<int>(best) ? isa : best;
}

namespace simd_detail {
/// The path ControllerIsa reports (a SimdIsa); -1 until SetControllerIsa or the first
/// ControllerIsa, which stores the widest the CPU has. StepLearner reads it directly.
inline std::atomic<int> controller_isa{-1};
}  // namespace simd_detail

/// Chooses the instruction set of a single controller's step (StepLearner and the coupled
/// network's CPG step) for the whole process; default: the widest this CPU has. A path the CPU
/// lacks falls back to the widest it has. The paths agree to rounding, not bit for bit (the wide
/// ones contract to FMA; tests/core/controller_test.cpp states the tolerance): choose kGeneric
/// for results that are identical on every x86-64 machine. Safe to call from any thread; takes
/// effect on each controller's next step. ControllerBatch has its own choice (set_isa).
inline void SetControllerIsa(SimdIsa isa) {
  simd_detail::controller_isa.store(static_cast<int>(SupportedSimdIsa(isa)), std::memory_order_relaxed);
}
inline SimdIsa ControllerIsa() {
  int isa = simd_detail::controller_isa.load(std::memory_order_relaxed);
  if (isa < 0) {
    // The default, remembered (unless SetControllerIsa chose a path in the meantime, which stays):
    // a step then finds the path in the variable and runs without a call into this check.
    isa = static_cast<int>(BestSimdIsa());
    int unset = -1;
    if (!simd_detail::controller_isa.compare_exchange_strong(unset, isa, std::memory_order_relaxed)) isa = unset;
  }
  return static_cast<SimdIsa>(isa);
}

/// "generic", "avx2", "avx512".
inline const char* SimdIsaName(SimdIsa isa) {
  switch (isa) {
    case SimdIsa::kAvx2: return "avx2";
    case SimdIsa::kAvx512: return "avx512";
    case SimdIsa::kGeneric: break;
  }
  return "generic";
}

namespace simd {

/// W doubles (explicit specialisations: GCC ignores vector_size on an alias template).
template <int W>
struct VecOf;
template <>
struct VecOf<2> {
  typedef double type __attribute__((vector_size(16)));
};
template <>
struct VecOf<4> {
  typedef double type __attribute__((vector_size(32)));
};
template <>
struct VecOf<8> {
  typedef double type __attribute__((vector_size(64)));
};
template <int W>
using Vec = typename VecOf<W>::type;
/// The mask type a comparison of two V gives (64-bit integer lanes, all ones or zero).
template <class V>
using MaskOf = decltype(V{} < V{});
/// Elements of V.
template <class V>
inline constexpr int kWidthOf = static_cast<int>(sizeof(V) / sizeof(double));

/// Element types: `double` (one value; its mask type is bool) or a Vec<W>. The helpers below
/// accept both, so an update law written once over the element type runs on a single controller
/// (T = double), on vectors of legs and on vectors of controllers.
template <class V>
inline constexpr bool kIsScalar = std::is_same_v<V, double>;

template <class V>
GAITGEN_SIMD_INLINE V Splat(double x) {
  if constexpr (kIsScalar<V>) return x;
  else return V{} + x;
}
/// x as a V: Splat of a double, a V itself unchanged.
template <class V, class E>
GAITGEN_SIMD_INLINE V Broadcast(E x) {
  if constexpr (std::is_same_v<E, double>) return Splat<V>(x);
  else return x;
}
template <class V>
GAITGEN_SIMD_INLINE V Load(const double* p) {
  V v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
template <class V>
GAITGEN_SIMD_INLINE void Store(double* p, V v) {
  std::memcpy(p, &v, sizeof v);
}
/// The mask m, made an integer vector in a register for the compiler (no instruction: an empty
/// asm that takes and gives m in a vector register); used by every mask helper below on 8-lane
/// vectors. Why: GCC (12) types a comparison by the instruction set of the function it is written
/// in. The update laws are written in functions without a target attribute, so there a comparison
/// of 8 doubles has the 512-bit integer mask type of the default target; inlined into an AVX-512
/// function, where such comparisons give mask registers, the and, or and selects on that type have
/// no instruction pattern and GCC split them lane by lane (the batch's AVX-512 step had 74 scalar
/// comparisons and ran 13 M steps/s, below the AVX2 path's 16 M, once the laws moved out of the
/// batch's own functions). A mask that has been through the asm is a plain integer vector, so the
/// compare stays one vector compare and the logic stays vector logic. Narrower vectors need none.
/// GCC only: clang does not split these masks, and it refuses a 64-byte register operand in a
/// header it reads for the default target (clang-tidy's parse of every file that includes this).
/// In a translation unit compiled for AVX-512 as a whole (__AVX512F__, as
/// src/controller_batch_avx512.cpp is) the laws are compiled for it too: their comparisons have
/// mask-register types, nothing is split, and the mask stays as GCC keeps it.
template <class M>
GAITGEN_SIMD_INLINE M Materialised(M m) {
#if defined(__GNUC__) && !defined(__clang__) && !defined(__AVX512F__)
  if constexpr (sizeof(M) == 64) asm("" : "+v"(m));
#endif
  return m;
}
/// Per lane: m ? a : b. On 8 lanes a bitwise select of the materialised mask (one ternary-logic
/// instruction); on narrower vectors the compiler's select (a blend).
template <class V>
GAITGEN_SIMD_INLINE V Select(MaskOf<V> m, V a, V b) {
  if constexpr (kWidthOf<V> == 8) {
    using VI = MaskOf<V>;
    const VI mm = Materialised(m);
    return std::bit_cast<V>((mm & std::bit_cast<VI>(a)) | (~mm & std::bit_cast<VI>(b)));
  } else {
    return m ? a : b;
  }
}
/// 1.0 where m is set, 0.0 elsewhere (a bitwise and: one instruction).
template <class V>
GAITGEN_SIMD_INLINE V Flag(MaskOf<V> m) {
  if constexpr (kIsScalar<V>) return m ? 1.0 : 0.0;
  else return std::bit_cast<V>(Materialised(m) & std::bit_cast<MaskOf<V>>(Splat<V>(1.0)));
}
/// Per lane: a and not b (masks).
template <class V>
GAITGEN_SIMD_INLINE MaskOf<V> AndNot(MaskOf<V> a, MaskOf<V> b) {
  if constexpr (kIsScalar<V>) return a && !b;
  else return Materialised(a) & ~Materialised(b);
}
/// Per lane: a and b (masks).
template <class V>
GAITGEN_SIMD_INLINE MaskOf<V> And(MaskOf<V> a, MaskOf<V> b) {
  if constexpr (kIsScalar<V>) return a && b;
  else return Materialised(a) & Materialised(b);
}
/// Per lane: a or b (masks).
template <class V>
GAITGEN_SIMD_INLINE MaskOf<V> Or(MaskOf<V> a, MaskOf<V> b) {
  if constexpr (kIsScalar<V>) return a || b;
  else return Materialised(a) | Materialised(b);
}
/// Whether any lane of the mask m is set (a branch on it skips work no lane of a vector needs;
/// the results are those of doing the work). On one value, the value.
template <class V>
GAITGEN_SIMD_INLINE bool AnyLane(MaskOf<V> m) {
  if constexpr (kIsScalar<V>) {
    return m;
  } else {
    using VI = MaskOf<V>;
#if defined(__GNUC__) && !defined(__clang__)
    // On 8 lanes (AVX-512 code only) one vptestmq into a mask register, whose byte is tested: the
    // tree of shuffles below and the two lanes out took 7 instructions where this takes 3.
    if constexpr (kWidthOf<V> == 8) {
      std::uint8_t bits;
      asm("vptestmq %1, %1, %0" : "=Yk"(bits) : "v"(m));
      return bits != 0;
    }
#endif
    VI v = Materialised(m);
    // A tree of ors by lane shuffles, then one lane out (not one extract per lane).
    if constexpr (kWidthOf<V> == 8) v |= Materialised<VI>(__builtin_shufflevector(v, v, 4, 5, 6, 7, 0, 1, 2, 3));
    if constexpr (kWidthOf<V> >= 4) {
      if constexpr (kWidthOf<V> == 8) v |= Materialised<VI>(__builtin_shufflevector(v, v, 2, 3, 0, 1, 6, 7, 4, 5));
      else v |= __builtin_shufflevector(v, v, 2, 3, 0, 1);
    }
    return (v[0] | v[1]) != 0;
  }
}

/// c where m is set, 0.0 elsewhere. Not materialised: GCC keeps a comparison and this and
/// together (one masked broadcast on AVX-512; the and on the mask type was never split), and the
/// asm would put two instructions on the phases' dependency chain (WrapTwoPi).
template <class V>
GAITGEN_SIMD_INLINE V Masked(MaskOf<V> m, double c) {
  return std::bit_cast<V>(m & std::bit_cast<MaskOf<V>>(Splat<V>(c)));
}
/// The comparisons of LaneBits.
enum class Compare { kLess, kLessEqual, kGreater, kGreaterEqual };

/// Bit k set where lane k of `a` compares true with lane k of `b` (false where either is NaN, as
/// the vector comparison), k < W. On 8 lanes under GCC one vcmppd into a mask register and one
/// kmov (AVX-512; the 8-lane vectors exist only in AVX-512 code): the comparison of the vector
/// extensions gives all-ones lanes, which then take a masked move, a weighted and and a
/// horizontal or of shuffles to become bits. Otherwise the bits of that comparison lane by lane.
template <Compare C, class V>
GAITGEN_SIMD_INLINE std::uint32_t LaneBits(V a, V b) {
#if defined(__GNUC__) && !defined(__clang__)
  if constexpr (kWidthOf<V> == 8) {
    // The predicates GCC gives <, <=, > and >= (ordered, signalling): LT_OS, LE_OS, GT_OS, GE_OS.
    constexpr int kPredicate = C == Compare::kLess        ? 0x01
                               : C == Compare::kLessEqual ? 0x02
                               : C == Compare::kGreater   ? 0x0E
                                                          : 0x0D;
    std::uint8_t bits;
    asm("vcmppd %3, %2, %1, %0" : "=Yk"(bits) : "v"(a), "v"(b), "i"(kPredicate));
    return bits;
  }
#endif
  MaskOf<V> m;
  if constexpr (C == Compare::kLess) m = a < b;
  else if constexpr (C == Compare::kLessEqual) m = a <= b;
  else if constexpr (C == Compare::kGreater) m = a > b;
  else m = a >= b;
  std::uint32_t bits = 0;
  for (int k = 0; k < kWidthOf<V>; ++k) bits |= m[k] != 0 ? 1u << k : 0u;
  return bits;
}

/// The mask of lanes [0, W) whose bit `first + k` of `bits` is set.
template <class V>
GAITGEN_SIMD_INLINE MaskOf<V> LaneMask(std::uint32_t bits, int first) {
  using VI = MaskOf<V>;
  VI weight;
  for (int k = 0; k < kWidthOf<V>; ++k) weight[k] = std::int64_t{1} << (first + k);
  return (weight & static_cast<std::int64_t>(bits)) != 0;
}

/// Per lane: a where a > b, else b (so b where either is NaN, and where a and b are zeros of
/// either sign): exactly Select(a > b, a, b), in one instruction (maxpd) where Select takes three
/// on 8 lanes (a compare, the mask made a vector, a bitwise select). T: `double` or a Vec.
template <class T>
GAITGEN_SIMD_INLINE T Larger(T a, T b) {
  return a > b ? a : b;
}
/// Per lane: a where a < b, else b: exactly Select(a < b, a, b), in one instruction (minpd).
template <class T>
GAITGEN_SIMD_INLINE T Smaller(T a, T b) {
  return a < b ? a : b;
}
template <class V>
GAITGEN_SIMD_INLINE V Max0(V x) {
  return Larger<V>(x, Splat<V>(0.0));
}
template <class V>
GAITGEN_SIMD_INLINE V Abs(V x) {
  return Select<V>(x < 0.0, -x, x);
}
/// Correctly rounded, so identical to std::sqrt. The library builds with -fno-math-errno
/// (lib/core/CMakeLists.txt), so this is one vector square root, not a call per lane.
template <class V>
GAITGEN_SIMD_INLINE V Sqrt(V x) {
  if constexpr (kIsScalar<V>) {
    return std::sqrt(x);
  } else {
    V r;
    for (int k = 0; k < kWidthOf<V>; ++k) r[k] = std::sqrt(x[k]);
    return r;
  }
}
/// Round to nearest integer (ties to even) by the 1.5·2^52 trick, |x| < 2^51.
template <class V>
GAITGEN_SIMD_INLINE V RoundToInt(V x) {
  constexpr double kRound = 0x1.8p52;
  return (x + kRound) - kRound;
}

/// The largest relative error of ExpUpTo709 and Exp against the exact e^x on [−708, 709], FMA
/// contraction or not: the degree-9 polynomial's own error on |r| ≤ ln2/2 is 7.4e-14 (a
/// Chebyshev fit, the coefficients rounded to doubles, measured in 50-digit arithmetic); the
/// one-part range reduction r = x − k·ln2 adds |k|·2.3e-17 (ln 2's rounding) and, without FMA,
/// the rounding of k·ln2: at most 2.4e-14 and 5.7e-14 at |x| ≈ 708, under 2e-15 on [−50, 0].
/// Measured on 4 million points of [−708, 709]: 1.5e-13 without FMA, 9.7e-14 with it, 7.7e-14
/// on [−50, 0]. The controller's exps are RBF activations exp(−ψ·d²) in (0, 1], each compared
/// with thresholds or multiplied into a learning step; an error of 2e-13 of such a value is
/// far under every tolerance the controller's tests and the suite use.
inline constexpr double kExpRelativeError = 2e-13;
/// ExpUpTo709 of every x < −708: e^−708 ≈ 3.3e-308 correctly rounded, standing in for the
/// smaller values (ExpUpTo709 of −708 itself is within kExpRelativeError of it).
inline constexpr double kExpOfMinus708 = 0x1.7c8ab2288c9abp-1022;

/// p·2^k for p in [0.7, 1.5] and an integral k (a double) with 2^k a normal double, exact: on 8
/// lanes under GCC one vscalefpd (AVX-512 F; the 8-lane vectors exist only in AVX-512 code),
/// otherwise 2^k built from k's bits in t (t = k + 1.5·2^52, whose low bits hold k) and one
/// multiply. Same bits either way.
template <class V>
GAITGEN_SIMD_INLINE V ScaleByPowerOfTwo(V p, [[maybe_unused]] V k, V t) {
  using VI = MaskOf<V>;
#if defined(__GNUC__) && !defined(__clang__)
  if constexpr (kWidthOf<V> == 8) {
    V out;
    asm("vscalefpd %2, %1, %0" : "=v"(out) : "v"(p), "v"(k));
    return out;
  }
#endif
  constexpr double kRound = 0x1.8p52;
  const VI ki = std::bit_cast<VI>(t) - std::bit_cast<VI>(Splat<V>(kRound));
  return p * std::bit_cast<V>((ki + 1023) << 52);
}

/// exp(x) for x ≤ 709 (and NaN), relative error ≤ kExpRelativeError: 2^k·e^r with
/// k = round(x/ln 2), r = x − k·ln2 (one FMA), |r| ≤ ln2/2, e^r by a degree-9 polynomial
/// 1 + r + r²·q(r) (q a Chebyshev fit of (e^r − 1 − r)/r², so e^0 is exactly 1) in Estrin's
/// scheme: ten multiply-type operations, four deep (fifteen before, Taylor to r^13). Below −708
/// the result is kExpOfMinus708 (every argument in the controller is −ψ·d² ≤ 0: e^−708 stands in
/// for smaller values), chosen by a select after the polynomial, so the comparison is off the
/// dependency chain; NaN in, NaN out.
/// Above 709 the result is meaningless: use Exp.
template <class V>
GAITGEN_SIMD_INLINE V ExpUpTo709Lanes(V x) {
  constexpr double kLog2e = 1.4426950408889634074;
  constexpr double kLn2 = 0.6931471805599453;  // ln 2 rounded: 2.3e-17 low, so r is k·2.3e-17 high
  constexpr double kRound = 0x1.8p52;
  const V t = x * kLog2e + kRound;
  const V k = t - kRound;
  const V r = x - k * kLn2;
  // q(r) = c2 + c3·r + … + c9·r^7 (mpmath.chebyfit of (e^r − 1 − r)/r² on [−ln2/2, ln2/2]).
  constexpr double c2 = 4.99999999999551081e-01, c3 = 1.66666666666625857e-01;
  constexpr double c4 = 4.16666667862657311e-02, c5 = 8.33333334420298041e-03;
  constexpr double c6 = 1.38888391105720086e-03, c7 = 1.98412245996560114e-04;
  constexpr double c8 = 2.48678701796877271e-05, c9 = 2.76175647858760863e-06;
  const V r2 = r * r;
  const V r4 = r2 * r2;
  const V p01 = 1.0 + r;
  const V p23 = c2 + r * c3;
  const V p45 = c4 + r * c5;
  const V p67 = c6 + r * c7;
  const V p89 = c8 + r * c9;
  const V p0_3 = p01 + r2 * p23;
  const V p4_7 = p45 + r2 * p67;
  const V p4_9 = p4_7 + r4 * p89;
  const V p = p0_3 + r4 * p4_9;
  // For x < −708 (|x| < 2^51 or infinite) k and so the scale are garbage; the select replaces
  // them. The comparison is false for NaN, which passes through. The vector select of the
  // comparison itself, not Select: on 8 lanes a compare into a mask register and a masked blend,
  // where Select's bitwise form adds the mask's move into a vector (the comparison feeds nothing
  // else, so GCC does not split it; see Materialised). Same lanes either way.
  return x < -708.0 ? Splat<V>(kExpOfMinus708) : ScaleByPowerOfTwo<V>(p, k, t);
}
template <class V>
GAITGEN_SIMD_INLINE V ExpUpTo709(V x) {
  // One value: lane 0 of the two-lane polynomial, so a single controller gets the same bits as
  // a lane of a vector.
  if constexpr (kIsScalar<V>) return ExpUpTo709Lanes<Vec<2>>(Splat<Vec<2>>(x))[0];
  else return ExpUpTo709Lanes<V>(x);
}

/// exp(x) for any x: ExpUpTo709 with x first clamped to 709 as well (e^709 ≈ 8e307).
template <class V>
GAITGEN_SIMD_INLINE V Exp(V x) {
  return ExpUpTo709<V>(Smaller<V>(Splat<V>(709.0), x));  // x > 709 ? 709 : x
}

/// The largest absolute error of SinCos against the exact sine and cosine on |x| ≤ 1e6, FMA or
/// not: the kernels' own error on |r| ≤ π/4 is 1.34e-14 (sine) and 7.6e-16 (cosine)
/// (Chebyshev fits in z = r², the coefficients rounded to doubles, measured in 50-digit
/// arithmetic; an odd quadrant gives the cosine the sine kernel's error), and the two-part
/// reduction's dropped tail of π/2 (2.0e-21) adds |q|·2.0e-21: 3e-20 for a phase, 1.3e-15 at 1e6.
/// Measured on 4 million points: 1.35e-14 on ±8π, 1.43e-14 on ±1e6 (tests/core/simd_test). Every
/// sine and cosine in the controller is of a phase in [0, 2π), summed into eq. 3's velocity; an
/// error of 2e-14 there is far under the tolerances of the controller's tests and the suite.
inline constexpr double kSinCosAbsoluteError = 2e-14;

/// sin(x) and cos(x) for |x| ≤ 1e6, within kSinCosAbsoluteError: x = q·π/2 + r with |r| ≤ π/4
/// (two-part Cody–Waite), then odd and even polynomials of r with five coefficients in z = r²
/// each (one fewer than fdlibm's kernels, whose error was 2 ulp), swapped and negated by q mod 4.
template <class V>
GAITGEN_SIMD_INLINE void SinCos(V x, V& sin_x, V& cos_x) {
  using VI = MaskOf<V>;
  constexpr double kTwoOverPi = 6.36619772367581382433e-01;
  constexpr double kPio2_1 = 1.57079632673412561417e+00;  // first 33 bits of π/2
  constexpr double kPio2_2 = 6.07710050630396597660e-11;  // next 33 bits (2.0e-21 short of π/2)
  constexpr double kRound = 0x1.8p52;
  // q = round(2x/π); the low bits of t hold q in two's complement, so q mod 4 is an integer and.
  const V t = x * kTwoOverPi + kRound;
  const V q = t - kRound;
  const VI qi = std::bit_cast<VI>(t);
  const V r = (x - q * kPio2_1) - q * kPio2_2;
  const V z = r * r;
  // sin r = r + r·z·S(z), cos r = 1 − z/2 + z²·C(z): S and C (mpmath.chebyfit of
  // (sin √z/√z − 1)/z and (cos √z − 1 + z/2)/z² on [0, (π/4)²]) in Estrin's scheme.
  const V z2 = z * z;
  const V z4 = z2 * z2;
  const V s12 = -1.66666666666638846e-01 + z * 8.33333333107922312e-03;
  const V s34 = -1.98412669169859658e-04 + z * 2.75559909295653188e-06;
  const V sin_poly = (s12 + z2 * s34) + z4 * -2.48056362418347625e-08;
  const V sin_r = r + (r * z) * sin_poly;
  const V c12 = 4.16666666666646798e-02 + z * -1.38888888872773422e-03;
  const V c34 = 2.48015852109905154e-05 + z * -2.75563696955730066e-07;
  const V cos_poly = (c12 + z2 * c34) + z4 * 2.07006004834331171e-09;
  const V cos_r = (1.0 - 0.5 * z) + z2 * cos_poly;
  // q mod 4 = 0, 1, 2, 3: sin x = sin r, cos r, −sin r, −cos r; cos x = cos r, −sin r, −cos r,
  // sin r. Odd q swaps the kernels; bit 1 of q (of q + 1) flips the sign of sin x (of cos x).
  // Integer masks and a sign-bit xor: no floating-point compare per quadrant.
  const VI odd = -(qi & 1);
  const VI swap_s = (std::bit_cast<VI>(cos_r) & odd) | (std::bit_cast<VI>(sin_r) & ~odd);
  const VI swap_c = (std::bit_cast<VI>(sin_r) & odd) | (std::bit_cast<VI>(cos_r) & ~odd);
  // The sign bit from bit 1 of q (of q + 1) by a shift by 62 and a mask of bit 63 (bit 0 lands on
  // bit 62): on AVX-512 the mask and the xor are one ternary-logic instruction, where the mask of
  // bit 1 first took one more.
  const VI sign = VI{} + std::numeric_limits<std::int64_t>::min();
  sin_x = std::bit_cast<V>(swap_s ^ ((qi << 62) & sign));
  cos_x = std::bit_cast<V>(swap_c ^ (((qi + 1) << 62) & sign));
}

/// WrapTwoPi of circle.hpp for x in [−2π, 4π) (every phase of a running controller), identical to
/// it: x, x − 2π (exact, Sterbenz) or x + 2π, and 0 where that rounds up to 2π.
template <class V>
GAITGEN_SIMD_INLINE V WrapTwoPiNear(V x) {
  const V r = (x - Masked<V>(x >= kTwoPi, kTwoPi)) + Masked<V>(x < 0.0, kTwoPi);
  return r - Masked<V>(r >= kTwoPi, kTwoPi);
}

/// WrapTwoPi of circle.hpp for any x (|x| < 2^50): x − 2π·round(x/2π), plus 2π if negative,
/// minus 2π if that rounds up to 2π. Identical to the scalar on [−2π, 4π): there the multiple is
/// −1, 0, 1 or 2, each product is exact and x − 2π·k is exact (Sterbenz) or the same single
/// rounding the scalar does; elsewhere within an ulp of x of fmod's result. For one value
/// (V = double) it is circle.hpp's WrapTwoPi itself (fmod: exact everywhere).
template <class V>
GAITGEN_SIMD_INLINE V WrapTwoPi(V x) {
  if constexpr (kIsScalar<V>) {
    return ::gaitgen::WrapTwoPi(x);
  } else {
    const V r0 = x - RoundToInt<V>(x * (1.0 / kTwoPi)) * kTwoPi;
    const V r = r0 + Masked<V>(r0 < 0.0, kTwoPi);
    return r - Masked<V>(r >= kTwoPi, kTwoPi);
  }
}

/// WrapPi of circle.hpp for x in (−3π, 3π]: into (−π, π].
/// For one value (V = double): circle.hpp's WrapPi (any x).
template <class V>
GAITGEN_SIMD_INLINE V WrapPi(V x) {
  if constexpr (kIsScalar<V>) return ::gaitgen::WrapPi(x);
  else return kPi - WrapTwoPiNear<V>(kPi - x);
}

/// a − b wrapped into [−π, π] as x − 2π·round(x/2π), x = a − b, |x| < 2^50: the signed shorter
/// arc (either sign at exactly ±π).
template <class V>
GAITGEN_SIMD_INLINE V SignedArc(V a, V b) {
  const V x = a - b;
  return x - RoundToInt<V>(x * (1.0 / kTwoPi)) * kTwoPi;
}

/// A value per leg in vectors V of W lanes, for the first L legs (L = 6 or kMaxLegs = 8):
/// ⌈L/W⌉ chunks (six legs: SSE2 three of 2 legs, AVX2 two of 4, AVX-512 one of 8; eight legs:
/// four, two, one), lanes past L padding (zero on load). The learner's code path for an
/// instruction set uses the vectors of that width, so no operation is split or wasted beyond the
/// padding; robots of up to six legs run the L = 6 code, which is the six-legged robot's code of
/// before the leg count became a run-time value, instruction for instruction.
template <class V, int L = kLegs>
struct Legs {
  static_assert(L == 6 || L == 8, "leg lanes come in the six-leg and the eight-leg form");
  static constexpr int kWidth = kWidthOf<V>;
  static constexpr int kLanes = L;
  static constexpr int kChunks = (L + kWidth - 1) / kWidth;
  std::array<V, kChunks> chunk;
};

/// Lanes [0, 4) and [4, 6) of an 8-lane vector, and back (padding zero): the pieces the legs are
/// loaded and stored in where no masked load exists (clang, and the narrower paths' 4 + 2).
GAITGEN_SIMD_INLINE Vec<8> Join(Vec<4> lo, Vec<2> hi) {
  return __builtin_shufflevector(lo, __builtin_shufflevector(hi, Vec<2>{}, 0, 1, 2, 3), 0, 1, 2, 3, 4, 5, 6, 7);
}
GAITGEN_SIMD_INLINE Vec<4> Widen(Vec<2> v) { return __builtin_shufflevector(v, Vec<2>{}, 0, 1, 2, 3); }

/// The six doubles at p in lanes [0, 6) of an 8-lane vector, lanes 6 and 7 zero, and the store of
/// lanes [0, 6) back: under GCC one masked vmovupd each (AVX-512 F; the 8-lane vectors of the legs
/// exist only in AVX-512 code), which reads and writes nothing past the six legs (a masked-off
/// lane neither loads nor faults). Before, a load was a 32- and a 16-byte load joined by a shuffle
/// (five instructions with the zero-extending moves GCC adds) and a store an extract, a shuffle
/// and two stores, for the phases, the four rows of centres, the outputs and the targets: the
/// masked moves took the AVX-512 learner body from 856 to 828 instructions. Same bits: moves only.
GAITGEN_SIMD_INLINE Vec<8> LoadSixOfEight(const double* p) {
#if defined(__GNUC__) && !defined(__clang__)
  Vec<8> out;
  asm("vmovupd %1, %0%{%2%}%{z%}" : "=v"(out) : "m"(*reinterpret_cast<const double(*)[6]>(p)), "Yk"(std::uint8_t{0x3F}));
  return out;
#else
  return Join(Load<Vec<4>>(p), Load<Vec<2>>(p + 4));
#endif
}
GAITGEN_SIMD_INLINE void StoreSixOfEight(double* p, Vec<8> v) {
#if defined(__GNUC__) && !defined(__clang__)
  asm("vmovupd %1, %0%{%2%}" : "=m"(*reinterpret_cast<double(*)[6]>(p)) : "v"(v), "Yk"(std::uint8_t{0x3F}));
#else
  Store<Vec<4>>(p, __builtin_shufflevector(v, v, 0, 1, 2, 3));
  Store<Vec<2>>(p + 4, __builtin_shufflevector(v, v, 4, 5));
#endif
}

/// L consecutive doubles at p (no read past them), padding lanes zero.
template <class V, int L = kLegs>
GAITGEN_SIMD_INLINE Legs<V, L> LoadLegs(const double* p) {
  Legs<V, L> out;
  if constexpr (L == 6 && kWidthOf<V> == 8) {
    out.chunk[0] = LoadSixOfEight(p);
  } else if constexpr (L == 6 && kWidthOf<V> == 4) {
    out.chunk[0] = Load<Vec<4>>(p);
    out.chunk[1] = Widen(Load<Vec<2>>(p + 4));
  } else {
    for (int c = 0; c < Legs<V, L>::kChunks; ++c) out.chunk[c] = Load<V>(p + c * kWidthOf<V>);
  }
  return out;
}
/// The L legs of `legs` to p (no write past them).
template <class V, int L>
GAITGEN_SIMD_INLINE void StoreLegs(double* p, const Legs<V, L>& legs) {
  if constexpr (L == 6 && kWidthOf<V> == 8) {
    StoreSixOfEight(p, legs.chunk[0]);
  } else if constexpr (L == 6 && kWidthOf<V> == 4) {
    Store<Vec<4>>(p, legs.chunk[0]);
    Store<Vec<2>>(p + 4, __builtin_shufflevector(legs.chunk[1], legs.chunk[1], 0, 1));
  } else {
    for (int c = 0; c < Legs<V, L>::kChunks; ++c) Store<V>(p + c * kWidthOf<V>, legs.chunk[c]);
  }
}
/// Every lane set to leg J's value.
template <int J, class V, int L>
GAITGEN_SIMD_INLINE V BroadcastLeg(const Legs<V, L>& legs) {
  constexpr int W = kWidthOf<V>;
  constexpr int K = J % W;
  const V v = legs.chunk[J / W];
  if constexpr (W == 8) return __builtin_shufflevector(v, v, K, K, K, K, K, K, K, K);
  else if constexpr (W == 4) return __builtin_shufflevector(v, v, K, K, K, K);
  else return __builtin_shufflevector(v, v, K, K);
}

/// Chunk c of a padded column (kPaddedLegs doubles: every chunk a full load).
template <class V>
GAITGEN_SIMD_INLINE V LoadPaddedChunk(const PaddedLegColumn& column, int c) {
  return Load<V>(column.data() + c * kWidthOf<V>);
}
template <class V, int L>
GAITGEN_SIMD_INLINE LegVector ToLegVector(const Legs<V, L>& legs) {
  LegVector out = LegVector::Zero();
  StoreLegs<V, L>(out.data(), legs);
  return out;
}

/// The vector of the generic (SSE2) path, used by the component functions that take LegVector.
using GenericVec = Vec<2>;

}  // namespace simd
}  // namespace gaitgen

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
