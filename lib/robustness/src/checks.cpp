#include "gaitgen/robustness/checks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "gaitgen/robustness/statistics.hpp"
#include "results_fields.hpp"

namespace gaitgen::robustness {

std::string_view OutcomeName(Outcome o) {
  switch (o) {
    case Outcome::kPass: return "PASS";
    case Outcome::kFail: return "FAIL";
    case Outcome::kXfail: return "XFAIL";
    case Outcome::kXpass: return "XPASS";
    case Outcome::kPending: return "PENDING";
  }
  return "?";
}

bool Fails(Outcome o) { return o == Outcome::kFail || o == Outcome::kXpass; }

std::string ReconvergenceCheckName(int event_index, const std::string& label) {
  return fmt::format("re-convergence after event {} ({})", event_index + 1, label);
}

std::string SpeedCheckName(int event_index, const std::string& label) {
  return fmt::format("speed after event {} ({})", event_index + 1, label);
}

std::string FallCheckName(int event_index, const std::string& label) {
  return fmt::format("no fall after event {} ({})", event_index + 1, label);
}

std::string CyclesLostCheckName(int event_index, const std::string& label) {
  return fmt::format("cycles lost after event {} ({})", event_index + 1, label);
}

io::Json ToJson(const Expectation& e) {
  if (!e.fail) return io::Json::object();
  return {{"expect", "fail"}, {"reason", e.reason}};
}

io::Json ToJson(const Thresholds& t) {
  io::Json j{{"min_converged_fraction", t.min_converged_fraction},
             {"max_reconvergence_periods", t.max_reconvergence_periods},
             {"min_reconverged_fraction", t.min_reconverged_fraction},
             {"max_diverged_fraction", t.max_diverged_fraction}};
  j.update(ToJson(t.convergence));
  return j;
}

namespace {

Expectation ReadExpectation(const fields::Reader& r, const io::Json& obj, const std::string& where) {
  Expectation e;
  if (!obj.contains("expect")) return e;
  const std::string x = r.String(obj, "expect", where);
  if (x != "fail" && x != "pass") r.Fail(where + ".expect", fmt::format("expected \"pass\" or \"fail\", got \"{}\"", x));
  e.fail = x == "fail";
  if (e.fail) e.reason = r.String(obj, "reason", where);
  return e;
}

/// The scenario's configuration without what does not change its runs.
io::Json Definition(const io::Json& sc) {
  io::Json d = sc;
  for (const char* k : {"description", "line", "thresholds", "traced_seeds", "plot_window", "controller"}) d.erase(k);
  if (d.contains("events") && d["events"].is_array())
    for (io::Json& e : d["events"])
      if (e.is_object())
        for (const char* k : {"label", "line", "expect", "reason"}) {
          e.erase(k);
          for (const char* t : {"speed_target", "no_fall", "cycles_lost"})
            if (e.contains(t) && e[t].is_object()) e[t].erase(k);
        }
  return d;
}

std::string Share(int k, int n) {
  return n > 0 ? fmt::format("{}/{} ({:.0f}%)", k, n, 100.0 * k / n) : fmt::format("{}/{}", k, n);
}

bool AtLeast(int k, double fraction, int n) { return static_cast<double>(k) >= fraction * static_cast<double>(n) - 1e-9; }

Check Decide(const std::string& scenario, std::string name, int event, bool met, const Expectation& expect,
             const std::string& measured) {
  Check c{scenario, std::move(name), event, Outcome::kPass, measured};
  if (!expect.fail) {
    c.outcome = met ? Outcome::kPass : Outcome::kFail;
  } else if (met) {
    c.outcome = Outcome::kXpass;
    c.reason = fmt::format("{} — passes, but is marked 'expect: fail' ({}): remove the mark", measured, expect.reason);
  } else {
    c.outcome = Outcome::kXfail;
    c.reason = fmt::format("{} — expected to fail: {}", measured, expect.reason);
  }
  return c;
}

}  // namespace

bool IsPartial(const io::Json& results) {
  if (!results.is_object() || !results.contains("runs") || !results.contains("total_runs")) return false;
  if (!results["runs"].is_array() || !results["total_runs"].is_number_integer()) return false;
  return static_cast<long>(results["runs"].size()) < results["total_runs"].get<long>();
}

namespace {

/// One event of a scenario of the results' suite: its label, time and expectations.
EventSample ReadEventSample(const fields::Reader& r, const io::Json& event, const std::string& ew) {
  EventSample e;
  e.label = r.String(event, "label", ew);
  e.at = r.Number(event, "at", ew);
  e.expect = ReadExpectation(r, event, ew);
  if (event.contains("speed_target")) {
    const io::Json& target = r.At(event, "speed_target", ew);
    const std::string sw = ew + ".speed_target";
    e.speed_target.set = true;
    e.speed_target.fraction = r.Number(target, "fraction", sw);
    const double cycles = r.Number(target, "cycles", sw);
    if (!(cycles >= 1 && cycles <= 1000 && cycles == std::floor(cycles)))
      r.Fail(sw + ".cycles", fmt::format("expected a whole number of cycles in [1, 1000], got {}", cycles));
    e.speed_target.cycles = static_cast<int>(cycles);
    e.speed_target.expect = ReadExpectation(r, target, sw);
  }
  if (event.contains("no_fall")) {
    e.no_fall.set = true;
    e.no_fall.expect = ReadExpectation(r, r.At(event, "no_fall", ew), ew + ".no_fall");
  }
  if (event.contains("cycles_lost")) {
    const io::Json& target = r.At(event, "cycles_lost", ew);
    const std::string cw = ew + ".cycles_lost";
    e.cycles_lost_target.set = true;
    e.cycles_lost_target.max = r.Number(target, "max", cw);
    e.cycles_lost_target.expect = ReadExpectation(r, target, cw);
  }
  return e;
}

/// One scenario of the results' suite, before any run is added.
ScenarioSample ReadScenarioSample(const fields::Reader& r, const io::Json& sc, const std::string& where) {
  ScenarioSample s;
  s.name = r.String(sc, "name", where);
  s.mode = r.String(sc, "mode", where);
  const io::Json& t = r.At(sc, "thresholds", where);
  const std::string tw = where + ".thresholds";
  s.thresholds.min_converged_fraction = r.Number(t, "min_converged_fraction", tw);
  s.thresholds.max_reconvergence_periods = r.Number(t, "max_reconvergence_periods", tw);
  s.thresholds.min_reconverged_fraction = r.Number(t, "min_reconverged_fraction", tw);
  // Results written before divergence had a threshold expected none.
  s.thresholds.max_diverged_fraction = t.contains("max_diverged_fraction") ? r.Number(t, "max_diverged_fraction", tw) : 0.0;
  s.thresholds.convergence = ReadExpectation(r, t, tw);
  const io::Json& events = r.Array(sc, "events", where);
  for (std::size_t k = 0; k < events.size(); ++k)
    s.events.push_back(ReadEventSample(r, events[k], fmt::format("{}.events[{}]", where, k)));
  s.definition = Definition(sc);
  return s;
}

/// Adds event `event` of one run (field `ew`) to the event's sample `e`; `max_periods` is the
/// scenario's limit on re-convergence.
void AddEventRun(const fields::Reader& r, const io::Json& event, const std::string& ew, double max_periods, bool world,
                 EventSample& e) {
  ++e.runs;
  if (!r.Bool(event, "reached", ew)) return;
  ++e.reached;
  if (r.Bool(event, "reconverged", ew)) {
    ++e.reconverged;
    const double p = r.NumberOrNaN(event, "reconvergence_periods", ew);
    if (std::isfinite(p)) {
      e.periods.push_back(p);
      if (p <= max_periods) ++e.within;
    }
  }
  const double lost = r.OptionalNumber(event, "distance_lost_m", ew);
  if (std::isfinite(lost)) e.distance_lost.push_back(lost);
  if (e.speed_target.set) e.speed_fractions.push_back(r.OptionalNumber(event, "speed_fraction", ew));
  if (e.no_fall.set && event.contains("fell_after") && r.Bool(event, "fell_after", ew)) ++e.fell;
  // Every world event that has the figure (the comparison reads them); NaN for a run without one.
  // A controller-only run writes the key as null: it never walks, so it has no such measure.
  if (e.cycles_lost_target.set || (world && event.contains("cycles_lost")))
    e.cycles_lost.push_back(r.OptionalNumber(event, "cycles_lost", ew));
}

/// Adds run `run` (field `where`) to its scenario's sample `s`.
void AddRun(const fields::Reader& r, const io::Json& run, const std::string& where, ScenarioSample& s) {
  ++s.runs;
  const std::string status = r.String(run, "status", where);
  const std::string seed = r.At(run, "seed", where).dump();
  if (status == "ok") {
    ++s.ok;
  } else if (status == "diverged") {
    ++s.diverged;
    s.diverged_runs.push_back(fmt::format("seed {}: {}", seed, r.String(run, "reason", where)));
  } else if (status == "failed") {
    ++s.failed;
    s.failed_runs.push_back(fmt::format("seed {}: {}", seed, r.String(run, "reason", where)));
  } else {
    r.Fail(where + ".status", fmt::format("expected \"ok\", \"diverged\" or \"failed\", got \"{}\"", status));
  }
  if (r.Bool(run, "converged_initially", where)) {
    ++s.converged;
    const double p = r.NumberOrNaN(run, "initial_convergence_periods", where);
    if (std::isfinite(p)) s.convergence_periods.push_back(p);
  }
  const io::Json& events = r.Array(run, "events", where);
  for (std::size_t k = 0; k < s.events.size() && k < events.size(); ++k)
    AddEventRun(r, events[k], fmt::format("{}.events[{}]", where, k), s.thresholds.max_reconvergence_periods, s.mode == "world",
                s.events[k]);
}

}  // namespace

std::vector<ScenarioSample> ReadSamples(const io::Json& results, const std::string& source) {
  const fields::Reader r(source);
  const io::Json& suite = r.At(results, "suite", "");
  const io::Json& scenarios = r.Array(suite, "scenarios", "suite");
  std::vector<ScenarioSample> out;
  std::map<std::string, std::size_t> by_name;
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    const std::string where = fmt::format("suite.scenarios[{}]", i);
    ScenarioSample s = ReadScenarioSample(r, scenarios[i], where);
    if (!by_name.emplace(s.name, out.size()).second) r.Fail(where + ".name", fmt::format("\"{}\" is used twice", s.name));
    out.push_back(std::move(s));
  }
  const io::Json& runs = r.Array(results, "runs", "");
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const io::Json& run = runs[i];
    const std::string where = fmt::format("runs[{}]", i);
    const std::string name = r.String(run, "scenario", where);
    const auto it = by_name.find(name);
    if (it == by_name.end()) r.Fail(where + ".scenario", fmt::format("\"{}\" is not a scenario of the suite", name));
    AddRun(r, run, where, out[it->second]);
  }
  return out;
}

