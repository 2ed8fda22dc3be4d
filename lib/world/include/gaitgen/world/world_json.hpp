#pragma once
/// \file world_json.hpp
/// JSON forms of a walk's results, the one place they are written so the walk command, the
/// robustness suite and the report read the same fields. The world owns its JSON: gaitgen::io
/// knows nothing of the world, so a build without Bullet (-DGAITGEN_BUILD_WORLD=OFF) has io.

#include "gaitgen/io/json.hpp"
#include "gaitgen/world/walker.hpp"

namespace gaitgen::world {

using io::Json;

/// The measures of a walk: distance_m, mean_speed_mps, lateral_drift_m, heading_change_rad, fell,
/// fall_time_s, max_roll_rad, max_pitch_rad, body_height_m, duty_factor (six, paper leg order),
/// icr_violations {contralateral, ipsilateral, order, total}, cycles_counted, triggers, energy_J,
/// cost_of_transport, transient_s, sim_time_s, wall_time_s, learn_time_s, learn_wall_time_s,
/// diverged. NaN becomes null.
Json WalkMeasuresJson(const WalkMeasures& m);

/// The world and walk parameters of a configuration (for reproducing a run), without the
/// controller configuration (see ConfigJson).
Json WorldConfigJson(const WalkConfig& c);

/// A whole walk: {"config": ..., "controller_config": ..., "learning_at_start": ..., "learned_at_end": ...,
/// "measures": ...} with the measures' fields also at the top level for readers that want them flat.
Json WalkResultJson(const WalkConfig& c, const WalkResult& r);

}  // namespace gaitgen::world
