// The code paths of ControllerBatch::Step, compiled here once per CPG, instruction set and leg
// lane count (see controller_batch.hpp for why they are not in the header).

#include "gaitgen/core/controller_batch.hpp"

namespace gaitgen {

template <class Cpg>
template <int NL>
__attribute__((noinline)) void ControllerBatch<Cpg>::StepGenericLegs(double dt) {
  StepAll<batch_detail::Vec<2>, NL>(dt);
}

#if defined(__x86_64__) && defined(__GNUC__)
template <class Cpg>
template <int NL>
__attribute__((noinline, target("avx2,fma"))) void ControllerBatch<Cpg>::StepAvx2Legs(double dt) {
  StepAll<batch_detail::Vec<4>, NL>(dt);
}

template <class Cpg>
template <int NL>
__attribute__((noinline, target("avx512f,avx512dq"))) void ControllerBatch<Cpg>::StepAvx512Legs(double dt) {
  StepAll<batch_detail::Vec<8>, NL>(dt);
}
#endif

template class ControllerBatch<Matsuoka>;
template class ControllerBatch<VanDerPol>;
template class ControllerBatch<CoupledMatsuoka>;

// Member templates are not instantiated with their class: each lane count of each path, here.
#if defined(__x86_64__) && defined(__GNUC__)
#define GAITGEN_BATCH_PATHS(Cpg, NL)                               \
  template void ControllerBatch<Cpg>::StepGenericLegs<NL>(double); \
  template void ControllerBatch<Cpg>::StepAvx2Legs<NL>(double);    \
  template void ControllerBatch<Cpg>::StepAvx512Legs<NL>(double);
#else
#define GAITGEN_BATCH_PATHS(Cpg, NL) template void ControllerBatch<Cpg>::StepGenericLegs<NL>(double);
#endif
GAITGEN_BATCH_PATHS(Matsuoka, 6)
GAITGEN_BATCH_PATHS(Matsuoka, kMaxLegs)
GAITGEN_BATCH_PATHS(VanDerPol, 6)
GAITGEN_BATCH_PATHS(VanDerPol, kMaxLegs)
GAITGEN_BATCH_PATHS(CoupledMatsuoka, 6)
GAITGEN_BATCH_PATHS(CoupledMatsuoka, kMaxLegs)
#undef GAITGEN_BATCH_PATHS

}  // namespace gaitgen
