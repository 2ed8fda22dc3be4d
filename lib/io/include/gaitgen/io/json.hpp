#pragma once
/// \file json.hpp
/// JSON forms of the core library's results and configuration: the one place they are written,
/// so the CLI, the robustness suite, the report and the tests read the same numbers.

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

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

/// What one learning run (`gaitgen learn`, `gaitgen.learn` in Python) gives.
struct LearningRun {
  /// Steps taken: `iterations`, or fewer when the state diverged.
  int steps = 0;
  /// Whether the state left the finite range (checked every 100 steps and at the end) or the
  /// evaluation saw divergence; diverged_at is the step it was seen at, -1 if never.
  bool diverged = false;
  long diverged_at = -1;
  /// Wall time of the steps, s (not deterministic).
  double wall_time_s = 0.0;
  ControllerSnapshot learned;
  /// The evaluation after the run; when the steps diverged, NaN figures with `diverged` true.
  LearningEvaluation evaluation;
};

/// Runs `iterations` steps of `dt` on `c`, calling `after_step(c, k)` after step k (0-based) when
/// given (the CLI's trace), then evaluates the result. The one learning loop the CLI and the
/// Python module share.
LearningRun RunLearning(AnyController& c, int iterations, double dt,
                        const std::function<void(const AnyController&, int)>& after_step = {});

/// The document `gaitgen learn --json` writes: command, version, seed, iterations, dt, preset,
/// isa, config, diverged, diverged_at_step, learned, metrics, wall_time_s.
Json LearnJson(const LearningRun& run, const ControllerConfig& config, CpgKind kind, std::uint64_t seed, int iterations,
               double dt, const std::string& preset, double random_cpg_state, const std::string& version);

}  // namespace gaitgen::io
