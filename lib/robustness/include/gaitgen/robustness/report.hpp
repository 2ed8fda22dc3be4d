#pragma once
/// \file report.hpp
/// The report writers: results.json (machine-readable), summary.md (fit for a CI job summary)
/// and report.html (self-contained: tables with pass/fail verdicts and inline SVG plots made by
/// gnuplot from the traces). Every file is written through a temporary file and a rename.

#include <filesystem>
#include <string>

#include "gaitgen/io/json.hpp"

namespace gaitgen::robustness {

/// How long the suite took: "Wall time 44.1 s for 736 runs with 2 jobs: 16.7 runs per second." (the
/// results' execution.wall_time_s, from the start of the first run to the last result; for merged
/// shards the sum of the shards' wall times, said so). summary.md, report.html and the command's
/// stdout print this same sentence.
std::string WallTimeText(const io::Json& results);

/// The summary.md text of a results document.
std::string SummaryMarkdown(const io::Json& unescaped);

/// The report.html text; traces are read from `dir` (where results.json lives) and plotted
/// with gnuplot. Plots that cannot be made (no gnuplot) are replaced by a visible notice.
std::string ReportHtml(const io::Json& results, const std::filesystem::path& dir);

/// Writes results.json, summary.md and report.html into `dir`.
void WriteOutputs(const io::Json& results, const std::filesystem::path& dir);

/// Number of plots ReportHtml makes for `results` (what a rendering test expects to find).
int ExpectedPlotCount(const io::Json& results);

}  // namespace gaitgen::robustness
