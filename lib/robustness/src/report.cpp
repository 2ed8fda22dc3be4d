#include "gaitgen/robustness/report.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <thread>
#include <vector>

#include "gaitgen/io/files.hpp"
#include "gaitgen/robustness/checks.hpp"
#include "gaitgen/robustness/replay.hpp"
#include "gaitgen/robustness/statistics.hpp"
#include "html_escape.hpp"

namespace gaitgen::robustness {

namespace fs = std::filesystem;

namespace {

using stats::Median;

double Num(const io::Json& j) { return j.is_number() ? j.get<double>() : std::nan(""); }

std::string Fmt(double v, int digits = 3) {
  if (!std::isfinite(v)) return "—";
  return fmt::format("{:.{}g}", v, digits);
}

/// A median of gait cycles lost: "—" without runs, "no figure" when most runs have none (+∞).
std::string CyclesText(double median) { return std::isinf(median) && median > 0 ? "no figure" : Fmt(median); }

/// Violations per gait cycle pooled over runs; NaN without a whole cycle.
double PerCycle(long violations, long cycles) {
  return cycles > 0 ? static_cast<double>(violations) / static_cast<double>(cycles) : std::nan("");
}

std::string Percent(int k, int n) { return n > 0 ? fmt::format("{}/{} ({:.0f}%)", k, n, 100.0 * k / n) : "0/0"; }

struct EventStats {
  std::string label;
  double at = 0;
  int reached = 0, reconverged = 0, within = 0, runs = 0;
  std::vector<double> periods, times, seconds;
  // ICR violations and gait cycles pooled over the reached runs: recovery (event → re-convergence)
  // and after re-convergence (→ end of the window).
  long icr_recovery = 0, cycles_recovery = 0, icr_reconverged = 0, cycles_reconverged = 0;
  std::vector<double> distance_before, distance_after;                                  // world runs, m
  std::vector<double> speed_before, speed_after, distance_lost, distance_lost_percent;  // world runs
  std::vector<double> cycles_lost;  // world runs: gait cycles lost against the event's target walk
  // Errors of the last convergence check of each reached run's window (frequency |aT - 1|, timing rad).
  std::vector<double> frequency_after, timing_after;
  int falls = 0;
  double max_periods = 0;
  // Leg loss (world events with a speed target; run.hpp): speed kept after the target's cycles,
  // during them, stability margin over the window, and the delay until the load mask changed.
  bool speed_target = false;
  int speed_cycles = 5;
  std::vector<double> speed_fraction, transition_fraction, margin_min, margin_positive, margin_positive_before, delay;
};

struct ScenarioStats {
  std::string name, description, cpg, gait, mode, time_unit, adapt = "off";
  /// Scenarios made from `variants:`: the controller variant and the suite scenario (group).
  std::string variant, group;
  double cpg_time_per_second = 1;
  int runs = 0, ok = 0, diverged = 0, failed = 0, converged = 0;
  std::vector<double> conv_times, conv_periods, conv_seconds;
  // ICR violations and gait cycles pooled over the runs: learning transient, converged gait.
  long icr_transient = 0, cycles_transient = 0, icr_converged = 0, cycles_converged = 0;
  std::vector<EventStats> events;
  std::vector<std::string> failures;
};

/// A scenario's figures before any run is added: its description from the results' suite.
ScenarioStats NewScenarioStats(const io::Json& sc) {
  ScenarioStats s;
  s.name = sc["name"];
  s.description = sc["description"];
  s.cpg = sc["cpg"];
  s.gait = sc["gait"];
  s.mode = sc["mode"];
  s.time_unit = sc["time_unit"];
  s.cpg_time_per_second = sc["cpg_time_per_second"];
  if (sc.contains("adapt")) s.adapt = sc["adapt"];
  if (sc.contains("variant") && sc["variant"].is_object()) {
    s.variant = sc["variant"]["name"];
    s.group = sc["variant"]["group"];
  }
  for (const io::Json& e : sc["events"]) {
    EventStats es;
    if (e.contains("speed_target")) {
      es.speed_target = true;
      es.speed_cycles = e["speed_target"]["cycles"];
    }
    es.label = e["label"];
    es.at = e["at"];
    es.max_periods = sc["thresholds"]["max_reconvergence_periods"];
    s.events.push_back(es);
  }
  return s;
}

/// Adds event `e` of one run to its figures `es`.
void AddEventRun(const io::Json& e, EventStats& es) {
  ++es.runs;
  if (!e["reached"].get<bool>()) return;
  ++es.reached;
  es.icr_recovery += e["icr_recovery"]["total"].get<long>();
  es.cycles_recovery += e["icr_recovery"]["cycles"].get<long>();
  es.icr_reconverged += e["icr_reconverged"]["total"].get<long>();
  es.cycles_reconverged += e["icr_reconverged"]["cycles"].get<long>();
  if (e["distance_before_m"].is_number()) es.distance_before.push_back(Num(e["distance_before_m"]));
  if (e["distance_after_m"].is_number()) es.distance_after.push_back(Num(e["distance_after_m"]));
  if (e["speed_before_mps"].is_number()) es.speed_before.push_back(Num(e["speed_before_mps"]));
  if (e["speed_after_mps"].is_number()) es.speed_after.push_back(Num(e["speed_after_mps"]));
  if (e["distance_lost_m"].is_number()) es.distance_lost.push_back(Num(e["distance_lost_m"]));
  if (e["distance_lost_percent"].is_number()) es.distance_lost_percent.push_back(Num(e["distance_lost_percent"]));
  es.falls += e["fell_after"].get<bool>() ? 1 : 0;
  auto keep = [&](const char* key, std::vector<double>& v) {
    if (e.contains(key) && e[key].is_number()) v.push_back(Num(e[key]));
  };
  keep("speed_fraction", es.speed_fraction);
  // A run without a figure (its target walk did not walk) counts as an unbounded loss, as in the
  // check (checks.cpp) and the comparison.
  if (e.contains("cycles_lost"))
    es.cycles_lost.push_back(e["cycles_lost"].is_number() ? Num(e["cycles_lost"]) : std::numeric_limits<double>::infinity());
  keep("transition_speed_fraction", es.transition_fraction);
  keep("margin_min_after_m", es.margin_min);
  keep("margin_positive_after", es.margin_positive);
  keep("margin_positive_before", es.margin_positive_before);
  keep("load_change_delay_s", es.delay);
  if (e.contains("frequency_error_after") && e["frequency_error_after"].is_number())
    es.frequency_after.push_back(Num(e["frequency_error_after"]));
  if (e.contains("timing_error_after") && e["timing_error_after"].is_number())
    es.timing_after.push_back(Num(e["timing_error_after"]));
  if (e["reconverged"].get<bool>()) {
    ++es.reconverged;
    const double p = Num(e["reconvergence_periods"]);
    es.periods.push_back(p);
    es.times.push_back(Num(e["reconvergence_time"]));
    es.seconds.push_back(Num(e["reconvergence_s"]));
    if (p <= es.max_periods) ++es.within;
  }
}

/// Adds run `r` of the scenario to its figures `s`.
void AddRun(const io::Json& r, ScenarioStats& s) {
  ++s.runs;
  const std::string status = r["status"];
  if (status == "ok") ++s.ok;
  if (status == "diverged") ++s.diverged;
  if (status == "failed") {
    ++s.failed;
    s.failures.push_back(fmt::format("seed {}: {}", r["seed"].dump(), r["reason"].get<std::string>()));
  }
  if (status == "diverged")
    s.failures.push_back(fmt::format("seed {}: diverged — {}", r["seed"].dump(), r["reason"].get<std::string>()));
  if (r["converged_initially"].get<bool>()) {
    ++s.converged;
    s.conv_times.push_back(Num(r["initial_convergence_time"]));
    s.conv_periods.push_back(Num(r["initial_convergence_periods"]));
    s.conv_seconds.push_back(Num(r["initial_convergence_s"]));
  }
  if (r.contains("icr_transient")) {
    s.icr_transient += r["icr_transient"]["total"].get<long>();
    s.cycles_transient += r["icr_transient"]["cycles"].get<long>();
    s.icr_converged += r["icr_converged"]["total"].get<long>();
    s.cycles_converged += r["icr_converged"]["cycles"].get<long>();
  }
  for (std::size_t k = 0; k < s.events.size() && k < r["events"].size(); ++k) AddEventRun(r["events"][k], s.events[k]);
}

std::vector<ScenarioStats> Aggregate(const io::Json& results) {
  std::vector<ScenarioStats> out;
  std::map<std::string, std::size_t> by_name;
  for (const io::Json& sc : results["suite"]["scenarios"]) {
    ScenarioStats s = NewScenarioStats(sc);
    by_name[s.name] = out.size();
    out.push_back(std::move(s));
  }
  for (const io::Json& r : results["runs"]) {
    auto it = by_name.find(r["scenario"].get<std::string>());
    if (it != by_name.end()) AddRun(r, out[it->second]);
  }
  // Verdicts are not computed here: checks.cpp evaluates every check once (EvaluateChecks).
  return out;
}

/// A copy of a results document with every string passed through Md, so that every name, label
/// and reason that reaches summary.md is escaped, whichever table shows it.
io::Json MarkdownSafe(const io::Json& j) {
  if (j.is_string()) return Md(j.get<std::string>());
  if (j.is_array()) {
    io::Json a = io::Json::array();
    for (const io::Json& v : j) a.push_back(MarkdownSafe(v));
    return a;
  }
  if (j.is_object()) {
    io::Json o = io::Json::object();
    for (const auto& [k, v] : j.items()) o[k] = MarkdownSafe(v);
    return o;
  }
  return j;
}

/// A verdict cell: the outcome's name and its CSS class.
struct VerdictCell {
  std::string text, css;
};

std::string Css(Outcome o) {
  switch (o) {
    case Outcome::kPass: return "pass";
    case Outcome::kXfail: return "xfail";
    case Outcome::kPending: return "pending";
    case Outcome::kFail:
    case Outcome::kXpass: return "fail";
  }
  return "fail";
}

/// One check's cell ("—" when the evaluation has no such check).
VerdictCell CheckCell(const Evaluation& ev, const std::string& scenario, const std::string& check) {
  const Check* c = ev.Find(scenario, check);
  if (!c) return {"—", ""};
  return {std::string(OutcomeName(c->outcome)), Css(c->outcome)};
}

/// The convergence table's cell: the convergence check, and the run checks when they do not pass.
VerdictCell ScenarioCell(const Evaluation& ev, const std::string& scenario) {
  VerdictCell cell = CheckCell(ev, scenario, std::string(kConvergenceCheck));
  for (std::string_view run_check : {kRunsCompletedCheck, kDivergenceCheck}) {
    const Check* c = ev.Find(scenario, std::string(run_check));
    if (!c || c->outcome == Outcome::kPass) continue;
    cell.text += fmt::format("; {} {}", run_check, OutcomeName(c->outcome));
    if (Fails(c->outcome)) cell.css = "fail";
  }
  return cell;
}

/// Convergence fraction by CPG × gait over the controller-only runs (how often a random start
/// reaches the gait before the first event).
std::map<std::pair<std::string, std::string>, std::pair<int, int>> ReachTable(const std::vector<ScenarioStats>& st) {
  std::map<std::pair<std::string, std::string>, std::pair<int, int>> t;
  for (const ScenarioStats& s : st) {
    if (s.mode != "controller") continue;  // world runs learn standing first: not a random start
    auto& c = t[{s.cpg, s.gait}];
    c.first += s.converged;
    c.second += s.runs;
  }
  return t;
}

std::string Header(const io::Json& results) {
  int ok = 0, diverged = 0, failed = 0;
  for (const io::Json& r : results["runs"]) {
    const std::string s = r["status"];
    ok += s == "ok" ? 1 : 0;
    diverged += s == "diverged" ? 1 : 0;
    failed += s == "failed" ? 1 : 0;
  }
  std::string shards;
  for (const io::Json& s : results["execution"]["shards"])
    shards += fmt::format("{}{}/{}", shards.empty() ? "" : ", ", s["index"].get<int>(), s["count"].get<int>());
  std::string part;
  if (const io::Json& suite = results["suite"]; suite.contains("only") && suite["only"].is_array()) {
    std::vector<std::string> patterns;
    for (const io::Json& p : suite["only"])
      if (p.is_string()) patterns.push_back(p.get<std::string>());
    part = fmt::format(" Part of the suite: the scenarios matching {} (--only).", fmt::join(patterns, ", "));
  }
  return fmt::format("{} of {} runs (shards {}): {} ok, {} diverged, {} failed.{} gaitgen {} ({}). {}", results["runs"].size(),
                     results["total_runs"].get<int>(), shards, ok, diverged, failed, part, results["version"].get<std::string>(),
                     results["commit"].get<std::string>(), WallTimeText(results));
}

constexpr const char* kTimeNote =
    "Times: controller-only runs count CPG time units (one controller step = dt of them); seconds = CPG time / "
    "cpg_time_per_second of the scenario. World runs count seconds of walking. Periods are CPG periods T measured "
    "from the CPG signal after re-convergence. \"never\" = not back within tolerance before the next event or the "
    "end of the run. World runs: the controller is feed-forward (it does not sense the body), so a world event "
    "shows in the distance, ICR violations and falls rather than in re-convergence, which there measures only the "
    "detector's latency of about one cycle, unless the event perturbs the CPG. ICR violations are counts per gait "
    "cycle (one measured CPG period), pooled over the runs: violations / cycles of the stretch. World runs count real "
    "foot contacts from the first step of walking; controller-only runs count virtual feet (each of the controller's "
    "lift-off triggers starts a swing of Δφ/2π of 1/a; an overlap longer than 5% of the period counts once per pair "
    "and cycle; order is judged at each cycle end). Stretches: learning transient (start → first convergence), "
    "recovery (event → re-convergence, or its whole window if never) and after re-convergence (→ the next event or "
    "the end). Distance lost = the paired control run's distance over the event's window (same seed and learned "
    "start, no events) minus the run's. Cycles lost = the event's target walk's distance over the window minus the "
    "run's, in the target walk's gait cycles; the target walk learned the setting in force after the event (set, "
    "scale, switch_cpg, gait of events 1..N) before walking, so a new gait's own pace is not counted as lost; it is "
    "the paired control while the setting is the run's own. \"no figure\": most runs' target walks did not walk "
    "(fell, or under 2 cm per cycle) or the event came at or after a leg's loss.";

std::string ReadAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

/// A gnuplot string literal holding `s` as text. Single-quoted gnuplot strings are not subject to
/// backquote command substitution or macro expansion; inside them only a single quote needs
/// care (written twice) and a line break would end the command, so control characters become
/// spaces. Nothing in the value can then run a gnuplot command (`system`, `!`, backquotes).
std::string GnuplotString(const std::string& s) {
  std::string o = "'";
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) o += ' ';
    else if (c == '\'') o += "''";
    else o += c;
  }
  return o + "'";
}

