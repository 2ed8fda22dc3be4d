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

template <class T>
constexpr Layout LayoutOf(const char* type) {
  return {type, sizeof(T), alignof(T)};
}
/// The layouts as the including translation unit sees them. Internal linkage, so each file has its
/// own (as an inline function the linker would keep one definition for both, and the test would
/// compare a file with itself).
static std::array<Layout, kTypes> LayoutsHere() {
  return {LayoutOf<LegVector>("LegVector"),
          LayoutOf<GaitPattern>("GaitPattern"),
          LayoutOf<LearnerParams>("LearnerParams"),
          LayoutOf<ControllerParams<Matsuoka>>("ControllerParams<Matsuoka>"),
          LayoutOf<ControllerState<Matsuoka>>("ControllerState<Matsuoka>"),
          LayoutOf<ControllerState<CoupledMatsuoka>>("ControllerState<CoupledMatsuoka>")};
}
/// The layouts in layout_probe.cpp, compiled for AVX-512.
std::array<Layout, kTypes> LayoutsInProbe();

}  // namespace gaitgen::layout_probe
