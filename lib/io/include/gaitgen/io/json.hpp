#pragma once
/// \file json.hpp
/// JSON forms of the core library's results and configuration: the one place they are written,
/// so the CLI, the robustness suite, the report and the tests read the same numbers.

#include <nlohmann/json.hpp>

#include "gaitgen/core/controller.hpp"
#include "gaitgen/core/measures.hpp"

namespace gaitgen::io {

using Json = nlohmann::ordered_json;

/// Six leg values as a JSON array in the paper's numbering (index 0 = leg 1).
Json LegArray(const LegVector& v, int n_legs = kLegs);

/// The learned quantities of a controller: a, phases, centres, pivot, ε, s.
Json LearnedJson(const ControllerSnapshot& s);

/// A LearningEvaluation as the `metrics` object of `gaitgen learn --json`.
Json MetricsJson(const LearningEvaluation& e);

/// Every parameter of a controller configuration, for reproducing a run.
Json ConfigJson(const ControllerConfig& c, CpgKind kind);

/// JSON numbers cannot be NaN or infinite: those become null.
Json Number(double v);

}  // namespace gaitgen::io
