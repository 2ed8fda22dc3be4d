// gaitgen world-accuracy: the world's physics settings against a fine reference, walk for walk
// (gaitgen/world/accuracy.hpp), as a table, JSON and CSV.

#include <fmt/core.h>
#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "commands.hpp"
#include "gaitgen/io/files.hpp"
#include "gaitgen/io/json.hpp"
#include "gaitgen/world/accuracy.hpp"
#include "options.hpp"

namespace gaitgen::app {

namespace {

/// The walks' transient (GaitMonitorParams::transient_s) and the longest walk (as walk's, 1e9 steps of 0.01 s).
constexpr double kTransientS = 5.0, kMaxDurationS = 1e7;

struct AccuracyOptions {
  double duration = 60.0;
  std::string seeds = "1,2,3";
  std::vector<std::string> settings;
  std::string json;
  std::string csv;
  bool quiet = false;
};

/// `LABEL:KEY=VALUE,KEY=VALUE` on top of the world's defaults.
world::WorldSetting ParseSettingFlag(const std::string& text) {
  const std::size_t colon = text.find(':');
  if (colon == std::string::npos || colon == 0)
    throw UsageError(fmt::format("--setting '{}': expected LABEL:KEY=VALUE[,KEY=VALUE...]", text));
  world::WorldSetting s{text.substr(0, colon), world::WorldParams{}};
  if (s.name == "reference") throw UsageError("--setting: the label 'reference' is taken by the reference itself");
  std::string rest = text.substr(colon + 1);
  if (rest.empty())
    throw UsageError(fmt::format("--setting '{}': no KEY=VALUE after the label; expected LABEL:KEY=VALUE[,KEY=VALUE...]", text));
  std::vector<std::string> keys;
  while (!rest.empty()) {
    const std::size_t comma = rest.find(',');
    const std::string item = rest.substr(0, comma);
    rest = comma == std::string::npos ? std::string() : rest.substr(comma + 1);
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos) throw UsageError(fmt::format("--setting '{}': '{}' is not KEY=VALUE", text, item));
    const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
    if (std::find(keys.begin(), keys.end(), key) != keys.end())
      throw UsageError(fmt::format("--setting '{}': {} is given twice; expected each key at most once", text, key));
    keys.push_back(key);
    double v = 0.0;
    const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
    if (ec != std::errc() || end != value.data() + value.size())
      throw UsageError(fmt::format("--setting '{}': {} = '{}' is not a number", text, key, value));
    try {
      world::SetWorldField(s.world, key, v);
    } catch (const std::invalid_argument& e) {
      throw UsageError(fmt::format("--setting '{}': {}", text, e.what()));
    }
  }
  return s;
}

std::vector<std::uint64_t> ParseSeedList(const std::string& text) {
  std::vector<std::uint64_t> seeds;
  std::string rest = text;
  while (true) {
    const std::size_t comma = rest.find(',');
    const std::uint64_t seed = ParseSeedFlag(rest.substr(0, comma), "--seeds");
    if (std::find(seeds.begin(), seeds.end(), seed) != seeds.end())
      throw UsageError(fmt::format("--seeds '{}': seed {} is listed twice; expected distinct seeds", text, seed));
    seeds.push_back(seed);
    if (comma == std::string::npos) break;
    rest = rest.substr(comma + 1);
  }
  return seeds;
}

/// What one setting did over all walks: the worst of each difference and the totals.
struct SettingSummary {
  world::AccuracyDifference worst;
  long walks = 0, within = 0, icr = 0, falls = 0;
  double lift_off_mean_s = 0.0, wall_per_step_s = 0.0;
  std::string first_failure;
};

SettingSummary Summarise(const std::vector<world::AccuracyWalk>& walks, const std::vector<world::AccuracyWalk>& reference,
                         const world::AccuracyTolerances& tol) {
  SettingSummary s;
  std::vector<double> walls;
  for (std::size_t k = 0; k < walks.size(); ++k) {
    const world::AccuracyDifference d = world::Compare(walks[k], reference[k]);
    world::AccuracyDifference& w = s.worst;
    if (std::abs(d.distance_rel) > std::abs(w.distance_rel)) w.distance_rel = d.distance_rel;
    w.duty_abs = std::max(w.duty_abs, d.duty_abs);
    w.height_abs_m = std::max(w.height_abs_m, d.height_abs_m);
    w.roll_range_abs_rad = std::max(w.roll_range_abs_rad, d.roll_range_abs_rad);
    w.pitch_range_abs_rad = std::max(w.pitch_range_abs_rad, d.pitch_range_abs_rad);
    w.lift_off_mean_abs_s = std::max(w.lift_off_mean_abs_s, d.lift_off_mean_abs_s);
    w.lift_off_max_abs_s = std::max(w.lift_off_max_abs_s, d.lift_off_max_abs_s);
    w.new_icr += std::max(0L, d.new_icr);
    w.new_fall = w.new_fall || d.new_fall;
    s.icr += walks[k].icr_violations;
    s.falls += (walks[k].fell || walks[k].diverged) ? 1 : 0;
    s.lift_off_mean_s += d.lift_off_mean_abs_s / static_cast<double>(walks.size());
    walls.push_back(walks[k].wall_per_step_s);
    ++s.walks;
    std::string why;
    if (world::WithinTolerances(d, tol, &why)) ++s.within;
    else if (s.first_failure.empty())
      s.first_failure = fmt::format("{} {} seed {}: {}", CpgName(walks[k].cpg), GaitName(walks[k].gait), walks[k].seed, why);
  }
  std::sort(walls.begin(), walls.end());
  if (!walls.empty()) s.wall_per_step_s = walls[walls.size() / 2];
  return s;
}

io::Json WalkJson(const world::AccuracyWalk& a) {
  io::Json lift = io::Json::array();
  for (const auto& leg : a.lift_off_s) lift.push_back(leg.size());
  io::Json duty = io::Json::array();
  for (double d : a.duty_factor) duty.push_back(io::Number(d));
  return io::Json{{"cpg", CpgName(a.cpg)},
                  {"gait", GaitName(a.gait)},
                  {"seed", a.seed},
                  {"distance_m", io::Number(a.distance_m)},
                  {"mean_speed_mps", io::Number(a.mean_speed_mps)},
                  {"duty_factor", duty},
                  {"body_height_m", io::Number(a.body_height_m)},
                  {"height_range_m", io::Number(a.height_range_m)},
                  {"roll_range_rad", io::Number(a.roll_range_rad)},
                  {"pitch_range_rad", io::Number(a.pitch_range_rad)},
                  {"icr_violations", a.icr_violations},
                  {"fell", a.fell},
                  {"diverged", a.diverged},
                  {"lift_offs", lift},
                  {"wall_per_step_s", io::Number(a.wall_per_step_s)}};
}

io::Json DifferenceJson(const world::AccuracyDifference& d) {
  return io::Json{{"distance_rel", io::Number(d.distance_rel)},
                  {"duty_abs", io::Number(d.duty_abs)},
                  {"height_abs_m", io::Number(d.height_abs_m)},
                  {"height_range_abs_m", io::Number(d.height_range_abs_m)},
                  {"roll_range_abs_rad", io::Number(d.roll_range_abs_rad)},
                  {"pitch_range_abs_rad", io::Number(d.pitch_range_abs_rad)},
                  {"new_icr", d.new_icr},
                  {"new_fall", d.new_fall},
                  {"lift_off_mean_abs_s", io::Number(d.lift_off_mean_abs_s)},
                  {"lift_off_max_abs_s", io::Number(d.lift_off_max_abs_s)},
                  {"lift_offs_matched", d.lift_offs_matched}};
}

io::Json WorldJson(const world::WorldParams& w) {
  return io::Json{{"physics_step_s", io::Number(w.physics_step_s)},
                  {"solver_iterations", w.solver_iterations},
                  {"merge_fixed_links", w.merge_fixed_links},
                  {"warm_start_servos", w.warm_start_servos},
                  {"solver_residual_threshold", io::Number(w.solver_residual_threshold)},
                  {"one_sided_servo_rows", w.one_sided_servo_rows},
                  {"joint_space_servo_response", w.joint_space_servo_response},
                  {"joint_space_contact_response", w.joint_space_contact_response},
                  {"compact_solver_rows", w.compact_solver_rows},
                  {"skip_distant_ground_pairs", w.skip_distant_ground_pairs},
                  {"warm_start_factor", io::Number(w.warm_start_factor)},
                  {"contact_erp", io::Number(w.contact_erp)},
                  {"contact_cfm", io::Number(w.contact_cfm)},
                  {"gyroscopic_term", w.gyroscopic_term}};
}

std::string CsvRow(const std::string& setting, const world::AccuracyWalk& a, const world::AccuracyDifference& d, bool within) {
  double duty_mean = 0.0;
  for (double v : a.duty_factor) duty_mean += v / static_cast<double>(kLegs);
  return fmt::format(
      "{},{},{},{},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{},{},{},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{},{:.6g},{:.6g},"
      "{}\n",
      setting, CpgName(a.cpg), GaitName(a.gait), a.seed, a.distance_m, a.mean_speed_mps, duty_mean, a.body_height_m,
      a.height_range_m, a.roll_range_rad, a.pitch_range_rad, a.icr_violations, a.fell ? 1 : 0, a.diverged ? 1 : 0, d.distance_rel,
      d.duty_abs, d.height_abs_m, d.roll_range_abs_rad, d.pitch_range_abs_rad, d.new_icr, d.lift_off_mean_abs_s,
      1e6 * a.wall_per_step_s, within ? 1 : 0);
}

/// The settings to compare: before, default and each --setting (labels unique).
std::vector<world::WorldSetting> SettingsToCompare(const AccuracyOptions& o) {
  std::vector<world::WorldSetting> settings{world::BeforeSetting(), world::DefaultSetting()};
  for (const std::string& text : o.settings) {
    world::WorldSetting s = ParseSettingFlag(text);
    for (const world::WorldSetting& other : settings)
      if (other.name == s.name) throw UsageError(fmt::format("--setting '{}': the label '{}' is used twice", text, s.name));
    settings.push_back(std::move(s));
  }
  return settings;
}

io::Json TolerancesJson(const world::AccuracyTolerances& tol) {
  return io::Json{{"distance_rel", tol.distance_rel},
                  {"duty_abs", tol.duty_abs},
                  {"height_abs_m", tol.height_abs_m},
                  {"tilt_range_abs_rad", tol.tilt_range_abs_rad},
                  {"lift_off_mean_abs_s", tol.lift_off_mean_abs_s},
                  {"new_icr", 0},
                  {"new_falls", 0}};
}

/// The table on standard output: the reference, then each setting's worst walk per figure.
void PrintTable(const AccuracyOptions& o, std::size_t walks, const world::WorldSetting& reference,
                const std::vector<world::AccuracyWalk>& ref, const std::vector<world::WorldSetting>& settings,
                const std::vector<SettingSummary>& summaries, const world::AccuracyTolerances& tol) {
  long ref_icr = 0, ref_falls = 0;
  for (const auto& a : ref) {
    ref_icr += a.icr_violations;
    ref_falls += (a.fell || a.diverged) ? 1 : 0;
  }
  fmt::print(
      "gaitgen world-accuracy: {} walks of {} s per setting (every CPG x gait, seeds {}) against the reference "
      "(step {} ms, {} iterations)\n",
      walks, o.duration, o.seeds, 1e3 * reference.world.physics_step_s, reference.world.solver_iterations);
  fmt::print(
      "tolerances per walk: distance {:.0f}%, duty {}, body height {} mm, roll/pitch range {} rad, mean lift-off {} ms, no new "
      "ICR violations or falls\n\n",
      100.0 * tol.distance_rel, tol.duty_abs, 1e3 * tol.height_abs_m, tol.tilt_range_abs_rad, 1e3 * tol.lift_off_mean_abs_s);
  fmt::print(
      "| setting | step ms | iterations | us/step | walks within | distance | duty | height mm | roll range | pitch range | "
      "ICR | falls | lift-off ms mean (max) |\n");
  fmt::print("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::vector<double> ref_walls;
  for (const auto& a : ref) ref_walls.push_back(a.wall_per_step_s);
  std::sort(ref_walls.begin(), ref_walls.end());
  fmt::print("| reference | {} | {} | {:.1f} | - | - | - | - | - | - | {} | {} | - |\n", 1e3 * reference.world.physics_step_s,
             reference.world.solver_iterations, 1e6 * ref_walls[ref_walls.size() / 2], ref_icr, ref_falls);
  for (std::size_t k = 0; k < settings.size(); ++k) {
    const SettingSummary& s = summaries[k];
    const world::AccuracyDifference& w = s.worst;
    fmt::print("| {} | {} | {} | {:.1f} | {}/{} | {:+.1f}% | {:.4f} | {:.2f} | {:.4f} | {:.4f} | {} | {} | {:.1f} ({:.1f}) |\n",
               settings[k].name, 1e3 * settings[k].world.physics_step_s, settings[k].world.solver_iterations,
               1e6 * s.wall_per_step_s, s.within, s.walks, 100.0 * w.distance_rel, w.duty_abs, 1e3 * w.height_abs_m,
               w.roll_range_abs_rad, w.pitch_range_abs_rad, s.icr, s.falls, 1e3 * s.lift_off_mean_s, 1e3 * w.lift_off_max_abs_s);
  }
  fmt::print("\nThe worst walk of each figure; us/step is the median wall time of a physics step (not deterministic).\n");
  for (std::size_t k = 0; k < settings.size(); ++k)
    if (!summaries[k].first_failure.empty()) fmt::print("{}: outside, first: {}\n", settings[k].name, summaries[k].first_failure);
}

int RunWorldAccuracy(const AccuracyOptions& o) {
  CheckOutputFlags({{"--json", o.json}, {"--csv", o.csv}});
  const std::vector<std::uint64_t> seeds = ParseSeedList(o.seeds);
  const std::vector<world::WorldSetting> settings = SettingsToCompare(o);
  const world::WorldSetting reference = world::ReferenceSetting();
  const std::vector<world::AccuracyCase> cases = world::AccuracyCases(seeds);
  const std::size_t total = cases.size() * (settings.size() + 1);
  std::size_t done = 0;
  const auto run_all = [&](const world::WorldSetting& s) {
    std::vector<world::AccuracyWalk> walks;
    for (const world::AccuracyCase& c : cases) {
      walks.push_back(world::MeasureAccuracyWalk(c.cpg, c.gait, c.seed, o.duration, s.world));
      ++done;
      if (!o.quiet)
        fmt::print(stderr, "[{}/{}] {} {} {} seed {}: {:.3f} m, {:.1f} us/step\n", done, total, s.name, CpgName(c.cpg),
                   GaitName(c.gait), c.seed, walks.back().distance_m, 1e6 * walks.back().wall_per_step_s);
    }
    return walks;
  };
  const std::vector<world::AccuracyWalk> ref = run_all(reference);
  const world::AccuracyTolerances tol;
  io::Json doc{{"command", "world-accuracy"},
               {"version", GAITGEN_VERSION},
               {"duration_s", io::Number(o.duration)},
               {"seeds", seeds},
               {"tolerances", TolerancesJson(tol)}};
  io::Json ref_walks = io::Json::array();
  for (const auto& a : ref) ref_walks.push_back(WalkJson(a));
  doc["reference"] = io::Json{{"name", reference.name}, {"world", WorldJson(reference.world)}, {"walks", ref_walks}};
  std::string csv =
      "setting,cpg,gait,seed,distance_m,mean_speed_mps,duty_mean,body_height_m,height_range_m,roll_range_rad,pitch_range_rad,icr_"
      "violations,fell,diverged,distance_rel,duty_abs,height_abs_m,roll_range_abs_rad,pitch_range_abs_rad,new_icr,lift_off_mean_"
      "abs_"
      "s,wall_per_step_us,within\n";
  for (std::size_t k = 0; k < ref.size(); ++k) csv += CsvRow(reference.name, ref[k], world::Compare(ref[k], ref[k]), true);
  std::vector<SettingSummary> summaries;
  io::Json setting_docs = io::Json::array();
  for (const world::WorldSetting& s : settings) {
    const std::vector<world::AccuracyWalk> walks = run_all(s);
    summaries.push_back(Summarise(walks, ref, tol));
    io::Json walk_docs = io::Json::array();
    for (std::size_t k = 0; k < walks.size(); ++k) {
      const world::AccuracyDifference d = world::Compare(walks[k], ref[k]);
      const bool within = world::WithinTolerances(d, tol);
      io::Json w = WalkJson(walks[k]);
      w["difference"] = DifferenceJson(d);
      w["within"] = within;
      walk_docs.push_back(w);
      csv += CsvRow(s.name, walks[k], d, within);
    }
    const SettingSummary& sum = summaries.back();
    setting_docs.push_back(io::Json{{"name", s.name},
                                    {"world", WorldJson(s.world)},
                                    {"walks_within", sum.within},
                                    {"walks", walk_docs},
                                    {"worst", DifferenceJson(sum.worst)},
                                    {"median_wall_per_step_s", io::Number(sum.wall_per_step_s)},
                                    {"within", sum.within == sum.walks},
                                    {"first_failure", sum.first_failure}});
  }
  doc["settings"] = setting_docs;

  PrintTable(o, cases.size(), reference, ref, settings, summaries, tol);
  std::vector<std::pair<std::filesystem::path, std::string_view>> outputs;
  const std::string json_text = o.json.empty() ? std::string() : doc.dump(2) + "\n";
  if (!o.json.empty()) outputs.emplace_back(o.json, json_text);
  if (!o.csv.empty()) outputs.emplace_back(o.csv, csv);
  io::WriteFilesTogether(outputs);  // all or none
  // The world's own defaults decide the exit code; the other settings are for comparison.
  return summaries[1].within == summaries[1].walks ? 0 : 1;
}

}  // namespace

Command AddWorldAccuracyCommand(CLI::App& root) {
  auto o = std::make_shared<AccuracyOptions>();
  CLI::App* app = root.add_subcommand(
      "world-accuracy",
      "Compare the world's physics settings with a fine reference (2.5 ms, 40 iterations) over every CPG x gait; exits 1 "
      "when the world's defaults are outside the tolerances");
  // The figures compared are measured after the walks' 5 s transient: a shorter walk has none.
  app->add_option("--duration", o->duration,
                  fmt::format("Walking time of each walk, s (in ({}, {:.0f}]: the figures are measured after the {} s transient)",
                              kTransientS, kMaxDurationS, kTransientS))
      ->capture_default_str()
      ->check(FiniteInRange(kTransientS, kMaxDurationS, true));
  app->add_option("--seeds", o->seeds, "Seeds, comma separated")->capture_default_str();
  app->add_option("--setting", o->settings,
                  "A setting to compare besides 'before' and 'default': LABEL:KEY=VALUE[,KEY=VALUE...] on the world's defaults "
                  "(keys: physics_step_s, solver_iterations, merge_fixed_links, warm_start_servos, one_sided_servo_rows, "
                  "joint_space_servo_response, joint_space_contact_response, compact_solver_rows, skip_distant_ground_pairs, "
                  "solver_residual_threshold, warm_start_factor, contact_erp, "
                  "contact_cfm, gyroscopic_term; for a control of chaos gravity_mps2, ground_friction, servo_time_constant_s; "
                  "repeatable)");
  app->add_option("--json", o->json, "Write every walk's figures and differences as JSON to FILE")->check(NonEmptyPath());
  app->add_option("--csv", o->csv, "Write one row per setting and walk as CSV to FILE")->check(NonEmptyPath());
  app->add_flag("--quiet", o->quiet, "No progress lines on standard error");
  return Command{app, [o] { return RunWorldAccuracy(*o); }};
}

}  // namespace gaitgen::app
