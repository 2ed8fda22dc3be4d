// The sizes and alignments of the library's structs as a translation unit compiled for AVX-512
// sees them (tests/core/CMakeLists.txt gives this file -mavx512f -mavx512dq -mfma on x86-64):
// layout_test.cpp compares them with its own, compiled like the library. Only sizeof and alignof
// here, so the file holds no AVX-512 instruction and the test runs on any machine.

#include "layout_probe.hpp"

namespace gaitgen::layout_probe {

std::array<Layout, kTypes> LayoutsInProbe() { return LayoutsHere(); }

}  // namespace gaitgen::layout_probe
