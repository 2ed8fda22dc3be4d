#include "gaitgen/robustness/history.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include "gaitgen/io/files.hpp"
#include "gaitgen/robustness/results_schema.hpp"
#include "gaitgen/robustness/statistics.hpp"
#include "results_fields.hpp"

namespace gaitgen::robustness {

namespace {

using stats::Median;

namespace fs = std::filesystem;

[[noreturn]] void Bad(const std::string& label, const std::string& field, const std::string& expected) {
  throw std::invalid_argument(fmt::format("{}: {}: expected {}", label, field, expected));
}

const io::Json& Field(const io::Json& j, const char* key, const std::string& label, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) Bad(label, where + key, "a field '" + std::string(key) + "'");
  return j[key];
}

std::string Text(const io::Json& j, const char* key, const std::string& label, const std::string& where) {
  const io::Json& v = Field(j, key, label, where);
  if (!v.is_string()) Bad(label, where + key, "a string");
  return v.get<std::string>();
}

bool Flag(const io::Json& j, const char* key, const std::string& label, const std::string& where) {
  const io::Json& v = Field(j, key, label, where);
  if (!v.is_boolean()) Bad(label, where + key, "true or false");
  return v.get<bool>();
}

// The controller's name before 2026-12-24 for what is now called "plain" (PresetRenameHint); a
// results document of that time names it as a preset, a variant and in scenario names.
constexpr std::string_view kRetiredName = "default";
constexpr std::string_view kItsName = "plain";

// The controller a scenario's runs used (ScenarioTrend::controller) and its name as this version
// names it: a variant "default" is "plain", scenario "G.default" is "G.plain"; a row of preset
// "default" named "...-default" (the goal rows) is "...-plain".
void ReadController(const io::Json& scenario, ScenarioTrend& s, const std::string& label, const std::string& where) {
  std::string controller;
  bool variant = false;
  if (scenario.contains("variant") && !scenario["variant"].is_null()) {
    controller = Text(Field(scenario, "variant", label, where), "name", label, where + "variant.");
    variant = true;
  } else if (scenario.contains("preset") && !scenario["preset"].is_null()) {
    controller = Text(scenario, "preset", label, where);
  }
  if (controller != kRetiredName) {
    s.controller = controller;
    return;
  }
  s.controller = kItsName;
  const std::string old_suffix = std::string(variant ? "." : "-") + std::string(kRetiredName);
  if (s.name.size() > old_suffix.size() && s.name.ends_with(old_suffix))
    s.name = s.name.substr(0, s.name.size() - kRetiredName.size()) + std::string(kItsName);
}

std::string Escape(std::string_view s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string Fraction(int k, int n) { return n > 0 ? fmt::format("{}/{} ({:.0f}%)", k, n, 100.0 * k / n) : "—"; }

std::string Number(double v) { return std::isfinite(v) ? fmt::format("{:.3g}", v) : "—"; }

/// The series of one scenario over the nights: converged fraction, then one per event.
struct Series {
  std::string name;
  std::vector<double> values;  // per night; NaN where the night lacks it
};

/// An inline SVG line plot of fractions in [0, 1] over the nights.
std::string FractionPlot(const std::vector<Series>& series, std::size_t nights) {
  constexpr double kW = 560, kH = 170, kLeft = 40, kRight = 150, kTop = 12, kBottom = 24;
  static constexpr const char* kColours[] = {"#2c3e50", "#c0392b", "#27ae60", "#8e44ad", "#d35400", "#16a085"};
  const double span = nights > 1 ? static_cast<double>(nights - 1) : 1.0;
  auto x = [&](std::size_t k) { return kLeft + (kW - kLeft - kRight) * static_cast<double>(k) / span; };
  auto y = [&](double v) { return kTop + (kH - kTop - kBottom) * (1.0 - v); };
  std::string svg = fmt::format(
      "<svg class=\"trend\" xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} {1}\" "
      "role=\"img\"><rect x=\"0\" y=\"0\" width=\"{0}\" height=\"{1}\" fill=\"#fff\" stroke=\"#ccc\"/>",
      kW, kH);
  for (double v : {0.0, 0.5, 1.0})
    svg += fmt::format(
        "<line x1=\"{0}\" x2=\"{1}\" y1=\"{2:.1f}\" y2=\"{2:.1f}\" stroke=\"#eee\"/><text x=\"4\" y=\"{3:.1f}\" "
        "font-size=\"10\">{4:.0f}%</text>",
        kLeft, kW - kRight, y(v), y(v) + 3, 100 * v);
  for (std::size_t s = 0; s < series.size(); ++s) {
    const char* colour = kColours[s % std::size(kColours)];
    std::string path;
    for (std::size_t k = 0; k < series[s].values.size(); ++k) {
      const double v = series[s].values[k];
      if (!std::isfinite(v)) continue;
      path += fmt::format("{}{:.1f},{:.1f} ", path.empty() ? "M" : "L", x(k), y(v));
      svg += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"2.5\" fill=\"{}\"/>", x(k), y(v), colour);
    }
    if (!path.empty()) svg += fmt::format("<path d=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"1.5\"/>", path, colour);
    svg += fmt::format("<text x=\"{}\" y=\"{:.1f}\" font-size=\"10\" fill=\"{}\">{}</text>", kW - kRight + 8,
                       kTop + 12.0 * static_cast<double>(s + 1), colour, Escape(series[s].name));
  }
  return svg + "</svg>";
}

}  // namespace