/// Runs `gnuplot SCRIPT` in folder `dir` with an argument vector (no shell), its standard output
/// and error going to `log`; returns its exit status (127 when it cannot be started, 128 + the
/// signal when killed).
int RunGnuplot(const fs::path& dir, const std::string& script, const std::string& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addchdir_np(&actions, dir.c_str());
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::string program = "gnuplot";
  std::vector<char*> argv = {program.data(), const_cast<char*>(script.c_str()), nullptr};
  pid_t pid = -1;
  const int err = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (err != 0) return 127;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return 127;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + WTERMSIG(status);
}

/// The plots of a report: each Plot() writes a gnuplot script and returns a placeholder; Render()
/// runs gnuplot on all of them (several at once) and puts the inline SVGs in their places.
/// gnuplot runs inside `dir` with relative file names only (the SVG beside its script, traces as
/// `../traces/NAME`), so no output path the user chose ever appears in a script.
struct Plotter {
  fs::path dir;
  int count = 0;
  std::vector<std::string> captions;

  static std::string Placeholder(int n) { return fmt::format("@@gaitgen-plot-{}@@", n); }

  std::string Plot(const std::string& body, const std::string& caption, int height) {
    ++count;
    const fs::path script = dir / fmt::format("plot-{}.gp", count);
    const fs::path svg = dir / fmt::format("plot-{}.svg", count);
    std::ofstream out(script);
    out << "set terminal svg size 900," << height << " font 'sans,10' background '#ffffff'\n"
        << "set encoding utf8\nset output " << GnuplotString(svg.filename().string()) << "\nset datafile separator ','\n"
        << "set grid\nset key outside right top\n"
        << body << "\nunset output\n";
    captions.push_back(caption);
    return Placeholder(count);
  }

