#pragma once
// The structs whose layout must not depend on the instruction set a program is compiled for
// (layout_test.cpp says why), measured where this header is included.

#include <array>
#include <cstddef>

#include "gaitgen/core/controller.hpp"
#include "gaitgen/core/cpg.hpp"
#include "gaitgen/core/gait_pattern.hpp"

namespace gaitgen::layout_probe {

struct Layout {
  const char* type;
  std::size_t size, align;
};
inline constexpr std::size_t kTypes = 6;

/// The layouts as the including translation unit sees them. Internal linkage (static), so each
/// file has its own: as inline functions the linker would keep one definition for both files, and
/// the test would compare a file with itself.
template <class T>
static constexpr Layout LayoutOf(const char* type) {
  return {type, sizeof(T), alignof(T)};
}
static constexpr std::array<Layout, kTypes> LayoutsHere() {
  return {LayoutOf<LegVector>("LegVector"),
          LayoutOf<GaitPattern>("GaitPattern"),
          LayoutOf<LearnerParams>("LearnerParams"),
          LayoutOf<ControllerParams<Matsuoka>>("ControllerParams<Matsuoka>"),
          LayoutOf<ControllerState<Matsuoka>>("ControllerState<Matsuoka>"),
          LayoutOf<ControllerState<CoupledMatsuoka>>("ControllerState<CoupledMatsuoka>")};
}
/// The layouts in layout_probe.cpp, compiled for AVX-512: constant data, so no code of that file
/// runs (it could hold AVX-512 instructions).
extern const std::array<Layout, kTypes> kLayoutsInProbe;
/// Whether layout_probe.cpp was compiled for AVX-512 (x86-64 GCC and Clang); elsewhere the test has
/// nothing to compare.
extern const bool kProbeIsAvx512;

}  // namespace gaitgen::layout_probe
