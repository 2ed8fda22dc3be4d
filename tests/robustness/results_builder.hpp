#pragma once
// Results documents built by hand for the checks, compare and JUnit tests: only the fields those
// read, in the form gaitgen writes them.

#include <string>
#include <vector>

#include "gaitgen/io/json.hpp"

namespace gaitgen::robustness::testing {

/// One run's outcome: status, converged from the start (after `periods`), and per event whether
/// it re-converged and after how many periods.
struct FakeRun {
  std::string status = "ok";
  bool converged = true;
  double periods = 30.0;
  std::vector<std::pair<bool, double>> events;  // (re-converged, periods)
};

class ResultsBuilder {
 public:
  explicit ResultsBuilder(std::string suite = "fake") {
    doc_ = {{"format", "gaitgen-robustness/1"},
            {"version", "0.1.0"},
            {"commit", "abc"},
            {"suite", {{"name", suite}, {"text", "suite: " + suite + "\n"}, {"scenarios", io::Json::array()}}},
            {"total_runs", 0},
            {"runs", io::Json::array()}};
  }
  /// Adds a scenario with events labelled `labels`; returns its thresholds for changes.
  io::Json& Scenario(const std::string& name, const std::vector<std::string>& labels, int duration = 600) {
    io::Json events = io::Json::array();
    for (std::size_t k = 0; k < labels.size(); ++k)
      events.push_back({{"at", 100.0 * static_cast<double>(k + 1)}, {"kind", "gait"}, {"label", labels[k]}, {"line", 3}});
    doc_["suite"]["scenarios"].push_back({{"name", name},
                                          {"description", "d"},
                                          {"cpg", "matsuoka"},
                                          {"gait", "tripod"},
                                          {"mode", "controller"},
                                          {"duration", duration},
                                          {"seeds", io::Json::array()},
                                          {"thresholds",
                                           {{"min_converged_fraction", 0.8},
                                            {"max_reconvergence_periods", 100.0},
                                            {"min_reconverged_fraction", 0.8},
                                            {"max_diverged_fraction", 0.0}}},
                                          {"events", events}});
    return doc_["suite"]["scenarios"].back();
  }
  void Run(const std::string& scenario, const FakeRun& r) {
    io::Json events = io::Json::array();
    for (const auto& [reconverged, periods] : r.events)
      events.push_back({{"reached", r.status != "failed"},
                        {"reconverged", reconverged},
                        {"reconvergence_periods", reconverged ? io::Json(periods) : io::Json(nullptr)}});
    const int index = static_cast<int>(doc_["runs"].size());
    doc_["runs"].push_back({{"index", index},
                            {"scenario", scenario},
                            {"seed", index + 1},
                            {"status", r.status},
                            {"reason", r.status == "ok" ? "" : (r.status == "failed" ? "crashed: signal 11" : "NaN at t = 3")},
                            {"converged_initially", r.converged},
                            {"initial_convergence_periods", r.converged ? io::Json(r.periods) : io::Json(nullptr)},
                            {"events", events}});
    doc_["total_runs"] = doc_["runs"].size();
  }
  /// `n` runs of `scenario`, the first `good` converging (and re-converging after `periods`).
  void Runs(const std::string& scenario, int n, int good, double periods = 20.0, int events = 1) {
    for (int i = 0; i < n; ++i) {
      FakeRun r;
      r.converged = true;
      for (int k = 0; k < events; ++k) r.events.emplace_back(i < good, periods + 0.1 * i);
      Run(scenario, r);
    }
  }
  io::Json& doc() { return doc_; }

 private:
  io::Json doc_;
};

}  // namespace gaitgen::robustness::testing