  std::string Figure(int n, int rc) const {
    const fs::path script = dir / fmt::format("plot-{}.gp", n);
    const std::string text = rc == 0 ? ReadAll(dir / fmt::format("plot-{}.svg", n)) : "";
    const auto start = text.find("<svg");
    std::string figure = fmt::format("<figure class=\"plot\" id=\"plot-{}\">", n);
    if (rc != 0 || start == std::string::npos)
      figure += fmt::format("<p class=\"fail\">plot not made: gnuplot failed (exit {}): {}</p>", rc,
                            Html(ReadAll(script.string() + ".log")));
    else figure += text.substr(start);
    return figure + fmt::format("<figcaption>{}</figcaption></figure>\n", Html(captions[static_cast<std::size_t>(n - 1)]));
  }

  void Render(std::string& html) const {
    std::vector<int> rc(static_cast<std::size_t>(count), -1);
    std::atomic<int> next{0};
    auto worker = [&] {
      for (int n = next++; n < count; n = next++) {
        const std::string script = fmt::format("plot-{}.gp", n + 1);
        rc[static_cast<std::size_t>(n)] = RunGnuplot(dir, script, (dir / (script + ".log")).string());
      }
    };
    const unsigned threads = std::max(1u, std::min(4u, std::thread::hardware_concurrency()));
    std::vector<std::thread> pool;
    for (unsigned i = 0; i < threads; ++i) pool.emplace_back(worker);
    for (auto& t : pool) t.join();
    // Placeholders appear in order: one pass copies the text between them and the figures.
    std::string out;
    std::size_t pos = 0;
    for (int n = 1; n <= count; ++n) {
      const std::string key = Placeholder(n);
      const auto at = html.find(key, pos);
      if (at == std::string::npos) continue;
      out.append(html, pos, at - pos);
      out += Figure(n, rc[static_cast<std::size_t>(n - 1)]);
      pos = at + key.size();
    }
    out.append(html, pos, std::string::npos);
    html = std::move(out);
  }
};

std::string Quote(const fs::path& p) { return GnuplotString(p.string()); }

std::string LearningPlot(const fs::path& trace, double x0, double x1, const std::vector<double>& marks, const std::string& unit,
                         int every) {
  std::string s =
      fmt::format("set xrange [{}:{}]\nset multiplot layout 3,1\nset xlabel {}\n", x0, x1, GnuplotString("t (" + unit + ")"));
  for (double m : marks) s += fmt::format("set arrow from {0},graph 0 to {0},graph 1 nohead dt 2 lw 1.5 lc rgb '#cc0000'\n", m);
  s += fmt::format(
      "set ylabel 'frequency (1/time)'\nplot {0} every ::1 using 1:2 with lines lw 1.5 title 'a (learned)', "
      "'' every ::1 using 1:3 with lines dt 3 lw 1.5 title '1/T (measured)'\n",
      Quote(trace));
  s += fmt::format("set ylabel 'ε'\nset logscale y\nplot {0} every ::1 using 1:4 with lines lw 1.5 title 'ε'\nunset logscale y\n",
                   Quote(trace));
  s += fmt::format(
      "set ylabel 'φ_i (rad)'\nset yrange [0:6.3]\nplot for [i=5:10] {0} every {1}::1 using 1:i with points pt 7 ps 0.2 "
      "title sprintf('φ_%d', i-4)\nunset multiplot\n",
      Quote(trace), every);
  return s;
}

