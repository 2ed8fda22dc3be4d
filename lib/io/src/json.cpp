#include "gaitgen/io/json.hpp"

#include <cmath>

namespace gaitgen::io {

Json Number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

Json LegArray(const LegVector& v) {
  Json a = Json::array();
  for (int i = 0; i < kLegs; ++i) a.push_back(Number(v[i]));
  return a;
}

namespace {
Json VectorJson(const CpgVector& v, int dim) {
  Json a = Json::array();
  for (int k = 0; k < dim; ++k) a.push_back(Number(v[k]));
  return a;
}
}  // namespace

Json LearnedJson(const ControllerSnapshot& s) {
  Json centers = Json::array();
  for (int i = 0; i < kLegs; ++i) centers.push_back(VectorJson(s.centers.col(i), s.dim));
  return Json{{"a", Number(s.a)},
              {"phases", LegArray(s.phases)},
              {"centers", centers},
              {"pivot", VectorJson(s.pivot_center, s.dim)},
              {"epsilon", Number(s.epsilon)},
              {"s", Number(s.s)},
              {"pulses", s.pulses}};
}

Json MetricsJson(const LearningEvaluation& e) {
  return Json{{"period_measured", Number(e.period_measured)},
              {"frequency_error", Number(e.frequency_error)},
              {"order_error", Number(e.order_error)},
              {"timing_error", Number(e.timing_error)},
              {"min_peak_activation", Number(e.min_peak_activation)},
              {"peak_phases", LegArray(e.peak_phases)},
              {"peak_heights", LegArray(e.peak_heights)},
              {"lift_offs_per_period", LegArray(e.lift_offs_per_period)},
              {"diverged", e.diverged}};
}

Json ConfigJson(const ControllerConfig& c, CpgKind kind) {
  const LearnerParams& l = c.learner;
  Json cpg;
  switch (kind) {
    case CpgKind::kMatsuoka:
      cpg = {{"tau1", c.matsuoka.tau1}, {"tau2", c.matsuoka.tau2}, {"beta1", c.matsuoka.beta1},
             {"beta2", c.matsuoka.beta2}, {"tonic", c.matsuoka.tonic}};
      break;
    case CpgKind::kVanDerPol: cpg = {{"zeta", c.vdp.zeta}}; break;
    case CpgKind::kCoupledMatsuoka: {
      Json osc = Json::array();
      for (const auto& o : c.coupled.oscillators) osc.push_back({{"tau1", o.tau1}, {"tau2", o.tau2}, {"beta1", o.beta1}, {"beta2", o.beta2}, {"tonic", o.tonic}});
      cpg = {{"coupling", c.coupled.coupling}, {"oscillators", osc}};
      break;
    }
  }
  return Json{
      {"cpg", CpgName(kind)},
      {"cpg_params", cpg},
      {"gait", GaitName(l.gait.gait)},
      {"phase_offset", l.gait.phase_offset},
      {"ordering", OrderingName(l.ordering.form)},
      {"ordering_gain", l.ordering.gain},
      {"psi", l.rbf.psi},
      {"psi_phase", l.rbf.psi_phase},
      {"learning_rate", l.rbf.learning_rate},
      {"sigma1", l.pivot.sigma1},
      {"sigma2", l.pivot.sigma2},
      {"epsilon_min", l.pivot.epsilon_min},
      {"kappa", l.frequency.kappa},
      {"xi", l.frequency.xi},
      {"pulse_threshold", l.frequency.pulse_threshold},
      {"pulse_release", l.frequency.pulse_release},
      {"reset", l.frequency.reset == ResetMode::kEdge ? "edge" : "level"},
      {"trigger_threshold", l.trigger_threshold},
      {"trigger_rearm", l.trigger_rearm},
      {"trigger_dominance", l.trigger_dominance},
      {"reanchor_periods", l.pivot.reanchor_periods},
      {"kappa_relative", l.frequency.kappa_relative},
      {"init", {{"a", c.init.a}, {"epsilon", c.init.epsilon}, {"center_spread", c.init.center_spread}, {"random_phases", c.init.random_phases}}}};
}

}  // namespace gaitgen::io
