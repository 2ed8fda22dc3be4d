#pragma once
/// \file history.hpp
/// `gaitgen robustness history DIR... --out DIR`: the results of several runs of a suite (one
/// folder with a results.json per night or commit, in the order given) side by side, as one
/// self-contained HTML trend page (no script, no network; inline SVG plots).
///
/// Per scenario and night: the converged fraction (runs whose controller reached the gait before
/// the first event, over all runs: the "Converged" column of summary.md) and, per event, the
/// re-converged fraction (runs that re-converged after the event, over the runs that reached it:
/// the "Re-converged" column) with the median re-convergence in gait periods over the runs that
/// re-converged (the "Median periods" column).
///
/// Each scenario also shows its controller per night and marks a night whose controller differs
/// from the night before: a scenario without a preset ran plain before 2026-12-24 and robust since,
/// and its figures of the two are not one series.

#include <filesystem>
#include <string>
#include <vector>

#include "gaitgen/io/json.hpp"

namespace gaitgen::robustness {

/// One event of a scenario in one night.
struct EventTrend {
  std::string label;
  int runs = 0, reached = 0, reconverged = 0;
  /// Median of reconvergence_periods over the runs that re-converged; NaN when none did.
  double median_periods = 0;
};

/// One scenario in one night.
struct ScenarioTrend {
  /// The scenario's name, with the controller's retired name "default" read as "plain" (see
  /// SummarizeNight), so that a row keeps its nights across the rename of 2026-12-24.
  std::string name;
  /// The controller its runs used: the variant's name for a scenario with variants, else its preset
  /// ("robust", "plain", "paper"); the retired preset "default" of documents written before
  /// 2026-12-24 reads "plain", the preset it named then. Empty where the document names none.
  std::string controller;
  int runs = 0, converged = 0;
  std::vector<EventTrend> events;
};

/// One night: a results.json.
struct NightTrend {
  std::string label;  // the folder's name
  std::string commit, version, suite;
  /// A part of the suite (`--only`, the document's `suite.only`): its patterns as the command line
  /// gave them, e.g. "--only \"goal-*\""; empty for a whole suite. The page marks the scenarios a
  /// part did not run "not in this part" rather than leaving their cells blank.
  std::string part;
  std::vector<ScenarioTrend> scenarios;
};

/// The trend figures of one results document; `label` names it on the page. Throws
/// std::invalid_argument naming `label`, the field and what was expected for a document that is
/// not a gaitgen results file.
NightTrend SummarizeNight(const io::Json& results, const std::string& label);

/// Reads DIR/results.json of every folder, in order. Throws std::invalid_argument naming the
/// folder for one without a readable results.json.
std::vector<NightTrend> LoadHistory(const std::vector<std::filesystem::path>& dirs);

/// The trend page.
std::string HistoryHtml(const std::vector<NightTrend>& nights);

/// Writes out/index.html (atomically; creates `out`).
void WriteHistory(const std::vector<NightTrend>& nights, const std::filesystem::path& out);

}  // namespace gaitgen::robustness