std::string GaitDiagram(const fs::path& trace, double b0, double b1, double a0, double a1,
                        const std::string& after_title = "end of the window") {
  std::string s =
      "set multiplot layout 1,2\nset yrange [0.5:6.5]\nset ytics 1\nset ylabel 'leg (paper number)'\nset xlabel 't (s)'\n";
  for (int pass = 0; pass < 2; ++pass) {
    s += fmt::format("set title {}\nset xrange [{}:{}]\n",
                     GnuplotString(pass == 0 ? std::string("before the event") : after_title), pass == 0 ? b0 : a0,
                     pass == 0 ? b1 : a1);
    s += fmt::format(
        "plot for [i=0:5] {0} every ::1 using 1:((int($17)/(2**i))%2 == 1 ? i+1 : 1/0) with points pt 5 ps 0.35 "
        "notitle\n",
        Quote(trace));
  }
  return s + "unset multiplot\n";
}

std::string PathPlot(const fs::path& trace) {
  return fmt::format(
      "set size ratio -1\nset xlabel 'x (m)'\nset ylabel 'y (m)'\nplot {0} every ::1 using 15:16 with lines lw 2 "
      "title 'body path'\n",
      Quote(trace));
}

/// Per event of the world runs, against the paired control runs (medians over the reached runs).
struct WorldEventRow {
  std::string scenario, label, reconverged, periods, seconds, icr_recovery, icr_after, speed, lost_m, lost_percent, cycles_lost,
      falls;
};

std::vector<WorldEventRow> WorldEventRows(const std::vector<ScenarioStats>& st) {
  std::vector<WorldEventRow> rows;
  for (const ScenarioStats& s : st) {
    if (s.mode != "world") continue;
    for (const EventStats& e : s.events)
      rows.push_back({s.name, e.label, Percent(e.reconverged, e.reached), Fmt(Median(e.periods)), Fmt(Median(e.seconds)),
                      Fmt(PerCycle(e.icr_recovery, e.cycles_recovery)), Fmt(PerCycle(e.icr_reconverged, e.cycles_reconverged)),
                      Fmt(Median(e.speed_before)) + " → " + Fmt(Median(e.speed_after)), Fmt(Median(e.distance_lost)),
                      Fmt(Median(e.distance_lost_percent)), CyclesText(Median(e.cycles_lost)), std::to_string(e.falls)});
  }
  return rows;
}

/// A Markdown table's header row and its separator, for the column names `columns`.
template <std::size_t N>
std::string MarkdownHeader(const char* const (&columns)[N]) {
  std::string md = "|";
  for (const char* c : columns) md += fmt::format(" {} |", c);
  md += "\n|";
  for (std::size_t k = 0; k < N; ++k) md += "---|";
  return md + "\n";
}

/// The `<th>` cells of an HTML table's header row for the column names `columns`.
template <std::size_t N>
std::string HtmlHeaderCells(const char* const (&columns)[N]) {
  std::string h;
  for (const char* c : columns) h += fmt::format("<th>{}</th>", Html(c));
  return h;
}

constexpr const char* kWorldEventColumns[] = {"Scenario",
                                              "Event",
                                              "Re-converged",
                                              "Median periods",
                                              "Median s",
                                              "ICR/cycle recovery",
                                              "ICR/cycle after",
                                              "Speed before → after (m/s)",
                                              "Distance lost vs control (m)",
                                              "Distance lost (%)",
                                              "Cycles lost vs target walk",
                                              "Falls"};

std::string WorldEventsMarkdown(const std::vector<ScenarioStats>& st) {
  const auto rows = WorldEventRows(st);
  if (rows.empty()) return "";
  std::string md = "\n## World events against the paired control run\n\n";
  md += MarkdownHeader(kWorldEventColumns);
  for (const WorldEventRow& r : rows)
    md +=
        fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", Md(r.scenario), Md(r.label), r.reconverged,
                    r.periods, r.seconds, r.icr_recovery, r.icr_after, r.speed, r.lost_m, r.lost_percent, r.cycles_lost, r.falls);
  return md;
}

std::string WorldEventsHtml(const std::vector<ScenarioStats>& st) {
  const auto rows = WorldEventRows(st);
  if (rows.empty()) return "";
  std::string h = "<h2>World events against the paired control run</h2>\n<table id=\"world-events\"><tr>";
  h += HtmlHeaderCells(kWorldEventColumns);
  h += "</tr>\n";
  for (const WorldEventRow& r : rows)
    h += fmt::format(
        "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>"
        "<td>{}</td><td>{}</td></tr>\n",
        Html(r.scenario), Html(r.label), r.reconverged, r.periods, r.seconds, r.icr_recovery, r.icr_after, r.speed, r.lost_m,
        r.lost_percent, r.cycles_lost, r.falls);
  return h + "</table>\n";
}

/// Leg loss: one row per world event with a speed target (README "the hexapod world").
struct LegLossRow {
  std::string scenario, label, adapt, kept, transition, margin_min, positive, delay, falls;
};

std::vector<LegLossRow> LegLossRows(const std::vector<ScenarioStats>& st) {
  std::vector<LegLossRow> rows;
  auto lowest = [](const std::vector<double>& v) {
    return v.empty() ? std::string("–") : Fmt(*std::min_element(v.begin(), v.end()));
  };
  auto percent = [](double f) { return std::isfinite(f) ? fmt::format("{:.0f}%", 100.0 * f) : std::string("–"); };
  for (const ScenarioStats& s : st)
    for (const EventStats& e : s.events) {
      if (!e.speed_target) continue;
      const double lo = e.speed_fraction.empty() ? std::numeric_limits<double>::quiet_NaN()
                                                 : *std::min_element(e.speed_fraction.begin(), e.speed_fraction.end());
      rows.push_back({s.name, e.label, s.adapt,
                      fmt::format("{} (lowest {}; {} of {} runs measured)", percent(Median(e.speed_fraction)), percent(lo),
                                  e.speed_fraction.size(), e.reached),
                      percent(Median(e.transition_fraction)), lowest(e.margin_min),
                      percent(Median(e.margin_positive_before)) + " → " + percent(Median(e.margin_positive)),
                      Fmt(Median(e.delay)), std::to_string(e.falls)});
    }
  return rows;
}

constexpr const char* kLegLossColumns[] = {"Scenario",
                                           "Event",
                                           "Adapt",
                                           "Speed kept, cycles K..2K (median)",
                                           "Speed in cycles 0..K",
                                           "Lowest stability margin after (m)",
                                           "Margin positive before → after",
                                           "Load mask changed after (s)",
                                           "Falls"};

std::string LegLossMarkdown(const std::vector<ScenarioStats>& st) {
  const auto rows = LegLossRows(st);
  if (rows.empty()) return "";
  std::string md =
      "\n## Leg loss against the paired control run\n\nSpeed kept: distance walked over gait cycles K..2K after the "
      "event over the control's in the same time (K = the target's cycles, 5). Stability margin: centre of mass to the "
      "edge of the support polygon, every physics step.\n\n";
  md += MarkdownHeader(kLegLossColumns);
  for (const LegLossRow& r : rows)
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", Md(r.scenario), Md(r.label), r.adapt, r.kept,
                      r.transition, r.margin_min, r.positive, r.delay, r.falls);
  return md;
}

