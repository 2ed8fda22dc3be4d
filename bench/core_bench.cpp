// bench_core: per-step cost of every unit of gaitgen::core, of the whole controller step per CPG,
// of a whole 20000-iteration learning run, and of the structure-of-arrays controller batch.
//
// Names are stable (gates and dashboards key on them): BM_<Unit>Step[/<cpg>], BM_ControllerStep/<cpg>,
// BM_LearningRun/<cpg>, BM_ControllerBatch. The per-path benchmarks run the default preset
// (BM_ControllerStepIsa/matsuoka/<isa>, BM_ControllerBatchIsa/<isa>) and the plain one beside it
// (BM_ControllerStepIsa/matsuoka-plain/<isa>, BM_ControllerBatchIsa/plain/<isa>). Every benchmark reports items/s, where one item
// is one step of the unit (one controller step for the controller, the run and the batch). Fixtures build their state once,
// outside the timed loop; a learning run restarts from a copy of the same prebuilt controller each iteration.

#include <benchmark/benchmark.h>

#include <cstdint>
#include <string>
#include <vector>

#include "bench_context.hpp"
#include "gaitgen/core/controller.hpp"
#include "gaitgen/core/controller_batch.hpp"
#include "gaitgen/core/cpg.hpp"
#include "gaitgen/core/frequency_estimator.hpp"
#include "gaitgen/core/phase_organizer.hpp"
#include "gaitgen/core/pivot_neuron.hpp"
#include "gaitgen/core/rbf_layer.hpp"
#include "gaitgen/core/simd.hpp"

