#include "gaitgen/robustness/compare.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "gaitgen/robustness/checks.hpp"
#include "gaitgen/robustness/results_schema.hpp"
#include "gaitgen/robustness/statistics.hpp"
#include "html_escape.hpp"
#include "results_fields.hpp"

namespace gaitgen::robustness {

namespace fs = std::filesystem;

int Comparison::Count(Change c) const {
  int n = 0;
  for (const CompareRow& r : rows) n += r.verdict == c ? 1 : 0;
  return n;
}

bool Comparison::Passed() const { return Count(Change::kRegression) == 0 && new_failed_runs.empty(); }

io::Json ReadResults(const std::string& path) {
  fs::path file = path;
  std::error_code ec;
  if (fs::is_directory(file, ec)) file /= "results.json";
  if (!fs::is_regular_file(file, ec))
    throw ResultsError(fmt::format("{}: not a results file (expected a results.json or a folder holding one)", file.string()));
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ResultsError(fmt::format("{}: cannot read", file.string()));
  std::ostringstream os;
  os << in.rdbuf();
  io::Json j = io::Json::parse(os.str(), nullptr, false);
  if (j.is_discarded()) throw ResultsError(fmt::format("{}: (top level): not JSON", file.string()));
  if (!j.is_object() || !j.contains("format") || j["format"] != "gaitgen-robustness/1")
    throw ResultsError(
        fmt::format("{}: format: expected \"gaitgen-robustness/1\" (a gaitgen robustness results file)", file.string()));
  // The same checks as merge (run count, duplicates, events per run, seeds, suite.only), so a
  // document merge refuses is not compared either; a baseline has no `execution` record.
  ValidateResults(j, file.string(), ExecutionField::kOptional);
  return j;
}

namespace {

std::string Share(int k, int n) { return n > 0 ? fmt::format("{}/{} ({:.0f}%)", k, n, 100.0 * k / n) : "0/0"; }

std::string Num(double v) { return std::isfinite(v) ? fmt::format("{:.3g}", v) : "—"; }

std::string PValue(double p) { return p < 1e-4 ? fmt::format("{:.1e}", p) : fmt::format("{:.3g}", p); }

/// p < alpha, with a relative tolerance: the exact p-values come from lgamma and sums, so a p that
/// is alpha exactly (3/3 against 0/3 is 2/20 = 0.1) may come out a few ulps either side, which
/// made Fisher's row tested and the Mann-Whitney row at the same sizes not. A p within 1e-9 of
/// alpha counts as alpha, not below it, for every test alike.
bool Below(double p, double alpha) { return p < alpha * (1.0 - 1e-9); }

/// Marks `r` untested when no outcome at these sample sizes could reach p < alpha (e.g. 3 runs
/// against 3: 0.1 at best), so a row that cannot show a change never reads as "no change".
bool Untestable(double smallest_p, int n_old, int n_new, double alpha, CompareRow& r) {
  if (Below(smallest_p, alpha)) return false;
  r.verdict = Change::kUntested;
  r.note = fmt::format("too few runs: with n = {} and {} no outcome reaches p < {:g} (at best p = {}); add seeds", n_old, n_new,
                       alpha, PValue(smallest_p));
  return true;
}

/// A fraction row: k of n in OLD against NEW, Fisher's exact test.
CompareRow FractionRow(const std::string& measure, int k_old, int n_old, int k_new, int n_new, const CompareThresholds& t) {
  CompareRow r;
  r.measure = measure;
  r.old_value = Share(k_old, n_old);
  r.new_value = Share(k_new, n_new);
  r.test = "Fisher exact";
  if (n_old == 0 || n_new == 0) {
    r.verdict = Change::kUntested;
    r.note = "no runs on one side";
    return r;
  }
  const double diff = static_cast<double>(k_new) / n_new - static_cast<double>(k_old) / n_old;
  r.change = fmt::format("{:+.0f} pp", 100.0 * diff);
  r.effect = fmt::format("Δp = {:+.2f}", diff);
  if (Untestable(stats::FisherSmallestP(n_old, n_new), n_old, n_new, t.alpha, r)) return r;
  r.p = stats::FisherExactTwoSided(k_old, n_old - k_old, k_new, n_new - k_new);
  const bool significant = Below(r.p, t.alpha);
  if (significant && diff <= -t.fraction_drop + 1e-12) {
    r.verdict = Change::kRegression;
    r.note = fmt::format("p < {:g} and a drop of at least {:g}", t.alpha, t.fraction_drop);
  } else if (significant && diff >= t.fraction_drop - 1e-12) {
    r.verdict = Change::kImprovement;
    r.note = fmt::format("p < {:g} and a rise of at least {:g}", t.alpha, t.fraction_drop);
  }
  return r;
}

/// A sample row where larger is worse (periods, distance lost): Mann-Whitney U on the medians.
CompareRow SampleRow(const std::string& measure, const std::vector<double>& old_v, const std::vector<double>& new_v, double alpha,
                     double min_pct, double min_abs, const char* unit) {
  CompareRow r;
  r.measure = measure;
  const double m_old = stats::Median(old_v), m_new = stats::Median(new_v);
  r.old_value = fmt::format("median {} (n = {})", Num(m_old), old_v.size());
  r.new_value = fmt::format("median {} (n = {})", Num(m_new), new_v.size());
  if (old_v.size() < 2 || new_v.size() < 2) {
    r.verdict = Change::kUntested;
    r.note = "fewer than 2 values on one side";
    r.test = "Mann-Whitney U";
    return r;
  }
  const stats::MannWhitney u = stats::MannWhitneyU(old_v, new_v);
  r.p = u.p;
  r.test = u.exact ? "Mann-Whitney U, exact" : "Mann-Whitney U, normal approx.";
  const double diff = m_new - m_old;
  // No median on a side (every value unbounded, e.g. no cycles-lost figure): no difference to show.
  // A percentage only where it is a number (an OLD median of 5e-324 made it "+inf%").
  const double pct = 100.0 * diff / std::abs(m_old);
  if (!std::isfinite(diff)) r.change = "—";
  else
    r.change = std::abs(m_old) > 0 && std::isfinite(pct) ? fmt::format("{:+.3g} {} ({:+.0f}%)", diff, unit, pct)
                                                         : fmt::format("{:+.3g} {}", diff, unit);
  const int nx = static_cast<int>(old_v.size()), ny = static_cast<int>(new_v.size());
  if (Untestable(stats::MannWhitneySmallestP(nx, ny), nx, ny, alpha, r)) return r;
  r.effect = fmt::format("δ = {:+.2f}", u.cliffs_delta);
  const bool significant = Below(u.p, alpha);
  const double scale = std::abs(m_old);
  if (significant && diff >= min_abs && diff >= min_pct / 100.0 * scale) {
    r.verdict = Change::kRegression;
    r.note = fmt::format("p < {:g} and the median up by at least {:g}% and {:g} {}", alpha, min_pct, min_abs, unit);
  } else if (significant && -diff >= min_abs && -diff >= min_pct / 100.0 * scale) {
    r.verdict = Change::kImprovement;
    r.note = fmt::format("p < {:g} and the median down by at least {:g}% and {:g} {}", alpha, min_pct, min_abs, unit);
  }
  return r;
}

std::string VerdictName(Change c) {
  switch (c) {
    case Change::kRegression: return "REGRESSION";
    case Change::kImprovement: return "improvement";
    case Change::kUntested: return "not tested";
    case Change::kNone: return "no significant change";
  }
  return "?";
}

std::string ThresholdText(const CompareThresholds& t) {
  return fmt::format(
      "a change is a regression when p < {:g} and a converged or re-converged fraction drops by at least {:g}, or "
      "the median (re-)convergence periods rise by at least {:g}% and {:g} periods, or the median distance lost "
      "rises by at least {:g}% and {:g} m, or the median gait cycles lost rise by at least {:g}% and {:g} cycles; "
      "improvements the same the other way",
      t.alpha, t.fraction_drop, t.periods_increase_pct, t.periods_increase, t.distance_increase_pct, t.distance_increase_m,
      t.cycles_increase_pct, t.cycles_increase);
}

std::string Commit(const io::Json& j) {
  if (j.contains("commit") && j["commit"].is_string()) return j["commit"].get<std::string>();
  return "unknown";
}

/// The thresholds: the defaults, then NEW's suite (`compare:`), then the command line.
void ChooseThresholds(const io::Json& new_results, const std::string& new_source, const CompareOverrides& o, Comparison& c) {
  c.thresholds_from = "defaults";
  const io::Json& new_suite = new_results["suite"];
  if (new_suite.contains("text") && new_suite["text"].is_string()) {
    const std::string text = new_suite["text"].get<std::string>();
    try {
      c.thresholds = ParseCompareThresholds(text, new_source + ": suite.text");
    } catch (const ScenarioError& e) {
      throw ResultsError(e.what());
    }
    if (text.find("compare:") != std::string::npos) c.thresholds_from = "the NEW suite's compare:";
  }
  bool cli = false;
  auto over = [&](const std::optional<double>& v, double& field) {
    if (v) {
      field = *v;
      cli = true;
    }
  };
  over(o.alpha, c.thresholds.alpha);
  over(o.fraction_drop, c.thresholds.fraction_drop);
  over(o.periods_increase_pct, c.thresholds.periods_increase_pct);
  over(o.periods_increase, c.thresholds.periods_increase);
  over(o.distance_increase_pct, c.thresholds.distance_increase_pct);
  over(o.distance_increase_m, c.thresholds.distance_increase_m);
  over(o.cycles_increase_pct, c.thresholds.cycles_increase_pct);
  over(o.cycles_increase, c.thresholds.cycles_increase);
  if (cli) c.thresholds_from += ", overridden on the command line";
}

/// Whether OLD and NEW come from the same suite: the same name and the same scenarios with the
/// same definitions. The differences are refused (SuiteMismatch) unless the options allow a suite
/// change; then they are the comparison's `skipped`.
void CheckSameSuite(const std::string& old_suite, const std::vector<ScenarioSample>& olds,
                    const std::map<std::string, const ScenarioSample*>& old_by_name, const std::vector<ScenarioSample>& news,
                    const std::string& parts, const CompareOptions& options, Comparison& c) {
  std::vector<std::string> differences;
  if (old_suite != c.suite) differences.push_back(fmt::format("suite \"{}\" against \"{}\"", old_suite, c.suite));
  std::map<std::string, bool> in_new;
  for (const ScenarioSample& s : news) {
    in_new[s.name] = true;
    const auto it = old_by_name.find(s.name);
    if (it == old_by_name.end()) differences.push_back(fmt::format("scenario {} is only in NEW", s.name));
    else if (it->second->definition != s.definition)
      differences.push_back(
          fmt::format("scenario {}: {} differs", s.name, fields::FirstDifferentField(it->second->definition, s.definition)));
  }
  for (const ScenarioSample& s : olds)
    if (!in_new.contains(s.name)) differences.push_back(fmt::format("scenario {} is only in OLD", s.name));
  if (!differences.empty() && !options.allow_suite_change) {
    std::string list;
    for (std::size_t i = 0; i < differences.size() && i < 8; ++i) list += (i > 0 ? "; " : "") + differences[i];
    if (differences.size() > 8) list += fmt::format("; and {} more", differences.size() - 8);
    throw SuiteMismatch(
        fmt::format("{} and {} come from different suites ({}){}; compare results of one suite, or pass "
                    "--allow-suite-change to compare the scenarios both have",
                    c.old_source, c.new_source, list, parts));
  }
  if (!differences.empty()) c.skipped = differences;
}

/// The rows of one scenario both documents have with the same definition: its convergence, then
/// per event the re-convergence and, in the world, the distance lost.
void CompareScenario(const ScenarioSample& s, const ScenarioSample& n, Comparison& c) {
  const CompareThresholds& t = c.thresholds;
  for (const std::string& f : n.failed_runs) c.new_failed_runs.push_back(n.name + " " + f);
  auto add = [&](CompareRow r, const std::string& row) {
    r.scenario = n.name;
    r.row = row;
    c.rows.push_back(std::move(r));
  };
  add(FractionRow("converged fraction", s.converged, s.runs, n.converged, n.runs, t), "convergence");
  add(SampleRow("convergence periods", s.convergence_periods, n.convergence_periods, t.alpha, t.periods_increase_pct,
                t.periods_increase, "periods"),
      "convergence");
  for (std::size_t k = 0; k < n.events.size() && k < s.events.size(); ++k) {
    const EventSample &eo = s.events[k], &en = n.events[k];
    const std::string row = fmt::format("event {}: {}", k + 1, en.label);
    add(FractionRow("re-converged fraction", eo.reconverged, eo.reached, en.reconverged, en.reached, t), row);
    add(SampleRow("re-convergence periods", eo.periods, en.periods, t.alpha, t.periods_increase_pct, t.periods_increase,
                  "periods"),
        row);
    if (!eo.distance_lost.empty() || !en.distance_lost.empty())
      add(SampleRow("distance lost (m)", eo.distance_lost, en.distance_lost, t.alpha, t.distance_increase_pct,
                    t.distance_increase_m, "m"),
          row);
    // Gait cycles lost against the target walk (results written before it have none); a run
    // without a figure counts as an unbounded loss, as in the check and the report.
    const auto unbounded = [](std::vector<double> v) {
      for (double& x : v)
        if (!std::isfinite(x)) x = std::numeric_limits<double>::infinity();
      return v;
    };
    const std::vector<double> co = unbounded(eo.cycles_lost), cn = unbounded(en.cycles_lost);
    if (!co.empty() || !cn.empty())
      add(SampleRow("cycles lost", co, cn, t.alpha, t.cycles_increase_pct, t.cycles_increase, "cycles"), row);
  }
}

}  // namespace

Comparison CompareResults(const io::Json& old_results, const std::string& old_source, const io::Json& new_results,
                          const std::string& new_source, const CompareOptions& options) {
  const fields::Reader ro(old_source), rn(new_source);
  Comparison c;
  c.old_source = old_source;
  c.new_source = new_source;
  c.old_commit = Commit(old_results);
  c.new_commit = Commit(new_results);
  const std::string old_suite = ro.String(ro.At(old_results, "suite", ""), "name", "suite");
  c.suite = rn.String(rn.At(new_results, "suite", ""), "name", "suite");
  if (IsPartial(old_results)) ro.Fail("runs", "holds one shard's runs (merge the shards first)");
  if (IsPartial(new_results)) rn.Fail("runs", "holds one shard's runs (merge the shards first)");
  const std::vector<ScenarioSample> olds = ReadSamples(old_results, old_source), news = ReadSamples(new_results, new_source);
  ChooseThresholds(new_results, new_source, options.overrides, c);
  std::map<std::string, const ScenarioSample*> old_by_name;
  for (const ScenarioSample& s : olds) old_by_name[s.name] = &s;
  // Which part each side ran (--only): the same scenarios are the same suite, whichever patterns
  // chose them (as for merge), but a message about scenarios on one side only says so.
  const auto part = [](const io::Json& results) {
    const std::string flags = fields::OnlyFlags(results["suite"]);
    return flags.empty() ? std::string("the whole suite") : flags;
  };
  const std::string po = part(old_results), pn = part(new_results);
  if (new_results["suite"].contains("only")) c.part = pn;
  const std::string parts = po == pn ? "" : fmt::format(" (OLD ran {}, NEW {})", po, pn);
  CheckSameSuite(old_suite, olds, old_by_name, news, parts, options, c);
  for (const ScenarioSample& n : news) {
    const auto it = old_by_name.find(n.name);
    if (it != old_by_name.end() && it->second->definition == n.definition) CompareScenario(*it->second, n, c);
  }
  return c;
}

std::string CompareMarkdown(const Comparison& c) {
  std::string md = fmt::format("# Robustness compare: suite `{}`\n\nOLD {} (commit {}) → NEW {} (commit {}).\n\n", Md(c.suite),
                               Md(c.old_source), Md(c.old_commit), Md(c.new_source), Md(c.new_commit));
  if (!c.part.empty()) md += fmt::format("A part of the suite: {}.\n\n", Md(c.part));
  md += fmt::format("Thresholds ({}): {}.\n\n", Md(c.thresholds_from), ThresholdText(c.thresholds));
  md += fmt::format("**{}: {} regression(s), {} improvement(s), {} measures compared ({} of them not tested){}.**\n\n",
                    c.Passed() ? "PASS" : "FAIL", c.Count(Change::kRegression), c.Count(Change::kImprovement), c.rows.size(),
                    c.Count(Change::kUntested),
                    c.new_failed_runs.empty() ? "" : fmt::format(", {} failed run(s) in NEW", c.new_failed_runs.size()));
  auto table = [&](const std::vector<const CompareRow*>& rows) {
    std::string s =
        "| Scenario | Row | Measure | OLD | NEW | Change | Effect | p | Test | Verdict "
        "|\n|---|---|---|---|---|---|---|---|---|---|\n";
    for (const CompareRow* r : rows)
      s += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", Md(r->scenario), Md(r->row), r->measure,
                       r->old_value, r->new_value, r->change.empty() ? "—" : r->change, r->effect.empty() ? "—" : r->effect,
                       r->verdict == Change::kUntested ? "—" : PValue(r->p), r->test,
                       r->verdict == Change::kUntested ? "not tested: " + r->note : VerdictName(r->verdict));
    return s;
  };
  for (Change kind : {Change::kRegression, Change::kImprovement}) {
    std::vector<const CompareRow*> rows;
    for (const CompareRow& r : c.rows)
      if (r.verdict == kind) rows.push_back(&r);
    if (!rows.empty())
      md += fmt::format("## {}\n\n{}\n", kind == Change::kRegression ? "Regressions" : "Improvements", table(rows));
  }
  if (!c.new_failed_runs.empty()) {
    md += "## Failed runs in NEW\n\n";
    for (const std::string& f : c.new_failed_runs) md += fmt::format("- {}\n", Md(f));
    md += "\n";
  }
  std::vector<const CompareRow*> all;
  for (const CompareRow& r : c.rows) all.push_back(&r);
  md += "## Every measure\n\n" + table(all);
  if (!c.skipped.empty()) {
    md += "\n## Not compared (--allow-suite-change)\n\n";
    for (const std::string& s : c.skipped) md += fmt::format("- {}\n", Md(s));
  }
  return md;
}

