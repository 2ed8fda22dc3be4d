#include "gaitgen/robustness/results_schema.hpp"

#include <fmt/format.h>
#include <sys/stat.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string_view>
#include <vector>

namespace gaitgen::robustness {

namespace fs = std::filesystem;

namespace {

/// Largest count of runs or scenarios a results file may claim (the nightly suite has 1515 runs).
constexpr long kMaxRuns = 10000000;

/// A short, printable form of a JSON value for messages (at most ~60 characters).
std::string Show(const io::Json& v) {
  std::string s = v.dump(-1, ' ', true, io::Json::error_handler_t::replace);
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

class Checker {
 public:
  explicit Checker(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void Fail(const std::string& field, const std::string& problem) const {
    throw ResultsError(fmt::format("{}: {}: {}", file_, field, problem));
  }

  const io::Json& Get(const io::Json& obj, const std::string& field, const char* key) const {
    if (!obj.is_object()) Fail(field, fmt::format("expected an object, got {}", Show(obj)));
    const auto it = obj.find(key);
    if (it == obj.end()) Fail(Join(field, key), "missing");
    return *it;
  }
  const io::Json& Object(const io::Json& obj, const std::string& field, const char* key) const {
    const io::Json& v = Get(obj, field, key);
    if (!v.is_object()) Fail(Join(field, key), fmt::format("expected an object, got {}", Show(v)));
    return v;
  }
  const io::Json& Array(const io::Json& obj, const std::string& field, const char* key) const {
    const io::Json& v = Get(obj, field, key);
    if (!v.is_array()) Fail(Join(field, key), fmt::format("expected a list, got {}", Show(v)));
    return v;
  }
  std::string String(const io::Json& obj, const std::string& field, const char* key) const {
    const io::Json& v = Get(obj, field, key);
    if (!v.is_string()) Fail(Join(field, key), fmt::format("expected a string, got {}", Show(v)));
    return v.get<std::string>();
  }
  std::string OneOf(const io::Json& obj, const std::string& field, const char* key,
                    const std::vector<std::string_view>& allowed) const {
    const std::string s = String(obj, field, key);
    for (auto a : allowed)
      if (s == a) return s;
    std::string list;
    for (auto a : allowed) list += fmt::format("{}'{}'", list.empty() ? "" : ", ", a);
    Fail(Join(field, key), fmt::format("expected one of {}, got {}", list, Show(Get(obj, field, key))));
  }
  bool Bool(const io::Json& obj, const std::string& field, const char* key) const {
    const io::Json& v = Get(obj, field, key);
    if (!v.is_boolean()) Fail(Join(field, key), fmt::format("expected true or false, got {}", Show(v)));
    return v.get<bool>();
  }
  double Number(const io::Json& obj, const std::string& field, const char* key, double lo = -std::numeric_limits<double>::max(),
                double hi = std::numeric_limits<double>::max()) const {
    const io::Json& v = Get(obj, field, key);
    if (!v.is_number()) Fail(Join(field, key), fmt::format("expected a number, got {}", Show(v)));
    const double d = v.get<double>();
    if (!std::isfinite(d) || d < lo || d > hi)
      Fail(Join(field, key), fmt::format("expected a number in [{}, {}], got {}", lo, hi, Show(v)));
    return d;
  }
  /// A number, or null for "not measured" (NaN is written as null).
  void NumberOrNull(const io::Json& obj, const std::string& field, const char* key) const {
    const io::Json& v = Get(obj, field, key);
    if (!v.is_null() && !v.is_number()) Fail(Join(field, key), fmt::format("expected a number or null, got {}", Show(v)));
  }
  /// A number in [lo, hi], or null.
  void NumberOrNull(const io::Json& obj, const std::string& field, const char* key, double lo, double hi) const {
    NumberOrNull(obj, field, key);
    const io::Json& v = Get(obj, field, key);
    if (v.is_number() && !(v.get<double>() >= lo && v.get<double>() <= hi))
      Fail(Join(field, key), fmt::format("expected a number in [{}, {}] or null, got {}", lo, hi, Show(v)));
  }
  long Integer(const io::Json& obj, const std::string& field, const char* key, long lo, long hi) const {
    const io::Json& v = Get(obj, field, key);
    if (!v.is_number_integer()) Fail(Join(field, key), fmt::format("expected an integer, got {}", Show(v)));
    if (v.is_number_unsigned() ? v.get<std::uint64_t>() > static_cast<std::uint64_t>(hi)
                               : (v.get<std::int64_t>() < lo || v.get<std::int64_t>() > hi))
      Fail(Join(field, key), fmt::format("expected an integer in [{}, {}], got {}", lo, hi, Show(v)));
    return static_cast<long>(v.get<std::int64_t>());
  }
  void Seed(const io::Json& obj, const std::string& field, const char* key) const {
    const io::Json& v = Get(obj, field, key);
    if (!v.is_number_integer() || (!v.is_number_unsigned() && v.get<std::int64_t>() < 0))
      Fail(Join(field, key), fmt::format("expected a seed (integer >= 0), got {}", Show(v)));
  }
  /// Element `i` of the list `list` (named `field`) is a seed.
  void Seed(const io::Json& list, const std::string& field, std::size_t i) const {
    const io::Json& v = list[i];
    if (!v.is_number_integer() || (!v.is_number_unsigned() && v.get<std::int64_t>() < 0))
      Fail(field, fmt::format("expected a seed (integer >= 0), got {}", Show(v)));
  }

  static std::string Join(const std::string& field, const char* key) { return field.empty() ? key : field + "." + key; }
  static std::string At(const std::string& field, std::size_t i) { return fmt::format("{}[{}]", field, i); }

  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

bool PlainName(std::string_view s) {
  return !s.empty() &&
         s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_.") == std::string_view::npos;
}

struct ScenarioShape {
  std::size_t events = 0;
  /// The scenario's seeds as written (its `seeds` list), when the document lists them.
  std::optional<std::set<std::uint64_t>> seeds;
};

std::map<std::string, ScenarioShape> CheckSuite(const Checker& c, const io::Json& suite) {
  c.String(suite, "suite", "name");
  c.String(suite, "suite", "description");
  c.String(suite, "suite", "source");
  c.String(suite, "suite", "text");
  c.Number(suite, "suite", "time_limit_s", 0.0);
  const io::Json* only = nullptr;
  if (suite.contains("only")) {  // the --only patterns of a part of the suite: what the CLI accepts
    only = &c.Array(suite, "suite", "only");
    if (only->empty()) c.Fail("suite.only", "expected at least one pattern (a whole suite has no suite.only)");
    for (std::size_t i = 0; i < only->size(); ++i)
      if (!(*only)[i].is_string() || (*only)[i].get<std::string>().empty())
        c.Fail(Checker::At("suite.only", i), fmt::format("expected a non-empty pattern, got {}", Show((*only)[i])));
  }
  const io::Json& list = c.Array(suite, "suite", "scenarios");
  if (list.size() > static_cast<std::size_t>(kMaxRuns)) c.Fail("suite.scenarios", "too many scenarios");
  std::map<std::string, ScenarioShape> shapes;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string f = Checker::At("suite.scenarios", i);
    const io::Json& sc = list[i];
    const std::string name = c.String(sc, f, "name");
    if (!PlainName(name)) c.Fail(f + ".name", fmt::format("expected letters, digits, '-', '_' or '.', got {}", Show(sc["name"])));
    if (shapes.contains(name)) c.Fail(f + ".name", fmt::format("'{}' is used twice", name));
    c.String(sc, f, "description");
    c.OneOf(sc, f, "cpg", {"matsuoka", "vdp", "coupled-matsuoka"});
    c.OneOf(sc, f, "gait", {"tripod", "transition", "wave"});
    const std::string mode = c.OneOf(sc, f, "mode", {"controller", "world"});
    c.OneOf(sc, f, "time_unit", {mode == "world" ? "s" : "CPG time units"});
    c.Number(sc, f, "cpg_time_per_second", std::numeric_limits<double>::min());
    c.Number(sc, f, "duration", std::numeric_limits<double>::min());
    const io::Json& th = c.Object(sc, f, "thresholds");
    c.Number(th, f + ".thresholds", "min_converged_fraction", 0.0, 1.0);
    c.Number(th, f + ".thresholds", "min_reconverged_fraction", 0.0, 1.0);
    c.Number(th, f + ".thresholds", "max_reconvergence_periods", 0.0);
    const io::Json& window = c.Array(sc, f, "plot_window");
    if (window.size() != 2 || !window[0].is_number() || !window[1].is_number())
      c.Fail(f + ".plot_window", fmt::format("expected [before, after], got {}", Show(window)));
    const io::Json& events = c.Array(sc, f, "events");
    // Results written before leg adaptation have no `adapt` and no event targets.
    if (sc.contains("adapt")) c.OneOf(sc, f, "adapt", {"off", "told", "detect"});
    for (std::size_t k = 0; k < events.size(); ++k) {
      const std::string ef = Checker::At(f + ".events", k);
      c.String(events[k], ef, "label");
      c.Number(events[k], ef, "at");
      if (events[k].contains("speed_target")) {
        const io::Json& t = c.Object(events[k], ef, "speed_target");
        c.Number(t, ef + ".speed_target", "fraction", std::numeric_limits<double>::min(), 10.0);
        c.Integer(t, ef + ".speed_target", "cycles", 1, 1000);
      }
      if (events[k].contains("no_fall")) c.Object(events[k], ef, "no_fall");
      if (events[k].contains("cycles_lost")) {
        const io::Json& t = c.Object(events[k], ef, "cycles_lost");
        c.Number(t, ef + ".cycles_lost", "max", 0.0, 1000.0);
      }
    }
    // A scenario made from `variants:` (scenario.hpp): its variant and the group it belongs to.
    if (sc.contains("variant")) {
      const std::string vf = f + ".variant";
      const io::Json& v = c.Object(sc, f, "variant");
      const std::string variant = c.String(v, vf, "name");
      const std::string group = c.String(v, vf, "group");
      if (!PlainName(variant))
        c.Fail(vf + ".name", fmt::format("expected letters, digits, '-', '_' or '.', got {}", Show(v["name"])));
      if (!PlainName(group))
        c.Fail(vf + ".group", fmt::format("expected letters, digits, '-', '_' or '.', got {}", Show(v["group"])));
      if (name != group + "." + variant)
        c.Fail(vf, fmt::format("scenario '{}' is not named GROUP.VARIANT for group '{}' and variant '{}'", name, group, variant));
      c.OneOf(v, vf, "method", {"self-organizing", "hand-set"});
      c.Bool(v, vf, "told_of_events");
      c.String(v, vf, "description");
      c.String(v, vf, "departures");
    }
    ScenarioShape shape{events.size(), std::nullopt};
    if (sc.contains("seeds")) {
      const io::Json& seeds = c.Array(sc, f, "seeds");
      shape.seeds.emplace();
      for (std::size_t k = 0; k < seeds.size(); ++k) {
        c.Seed(seeds, Checker::At(f + ".seeds", k), k);
        if (!shape.seeds->insert(seeds[k].get<std::uint64_t>()).second)
          c.Fail(Checker::At(f + ".seeds", k), fmt::format("seed {} is listed twice", seeds[k].dump()));
      }
    }
    shapes[name] = std::move(shape);
  }
  return shapes;
}

/// An ICR tally (run.hpp): integer counts and gait cycles, per_cycle a number or null.
void CheckIcr(const Checker& c, const io::Json& obj, const std::string& f, const char* key) {
  const io::Json& t = c.Object(obj, f, key);
  const std::string tf = Checker::Join(f, key);
  for (const char* n : {"contralateral", "ipsilateral", "order", "total", "cycles"})
    c.Integer(t, tf, n, 0, std::numeric_limits<int>::max());
  c.NumberOrNull(t, tf, "per_cycle");
}

void CheckRun(const Checker& c, const io::Json& run, const std::string& f, long total,
              const std::map<std::string, ScenarioShape>& shapes) {
  c.Integer(run, f, "index", 0, total - 1);
  const std::string scenario = c.String(run, f, "scenario");
  const auto shape = shapes.find(scenario);
  if (shape == shapes.end()) c.Fail(f + ".scenario", fmt::format("'{}' is not a scenario of the suite", scenario));
  c.Seed(run, f, "seed");
  if (shape->second.seeds && !shape->second.seeds->contains(run["seed"].get<std::uint64_t>()))
    c.Fail(f + ".seed", fmt::format("{} is not one of the seeds of scenario '{}'", run["seed"].dump(), scenario));
  c.OneOf(run, f, "status", {"ok", "diverged", "failed"});
  c.String(run, f, "reason");
  ValidateTraceName(c.String(run, f, "trace"), c.file(), f + ".trace");
  c.Bool(run, f, "converged_initially");
  for (const char* k : {"initial_convergence_time", "initial_convergence_periods", "initial_convergence_s"})
    c.NumberOrNull(run, f, k);
  for (const char* icr : {"icr_total", "icr_transient", "icr_recovery", "icr_converged"}) CheckIcr(c, run, f, icr);
  const io::Json& events = c.Array(run, f, "events");
  if (events.size() != shape->second.events)
    c.Fail(f + ".events", fmt::format("{} events, but scenario '{}' has {}", events.size(), scenario, shape->second.events));
  for (std::size_t k = 0; k < events.size(); ++k) {
    const std::string ef = Checker::At(f + ".events", k);
    const io::Json& e = events[k];
    for (const char* b : {"reached", "reconverged", "fell_after"}) c.Bool(e, ef, b);
    for (const char* icr : {"icr_recovery", "icr_reconverged"}) CheckIcr(c, e, ef, icr);
    for (const char* n :
         {"reconvergence_time", "reconvergence_periods", "reconvergence_s", "distance_before_m", "distance_after_m",
          "speed_before_mps", "speed_after_mps", "control_distance_m", "distance_lost_m", "distance_lost_percent"})
      c.NumberOrNull(e, ef, n);
    c.Number(e, ef, "window_end");
    // Leg-loss and target-walk measures (absent from results written before them; typed when present).
    for (const char* n : {"cycles_distance_m", "cycles_time_s", "cycles_control_distance_m", "transition_speed_fraction",
                          "settled_distance_m", "settled_control_distance_m", "speed_fraction", "margin_min_before_m",
                          "margin_positive_before", "margin_min_after_m", "margin_positive_after", "load_change_delay_s"})
      if (e.contains(n)) c.NumberOrNull(e, ef, n);
    // A walk covers metres and gait cycles in the thousands at most; a figure beyond 1e6 is not
    // one gaitgen wrote.
    for (const char* n : {"target_distance_m", "target_cycles", "cycles_lost"})
      if (e.contains(n)) c.NumberOrNull(e, ef, n, -1e6, 1e6);
    if (e.contains("speed_cycles")) c.Integer(e, ef, "speed_cycles", 1, 1000);
    if (e.contains("load_mask_after")) c.Integer(e, ef, "load_mask_after", 0, 63);
  }
}

void CheckExecution(const Checker& c, const io::Json& ex) {
  c.Integer(ex, "execution", "jobs", 1, 1000000);
  if (ex.contains("isa")) c.String(ex, "execution", "isa");
  const io::Json& shards = c.Array(ex, "execution", "shards");
  if (shards.empty()) c.Fail("execution.shards", "expected at least one shard");
  for (std::size_t i = 0; i < shards.size(); ++i) {
    const std::string f = Checker::At("execution.shards", i);
    const long count = c.Integer(shards[i], f, "count", 1, 1000000);
    c.Integer(shards[i], f, "index", 0, count - 1);
  }
  c.Number(ex, "execution", "time_limit_s", 0.0);
  c.Number(ex, "execution", "wall_time_s", 0.0);
  const io::Json& walls = c.Object(ex, "execution", "run_wall_time_s");
  for (const auto& [k, v] : walls.items())
    if (!v.is_number()) c.Fail("execution.run_wall_time_s." + k, fmt::format("expected a number, got {}", Show(v)));
}

}  // namespace

void ValidateTraceName(const std::string& trace, const std::string& file, const std::string& field) {
  if (trace.empty()) return;
  constexpr std::string_view prefix = "traces/";
  const std::string name = trace.rfind(prefix, 0) == 0 ? trace.substr(prefix.size()) : std::string();
  bool plain = !name.empty() && name != "." && name != ".." && name.find('/') == std::string::npos;
  for (char ch : name) plain = plain && static_cast<unsigned char>(ch) >= 0x20 && ch != 0x7f;
  if (!plain)
    throw ResultsError(
        fmt::format("{}: {}: {} is not a plain file name inside traces/ (expected traces/NAME, NAME without '/' or "
                    "'..')",
                    file, field, Show(io::Json(trace))));
}

void ValidateResults(const io::Json& results, const std::string& file, ExecutionField execution) {
  const Checker c(file);
  if (!results.is_object()) c.Fail("(top level)", fmt::format("expected an object, got {}", Show(results)));
  const std::string format = c.String(results, "", "format");
  if (format != kResultsFormat)
    c.Fail("format",
           fmt::format("expected '{}' (a gaitgen robustness results file), got {}", kResultsFormat, Show(results["format"])));
  c.String(results, "", "version");
  c.String(results, "", "commit");
  const long total = c.Integer(results, "", "total_runs", 0, kMaxRuns);
  const auto shapes = CheckSuite(c, c.Object(results, "", "suite"));
  const io::Json& runs = c.Array(results, "", "runs");
  if (runs.size() > static_cast<std::size_t>(total))
    c.Fail("runs", fmt::format("{} runs, more than total_runs = {}", runs.size(), total));
  std::set<long> seen;
  std::map<std::pair<std::string, std::uint64_t>, std::size_t> seed_of;  // (scenario, seed) -> first run
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::string f = Checker::At("runs", i);
    CheckRun(c, runs[i], f, total, shapes);
    if (!seen.insert(runs[i]["index"].get<long>()).second)
      c.Fail(f + ".index", fmt::format("run {} is listed twice", runs[i]["index"].get<long>()));
    const auto [it, fresh] =
        seed_of.emplace(std::pair(runs[i]["scenario"].get<std::string>(), runs[i]["seed"].get<std::uint64_t>()), i);
    if (!fresh)
      c.Fail(f + ".seed",
             fmt::format("scenario '{}' with seed {} is also runs[{}]", it->first.first, it->first.second, it->second));
  }
  if (execution == ExecutionField::kRequired || results.contains("execution"))
    CheckExecution(c, c.Object(results, "", "execution"));
}

io::Json ReadResultsFolder(const fs::path& dir) {
  const fs::path file = dir / "results.json";
  const std::string name = file.string();
  struct stat st {};
  if (::lstat(file.c_str(), &st) != 0) throw ResultsError(fmt::format("{}: cannot read (no such file)", name));
  if (!S_ISREG(st.st_mode)) throw ResultsError(fmt::format("{}: not a regular file (a link or a special file is refused)", name));
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ResultsError(fmt::format("{}: cannot read", name));
  std::ostringstream os;
  os << in.rdbuf();
  io::Json j;
  try {
    j = io::Json::parse(os.str());
  } catch (const io::Json::parse_error& e) {
    throw ResultsError(fmt::format("{}: (syntax): not valid JSON at byte {}", name, e.byte));
  } catch (const io::Json::out_of_range& e) {
    // A number beyond a double (1e999): not a results file gaitgen wrote.
    throw ResultsError(fmt::format("{}: (syntax): a number out of the range of a double ({})", name, e.what()));
  }
  ValidateResults(j, name);
  bool any_trace = false;
  for (std::size_t i = 0; i < j["runs"].size(); ++i) any_trace = any_trace || !j["runs"][i]["trace"].get<std::string>().empty();
  if (!any_trace) return j;
  struct stat ds {};
  const fs::path traces = dir / "traces";
  if (::lstat(traces.c_str(), &ds) != 0 || !S_ISDIR(ds.st_mode))
    throw ResultsError(
        fmt::format("{}: runs: traces are named, but {} is not a folder (a link is refused)", name, traces.string()));
  for (std::size_t i = 0; i < j["runs"].size(); ++i) {
    const std::string trace = j["runs"][i]["trace"];
    if (trace.empty()) continue;
    const fs::path p = dir / trace;
    struct stat ts {};
    if (::lstat(p.c_str(), &ts) != 0)
      throw ResultsError(fmt::format("{}: runs[{}].trace: {} does not exist", name, i, p.string()));
    if (!S_ISREG(ts.st_mode))
      throw ResultsError(
          fmt::format("{}: runs[{}].trace: {} is not a regular file (a link or a special file is refused)", name, i, p.string()));
  }
  return j;
}

}  // namespace gaitgen::robustness
