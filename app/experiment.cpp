#include <fmt/core.h>
#include <cstdlib>
#include "gaitgen/core/measures.hpp"
using namespace gaitgen;
int main(int argc, char** argv) {
  CpgKind kind = *ParseCpg(argc > 1 ? argv[1] : "matsuoka");
  Gait gait = *ParseGait(argc > 2 ? argv[2] : "tripod");
  int seeds = argc > 3 ? std::atoi(argv[3]) : 5;
  double a0 = argc > 4 ? std::atof(argv[4]) : -0.4;
  double zeta = argc > 5 ? std::atof(argv[5]) : 3.0;
  for (int seed = 1; seed <= seeds; ++seed) {
    auto cfg = DefaultConfig(kind, gait);
    cfg.init.a = a0; cfg.vdp.zeta = zeta;
    if (getenv("PSI")) cfg.learner.rbf.psi = atof(getenv("PSI"));
    if (getenv("PSIP")) cfg.learner.rbf.psi_phase = atof(getenv("PSIP"));
    if (getenv("KAPPA")) cfg.learner.frequency.kappa = atof(getenv("KAPPA"));
    if (getenv("THR")) cfg.learner.frequency.pulse_threshold = atof(getenv("THR"));
    if (getenv("LEVEL")) cfg.learner.frequency.reset = ResetMode::kLevel;
    if (getenv("FORM")) cfg.learner.ordering.form = *ParseOrdering(getenv("FORM"));
    auto c = MakeController(kind, cfg, seed);
    for (int k = 0; k < 20000; ++k) Step(c, 0.01);
    auto s = Snapshot(c);
    auto e = Evaluate(c, 0.01);
    fmt::print("seed {} a={:.5f} T={:.4f} ferr={:.4f} eps={:.4f} pulses={} order={:.3f} timing={:.3f} minpeak={:.3f}\n",
               seed, s.a, e.period_measured, e.frequency_error, s.epsilon, s.pulses, e.order_error, e.timing_error, e.min_peak_activation);
  }
}
