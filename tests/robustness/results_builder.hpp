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

  /// doc() with every field the schema check (results_schema.hpp) requires and the builder does
  /// not set filled in (empty text, nulls, zero tallies), each scenario's `seeds` those of its
  /// runs: a document `compare` and `merge` read from a file.
  io::Json Complete() const {
    io::Json j = doc_;
    auto fill = [](io::Json& obj, const char* key, const io::Json& value) {
      if (!obj.contains(key)) obj[key] = value;
    };
    const io::Json icr = {{"contralateral", 0}, {"ipsilateral", 0}, {"order", 0},
                          {"total", 0},         {"cycles", 0},      {"per_cycle", nullptr}};
    io::Json& suite = j["suite"];
    fill(suite, "description", "");
    fill(suite, "source", "fake.yaml");
    fill(suite, "time_limit_s", 60.0);
    for (io::Json& sc : suite["scenarios"]) {
      io::Json seeds = io::Json::array();
      for (const io::Json& r : j["runs"])
        if (r["scenario"] == sc["name"]) seeds.push_back(r["seed"]);
      sc["seeds"] = seeds;
      fill(sc, "time_unit", sc["mode"] == "world" ? "s" : "CPG time units");
      fill(sc, "cpg_time_per_second", 1.0);
      fill(sc, "plot_window", io::Json::array({-10.0, 50.0}));
    }
    for (io::Json& r : j["runs"]) {
      fill(r, "trace", "");
      for (const char* k : {"initial_convergence_time", "initial_convergence_periods", "initial_convergence_s"})
        fill(r, k, nullptr);
      for (const char* k : {"icr_total", "icr_transient", "icr_recovery", "icr_converged"}) fill(r, k, icr);
      for (io::Json& e : r["events"]) {
        fill(e, "fell_after", false);
        for (const char* k : {"icr_recovery", "icr_reconverged"}) fill(e, k, icr);
        for (const char* k :
             {"reconvergence_time", "reconvergence_periods", "reconvergence_s", "distance_before_m", "distance_after_m",
              "speed_before_mps", "speed_after_mps", "control_distance_m", "distance_lost_m", "distance_lost_percent"})
          fill(e, k, nullptr);
        fill(e, "window_end", 0.0);
      }
    }
    return j;
  }

 private:
  io::Json doc_;
};

}  // namespace gaitgen::robustness::testing
