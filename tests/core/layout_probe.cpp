// The sizes and alignments of the library's structs as a translation unit compiled for AVX-512
// sees them (tests/core/CMakeLists.txt gives this file -mavx512f -mavx512dq -mfma on x86-64 GCC and
// Clang): layout_test.cpp compares them with its own, compiled like the library. Constant data
// only (constinit), so nothing of this file runs and the test runs on any machine.

#include "layout_probe.hpp"

namespace gaitgen::layout_probe {

constinit const std::array<Layout, kTypes> kLayoutsInProbe = LayoutsHere();
#if defined(__AVX512F__)
constinit const bool kProbeIsAvx512 = true;
#else
constinit const bool kProbeIsAvx512 = false;
#endif

}  // namespace gaitgen::layout_probe