std::string LegLossHtml(const std::vector<ScenarioStats>& st) {
  const auto rows = LegLossRows(st);
  if (rows.empty()) return "";
  std::string h = "<h2>Leg loss against the paired control run</h2>\n<table id=\"leg-loss\"><tr>";
  h += HtmlHeaderCells(kLegLossColumns);
  h += "</tr>\n";
  for (const LegLossRow& r : rows)
    h += fmt::format(
        "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
        Html(r.scenario), Html(r.label), Html(r.adapt), Html(r.kept), Html(r.transition), Html(r.margin_min), Html(r.positive),
        Html(r.delay), Html(r.falls));
  return h + "</table>\n";
}

/// One row of the side-by-side table: one check (the start or an event) of one variant of a
/// suite scenario, and its difference from the group's base variant.
struct SideBySideRow {
  std::string group, check, variant, result, median, worst, lost, cycles_lost, errors, difference;
  VerdictCell verdict;
};

/// The measured figures of one row, kept as numbers for the differences.
struct SideFigures {
  double fraction = std::nan(""), median = std::nan(""), worst = std::nan(""), lost = std::nan(""), cycles_lost = std::nan("");
};

std::string Signed(double v, const char* unit, int digits = 3) {
  if (!std::isfinite(v)) return "";
  return fmt::format("{}{}{}", v > 0 ? "+" : (v < 0 ? "−" : "±"), Fmt(std::abs(v), digits), unit);
}

/// "+40 pp; −3.1 T median; +2 T worst; +0.2 m lost" against the base row.
std::string Difference(const SideFigures& v, const SideFigures& base) {
  std::string d;
  auto add = [&](double a, double b, const char* unit, double scale) {
    if (!std::isfinite(a) || !std::isfinite(b)) return;
    const std::string part = Signed((a - b) * scale, unit);
    if (!part.empty()) d += (d.empty() ? "" : "; ") + part;
  };
  add(v.fraction, base.fraction, " pp", 100.0);
  add(v.median, base.median, " T median", 1.0);
  add(v.worst, base.worst, " T worst", 1.0);
  add(v.lost, base.lost, " m lost", 1.0);
  add(v.cycles_lost, base.cycles_lost, " cycles lost", 1.0);
  return d.empty() ? "—" : d;
}

double Max(const std::vector<double>& v) { return v.empty() ? std::nan("") : *std::max_element(v.begin(), v.end()); }

/// The scenarios made from `variants:`, side by side: per suite scenario and check (the start,
/// then each event), one row per variant with what it measured and its difference from the
/// group's base variant (the default preset's, `robust`, when the group has it, else the first listed). Verdicts are
/// the evaluation's (checks.cpp).
std::vector<SideBySideRow> SideBySideRows(const std::vector<ScenarioStats>& st, const Evaluation& ev) {
  std::vector<std::string> groups;
  for (const ScenarioStats& s : st)
    if (!s.variant.empty() && std::find(groups.begin(), groups.end(), s.group) == groups.end()) groups.push_back(s.group);
  std::vector<SideBySideRow> rows;
  for (const std::string& g : groups) {
    std::vector<const ScenarioStats*> members;
    for (const ScenarioStats& s : st)
      if (!s.variant.empty() && s.group == g) members.push_back(&s);
    const ScenarioStats* base = members.front();
    for (const ScenarioStats* m : members)
      if (m->variant == PresetName(kDefaultPreset)) base = m;
    const std::size_t events = base->events.size();
    for (std::size_t k = 0; k <= events; ++k) {  // k = 0: from the start; k > 0: event k
      auto figures = [&](const ScenarioStats& s) {
        SideFigures f;
        if (k == 0) {
          if (s.runs > 0) f.fraction = static_cast<double>(s.converged) / s.runs;
          f.median = Median(s.conv_periods);
          f.worst = Max(s.conv_periods);
        } else if (k - 1 < s.events.size()) {
          const EventStats& e = s.events[k - 1];
          if (e.runs > 0) f.fraction = static_cast<double>(e.within) / e.runs;
          f.median = Median(e.periods);
          f.worst = Max(e.periods);
          f.lost = Median(e.distance_lost);
          f.cycles_lost = Median(e.cycles_lost);
        }
        return f;
      };
      const SideFigures bf = figures(*base);
      for (const ScenarioStats* m : members) {
        if (k > 0 && k - 1 >= m->events.size()) continue;
        const SideFigures f = figures(*m);
        SideBySideRow r;
        r.group = g;
        r.variant = m->variant;
        if (k == 0) {
          r.check = "from the start";
          r.result = Percent(m->converged, m->runs);
          r.verdict = ScenarioCell(ev, m->name);
          r.errors = "—";
        } else {
          const EventStats& e = m->events[k - 1];
          r.check = fmt::format("event {}: {}", k, e.label);
          r.result = Percent(e.within, e.runs);
          r.verdict = CheckCell(ev, m->name, ReconvergenceCheckName(static_cast<int>(k - 1), e.label));
          r.errors = Fmt(Median(e.frequency_after)) + " / " + Fmt(Median(e.timing_after));
        }
        r.median = Fmt(f.median);
        r.worst = Fmt(f.worst);
        r.lost = Fmt(f.lost);
        r.cycles_lost = CyclesText(f.cycles_lost);
        r.difference = m == base ? "(base)" : Difference(f, bf);
        rows.push_back(std::move(r));
      }
    }
  }
  return rows;
}

constexpr const char* kSideBySideColumns[] = {"Scenario",
                                              "Check",
                                              "Variant",
                                              "Reached (within limit)",
                                              "Median periods",
                                              "Worst periods",
                                              "Distance lost (m)",
                                              "Cycles lost vs target walk",
                                              "End errors: frequency / timing (rad)",
                                              "Verdict",
                                              "Difference from the base variant"};

constexpr const char* kSideBySideNote =
    "Each scenario listed with `variants:` runs once per controller variant on the same seeds and timeline. "
    "\"From the start\": runs that reached the gait before the first event and in how many CPG periods; \"event K\": runs "
    "that re-converged within the scenario's limit, and in how many periods (of those that did). Distance lost: world runs, "
    "median against the paired control. Cycles lost: world runs, median gait cycles of travel lost against the event's "
    "target walk (a walk that learned the setting in force after the event; the paired control when the event keeps "
    "the setting). End errors: medians, over the runs, of the last convergence check in each event's window "
    "(frequency: the relative error of a against 1/T; timing: the order error of the lift-off phases, rad). The base "
    "variant is `robust` (the default) where the scenario runs it, else the first listed; differences are variant − base (pp = "
    "percentage points).";

