// Eigen aligns a fixed-size type such as LegVector to the widest vector of the instruction set a
// file is compiled for (16 bytes by default, 32 with AVX, 64 with AVX-512), so without a fixed
// bound a program built with -mavx2 or -march=native laid out every struct holding one (the
// gait pattern, the parameters, the states) differently from the library it linked, and read
// the library's structs at the wrong offsets (GaitPattern: 4768 bytes aligned to 16 in the
// library, 4800 aligned to 64 under -march=native on an AVX-512 machine). The library pins the
// bound (EIGEN_MAX_ALIGN_BYTES, lib/core/CMakeLists.txt, passed on to every program that links
// it and in gaitgen.pc); this compares the layouts of a file compiled like the library with those
// of one compiled for AVX-512 (layout_probe.cpp).

#include <gtest/gtest.h>

#include "layout_probe.hpp"

namespace gaitgen::layout_probe {
namespace {

TEST(Layout, StructsAreLaidOutAlikeWhateverTheInstructionSet) {
  if (!kProbeIsAvx512) GTEST_SKIP() << "layout_probe.cpp is compiled for AVX-512 only on x86-64 GCC and Clang";
  const auto here = LayoutsHere();
  const auto& probe = kLayoutsInProbe;
  for (std::size_t k = 0; k < kTypes; ++k) {
    EXPECT_EQ(here[k].size, probe[k].size) << here[k].type;
    EXPECT_EQ(here[k].align, probe[k].align) << here[k].type;
  }
  // The pinned bound itself: LegVector (eight doubles) aligned to 16 bytes, not to its 64.
  EXPECT_EQ(here[0].align, 16u);
}

}  // namespace
}  // namespace gaitgen::layout_probe
