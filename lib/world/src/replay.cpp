#include "gaitgen/world/replay.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>
#include <string_view>

#include "gaitgen/world/leg_kinematics.hpp"

#ifdef GAITGEN_HAVE_THREE_JS
// Generated at build time from Debian's three.min.js and replay_player.js (see CMakeLists.txt).
extern const char kGaitgenThreeJs[];
extern const char kGaitgenReplayPlayerJs[];
#endif

namespace gaitgen::world {

namespace {

/// Integer units of the frame data: ms, 0.1 mm, mrad.
constexpr double kTimeUnit = 1e-3, kPositionUnit = 1e-4, kAngleUnit = 1e-3;

long Units(double v, double unit) { return std::isfinite(v) ? std::lround(v / unit) : 0; }

io::Json Vec(const Eigen::Vector3d& v) { return io::Json::array({v.x(), v.y(), v.z()}); }

io::Json Quat(const Eigen::Isometry3d& t) {
  const Eigen::Quaterniond q(t.linear());
  return io::Json::array({q.x(), q.y(), q.z(), q.w()});
}

io::Json ShapeJson(const CollisionShape& s) {
  const char* type = s.type == CollisionShape::Type::kBox      ? "box"
                     : s.type == CollisionShape::Type::kSphere ? "sphere"
                                                               : "cylinder";
  return {{"type", type}, {"size", Vec(s.size)}, {"p", Vec(s.origin.translation())}, {"q", Quat(s.origin)}};
}

std::string Html(std::string_view s) {
  std::string o;
  for (char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else if (c == '"') o += "&quot;";
    else o += c;
  }
  return o;
}

constexpr const char* kStyle =
    "<style>.gaitgen-replay{border:1px solid #ddd;padding:6px;margin:1em 0;max-width:1000px}"
    ".replay-view{position:relative;width:100%;height:440px;background:#f4f4f0;display:flex;align-items:center;"
    "justify-content:center;cursor:grab}.replay-view canvas{display:block}"
    ".replay-bar{display:flex;gap:10px;align-items:center;margin:6px 0;font-size:90%}"
    ".replay-timeline{position:relative;padding-top:14px}.replay-scrub{width:100%;margin:0}"
    ".replay-mark{position:absolute;top:0;width:3px;height:14px;margin-left:-1px;background:#c00;border:0;padding:0;cursor:"
    "pointer}"
    ".replay-events{font-size:85%;margin:4px 0}.replay-events button{font-size:90%}"
    ".replay-feet span{display:inline-block;width:1.4em;text-align:center;margin-right:2px;border:1px solid #999;"
    "border-radius:3px}.replay-feet span.on{background:#e8731a;color:#fff}"
    ".replay-note{color:#555;font-size:85%}</style>\n";

}  // namespace

bool Replay::Add(const ReplayFrame& f) {
  if (!frames.empty() && f.t < frames.back().t + kReplayFramePeriodS - 1e-9) return false;
  frames.push_back(f);
  return true;
}

void ReplayRecorder::Write(const TraceRow& row) { replay_.Add({row.t, row.body, row.joints, row.contacts}); }

io::Json ReplayRobotJson(const RobotModel& model) {
  io::Json links = io::Json::array(), joints = io::Json::array();
  for (const RobotLink& l : model.links) {
    io::Json shapes = io::Json::array();
    for (const CollisionShape& s : l.visuals.empty() ? l.collisions : l.visuals) shapes.push_back(ShapeJson(s));
    links.push_back({{"name", l.name}, {"joint", l.parent_joint}, {"foot", -1}, {"shapes", shapes}});
  }
  for (const RobotJoint& j : model.joints)
    joints.push_back({{"name", j.name},
                      {"parent", j.parent_link},
                      {"child", j.child_link},
                      {"p", Vec(j.origin.translation())},
                      {"q", Quat(j.origin)},
                      {"axis", Vec(j.axis)},
                      {"trace", -1}});
  for (int i = 0; i < kLegs; ++i) {
    const LegGeometry g = LegGeometryFromModel(model, LegUrdfNames()[static_cast<std::size_t>(i)]);
    for (int k = 0; k < 3; ++k) joints[static_cast<std::size_t>(g.joints[static_cast<std::size_t>(k)])]["trace"] = 3 * i + k;
    links[static_cast<std::size_t>(g.foot_link)]["foot"] = i;
  }
  return {{"name", model.name}, {"links", links}, {"joints", joints}};
}

std::string ScriptJson(const io::Json& j) {
  const std::string text = j.dump();
  std::string o;
  o.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '<') o += "\\u003c";
    else if (c == '>') o += "\\u003e";
    else if (c == '&') o += "\\u0026";
    else if (c == '@') o += "\\u0040";
    else if (c == '\xe2' && i + 2 < text.size() && text[i + 1] == '\x80' && (text[i + 2] == '\xa8' || text[i + 2] == '\xa9')) {
      o += text[i + 2] == '\xa8' ? "\\u2028" : "\\u2029";
      i += 2;
    } else {
      o += c;
    }
  }
  return o;
}

