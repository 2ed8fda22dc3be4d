// The code paths of ControllerBatch::Step, compiled here once per CPG, instruction set, leg
// lane count and body (with or without the near-pass re-anchor and the fallback lift-offs; see
// controller_batch.hpp for why they are not in the header).

#include "gaitgen/core/controller_batch.hpp"

namespace gaitgen {

template <class Cpg>
template <int NL, bool M>
__attribute__((noinline)) void ControllerBatch<Cpg>::StepGenericLegs(double dt) {
  StepAll<batch_detail::Vec<2>, NL, M>(dt);
}

#if defined(__x86_64__) && defined(__GNUC__)
template <class Cpg>
template <int NL, bool M>
__attribute__((noinline, target("avx2,fma"))) void ControllerBatch<Cpg>::StepAvx2Legs(double dt) {
  StepAll<batch_detail::Vec<4>, NL, M>(dt);
}

#endif
// The AVX-512 paths are in src/controller_batch_avx512.cpp, a translation unit of their own
// (it says why).

template class ControllerBatch<Matsuoka>;
template class ControllerBatch<VanDerPol>;
template class ControllerBatch<CoupledMatsuoka>;

// Member templates are not instantiated with their class: each lane count and body (M) of each
// path, here.
#if defined(__x86_64__) && defined(__GNUC__)
#define GAITGEN_BATCH_PATHS(Cpg, NL, M)                               \
  template void ControllerBatch<Cpg>::StepGenericLegs<NL, M>(double); \
  template void ControllerBatch<Cpg>::StepAvx2Legs<NL, M>(double);
#else
#define GAITGEN_BATCH_PATHS(Cpg, NL, M) template void ControllerBatch<Cpg>::StepGenericLegs<NL, M>(double);
#endif
GAITGEN_BATCH_PATHS(Matsuoka, 6, false)
GAITGEN_BATCH_PATHS(Matsuoka, 6, true)
GAITGEN_BATCH_PATHS(Matsuoka, kMaxLegs, false)
GAITGEN_BATCH_PATHS(Matsuoka, kMaxLegs, true)
GAITGEN_BATCH_PATHS(VanDerPol, 6, false)
GAITGEN_BATCH_PATHS(VanDerPol, 6, true)
GAITGEN_BATCH_PATHS(VanDerPol, kMaxLegs, false)
GAITGEN_BATCH_PATHS(VanDerPol, kMaxLegs, true)
GAITGEN_BATCH_PATHS(CoupledMatsuoka, 6, false)
GAITGEN_BATCH_PATHS(CoupledMatsuoka, 6, true)
GAITGEN_BATCH_PATHS(CoupledMatsuoka, kMaxLegs, false)
GAITGEN_BATCH_PATHS(CoupledMatsuoka, kMaxLegs, true)
#undef GAITGEN_BATCH_PATHS

}  // namespace gaitgen