namespace gaitgen::bench {
namespace {

/// The paper's Euler step, CPG time units.
constexpr double kDt = 0.01;
/// Iterations of the paper's learning run.
constexpr int kLearningIterations = 20000;
/// Steps a fixture runs before timing, so the state is on the limit cycle rather than at its
/// initial transient (the cost of some branches differs there).
constexpr int kWarmupSteps = 2000;
/// Controllers in BM_ControllerBatch, the size its targets and dashboards are stated for. Their
/// blocks (14,208 bytes per 16 Matsuoka controllers: 0.91 MB, of which a robust step touches about
/// 0.55 MB on the AVX2 path, more on AVX-512) come close to a 1 MB L2: the batch runs a few percent faster at 64 and 256
/// controllers (BM_ControllerBatchSize), and some processes run 10% slower at 1024 than others.
constexpr int kBatchControllers = 1024;
/// The fixed seed of every single-controller fixture.
constexpr std::uint64_t kSeed = 1;

/// A controller of type Cpg with `preset` (the default's unless told) built by the library's own
/// factory, warmed up by `warmup` steps.
template <class Cpg>
Controller<Cpg> MakeWarmController(std::uint64_t seed, int warmup, Preset preset = kDefaultPreset) {
  const CpgKind kind = Cpg::kKind;
  AnyController any = MakeController(kind, MakeConfig(kind, Gait::kTripod, preset), seed);
  auto c = std::get<Controller<Cpg>>(any);
  for (int k = 0; k < warmup; ++k) c.Step(kDt);
  return c;
}

// ---- CPGs ------------------------------------------------------------------------------------

template <class Cpg>
void BM_CpgStep(benchmark::State& st) {
  const auto c = MakeWarmController<Cpg>(kSeed, kWarmupSteps);
  typename Cpg::State s = c.state.cpg;
  const typename Cpg::Params p = c.params.cpg;
  for (auto _ : st) {
    Cpg::Step(p, s, kDt);
    benchmark::DoNotOptimize(s);
  }
  st.SetItemsProcessed(st.iterations());
}

// ---- Learning units, each fed the CPG signal it sees in a real run ------------------------------

/// A recorded cycle of Matsuoka states and of the signals derived from them, replayed in order so
/// each unit's branches follow the real run's pattern without the CPG's cost in the timing.
struct Recording {
  std::vector<Matsuoka::Vector> y;
  std::vector<double> pivot_activation;
  std::vector<double> phase_estimate;
  Controller<Matsuoka> controller;
};

const Recording& MatsuokaRecording() {
  static const Recording r = [] {
    Recording rec;
    rec.controller = MakeWarmController<Matsuoka>(kSeed, kWarmupSteps);
    Controller<Matsuoka> c = rec.controller;
    // A little more than one cycle (period ≈ 1.26 time units = 126 steps with the defaults); a
    // power of two lets the replay index wrap with a mask.
    for (int k = 0; k < 256; ++k) {
      c.Step(kDt);
      rec.y.push_back(c.state.cpg.y);
      rec.pivot_activation.push_back(c.state.learner.pivot_activation);
      rec.phase_estimate.push_back(c.state.learner.phase_estimate);
    }
    return rec;
  }();
  return r;
}
constexpr std::size_t kRecordingMask = 255;

void BM_PivotNeuronStep(benchmark::State& st) {
  const Recording& r = MatsuokaRecording();
  const PivotNeuronParams p = r.controller.params.learner.pivot;
  PivotNeuronState<Matsuoka::kDim> s = r.controller.state.learner.pivot;
  std::size_t k = 0;
  for (auto _ : st) {
    double d2 = StepPivotNeuron<Matsuoka::kDim>(p, s, r.y[k++ & kRecordingMask], kDt);
    benchmark::DoNotOptimize(d2);
    benchmark::DoNotOptimize(s);
  }
  st.SetItemsProcessed(st.iterations());
}

void BM_FrequencyEstimatorStep(benchmark::State& st) {
  const Recording& r = MatsuokaRecording();
  const FrequencyEstimatorParams p = r.controller.params.learner.frequency;
  FrequencyEstimatorState s = r.controller.state.learner.frequency;
  std::size_t k = 0;
  for (auto _ : st) {
    bool pulse = StepFrequencyEstimator(p, s, r.pivot_activation[k++ & kRecordingMask], kDt);
    double phase = EstimatedPhase(s);
    benchmark::DoNotOptimize(pulse);
    benchmark::DoNotOptimize(phase);
    benchmark::DoNotOptimize(s);
  }
  st.SetItemsProcessed(st.iterations());
}

void BM_PhaseOrganizerStep(benchmark::State& st, Gait gait, OrderingForm form) {
  PhaseOrganizerParams p;
  p.form = form;
  const GaitPattern g = MakeGaitPattern(gait);
  // Start from the learned phases of a warm run: the organizer's steady-state workload.
  LegVector phi = MatsuokaRecording().controller.state.learner.phases;
  for (auto _ : st) {
    StepPhaseOrganizer(p, g, phi, kDt);
    benchmark::DoNotOptimize(phi);
  }
  st.SetItemsProcessed(st.iterations());
}

void BM_RbfTargetSignals(benchmark::State& st) {
  const Recording& r = MatsuokaRecording();
  const RbfLayerParams p = r.controller.params.learner.rbf;
  const LegVector phases = r.controller.state.learner.phases;
  std::size_t k = 0;
  for (auto _ : st) {
    LegVector t = TargetSignals(p, r.phase_estimate[k++ & kRecordingMask], phases);
    benchmark::DoNotOptimize(t);
  }
  st.SetItemsProcessed(st.iterations());
}

void BM_RbfGrossbergStep(benchmark::State& st) {
  const Recording& r = MatsuokaRecording();
  const RbfLayerParams p = r.controller.params.learner.rbf;
  LegCenters<Matsuoka::kDim> w = r.controller.state.learner.centers;
  const LegVector targets = r.controller.state.learner.targets;
  std::size_t k = 0;
  for (auto _ : st) {
    StepGrossberg<Matsuoka::kDim>(p, w, r.y[k++ & kRecordingMask], targets, kDt);
    benchmark::DoNotOptimize(w);
  }
  st.SetItemsProcessed(st.iterations());
}

void BM_RbfLegOutputs(benchmark::State& st) {
  const Recording& r = MatsuokaRecording();
  const RbfLayerParams p = r.controller.params.learner.rbf;
  const LegCenters<Matsuoka::kDim> w = r.controller.state.learner.centers;
  std::size_t k = 0;
  for (auto _ : st) {
    LegVector out = LegOutputs<Matsuoka::kDim>(p, w, r.y[k++ & kRecordingMask]);
    benchmark::DoNotOptimize(out);
  }
  st.SetItemsProcessed(st.iterations());
}

/// The whole RBF layer of one step: targets, Grossberg update and outputs.
void BM_RbfLayerStep(benchmark::State& st) {
  const Recording& r = MatsuokaRecording();
  const RbfLayerParams p = r.controller.params.learner.rbf;
  LegCenters<Matsuoka::kDim> w = r.controller.state.learner.centers;
  const LegVector phases = r.controller.state.learner.phases;
  std::size_t k = 0;
  for (auto _ : st) {
    const std::size_t i = k++ & kRecordingMask;
    const LegVector t = TargetSignals(p, r.phase_estimate[i], phases);
    StepGrossberg<Matsuoka::kDim>(p, w, r.y[i], t, kDt);
    LegVector out = LegOutputs<Matsuoka::kDim>(p, w, r.y[i]);
    benchmark::DoNotOptimize(out);
    benchmark::DoNotOptimize(w);
  }
  st.SetItemsProcessed(st.iterations());
}

// ---- Whole controller ------------------------------------------------------------------------

/// One step of the fixed-type Controller<Cpg>: the form hot loops use.
template <class Cpg>
void BM_ControllerStep(benchmark::State& st, Preset preset) {
  auto c = MakeWarmController<Cpg>(kSeed, kWarmupSteps, preset);
  for (auto _ : st) {
    c.Step(kDt);
    benchmark::DoNotOptimize(c.state);
  }
  st.SetItemsProcessed(st.iterations());
}

/// The Matsuoka controller step with `preset` on one instruction-set path (information: what a
/// CPU without AVX-512, or a run pinned with --isa, gets). The label names the path that ran.
void BM_ControllerStepIsa(benchmark::State& st, SimdIsa isa, Preset preset) {
  const SimdIsa saved = ControllerIsa();
  SetControllerIsa(isa);
  auto c = MakeWarmController<Matsuoka>(kSeed, kWarmupSteps, preset);
  for (auto _ : st) {
    c.Step(kDt);
    benchmark::DoNotOptimize(c.state);
  }
  st.SetItemsProcessed(st.iterations());
  st.SetLabel(SimdIsaName(ControllerIsa()));
  SetControllerIsa(saved);
}

/// One step through the AnyController variant (the run-time-kind path the CLI and world use).
void BM_AnyControllerStep(benchmark::State& st, CpgKind kind) {
  AnyController c = MakeController(kind, MakeConfig(kind, Gait::kTripod, kDefaultPreset), kSeed);
  for (int k = 0; k < kWarmupSteps; ++k) StepController(c, kDt);
  for (auto _ : st) {
    StepController(c, kDt);
    benchmark::DoNotOptimize(c);
  }
  st.SetItemsProcessed(st.iterations());
}

/// A whole learning run: 20000 steps from the initial state (a = −0.4), as `gaitgen learn` does.
template <class Cpg>
void BM_LearningRun(benchmark::State& st) {
  const auto initial = MakeWarmController<Cpg>(kSeed, 0);
  for (auto _ : st) {
    auto c = initial;
    for (int k = 0; k < kLearningIterations; ++k) c.Step(kDt);
    benchmark::DoNotOptimize(c.state);
  }
  st.SetItemsProcessed(st.iterations() * kLearningIterations);
}

// ---- Batch -----------------------------------------------------------------------------------

/// Many independent controllers (one seed each) stepped together, with `preset`; one item = one
/// controller step.
template <class Cpg>
void BM_ControllerBatchOf(benchmark::State& st, int n, BatchIsa isa, Preset preset) {
  const CpgKind kind = Cpg::kKind;
  const ControllerConfig config = MakeConfig(kind, Gait::kTripod, preset);
  ControllerBatch<Cpg> batch(std::get<Controller<Cpg>>(MakeController(kind, config, kSeed)).params, n);
  batch.set_isa(isa);
  st.SetLabel(BatchIsaName(batch.isa()));
  for (int i = 0; i < n; ++i)
    batch.Set(i, std::get<Controller<Cpg>>(MakeController(kind, config, kSeed + static_cast<std::uint64_t>(i))).state);
  for (int k = 0; k < kWarmupSteps; ++k) batch.Step(kDt);
  for (auto _ : st) {
    batch.Step(kDt);
    benchmark::ClobberMemory();
  }
  st.SetItemsProcessed(st.iterations() * n);
}

// ---- The call-free exp alone ----------------------------------------------------------------

/// Doubles the exp benchmarks run over (1024: a few KiB, in L1).
constexpr int kExpValues = 1024;

/// Every value of x replaced by ExpUpTo709 of it scaled by −1e-3 (so the values stay in range
/// from one iteration to the next), 8 lanes at a time: independent exps, the throughput of the
/// exp on the AVX-512 path.
__attribute__((noinline, target("avx512f,avx512dq"))) void ExpSweepAvx512(double* x) {
  using V = simd::Vec<8>;
  for (int i = 0; i < kExpValues; i += 8) simd::Store<V>(x + i, simd::ExpUpTo709<V>(simd::Load<V>(x + i)) * -1e-3);
}
/// Eight dependent exps on one 8-lane vector: the latency of the exp on the AVX-512 path.
__attribute__((noinline, target("avx512f,avx512dq"))) void ExpChainAvx512(double* x) {
  using V = simd::Vec<8>;
  V v = simd::Load<V>(x);
  for (int k = 0; k < 8; ++k) v = simd::ExpUpTo709<V>(v) * -1e-3;
  simd::Store<V>(x, v);
}

/// One item = one 8-lane exp (ExpSweepAvx512 or ExpChainAvx512). Information for the step's
/// analysis (README, "What bounds the batch"); skipped on a CPU without AVX-512.
void BM_SimdExpAvx512(benchmark::State& st, bool chain) {
  if (BestSimdIsa() != SimdIsa::kAvx512) {
    st.SkipWithError("no AVX-512 on this CPU");
    return;
  }
  std::vector<double> x(kExpValues, -0.5);
  for (auto _ : st) {
    if (chain) ExpChainAvx512(x.data());
    else ExpSweepAvx512(x.data());
    benchmark::ClobberMemory();
  }
  st.SetItemsProcessed(st.iterations() * (chain ? 8 : kExpValues / 8));
}

void RegisterAll() {
  benchmark::RegisterBenchmark("BM_CpgStep/matsuoka", BM_CpgStep<Matsuoka>);
  benchmark::RegisterBenchmark("BM_CpgStep/vdp", BM_CpgStep<VanDerPol>);
  benchmark::RegisterBenchmark("BM_CpgStep/coupled-matsuoka", BM_CpgStep<CoupledMatsuoka>);
  benchmark::RegisterBenchmark("BM_PivotNeuronStep", BM_PivotNeuronStep);
  benchmark::RegisterBenchmark("BM_FrequencyEstimatorStep", BM_FrequencyEstimatorStep);
  // Every ordering form (sine is the default preset's) on the tripod, and the default on the wave.
  for (OrderingForm form : {OrderingForm::kPaper, OrderingForm::kWrapped, OrderingForm::kSine})
    benchmark::RegisterBenchmark(("BM_PhaseOrganizerStep/" + std::string(OrderingName(form))).c_str(), BM_PhaseOrganizerStep,
                                 Gait::kTripod, form);
  benchmark::RegisterBenchmark("BM_PhaseOrganizerStep/sine-wave", BM_PhaseOrganizerStep, Gait::kWave, OrderingForm::kSine);
  benchmark::RegisterBenchmark("BM_RbfTargetSignals", BM_RbfTargetSignals);
  benchmark::RegisterBenchmark("BM_RbfGrossbergStep", BM_RbfGrossbergStep);
  benchmark::RegisterBenchmark("BM_RbfLegOutputs", BM_RbfLegOutputs);
  benchmark::RegisterBenchmark("BM_RbfLayerStep", BM_RbfLayerStep);
  benchmark::RegisterBenchmark("BM_ControllerStep/matsuoka", BM_ControllerStep<Matsuoka>, kDefaultPreset);
  benchmark::RegisterBenchmark("BM_ControllerStep/vdp", BM_ControllerStep<VanDerPol>, kDefaultPreset);
  benchmark::RegisterBenchmark("BM_ControllerStep/coupled-matsuoka", BM_ControllerStep<CoupledMatsuoka>, kDefaultPreset);
  // The plain preset's step beside it: what the mechanisms that keep the gait cost a step.
  benchmark::RegisterBenchmark("BM_ControllerStep/matsuoka-plain", BM_ControllerStep<Matsuoka>, Preset::kPlain);
  for (SimdIsa isa : {SimdIsa::kGeneric, SimdIsa::kAvx2, SimdIsa::kAvx512})
    benchmark::RegisterBenchmark((std::string("BM_ControllerStepIsa/matsuoka/") + SimdIsaName(isa)).c_str(), BM_ControllerStepIsa,
                                 isa, kDefaultPreset);
  // The plain preset on each path beside it (what the robust preset's mechanisms cost per path).
  for (SimdIsa isa : {SimdIsa::kGeneric, SimdIsa::kAvx2, SimdIsa::kAvx512})
    benchmark::RegisterBenchmark((std::string("BM_ControllerStepIsa/matsuoka-plain/") + SimdIsaName(isa)).c_str(),
                                 BM_ControllerStepIsa, isa, Preset::kPlain);
  benchmark::RegisterBenchmark("BM_AnyControllerStep/matsuoka", BM_AnyControllerStep, CpgKind::kMatsuoka);
  benchmark::RegisterBenchmark("BM_AnyControllerStep/vdp", BM_AnyControllerStep, CpgKind::kVanDerPol);
  benchmark::RegisterBenchmark("BM_AnyControllerStep/coupled-matsuoka", BM_AnyControllerStep, CpgKind::kCoupledMatsuoka);
  benchmark::RegisterBenchmark("BM_LearningRun/matsuoka", BM_LearningRun<Matsuoka>)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_LearningRun/vdp", BM_LearningRun<VanDerPol>)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_LearningRun/coupled-matsuoka", BM_LearningRun<CoupledMatsuoka>)->Unit(benchmark::kMillisecond);
  // The stable name: Matsuoka, six legs, kBatchControllers controllers.
  benchmark::RegisterBenchmark("BM_ControllerBatch", BM_ControllerBatchOf<Matsuoka>, kBatchControllers, BestBatchIsa(),
                               kDefaultPreset)
      ->Unit(benchmark::kMicrosecond);
  // How throughput depends on the batch size and the CPG (information, not a target).
  for (int n : {64, 256, 4096, 16384})
    benchmark::RegisterBenchmark(("BM_ControllerBatchSize/matsuoka/" + std::to_string(n)).c_str(), BM_ControllerBatchOf<Matsuoka>,
                                 n, BestBatchIsa(), kDefaultPreset)
        ->Unit(benchmark::kMicrosecond);
  // Each code path of the batch (one the CPU lacks runs the widest it has; the label says which).
  for (BatchIsa isa : {BatchIsa::kGeneric, BatchIsa::kAvx2, BatchIsa::kAvx512})
    benchmark::RegisterBenchmark((std::string("BM_ControllerBatchIsa/") + BatchIsaName(isa)).c_str(),
                                 BM_ControllerBatchOf<Matsuoka>, kBatchControllers, isa, kDefaultPreset)
        ->Unit(benchmark::kMicrosecond);
  // The plain preset on each path beside it (not matched by `^BM_ControllerBatchIsa/avx`).
  for (BatchIsa isa : {BatchIsa::kGeneric, BatchIsa::kAvx2, BatchIsa::kAvx512})
    benchmark::RegisterBenchmark((std::string("BM_ControllerBatchIsa/plain/") + BatchIsaName(isa)).c_str(),
                                 BM_ControllerBatchOf<Matsuoka>, kBatchControllers, isa, Preset::kPlain)
        ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_ControllerBatchSize/vdp/1024", BM_ControllerBatchOf<VanDerPol>, kBatchControllers,
                               BestBatchIsa(), kDefaultPreset)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_SimdExp/avx512/independent", BM_SimdExpAvx512, false);
  benchmark::RegisterBenchmark("BM_SimdExp/avx512/chain", BM_SimdExpAvx512, true);
  benchmark::RegisterBenchmark("BM_ControllerBatchSize/coupled-matsuoka/1024", BM_ControllerBatchOf<CoupledMatsuoka>,
                               kBatchControllers, BestBatchIsa(), kDefaultPreset)
      ->Unit(benchmark::kMicrosecond);
}

}  // namespace
}  // namespace gaitgen::bench

int main(int argc, char** argv) {
  gaitgen::bench::RegisterAll();
  return gaitgen::bench::RunRegisteredBenchmarks(argc, argv);
}