std::string CompareHtml(const Comparison& c) {
  std::string h =
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>gaitgen robustness compare</title>\n<style>"
      "body{font-family:sans-serif;margin:2em;max-width:1200px}table{border-collapse:collapse;margin:1em 0}"
      "td,th{border:1px solid #bbb;padding:3px 8px;font-size:90%}th{background:#eee}"
      ".regression{color:#fff;background:#b22}.improvement{color:#fff;background:#2a7a2a}.untested{color:#555}"
      ".pass{color:#2a7a2a}.fail{color:#b22}</style></head><body>\n";
  h += fmt::format("<h1>Robustness compare: suite <code>{}</code></h1>\n<p>OLD {} (commit {}) → NEW {} (commit {}).</p>\n",
                   Html(c.suite), Html(c.old_source), Html(c.old_commit), Html(c.new_source), Html(c.new_commit));
  if (!c.part.empty()) h += fmt::format("<p>A part of the suite: {}.</p>\n", Html(c.part));
  h += fmt::format("<p>Thresholds ({}): {}.</p>\n", Html(c.thresholds_from), Html(ThresholdText(c.thresholds)));
  h += fmt::format(
      "<p id=\"verdict\" class=\"{}\"><b>{}: {} regression(s), {} improvement(s), {} measures compared ({} of them not "
      "tested); {} failed run(s) in NEW.</b></p>\n",
      c.Passed() ? "pass" : "fail", c.Passed() ? "PASS" : "FAIL", c.Count(Change::kRegression), c.Count(Change::kImprovement),
      c.rows.size(), c.Count(Change::kUntested), c.new_failed_runs.size());
  h += "<table "
       "id=\"compare\"><tr><th>Scenario</th><th>Row</th><th>Measure</th><th>OLD</th><th>NEW</th><th>Change</th><th>Effect</th>"
       "<th>p</th><th>Test</th><th>Verdict</th></tr>\n";
  for (const CompareRow& r : c.rows) {
    const char* css = r.verdict == Change::kRegression    ? "regression"
                      : r.verdict == Change::kImprovement ? "improvement"
                      : r.verdict == Change::kUntested    ? "untested"
                                                          : "";
    h += fmt::format(
        "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>"
        "<td class=\"{}\" title=\"{}\">{}</td></tr>\n",
        Html(r.scenario), Html(r.row), Html(r.measure), Html(r.old_value), Html(r.new_value),
        Html(r.change.empty() ? "—" : r.change), Html(r.effect.empty() ? "—" : r.effect),
        r.verdict == Change::kUntested ? "—" : PValue(r.p), Html(r.test), css, Html(r.note), Html(VerdictName(r.verdict)));
  }
  h += "</table>\n";
  if (!c.new_failed_runs.empty()) {
    h += "<h2>Failed runs in NEW</h2><ul>\n";
    for (const std::string& f : c.new_failed_runs) h += "<li>" + Html(f) + "</li>\n";
    h += "</ul>\n";
  }
  if (!c.skipped.empty()) {
    h += "<h2>Not compared (--allow-suite-change)</h2><ul>\n";
    for (const std::string& s : c.skipped) h += "<li>" + Html(s) + "</li>\n";
    h += "</ul>\n";
  }
  return h + "</body></html>\n";
}

}  // namespace gaitgen::robustness