bool ReplayAvailable() {
#ifdef GAITGEN_HAVE_THREE_JS
  return true;
#else
  return false;
#endif
}

std::string ReplaySection(const Replay& r, int id) {
  io::Json t = io::Json::array(), p = io::Json::array(), o = io::Json::array(), q = io::Json::array(), c = io::Json::array();
  for (const ReplayFrame& f : r.frames) {
    t.push_back(Units(f.t, kTimeUnit));
    for (int k = 0; k < 3; ++k) p.push_back(Units(f.body.position[k], kPositionUnit));
    for (double a : {f.body.roll, f.body.pitch, f.body.yaw}) o.push_back(Units(a, kAngleUnit));
    for (double a : f.joints) q.push_back(Units(a, kAngleUnit));
    c.push_back(f.contacts);
  }
  io::Json events = io::Json::array();
  for (const ReplayEvent& e : r.events) events.push_back({{"t", e.t}, {"label", e.label}});
  const double duration = r.frames.empty() ? 0.0 : r.frames.back().t;
  const io::Json data{{"title", r.title},
                      {"duration", duration},
                      {"scale", {{"time", kTimeUnit}, {"position", kPositionUnit}, {"angle", kAngleUnit}}},
                      {"events", events},
                      {"frames", {{"t", t}, {"p", p}, {"r", o}, {"q", q}, {"c", c}}}};
  std::string h = fmt::format("<div class=\"gaitgen-replay\" id=\"replay-{}\">\n", id);
  if (!ReplayAvailable())
    return h +
           "<p class=\"replay-note\">3D replay not available: this gaitgen was built without three.js (Debian package "
           "libjs-three).</p></div>\n";
  if (r.frames.size() < 2)
    return h + "<p class=\"replay-note\">3D replay not available: the trace has fewer than two frames.</p></div>\n";
  h += "<div class=\"replay-view\"><button type=\"button\" class=\"replay-show\">Show the 3D replay here</button></div>\n"
       "<div class=\"replay-bar\"><button type=\"button\" class=\"replay-play\">Play</button>"
       "<label>speed <select class=\"replay-speed\"><option value=\"0.25\">0.25×</option><option value=\"0.5\">0.5×</option>"
       "<option value=\"1\" selected>1×</option><option value=\"2\">2×</option><option value=\"4\">4×</option></select></label>"
       "<span class=\"replay-time\"></span><span class=\"replay-feet\" title=\"feet on the ground (paper leg numbers)\"></span>"
       "<span class=\"replay-note\">drag to orbit, wheel to zoom</span></div>\n";
  h += fmt::format(
      "<div class=\"replay-timeline\"><div class=\"replay-marks\"></div><input class=\"replay-scrub\" type=\"range\" min=\"0\" "
      "max=\"{:.3f}\" step=\"0.01\" value=\"0\" aria-label=\"time (s)\"></div>\n<ol class=\"replay-events\"></ol>\n",
      duration);
  h += "<script type=\"application/json\" class=\"replay-data\">" + ScriptJson(data) + "</script>\n</div>\n";
  return h;
}

std::string ReplayScripts(const io::Json& robot) {
  std::string h = kStyle;
  if (!ReplayAvailable()) return h;
  h += "<script type=\"application/json\" id=\"gaitgen-replay-robot\">" + ScriptJson(robot) + "</script>\n";
#ifdef GAITGEN_HAVE_THREE_JS
  // three.js r111 (MIT licence), as Debian ships it.
  h += "<script>\n";
  h += kGaitgenThreeJs;
  h += "\n</script>\n<script>\n";
  h += kGaitgenReplayPlayerJs;
  h += "\n</script>\n";
#endif
  return h;
}

std::string ReplayPage(const Replay& replay, const io::Json& robot, const std::string& heading, const std::string& note) {
  std::string h = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" + Html(heading) +
                  "</title>\n<style>body{font-family:sans-serif;margin:2em;max-width:1100px}</style></head><body>\n";
  h += "<h1>" + Html(heading) + "</h1>\n<p>" + Html(note) + "</p>\n";
  h += ReplaySection(replay, 1);
  h += ReplayScripts(robot);
  return h + "</body></html>\n";
}

}  // namespace gaitgen::world
