// The code paths of ControllerBatch::Step, compiled here once per CPG and instruction set (see
// controller_batch.hpp for why they are not in the header).

#include "gaitgen/core/controller_batch.hpp"

namespace gaitgen {

template <class Cpg>
__attribute__((noinline)) void ControllerBatch<Cpg>::StepGeneric(double dt) {
  StepAll<batch_detail::Vec<2>>(dt);
}

#if defined(__x86_64__) && defined(__GNUC__)
template <class Cpg>
__attribute__((noinline, target("avx2,fma"))) void ControllerBatch<Cpg>::StepAvx2(double dt) {
  StepAll<batch_detail::Vec<4>>(dt);
}

template <class Cpg>
__attribute__((noinline, target("avx512f,avx512dq"))) void ControllerBatch<Cpg>::StepAvx512(double dt) {
  StepAll<batch_detail::Vec<8>>(dt);
}
#endif

template class ControllerBatch<Matsuoka>;
template class ControllerBatch<VanDerPol>;
template class ControllerBatch<CoupledMatsuoka>;

}  // namespace gaitgen
