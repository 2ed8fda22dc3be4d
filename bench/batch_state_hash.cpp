// bench_batch_hash: a hash of every controller's state (ControllerBatch::Get) over a run of the
// batch, for each CPG, preset, leg lane count (six and eight legs) and code path (and the other
// forms of eq. 3 on one CPG), one line each.
//
// For optimisations of the batch that must leave its results bit for bit as they were: build it
// before and after the change and compare the two outputs (`diff`); any changed bit of any state
// quantity of any controller at any sampled step changes its line. Not a timing and not a test of
// the batch's agreement with the scalar controller (tests/core/controller_batch_test.cpp is that).
//
//   bench_batch_hash [steps]     (default 12000 steps; the state is hashed every 50 steps)

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "gaitgen/core/controller.hpp"
#include "gaitgen/core/controller_batch.hpp"
#include "gaitgen/core/phase_organizer.hpp"

namespace gaitgen::bench {
namespace {

constexpr double kDt = 0.01;
/// Not a multiple of kBatchLanes: a partly filled block is stepped and hashed too.
constexpr int kControllers = 3 * kBatchLanes + 5;
constexpr int kHashEvery = 50;

/// FNV-1a over the bytes of the values fed to it.
struct Hash {
  std::uint64_t h = 1469598103934665603ull;
  void Bytes(const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ c[i]) * 1099511628211ull;
  }
  void Double(double x) { Bytes(&x, sizeof x); }
  void Int(std::int64_t x) { Bytes(&x, sizeof x); }
  template <class A>
  void Doubles(const A& a) {
    for (double x : a) Double(x);
  }
};

/// Every field ControllerBatch::Get fills, one by one (no padding bytes).
template <class Cpg>
void HashState(Hash& h, const ControllerState<Cpg>& s) {
  if constexpr (std::is_same_v<Cpg, CoupledMatsuoka>) {
    for (const auto& o : s.cpg.y) h.Doubles(o);
  } else {
    h.Doubles(s.cpg.y);
  }
  h.Int(s.steps);
  const auto& x = s.learner;
  h.Doubles(x.pivot.w);
  h.Double(x.pivot.epsilon);
  h.Doubles(x.pivot.near_w);
  h.Double(x.pivot.near_s);
  h.Int(x.pivot.near_pass);
  h.Int(x.pivot.rising);
  h.Int(x.pivot.reanchored_on_near_pass);
  h.Double(x.fallback_left);
  h.Double(x.frequency.s);
  h.Double(x.frequency.a);
  h.Int(x.frequency.in_pulse);
  h.Int(x.frequency.pulses);
  h.Int(x.frequency.reanchors);
  h.Double(x.frequency.reanchor_backoff);
  h.Double(x.frequency.last_s_minus);
  h.Double(x.remembered_output);
  h.Double(x.pivot_activation);
  h.Double(x.phase_estimate);
  h.Int(x.pulse);
  h.Doubles(x.targets);
  h.Doubles(x.phases);
  h.Doubles(x.outputs);
  h.Doubles(x.since_lift);
  h.Doubles(x.pending_peak);
  h.Doubles(x.since_pending);
  for (int i = 0; i < kMaxLegs; ++i)
    for (int k = 0; k < Cpg::kDim; ++k) h.Double(x.centers(k, i));
  h.Int(x.rising);
  h.Int(x.triggers);
  h.Int(x.armed);
  h.Int(x.pending);
}

/// Slows the CPG: Matsuoka's time constants ×1.6, Van der Pol's ζ 3 → 1.
void ChangePeriod(MatsuokaParams& p) {
  p.tau1 *= 1.6;
  p.tau2 *= 1.6;
}
void ChangePeriod(VanDerPolParams& p) { p.zeta = 1.0; }
void ChangePeriod(CoupledMatsuokaParams& p) {
  for (MatsuokaParams& o : p.oscillators) ChangePeriod(o);
}

template <class Cpg>
void Run(const char* cpg_name, const char* preset_name, Preset preset, int n_legs, BatchIsa isa, int steps, OrderingForm form) {
  const CpgKind kind = Cpg::kKind;
  ControllerConfig config =
      n_legs == 6 ? MakeConfig(kind, Gait::kTripod, preset) : MakeConfig(kind, MakeGaitPattern(n_legs, 0.5), preset);
  config.learner.ordering.form = form;
  ControllerBatch<Cpg> batch(std::get<Controller<Cpg>>(MakeController(kind, config, 1)).params, kControllers);
  batch.set_isa(isa);
  for (int i = 0; i < kControllers; ++i)
    batch.Set(i, std::get<Controller<Cpg>>(MakeController(kind, config, 1 + static_cast<std::uint64_t>(i))).state);
  Hash h;
  long triggers = 0;
  for (int k = 1; k <= steps; ++k) {
    // A third of the way in, the CPG's period changes on every controller (as an event changes
    // params().cpg mid-run), so the robust preset's re-anchors and fallback lift-offs run.
    if (k == steps / 3) ChangePeriod(batch.params().cpg);
    batch.Step(kDt);
    if (k % kHashEvery == 0 || k == steps) {
      for (int i = 0; i < kControllers; ++i) HashState<Cpg>(h, batch.Get(i));
    }
    for (int i = 0; i < kControllers; ++i) triggers += __builtin_popcount(batch.Get(i).learner.triggers);
  }
  long reanchors = 0;
  for (int i = 0; i < kControllers; ++i) reanchors += batch.Get(i).learner.frequency.reanchors;
  std::printf("%-16s %-6s %-7s legs %d %-7s %016llx triggers %ld reanchors %ld\n", cpg_name, preset_name,
              std::string(OrderingName(form)).c_str(), n_legs, BatchIsaName(batch.isa()), static_cast<unsigned long long>(h.h),
              triggers, reanchors);
}

}  // namespace
}  // namespace gaitgen::bench

int main(int argc, char** argv) {
  using namespace gaitgen;         // NOLINT(google-build-using-namespace): a small program
  using namespace gaitgen::bench;  // NOLINT(google-build-using-namespace)
  int steps = 12000;
  if (argc > 1) {
    char* end = nullptr;
    const long v = std::strtol(argv[1], &end, 10);
    if (end == argv[1] || *end != '\0' || v < 1 || v > 10000000) {
      std::fprintf(stderr, "bench_batch_hash: steps = '%s': expected a whole number of steps in 1 .. 10000000\n", argv[1]);
      return 2;
    }
    steps = static_cast<int>(v);
  }
  for (BatchIsa isa : {BatchIsa::kGeneric, BatchIsa::kAvx2, BatchIsa::kAvx512}) {
    if (static_cast<int>(isa) > static_cast<int>(BestBatchIsa())) continue;
    for (int n_legs : {6, 8}) {
      for (const auto& [name, preset] : {std::pair{"plain", Preset::kPlain}, std::pair{"robust", Preset::kRobust}}) {
        Run<Matsuoka>("matsuoka", name, preset, n_legs, isa, steps, OrderingForm::kSine);
        Run<VanDerPol>("vdp", name, preset, n_legs, isa, steps, OrderingForm::kSine);
        Run<CoupledMatsuoka>("coupled-matsuoka", name, preset, n_legs, isa, steps, OrderingForm::kSine);
      }
      // The other forms of eq. 3 (the presets use the sine form), on one CPG.
      for (OrderingForm form : {OrderingForm::kPaper, OrderingForm::kWrapped})
        Run<Matsuoka>("matsuoka", "robust", Preset::kRobust, n_legs, isa, steps, form);
    }
  }
  return 0;
}