namespace {

/// The first three runs of a list, for a reason.
std::string FirstRuns(const std::vector<std::string>& runs) {
  std::string list;
  for (std::size_t i = 0; i < runs.size() && i < 3; ++i) list += (i == 0 ? ": " : "; ") + runs[i];
  return list + (runs.size() > 3 ? fmt::format("; and {} more", runs.size() - 3) : "");
}

/// A scenario with no runs in these results (one shard's): every check is pending.
void PendingChecks(const ScenarioSample& s, Evaluation& ev) {
  for (std::string_view n : {kRunsCompletedCheck, kDivergenceCheck, kConvergenceCheck})
    ev.checks.push_back({s.name, std::string(n), -1, Outcome::kPending, "no runs of this scenario in these results"});
  for (std::size_t k = 0; k < s.events.size(); ++k) {
    const int index = static_cast<int>(k);
    const std::string& label = s.events[k].label;
    ev.checks.push_back(
        {s.name, ReconvergenceCheckName(index, label), index, Outcome::kPending, "no runs of this scenario in these results"});
    if (s.events[k].speed_target.set)
      ev.checks.push_back(
          {s.name, SpeedCheckName(index, label), index, Outcome::kPending, "no runs of this scenario in these results"});
    if (s.events[k].no_fall.set)
      ev.checks.push_back(
          {s.name, FallCheckName(index, label), index, Outcome::kPending, "no runs of this scenario in these results"});
    if (s.events[k].cycles_lost_target.set)
      ev.checks.push_back(
          {s.name, CyclesLostCheckName(index, label), index, Outcome::kPending, "no runs of this scenario in these results"});
  }
}

/// The cycles-lost check of event `index` (sample `e`) of scenario `s`: the median over the runs
/// that reached it, a run without a figure counted as an unbounded loss.
void CyclesLostCheck(const ScenarioSample& s, int index, const EventSample& e, Evaluation& ev) {
  std::vector<double> v = e.cycles_lost;
  int missing = 0;
  for (double& x : v)
    if (!std::isfinite(x)) {
      x = std::numeric_limits<double>::infinity();
      ++missing;
    }
  const double median = stats::Median(v);
  std::vector<double> figures;
  for (double x : v)
    if (std::isfinite(x)) figures.push_back(x);
  const auto [lo, hi] = std::minmax_element(figures.begin(), figures.end());
  const std::string m =
      fmt::format("median {} gait cycles lost against the target walk over {} run{}{} (range {}); required: at most {:g}",
                  std::isfinite(median) ? fmt::format("{:.2f}", median) : std::string("n/a"), v.size(), v.size() == 1 ? "" : "s",
                  missing > 0 ? fmt::format(", {} without a figure", missing) : std::string(),
                  figures.empty() ? std::string("n/a") : fmt::format("{:.2f} to {:.2f}", *lo, *hi), e.cycles_lost_target.max);
  const std::string name = CyclesLostCheckName(index, e.label);
  if (ev.partial) ev.checks.push_back({s.name, name, index, Outcome::kPending, m + " in this shard (decided when merged)"});
  else
    ev.checks.push_back(Decide(s.name, name, index, e.reached > 0 && !v.empty() && median <= e.cycles_lost_target.max,
                               e.cycles_lost_target.expect, m));
}

/// The checks of event `index` of scenario `s`: re-convergence, and its world targets.
void EventChecks(const ScenarioSample& s, int index, Evaluation& ev) {
  const EventSample& e = s.events[static_cast<std::size_t>(index)];
  const std::string measured = fmt::format("{} re-converged within {:g} periods; required: {:.0f}%", Share(e.within, e.runs),
                                           s.thresholds.max_reconvergence_periods, 100.0 * s.thresholds.min_reconverged_fraction);
  if (ev.partial)
    ev.checks.push_back({s.name, ReconvergenceCheckName(index, e.label), index, Outcome::kPending,
                         measured + " in this shard (decided when merged)"});
  else
    ev.checks.push_back(Decide(s.name, ReconvergenceCheckName(index, e.label), index,
                               e.runs > 0 && AtLeast(e.within, s.thresholds.min_reconverged_fraction, e.runs), e.expect,
                               measured));
  if (e.speed_target.set) {
    int met = 0;
    double lowest = std::numeric_limits<double>::infinity();
    for (double f : e.speed_fractions) {
      met += f >= e.speed_target.fraction ? 1 : 0;  // NaN (window shorter than the cycles) misses
      if (f < lowest) lowest = f;
    }
    const std::string m = fmt::format(
        "{} kept at least {:.0f}% of the control's speed after {} gait cycles (lowest {}); "
        "required: every run",
        Share(met, e.reached), 100.0 * e.speed_target.fraction, e.speed_target.cycles,
        std::isinf(lowest) ? std::string("n/a") : fmt::format("{:.0f}%", 100.0 * lowest));
    if (ev.partial)
      ev.checks.push_back(
          {s.name, SpeedCheckName(index, e.label), index, Outcome::kPending, m + " in this shard (decided when merged)"});
    else
      ev.checks.push_back(
          Decide(s.name, SpeedCheckName(index, e.label), index, e.reached > 0 && met == e.reached, e.speed_target.expect, m));
  }
  if (e.no_fall.set) {
    const std::string m = fmt::format("{} fell after the event; required: none", Share(e.fell, e.reached));
    if (ev.partial)
      ev.checks.push_back(
          {s.name, FallCheckName(index, e.label), index, Outcome::kPending, m + " in this shard (decided when merged)"});
    else
      ev.checks.push_back(
          Decide(s.name, FallCheckName(index, e.label), index, e.reached > 0 && e.fell == 0, e.no_fall.expect, m));
  }
  if (e.cycles_lost_target.set) CyclesLostCheck(s, index, e, ev);
}

/// The checks of scenario `s`, which has runs: runs completed, divergence, convergence, then each event's.
void ScenarioChecks(const ScenarioSample& s, Evaluation& ev) {
  const Expectation none;
  // Runs that broke are never a finding: the check cannot be marked as expected to fail.
  ev.checks.push_back(Decide(s.name, std::string(kRunsCompletedCheck), -1, s.failed == 0, none,
                             s.failed == 0 ? fmt::format("{} of {} runs completed", s.runs, s.runs)
                                           : fmt::format("{} of {} runs failed{}", s.failed, s.runs, FirstRuns(s.failed_runs))));
  const double allowed = s.thresholds.max_diverged_fraction;
  const std::string diverged = fmt::format("{} diverged (NaN or blow-up); allowed: {:.0f}%{}", Share(s.diverged, s.runs),
                                           100.0 * allowed, FirstRuns(s.diverged_runs));
  if (ev.partial && s.diverged > 0 && allowed > 0)
    ev.checks.push_back({s.name, std::string(kDivergenceCheck), -1, Outcome::kPending, diverged + " (decided over all shards)"});
  else
    ev.checks.push_back(Decide(s.name, std::string(kDivergenceCheck), -1,
                               static_cast<double>(s.diverged) <= allowed * static_cast<double>(s.runs) + 1e-9, none, diverged));
  const std::string converged = fmt::format("{} converged from the start; required: {:.0f}%", Share(s.converged, s.runs),
                                            100.0 * s.thresholds.min_converged_fraction);
  if (ev.partial)
    ev.checks.push_back(
        {s.name, std::string(kConvergenceCheck), -1, Outcome::kPending, converged + " in this shard (decided when merged)"});
  else
    ev.checks.push_back(Decide(s.name, std::string(kConvergenceCheck), -1,
                               AtLeast(s.converged, s.thresholds.min_converged_fraction, s.runs), s.thresholds.convergence,
                               converged));
  for (std::size_t k = 0; k < s.events.size(); ++k) EventChecks(s, static_cast<int>(k), ev);
}

}  // namespace

