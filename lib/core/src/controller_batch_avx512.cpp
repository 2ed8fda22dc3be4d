// The AVX-512 code paths of ControllerBatch::Step, in a translation unit of their own compiled for
// AVX-512 F + DQ as a whole (-mavx512f -mavx512dq -mfma with GCC, except in Debug builds;
// lib/core/CMakeLists.txt), not only through the target attribute of the step functions.
//
// Why: GCC gives a comparison of 8-lane vectors the mask type of the instruction set the function
// it is written in is compiled for, and the update laws (templates with no target attribute) are
// compiled for the translation unit's. For the default target their masks are 512-bit integer
// vectors, which simd::Materialised must keep as vectors inside an AVX-512 function (or GCC splits
// their logic lane by lane): each comparison then costs a compare into a mask register and a move
// out of it, and each and, or and select a vector instruction. Compiled for AVX-512, the masks stay
// in mask registers (a compare feeds a masked blend or a mask-register and), and Materialised has
// nothing to do (it checks __AVX512F__). The same operations on every lane: the same bits
// (bench_batch_hash).
//
// Two things make this file safe:
// - The structs have the same layout here as in the rest of the library: Eigen would align them
//   to 64 bytes under AVX-512, and the library pins the bound to 16 (EIGEN_MAX_ALIGN_BYTES;
//   tests/core/layout_test.cpp compares the layouts with a file compiled like this one).
// - Nothing else is compiled here: a function of the headers that GCC emitted out of line in this
//   file would hold AVX-512 instructions, and the linker may keep that copy for every caller, also
//   on a machine without AVX-512; start-up code runs on every machine. tests/core/check-avx512-codegen
//   checks that no function of this object but the step functions holds an AVX instruction.

#include "gaitgen/core/controller_batch.hpp"

#if defined(__x86_64__) && defined(__GNUC__)
namespace gaitgen {

template <class Cpg>
template <int NL, bool M>
__attribute__((noinline, target("avx512f,avx512dq"))) void ControllerBatch<Cpg>::StepAvx512Legs(double dt) {
  StepAll<batch_detail::Vec<8>, NL, M>(dt);
}

// Each CPG, lane count and body (M) of the AVX-512 path.
#define GAITGEN_BATCH_AVX512_PATHS(Cpg)                                        \
  template void ControllerBatch<Cpg>::StepAvx512Legs<6, false>(double);        \
  template void ControllerBatch<Cpg>::StepAvx512Legs<6, true>(double);         \
  template void ControllerBatch<Cpg>::StepAvx512Legs<kMaxLegs, false>(double); \
  template void ControllerBatch<Cpg>::StepAvx512Legs<kMaxLegs, true>(double);
GAITGEN_BATCH_AVX512_PATHS(Matsuoka)
GAITGEN_BATCH_AVX512_PATHS(VanDerPol)
GAITGEN_BATCH_AVX512_PATHS(CoupledMatsuoka)
#undef GAITGEN_BATCH_AVX512_PATHS

}  // namespace gaitgen
#endif