NightTrend SummarizeNight(const io::Json& results, const std::string& label) {
  NightTrend night;
  night.label = label;
  // Every field read below is checked here; the rest of the document is not needed.
  if (Text(results, "format", label, "") != kResultsFormat) Bad(label, "format", fmt::format("\"{}\"", kResultsFormat));
  night.commit = Text(results, "commit", label, "");
  night.version = Text(results, "version", label, "");
  const io::Json& suite = Field(results, "suite", label, "");
  night.suite = Text(suite, "name", label, "suite.");
  if (suite.contains("only")) {
    const io::Json& only = suite["only"];
    if (!only.is_array() || only.empty()) Bad(label, "suite.only", "a non-empty array of patterns");
    for (std::size_t i = 0; i < only.size(); ++i)
      if (!only[i].is_string()) Bad(label, fmt::format("suite.only[{}]", i), "a pattern (a string)");
    night.part = fields::OnlyFlags(suite);
  }
  const io::Json& scenarios = Field(suite, "scenarios", label, "suite.");
  if (!scenarios.is_array()) Bad(label, "suite.scenarios", "an array");
  std::map<std::string, std::size_t> index;
  std::vector<std::vector<std::vector<double>>> periods;  // scenario, event, runs
  std::vector<std::string> names;                         // as the document names them (its runs do too)
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    const std::string where = fmt::format("suite.scenarios[{}].", i);
    ScenarioTrend s;
    s.name = Text(scenarios[i], "name", label, where);
    names.push_back(s.name);
    ReadController(scenarios[i], s, label, where);
    const io::Json& events = Field(scenarios[i], "events", label, where);
    if (!events.is_array()) Bad(label, where + "events", "an array");
    for (std::size_t k = 0; k < events.size(); ++k)
      s.events.push_back(EventTrend{Text(events[k], "label", label, fmt::format("{}events[{}].", where, k))});
    index[names.back()] = night.scenarios.size();
    periods.emplace_back(s.events.size());
    night.scenarios.push_back(std::move(s));
  }
  const io::Json& runs = Field(results, "runs", label, "");
  if (!runs.is_array()) Bad(label, "runs", "an array");
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const std::string where = fmt::format("runs[{}].", r);
    const std::string name = Text(runs[r], "scenario", label, where);
    const auto it = index.find(name);
    if (it == index.end()) Bad(label, where + "scenario", fmt::format("a scenario of the suite, not '{}'", name));
    ScenarioTrend& s = night.scenarios[it->second];
    ++s.runs;
    s.converged += Flag(runs[r], "converged_initially", label, where) ? 1 : 0;
    const io::Json& events = Field(runs[r], "events", label, where);
    if (!events.is_array()) Bad(label, where + "events", "an array");
    for (std::size_t k = 0; k < s.events.size() && k < events.size(); ++k) {
      const std::string ew = fmt::format("{}events[{}].", where, k);
      EventTrend& e = s.events[k];
      ++e.runs;
      if (!Flag(events[k], "reached", label, ew)) continue;
      ++e.reached;
      if (!Flag(events[k], "reconverged", label, ew)) continue;
      ++e.reconverged;
      const io::Json& p = Field(events[k], "reconvergence_periods", label, ew);
      if (p.is_number()) periods[it->second][k].push_back(p.get<double>());
    }
  }
  for (std::size_t i = 0; i < night.scenarios.size(); ++i)
    for (std::size_t k = 0; k < night.scenarios[i].events.size(); ++k)
      night.scenarios[i].events[k].median_periods = Median(periods[i][k]);
  return night;
}