std::string SideBySideMarkdown(const std::vector<ScenarioStats>& st, const Evaluation& ev) {
  const auto rows = SideBySideRows(st, ev);
  if (rows.empty()) return "";
  std::string md = fmt::format("\n## Controller variants side by side\n\n{}\n\n", kSideBySideNote);
  md += MarkdownHeader(kSideBySideColumns);
  for (const SideBySideRow& r : rows)
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", r.group, r.check, r.variant, r.result,
                      r.median, r.worst, r.lost, r.cycles_lost, r.errors, r.verdict.text,
                      r.difference);  // names and labels escaped by MarkdownSafe
  return md;
}

std::string SideBySideHtml(const std::vector<ScenarioStats>& st, const Evaluation& ev) {
  const auto rows = SideBySideRows(st, ev);
  if (rows.empty()) return "";
  std::string h =
      fmt::format("<h2>Controller variants side by side</h2>\n<p>{}</p>\n<table id=\"variants\"><tr>", Html(kSideBySideNote));
  h += HtmlHeaderCells(kSideBySideColumns);
  h += "</tr>\n";
  for (const SideBySideRow& r : rows)
    h += fmt::format(
        "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>"
        "<td class=\"{}\">{}</td><td>{}</td></tr>\n",
        Html(r.group), Html(r.check), Html(r.variant), r.result, r.median, r.worst, r.lost, r.cycles_lost, r.errors,
        r.verdict.css, Html(r.verdict.text), Html(r.difference));
  return h + "</table>\n";
}

std::string IcrHtml(const std::vector<ScenarioStats>& st) {
  std::string h =
      "<h2>ICR violations per gait cycle</h2>\n<table id=\"icr\"><tr><th>Scenario</th><th>Mode</th>"
      "<th>Learning transient</th><th>Recovery (all events)</th><th>Converged gait</th></tr>\n";
  for (const ScenarioStats& s : st) {
    long rec = 0, rec_cycles = 0;
    for (const EventStats& e : s.events) {
      rec += e.icr_recovery;
      rec_cycles += e.cycles_recovery;
    }
    h += fmt::format("<tr><td>{}</td><td>{}</td><td>{} ({} cycles)</td><td>{} ({} cycles)</td><td>{} ({} cycles)</td></tr>\n",
                     Html(s.name), s.mode, Fmt(PerCycle(s.icr_transient, s.cycles_transient)), s.cycles_transient,
                     Fmt(PerCycle(rec, rec_cycles)), rec_cycles, Fmt(PerCycle(s.icr_converged, s.cycles_converged)),
                     s.cycles_converged);
  }
  return h + "</table>\n";
}

/// A verdict as a table cell, coloured by its outcome.
std::string HtmlCell(const VerdictCell& v) { return fmt::format("<td class=\"{}\">{}</td>", v.css, Html(v.text)); }

/// The table of convergence from a random start, one row per scenario.
std::string ConvergenceHtml(const std::vector<ScenarioStats>& st, const Evaluation& ev) {
  std::string h;
  h += "<h2>Convergence from a random start</h2>\n<table "
       "id=\"summary\"><tr><th>Scenario</th><th>CPG</th><th>Gait</th><th>Mode</th>"
       "<th>Runs</th><th>Converged</th><th>Median time (CPG units)</th><th>Median periods</th><th>Median s</th><th>Diverged</th>"
       "<th>Failed</th><th>Verdict</th></tr>\n";
  for (const auto& s : st)
    h += fmt::format(
        "<tr><td><a href=\"#{0}\">{0}</a></td><td>{1}</td><td>{2}</td><td>{3}</td><td>{4}</td><td>{5}</td><td>{6}</td>"
        "<td>{7}</td><td>{8}</td><td>{9}</td><td>{10}</td>{11}</tr>\n",
        Html(s.name), s.cpg, s.gait, s.mode, s.runs, Percent(s.converged, s.runs), Fmt(Median(s.conv_times)),
        Fmt(Median(s.conv_periods)), Fmt(Median(s.conv_seconds)), s.diverged, s.failed, HtmlCell(ScenarioCell(ev, s.name)));
  return h + "</table>\n";
}

/// How often random initialisations reach each gait, per CPG and gait.
std::string ReachHtml(const std::vector<ScenarioStats>& st) {
  std::string h =
      "<h2>How often random initialisations reach each gait</h2>\n<table><tr><th>CPG</th><th>Gait</th><th>Converged "
      "runs</th></tr>\n";
  for (const auto& [key, c] : ReachTable(st))
    h += fmt::format("<tr><td>{}</td><td>{}</td><td>{}</td></tr>\n", key.first, key.second, Percent(c.first, c.second));
  return h + "</table>\n";
}

/// Re-convergence after each event, one row per scenario and event.
std::string EventsHtml(const std::vector<ScenarioStats>& st, const Evaluation& ev) {
  std::string h =
      "<h2>Re-convergence after each event</h2>\n<table id=\"events\"><tr><th>Scenario</th><th>Event</th><th>At</th>"
      "<th>Re-converged</th><th>Within limit</th><th>Median time (CPG units)</th><th>Median periods</th><th>Max periods</th>"
      "<th>Median s</th><th>ICR/cycle recovery → after</th><th>Distance before → after "
      "(m)</th><th>Falls</th><th>Verdict</th></tr>\n";
  for (const auto& s : st)
    for (std::size_t k = 0; k < s.events.size(); ++k) {
      const auto& e = s.events[k];
      const VerdictCell verdict = CheckCell(ev, s.name, ReconvergenceCheckName(static_cast<int>(k), e.label));
      const double max_p = e.periods.empty() ? std::nan("") : *std::max_element(e.periods.begin(), e.periods.end());
      h += fmt::format(
          "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{} (≤ {} T)</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>"
          "<td>{} → {}</td><td>{} → {}</td><td>{}</td>{}</tr>\n",
          Html(s.name), Html(e.label), Fmt(e.at, 6),
          e.reconverged == 0 && e.reached > 0 ? "never" : Percent(e.reconverged, e.reached), Percent(e.within, e.runs),
          Fmt(e.max_periods, 6), Fmt(Median(e.times)), Fmt(Median(e.periods)), Fmt(max_p), Fmt(Median(e.seconds)),
          Fmt(PerCycle(e.icr_recovery, e.cycles_recovery)), Fmt(PerCycle(e.icr_reconverged, e.cycles_reconverged)),
          Fmt(Median(e.distance_before)), Fmt(Median(e.distance_after)), s.mode == "world" ? std::to_string(e.falls) : "—",
          HtmlCell(verdict));
    }
  return h + "</table>\n";
}

