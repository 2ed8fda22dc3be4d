#pragma once
/// \file replay.hpp
/// An interactive 3D replay of a walk as HTML: the robot drawn from the shapes of its URDF (as
/// the world's RobotModel holds them), posed over time by the body pose and joint angles of a
/// trace, feet coloured while they touch the ground, a timeline with the run's events marked,
/// play, pause, scrub and an orbiting camera. three.js (Debian's libjs-three) and the player are
/// inlined, so a page needs no network.
///
/// Frame data is written as integers (time in ms, positions in 0.1 mm, angles in mrad) and kept
/// at most every kReplayFramePeriodS; the player interpolates between frames.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "gaitgen/io/json.hpp"
#include "gaitgen/world/robot_model.hpp"
#include "gaitgen/world/walker.hpp"

namespace gaitgen::world {

/// Smallest time between two kept replay frames, s (25 frames per second of robot time).
inline constexpr double kReplayFramePeriodS = 0.04;

/// One pose of the robot: walking time (s), body pose, joint angles (TraceRow::joints order:
/// leg i's coxa, femur, tibia at 3i, 3i + 1, 3i + 2; rad) and feet on the ground (bit i = leg i).
struct ReplayFrame {
  double t = 0.0;
  BodyState body;
  std::array<double, 18> joints{};
  std::uint8_t contacts = 0;
};

/// A mark on the timeline: time (s) and what happened.
struct ReplayEvent {
  double t = 0.0;
  std::string label;
};

/// What one replay shows.
struct Replay {
  std::string title;
  std::vector<ReplayFrame> frames;
  std::vector<ReplayEvent> events;
  /// Appends `f` when it is at least kReplayFramePeriodS after the last kept frame (or the first);
  /// returns whether it was kept. Frames must come in time order.
  bool Add(const ReplayFrame& f);
};

/// A TraceSink that records a replay from a walk's trace rows.
class ReplayRecorder : public TraceSink {
 public:
  void Write(const TraceRow& row) override;
  Replay& replay() { return replay_; }

 private:
  Replay replay_;
};

/// The robot as the replay draws it: every link with its visual shapes (its collision shapes
/// when it has no visual), every joint's frame and axis, which trace column turns each leg joint
/// and which link is each leg's foot. Throws std::runtime_error when the model lacks a leg.
io::Json ReplayRobotJson(const RobotModel& model);

/// `j` as text that is safe inside an HTML <script> element: '<', '>', '&', '@', U+2028 and U+2029
/// are written as JSON \u escapes (they can occur only inside JSON strings), so no value can close
/// the element, open a comment or end a JavaScript line.
std::string ScriptJson(const io::Json& j);

/// Whether this build holds three.js (libjs-three was found when it was built).
bool ReplayAvailable();

/// The markup of one replay (controls, timeline and its frame data); `id` tells replays on one
/// page apart. The page also needs ReplayScripts once, after every replay.
std::string ReplaySection(const Replay& replay, int id);

/// The robot, the style, three.js and the player: once per page, after the replays' sections.
std::string ReplayScripts(const io::Json& robot);

/// A whole self-contained HTML page with one replay.
std::string ReplayPage(const Replay& replay, const io::Json& robot, const std::string& heading, const std::string& note);

}  // namespace gaitgen::world
