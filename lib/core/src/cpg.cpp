#include "gaitgen/core/cpg.hpp"

#include "gaitgen/core/simd.hpp"

namespace gaitgen {

std::string_view CpgName(CpgKind kind) {
  switch (kind) {
    case CpgKind::kMatsuoka: return "matsuoka";
    case CpgKind::kVanDerPol: return "vdp";
    case CpgKind::kCoupledMatsuoka: return "coupled-matsuoka";
  }
  return "matsuoka";
}

std::optional<CpgKind> ParseCpg(std::string_view name) {
  for (CpgKind k : {CpgKind::kMatsuoka, CpgKind::kVanDerPol, CpgKind::kCoupledMatsuoka})
    if (CpgName(k) == name) return k;
  return std::nullopt;
}

// Detuning of the four other oscillators' time constants: two faster, two slower, so the
// synchronised network runs near, not at, the unperturbed frequency.
namespace {
constexpr std::array<double, kNetworkOscillators> kDetune = {1.0, 0.9, 1.1, 0.85, 1.15};
}

CoupledMatsuokaParams::CoupledMatsuokaParams() {
  for (int k = 0; k < kNetworkOscillators; ++k) {
    oscillators[k].tau1 *= kDetune[k];
    oscillators[k].tau2 *= kDetune[k];
  }
}

CoupledMatsuoka::State::State() {
  // Start the oscillators at different points so synchronisation is something the network does.
  for (int k = 0; k < kNetworkOscillators; ++k) y[k] = Vector(0.1 + 0.05 * k, 0.02 * k, 0.0, 0.01 * k);
}

namespace {

/// The ring's step (CoupledRingEuler), inlined into one function per instruction set so the ten
/// rates 1/τ are one vectorisable loop of divisions (the divider, not the arithmetic, bounds this
/// step).
inline __attribute__((always_inline)) void StepRing(const CoupledMatsuokaParams& p, CoupledMatsuoka::State& s, double dt) {
  CoupledRingEuler<double>(p, RingRatesOf(p), s.y, dt);
}

__attribute__((noinline)) void StepRingGeneric(const CoupledMatsuokaParams& p, CoupledMatsuoka::State& s, double dt) {
  StepRing(p, s, dt);
}
#if defined(__x86_64__) && defined(__GNUC__)
__attribute__((noinline, target("avx2,fma"))) void StepRingAvx2(const CoupledMatsuokaParams& p, CoupledMatsuoka::State& s,
                                                                double dt) {
  StepRing(p, s, dt);
}
__attribute__((noinline, target("avx512f,avx512dq"))) void StepRingAvx512(const CoupledMatsuokaParams& p,
                                                                          CoupledMatsuoka::State& s, double dt) {
  StepRing(p, s, dt);
}
#endif

}  // namespace

void CoupledMatsuoka::Step(const Params& p, State& s, double dt) {
#if defined(__x86_64__) && defined(__GNUC__)
  switch (ControllerIsa()) {
    case SimdIsa::kAvx512: return StepRingAvx512(p, s, dt);
    case SimdIsa::kAvx2: return StepRingAvx2(p, s, dt);
    case SimdIsa::kGeneric: break;
  }
#endif
  StepRingGeneric(p, s, dt);
}

}  // namespace gaitgen