std::vector<NightTrend> LoadHistory(const std::vector<fs::path>& dirs) {
  std::vector<NightTrend> nights;
  for (const fs::path& dir : dirs) {
    const fs::path file = dir / "results.json";
    std::error_code ec;
    if (!fs::is_regular_file(file, ec))
      throw std::invalid_argument(
          fmt::format("history: '{}' has no results.json (expected a folder written by gaitgen robustness)", dir.string()));
    std::ifstream in(file, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    io::Json j = io::Json::parse(text.str(), nullptr, /*allow_exceptions=*/false);
    if (j.is_discarded()) throw std::invalid_argument(fmt::format("history: {}: not valid JSON", file.string()));
    const std::string label = dir.filename().empty() ? dir.parent_path().filename().string() : dir.filename().string();
    nights.push_back(SummarizeNight(j, label.empty() ? dir.string() : label));
  }
  return nights;
}

std::string HistoryHtml(const std::vector<NightTrend>& nights) {
  // Scenarios and events in order of first appearance; a night without one leaves its cells empty.
  std::vector<std::string> names;
  std::map<std::string, std::vector<std::string>> events;
  for (const NightTrend& n : nights)
    for (const ScenarioTrend& s : n.scenarios) {
      if (!events.contains(s.name)) names.push_back(s.name);
      auto& labels = events[s.name];
      for (const EventTrend& e : s.events)
        if (std::find(labels.begin(), labels.end(), e.label) == labels.end()) labels.push_back(e.label);
    }
  std::string head = "<tr><th></th>";
  for (const NightTrend& n : nights)
    head += fmt::format("<th>{}<br>{}<br>{} {}{}</th>", Escape(n.label), Escape(n.commit), Escape(n.suite), Escape(n.version),
                        n.part.empty() ? std::string() : "<br>part: " + Escape(n.part));
  head += "</tr>";

  std::string body;
  for (const std::string& name : names) {
    std::vector<Series> series{{"converged", {}}};
    std::string converged = "<tr><th>converged</th>";
    std::string controller = "<tr><th>controller</th>";
    std::string last_controller;  // of the last night that ran the scenario
    std::vector<std::string> fraction_rows, median_rows;
    for (const std::string& label : events[name]) {
      series.push_back({label, {}});
      fraction_rows.push_back(fmt::format("<tr><th>{}: re-converged</th>", Escape(label)));
      median_rows.push_back(fmt::format("<tr><th>{}: median periods</th>", Escape(label)));
    }
    for (const NightTrend& n : nights) {
      const auto s = std::find_if(n.scenarios.begin(), n.scenarios.end(), [&](const ScenarioTrend& x) { return x.name == name; });
      const bool has = s != n.scenarios.end();
      // A part of the suite that did not run this scenario says so; a whole suite without it
      // (a scenario added or renamed since) leaves the cells empty.
      const std::string absent = n.part.empty() ? std::string() : std::string("<span class=\"absent\">not in this part</span>");
      converged += "<td>" + (has ? Fraction(s->converged, s->runs) : absent) + "</td>";
      if (!has) {
        controller += "<td>" + absent + "</td>";
      } else if (!last_controller.empty() && s->controller != last_controller) {
        controller += fmt::format("<td class=\"changed\">{} (was {})</td>", Escape(s->controller), Escape(last_controller));
      } else {
        controller += "<td>" + Escape(s->controller) + "</td>";
      }
      if (has) last_controller = s->controller;
      series[0].values.push_back(has && s->runs > 0 ? static_cast<double>(s->converged) / s->runs : std::nan(""));
      for (std::size_t k = 0; k < events[name].size(); ++k) {
        const EventTrend* e = nullptr;
        if (has)
          for (const EventTrend& x : s->events)
            if (x.label == events[name][k]) e = &x;
        fraction_rows[k] += "<td>" + (e ? Fraction(e->reconverged, e->reached) : has ? std::string() : absent) + "</td>";
        median_rows[k] += "<td>" + (e ? Number(e->median_periods) : has ? std::string() : absent) + "</td>";
        series[k + 1].values.push_back(e && e->reached > 0 ? static_cast<double>(e->reconverged) / e->reached : std::nan(""));
      }
    }
    std::string rows = controller + "</tr>" + converged + "</tr>";
    for (std::size_t k = 0; k < fraction_rows.size(); ++k) rows += fraction_rows[k] + "</tr>" + median_rows[k] + "</tr>";
    body += fmt::format("<section class=\"scenario\"><h2>{}</h2>{}<table>{}{}</table></section>", Escape(name),
                        FractionPlot(series, nights.size()), head, rows);
  }
  return fmt::format(
      "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>gaitgen robustness history</title><style>"
      "body{{font-family:sans-serif;margin:1.5em;color:#222}}table{{border-collapse:collapse;font-size:12px}}"
      "td,th{{border:1px solid #ccc;padding:3px 6px;text-align:right;vertical-align:top}}section{{margin-bottom:2em}}"
      ".absent{{color:#888;font-style:italic}}.changed{{background:#fde8c8;font-weight:bold}}"
      "</style></head><body><h1>gaitgen robustness history</h1><p id=\"about\">{} nights, {} scenarios, in the order given. "
      "Converged: runs that reached the gait before the first event, of all runs. Re-converged: runs that re-converged "
      "after the event, of those that reached it; median periods: the median re-convergence time in gait periods of "
      "those that re-converged (the columns of summary.md). A night that ran a part of the suite (--only) names it in its "
      "column's head, and its cells of the scenarios outside the part read \"not in this part\". Controller: the preset or "
      "variant the scenario's runs used, highlighted where it differs from the night before (the figures on either side "
      "are of different controllers); documents written before 2026-12-24 call the plain preset \"default\", which "
      "this page reads as \"plain\", in scenario names too.</p>{}</body></html>\n",
      nights.size(), names.size(), body);
}

void WriteHistory(const std::vector<NightTrend>& nights, const fs::path& out) {
  fs::create_directories(out);
  io::WriteFileAtomically(out / "index.html", HistoryHtml(nights), io::Links::kRefuse);
}

}  // namespace gaitgen::robustness
