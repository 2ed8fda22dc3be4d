#pragma once
/// \file replay.hpp
/// The report's 3D replays: one per traced world run, drawn from the run's trace (body pose,
/// joint angles, feet) with the default robot model, the scenario's events marked on its
/// timeline (see gaitgen/world/replay.hpp for the player).

#include <filesystem>
#include <string>

#include "gaitgen/io/json.hpp"

namespace gaitgen::robustness {

/// The replay of traced world run `run` of `scenario` (results.json forms), its trace read from
/// `dir`; `id` tells the page's replays apart. When there can be none (a build without the world
/// or three.js, a trace without joint angles, a trace that does not parse, a robot model that
/// does not load) a short note says why instead.
std::string RunReplayHtml(const io::Json& scenario, const io::Json& run, const std::filesystem::path& dir, int id);

/// What the page needs once after its replays (the robot, three.js, the player).
std::string ReplayScriptsHtml();

}  // namespace gaitgen::robustness