/// Every check with its verdict and reason.
std::string ChecksHtml(const Evaluation& ev) {
  std::string h;
  h += "<h2>Checks</h2>\n<p>FAIL and XPASS fail the run; XFAIL is a known finding marked <code>expect: fail</code> in the "
       "suite; PENDING is decided when the shards are merged.</p>\n<table id=\"checks\"><tr><th>Scenario</th><th>Check</th>"
       "<th>Verdict</th><th>Reason</th></tr>\n";
  for (const Check& c : ev.checks)
    h += fmt::format("<tr><td>{}</td><td>{}</td>{}<td>{}</td></tr>\n", Html(c.scenario), Html(c.name),
                     HtmlCell({std::string(OutcomeName(c.outcome)), Css(c.outcome)}), Html(c.reason));
  h += "</table>\n";
  return h;
}

/// The plots around each event of traced run `r` of scenario `sc` (`current` is its name, `trace`
/// its trace relative to the plots' folder).
std::string EventPlotsHtml(Plotter& plotter, const io::Json& sc, const io::Json& r, const std::string& current,
                           const fs::path& trace) {
  const std::string unit = sc["time_unit"];
  const double duration = sc["duration"];
  std::string h;
  const double before = sc["plot_window"][0], after = sc["plot_window"][1];
  for (std::size_t k = 0; k < sc["events"].size(); ++k) {
    const io::Json& e = sc["events"][k];
    const io::Json& er = r["events"][k];
    const double at = e["at"];
    const std::string outcome = er["reconverged"].get<bool>()
                                    ? fmt::format("re-converged after {} {} ({} periods)", Fmt(Num(er["reconvergence_time"])),
                                                  unit, Fmt(Num(er["reconvergence_periods"])))
                                    : (er["reached"].get<bool>() ? "never re-converged within its window" : "not reached");
    h += plotter.Plot(LearningPlot(trace, std::max(0.0, at - before), std::min(duration, at + after), {at}, unit, 3),
                      fmt::format("{} seed {}: around '{}' at {} {} — {}", current, r["seed"].dump(),
                                  e["label"].get<std::string>(), Fmt(at), unit, outcome),
                      620);
    if (sc["mode"] == "world") {
      const double end = er["window_end"];
      // A leg loss: the gait walked after it, on the legs the controller was told carry load.
      std::string after_title = "end of the window";
      if (er.contains("load_mask_after") && er["load_mask_after"].is_number_integer() && er["load_mask_after"].get<int>() != 63) {
        std::string legs;
        for (int i = 0; i < 6; ++i)
          if (((er["load_mask_after"].get<int>() >> i) & 1) != 0) legs += fmt::format("{}{}", legs.empty() ? "" : ",", i + 1);
        after_title = fmt::format("after: walking on legs {}", legs);
      }
      h += plotter.Plot(GaitDiagram(trace, std::max(0.0, at - before), at, std::max(at, end - before), end, after_title),
                        fmt::format("{} seed {}: feet on the ground (squares) before '{}' and at the end of its window", current,
                                    r["seed"].dump(), e["label"].get<std::string>()),
                        360);
    }
  }
  return h;
}

/// The plots of every traced run (placeholders that Plotter::Render replaces) and the 3D replays
/// of world runs.
std::string RunPlotsHtml(const io::Json& results, const fs::path& dir, Plotter& plotter) {
  std::map<std::string, io::Json> scenarios;
  for (const io::Json& sc : results["suite"]["scenarios"]) scenarios[sc["name"]] = sc;
  std::string h, current;
  int replays = 0;
  for (const io::Json& r : results["runs"]) {
    const std::string trace_name = r["trace"];
    if (trace_name.empty()) continue;
    const io::Json& sc = scenarios[r["scenario"]];
    // Relative to the folder gnuplot runs in (Plotter): no user path in a script.
    const fs::path trace = fs::path("..") / trace_name;
    const std::string unit = sc["time_unit"];
    const double duration = sc["duration"];
    if (r["scenario"] != current) {
      current = r["scenario"];
      h += fmt::format("<h2 id=\"{0}\">Scenario {0}</h2>\n<p>{1}</p>\n", Html(current), Html(sc["description"]));
    }
    std::vector<double> marks;
    for (const io::Json& e : sc["events"]) marks.push_back(e["at"]);
    h += fmt::format("<h3>Seed {} — status {}</h3>\n", r["seed"].dump(), Html(r["status"]));
    h += plotter.Plot(LearningPlot(trace, 0, duration, marks, unit, 10),
                      fmt::format("{} seed {}: the whole run (events dashed red)", current, r["seed"].dump()), 620);
    h += EventPlotsHtml(plotter, sc, r, current, trace);
    if (sc["mode"] == "world")
      h += plotter.Plot(PathPlot(trace), fmt::format("{} seed {}: body path seen from above", current, r["seed"].dump()), 420);
    if (sc["mode"] == "world") h += RunReplayHtml(sc, r, dir, ++replays);  // the 3D replay (replay.cpp)
  }
  if (replays > 0) h += ReplayScriptsHtml();
  return h;
}

}  // namespace

std::string WallTimeText(const io::Json& results) {
  const io::Json& ex = results["execution"];
  const double wall = ex["wall_time_s"].get<double>();
  const std::size_t runs = results["runs"].size();
  const double per_second = wall > 0.0 ? static_cast<double>(runs) / wall : std::numeric_limits<double>::quiet_NaN();
  const std::string rate = per_second < 10.0 ? fmt::format("{:.2f}", per_second) : fmt::format("{:.1f}", per_second);
  if (ex["shards"].size() > 1)
    return fmt::format("Wall time {:.1f} s for {} runs, summed over {} shards: {} runs per second of shard time.", wall, runs,
                       ex["shards"].size(), rate);
  const int jobs = ex["jobs"].get<int>();
  return fmt::format("Wall time {:.1f} s for {} runs with {} job{}: {} runs per second.", wall, runs, jobs, jobs == 1 ? "" : "s",
                     rate);
}

int ExpectedPlotCount(const io::Json& results) {
  int n = 0;
  std::map<std::string, io::Json> scenarios;
  for (const io::Json& sc : results["suite"]["scenarios"]) scenarios[sc["name"]] = sc;
  for (const io::Json& r : results["runs"]) {
    if (r["trace"].get<std::string>().empty()) continue;
    const io::Json& sc = scenarios[r["scenario"]];
    const int events = static_cast<int>(sc["events"].size());
    n += 1 + events;
    if (sc["mode"] == "world") n += events + 1;
  }
  return n;
}

