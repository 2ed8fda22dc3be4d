#pragma once
/// \file results_schema.hpp
/// Checks a results.json document (one `gaitgen robustness` wrote, possibly on another machine,
/// possibly hostile) before anything reads it: every field that `merge` and the report touch
/// must be there with the right type and a sane value, and every trace path must be a plain file
/// name inside the shard's `traces/` folder. A document that passes can be merged and reported
/// without any library exception.

#include <filesystem>
#include <stdexcept>
#include <string>

#include "gaitgen/io/json.hpp"

namespace gaitgen::robustness {

/// A results file that cannot be used: "FILE: FIELD: problem".
struct ResultsError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

/// The `format` field of every results document this version writes.
inline constexpr const char* kResultsFormat = "gaitgen-robustness/1";

/// Whether a results document must have its `execution` record: a shard's or merged results do;
/// a baseline (ComparableResults) has it removed, and compare reads either.
enum class ExecutionField { kRequired, kOptional };

/// Throws ResultsError "FILE: FIELD: problem" (FILE = `file`) unless `results` has the schema
/// merge, compare and the report rely on: every field typed and in range, each run's index once,
/// its scenario one of the suite's with as many events, its seed one of that scenario's seeds and
/// each (scenario, seed) once, no more runs than total_runs. Does not look at the file system.
void ValidateResults(const io::Json& results, const std::string& file, ExecutionField execution = ExecutionField::kRequired);

/// Checks a run's `trace` field: "" (no trace) or "traces/NAME" with NAME a plain file name (no
/// '/', not "." or "..", no control characters). Throws ResultsError naming `file` and `field`.
void ValidateTraceName(const std::string& trace, const std::string& file, const std::string& field);

/// Reads and parses `dir`/results.json and validates it (ValidateResults), and checks that every
/// trace it names is a regular file (not a symbolic link) inside `dir`/traces, itself a real
/// folder. Throws ResultsError "FILE: FIELD: problem".
io::Json ReadResultsFolder(const std::filesystem::path& dir);

}  // namespace gaitgen::robustness
