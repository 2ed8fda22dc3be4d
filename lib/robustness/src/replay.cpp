#include "gaitgen/robustness/replay.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <vector>

#ifdef GAITGEN_HAVE_WORLD
#include "gaitgen/world/replay.hpp"
#include "gaitgen/world/walker.hpp"
#endif

namespace gaitgen::robustness {

namespace fs = std::filesystem;

namespace {

std::string Note(int id, const std::string& why) {
  std::string text;
  for (char c : why) {
    if (c == '<') text += "&lt;";
    else if (c == '>') text += "&gt;";
    else if (c == '&') text += "&amp;";
    else text += c;
  }
  return fmt::format(
      "<div class=\"gaitgen-replay\" id=\"replay-{}\"><p class=\"replay-note\">3D replay not available: {}</p></div>\n", id,
      text);
}

#ifdef GAITGEN_HAVE_WORLD
/// The robot every world run walks with (the default model), or why it could not be loaded.
// clang-tidy 14 reads the io::Json member's noexcept move constructor as throwing (it calls
// nlohmann's assert_invariant); nothing here throws.
// NOLINTNEXTLINE(bugprone-exception-escape)
struct DefaultRobot {
  io::Json json;
  std::string problem;
};

const DefaultRobot& Robot() {
  static const DefaultRobot robot = [] {
    DefaultRobot r;
    try {
      r.json = world::ReplayRobotJson(world::LoadRobotModel(world::DefaultUrdfPath()));
    } catch (const std::exception& e) {
      r.problem = e.what();
    }
    return r;
  }();
  return robot;
}

std::vector<std::string_view> Split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= line.size(); ++i)
    if (i == line.size() || line[i] == ',') {
      out.push_back(line.substr(start, i - start));
      start = i + 1;
    }
  return out;
}

std::optional<double> Number(std::string_view s) {
  double v = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

/// The frames of a robustness trace (run.cpp's TraceWriter), found by column name. Throws
/// std::runtime_error naming the column or line that is missing or wrong.
world::Replay ReadTrace(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(fs::symlink_status(file, ec))) throw std::runtime_error("its trace is not a regular file");
  std::ifstream in(file, std::ios::binary);
  std::string line;
  if (!in || !std::getline(in, line)) throw std::runtime_error("its trace cannot be read");
  std::map<std::string, std::size_t, std::less<>> column;
  const auto names = Split(line);
  for (std::size_t i = 0; i < names.size(); ++i) column.emplace(std::string(names[i]), i);
  std::vector<std::string> wanted = {"t", "contacts", "x", "y", "z", "roll", "pitch", "yaw"};
  for (int i = 1; i <= kLegs; ++i)
    for (const char* j : {"coxa", "femur", "tibia"}) wanted.push_back(fmt::format("q{}_{}", i, j));
  std::vector<std::size_t> at;
  for (const std::string& w : wanted) {
    const auto it = column.find(w);
    if (it == column.end())
      throw std::runtime_error(
          fmt::format("its trace has no column '{}' (a trace made before gaitgen recorded joint angles)", w));
    at.push_back(it->second);
  }
  world::Replay replay;
  std::vector<double> v(wanted.size());
  long number = 1;
  double last_t = -std::numeric_limits<double>::infinity();
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    const auto cells = Split(line);
    for (std::size_t k = 0; k < at.size(); ++k) {
      const auto n = at[k] < cells.size() ? Number(cells[at[k]]) : std::nullopt;
      if (!n) throw std::runtime_error(fmt::format("its trace's line {} has no number in column '{}'", number, wanted[k]));
      v[k] = *n;
    }
    if (!(v[0] > last_t))
      throw std::runtime_error(fmt::format("its trace's line {}: time {} does not follow {}", number, v[0], last_t));
    last_t = v[0];
    if (!(v[1] >= 0 && v[1] < 64 && v[1] == std::floor(v[1])))
      throw std::runtime_error(fmt::format("its trace's line {}: contacts {} is not a 6-bit mask", number, v[1]));
    world::ReplayFrame f;
    f.t = v[0];
    f.contacts = static_cast<std::uint8_t>(v[1]);
    f.body.position = {v[2], v[3], v[4]};
    f.body.roll = v[5];
    f.body.pitch = v[6];
    f.body.yaw = v[7];
    for (std::size_t k = 0; k < 18; ++k) f.joints[k] = v[8 + k];
    replay.Add(f);
  }
  return replay;
}
#endif

}  // namespace

std::string RunReplayHtml(const io::Json& scenario, const io::Json& run, const fs::path& dir, int id) {
#ifdef GAITGEN_HAVE_WORLD
  if (!world::ReplayAvailable()) return Note(id, "this gaitgen was built without three.js (Debian package libjs-three)");
  if (!Robot().problem.empty()) return Note(id, "the robot model does not load: " + Robot().problem);
  world::Replay replay;
  try {
    replay = ReadTrace(dir / run["trace"].get<std::string>());
  } catch (const std::runtime_error& e) {
    return Note(id, e.what());
  }
  replay.title = fmt::format("{} seed {}", scenario["name"].get<std::string>(), run["seed"].dump());
  for (const io::Json& e : scenario["events"]) replay.events.push_back({e["at"].get<double>(), e["label"].get<std::string>()});
  return world::ReplaySection(replay, id);
#else
  (void)scenario;
  (void)run;
  (void)dir;
  return Note(id, "this gaitgen was built without the world");
#endif
}

std::string ReplayScriptsHtml() {
#ifdef GAITGEN_HAVE_WORLD
  return Robot().problem.empty() ? world::ReplayScripts(Robot().json) : std::string();
#else
  return {};
#endif
}

}  // namespace gaitgen::robustness