std::string SummaryMarkdown(const io::Json& unescaped) {
  const io::Json results = MarkdownSafe(unescaped);
  const auto st = Aggregate(results);
  // Evaluated on the escaped document, so names, labels and reasons reach the tables escaped.
  const Evaluation ev = EvaluateChecks(results);
  std::string md = fmt::format("# Robustness suite {}\n\n{}\n\n", results["suite"]["name"].get<std::string>(), Header(results));
  md += fmt::format("**{}** {}\n\n", ev.Headline(), kTimeNote);
  std::string listed;
  for (const Check& c : ev.checks)
    if (c.outcome != Outcome::kPass)
      listed += fmt::format("| {} | {} | {} | {} |\n", c.scenario, c.name, OutcomeName(c.outcome), c.reason);  // escaped above
  if (!listed.empty())
    md +=
        "## Checks other than PASS\n\nFAIL and XPASS fail the run; XFAIL is a known finding marked `expect: fail` in the suite; "
        "PENDING is decided when the shards are merged.\n\n"
        "| Scenario | Check | Verdict | Reason |\n|---|---|---|---|\n" +
        listed + "\n";
  md +=
      "## Convergence from a random start\n\n| Scenario | CPG | Gait | Mode | Runs | Converged | Median time (CPG units) | "
      "Median periods | "
      "Median s | Diverged | Failed | Verdict |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& s : st)
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", s.name, s.cpg, s.gait, s.mode, s.runs,
                      Percent(s.converged, s.runs), Fmt(Median(s.conv_times)), Fmt(Median(s.conv_periods)),
                      Fmt(Median(s.conv_seconds)), s.diverged, s.failed, ScenarioCell(ev, s.name).text);
  md += "\n## How often random initialisations reach each gait\n\n| CPG | Gait | Converged runs |\n|---|---|---|\n";
  for (const auto& [key, c] : ReachTable(st))
    md += fmt::format("| {} | {} | {} |\n", key.first, key.second, Percent(c.first, c.second));
  md +=
      "\n## Re-convergence after each event\n\n| Scenario | Event | At | Re-converged | Within limit | Median time (CPG units) | "
      "Median periods | Max periods | Median s | ICR/cycle recovery → after | Distance before → after (m) | Falls | Verdict |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& s : st)
    for (std::size_t k = 0; k < s.events.size(); ++k) {
      const auto& e = s.events[k];
      const std::string verdict = CheckCell(ev, s.name, ReconvergenceCheckName(static_cast<int>(k), e.label)).text;
      const double max_p = e.periods.empty() ? std::nan("") : *std::max_element(e.periods.begin(), e.periods.end());
      md += fmt::format(
          "| {} | {} | {} | {} | {} (≤ {} T) | {} | {} | {} | {} | {} → {} | {} → {} | {} | {} |\n", s.name, e.label,
          Fmt(e.at, 6),
          e.reconverged == 0 && e.reached > 0 ? "never (" + Percent(0, e.reached) + ")" : Percent(e.reconverged, e.reached),
          Percent(e.within, e.runs), Fmt(e.max_periods, 6), Fmt(Median(e.times)), Fmt(Median(e.periods)), Fmt(max_p),
          Fmt(Median(e.seconds)), Fmt(PerCycle(e.icr_recovery, e.cycles_recovery)),
          Fmt(PerCycle(e.icr_reconverged, e.cycles_reconverged)), Fmt(Median(e.distance_before)), Fmt(Median(e.distance_after)),
          s.mode == "world" ? std::to_string(e.falls) : "—", verdict);
    }
  md += SideBySideMarkdown(st, ev);
  md +=
      "\n## ICR violations per gait cycle\n\n| Scenario | Mode | Learning transient | Recovery (all events) | Converged gait |\n"
      "|---|---|---|---|---|\n";
  for (const auto& s : st) {
    long rec = 0, rec_cycles = 0;
    for (const auto& e : s.events) {
      rec += e.icr_recovery;
      rec_cycles += e.cycles_recovery;
    }
    md += fmt::format("| {} | {} | {} ({} cycles) | {} ({} cycles) | {} ({} cycles) |\n", s.name, s.mode,
                      Fmt(PerCycle(s.icr_transient, s.cycles_transient)), s.cycles_transient, Fmt(PerCycle(rec, rec_cycles)),
                      rec_cycles, Fmt(PerCycle(s.icr_converged, s.cycles_converged)), s.cycles_converged);
  }
  md += WorldEventsMarkdown(st);
  md += LegLossMarkdown(st);
  std::string failures;
  for (const auto& s : st)
    for (const auto& f : s.failures) failures += fmt::format("- {}: {}\n", s.name, f);
  if (!failures.empty()) md += "\n## Failed and diverged runs\n\n" + failures;
  return md;
}

std::string ReportHtml(const io::Json& results, const fs::path& dir) {
  const auto st = Aggregate(results);
  const Evaluation ev = EvaluateChecks(results);
  std::string h =
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>gaitgen robustness report</title>\n<style>"
      "body{font-family:sans-serif;margin:2em;max-width:1100px}table{border-collapse:collapse;margin:1em 0}"
      "td,th{border:1px solid #bbb;padding:3px 8px;font-size:90%}th{background:#eee}.pass{color:#fff;background:#2a7a2a}"
      ".fail{color:#fff;background:#b22}.xfail{color:#000;background:#f0c040}.pending{color:#000;background:#ccc}figure{margin:"
      "1em 0;border:1px solid #ddd;padding:4px}"
      "figcaption{font-size:90%;color:#333}</style></head><body>\n";
  h += fmt::format("<h1>Robustness suite <code>{}</code></h1>\n<p>{}</p>\n<p>{}</p>\n<p>{}</p>\n", Html(results["suite"]["name"]),
                   Html(results["suite"]["description"]), Html(Header(results)), Html(kTimeNote));
  h += fmt::format("<p id=\"headline\" class=\"{}\"><b>{}</b></p>\n", ev.Passed() ? "pass" : "fail", Html(ev.Headline()));
  h += ConvergenceHtml(st, ev);
  h += ReachHtml(st);
  h += EventsHtml(st, ev);
  h += SideBySideHtml(st, ev);
  h += ChecksHtml(ev);
  h += IcrHtml(st);
  h += WorldEventsHtml(st);
  h += LegLossHtml(st);
  // Plots of the traced runs.
  const fs::path plot_dir = dir / ".plots";
  fs::create_directories(plot_dir);
  Plotter plotter{plot_dir, 0, {}};
  h += RunPlotsHtml(results, dir, plotter);
  h += fmt::format(
      "<h2>Reproduce</h2><p>Suite file <code>{}</code>; every run's configuration and seed are in results.json.</p>\n"
      "<details><summary>Suite file</summary><pre>{}</pre></details>\n</body></html>\n",
      Html(results["suite"]["source"]), Html(results["suite"]["text"]));
  plotter.Render(h);
  std::error_code ec;
  fs::remove_all(plot_dir, ec);
  return h;
}

void WriteOutputs(const io::Json& results, const fs::path& dir) {
  fs::create_directories(dir);
  // The robustness commands never write through a link (files.hpp, Links::kRefuse).
  io::WriteFileAtomically(dir / "results.json", results.dump(1) + "\n", io::Links::kRefuse);
  io::WriteFileAtomically(dir / "summary.md", SummaryMarkdown(results), io::Links::kRefuse);
  io::WriteFileAtomically(dir / "report.html", ReportHtml(results, dir), io::Links::kRefuse);
}

}  // namespace gaitgen::robustness