Evaluation EvaluateChecks(const io::Json& results, const std::string& source) {
  Evaluation ev;
  ev.partial = IsPartial(results);
  for (const ScenarioSample& s : ReadSamples(results, source)) {
    if (s.runs == 0) PendingChecks(s, ev);  // only in one shard's results: this shard has none of the scenario's runs
    else ScenarioChecks(s, ev);
  }
  return ev;
}

int Evaluation::Count(Outcome o) const {
  int n = 0;
  for (const Check& c : checks) n += c.outcome == o ? 1 : 0;
  return n;
}

bool Evaluation::Passed() const {
  return std::none_of(checks.begin(), checks.end(), [](const Check& c) { return Fails(c.outcome); });
}

const Check* Evaluation::Find(const std::string& scenario, const std::string& name) const {
  for (const Check& c : checks)
    if (c.scenario == scenario && c.name == name) return &c;
  return nullptr;
}

std::string Evaluation::Headline() const {
  const int pass = Count(Outcome::kPass), xfail = Count(Outcome::kXfail), fail = Count(Outcome::kFail),
            xpass = Count(Outcome::kXpass), pending = Count(Outcome::kPending);
  std::string s = fmt::format("{} of {} checks pass ({} PASS, {} XFAIL); {} FAIL, {} XPASS", pass + xfail,
                              checks.size() - pending, pass, xfail, fail, xpass);
  if (pending > 0) s += fmt::format("; {} PENDING until the shards are merged", pending);
  return s + ".";
}

}  // namespace gaitgen::robustness
