#include "gaitgen/core/cpg.hpp"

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
  for (int k = 0; k < kNetworkOscillators; ++k)
    y[k] = Vector(0.1 + 0.05 * k, 0.02 * k, 0.0, 0.01 * k);
}

void CoupledMatsuoka::Step(const Params& p, State& s, double dt) {
  std::array<double, kNetworkOscillators> out{};
  for (int k = 0; k < kNetworkOscillators; ++k) out[k] = Rectify(s.y[k][0]) - Rectify(s.y[k][1]);
  std::array<Vector, kNetworkOscillators> dy;
  for (int k = 0; k < kNetworkOscillators; ++k) {
    const int prev = (k + kNetworkOscillators - 1) % kNetworkOscillators;
    const int next = (k + 1) % kNetworkOscillators;
    const double drive = p.coupling * (out[prev] + out[next]);
    dy[k] = Matsuoka::Derivative(p.oscillators[k], s.y[k], drive, -drive);
  }
  for (int k = 0; k < kNetworkOscillators; ++k) s.y[k] += dt * dy[k];
}

}  // namespace gaitgen
