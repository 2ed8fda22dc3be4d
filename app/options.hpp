#pragma once
/// \file options.hpp
/// Parsing of the flags every subcommand shares (CPG, gait, ordering, preset, --set), with
/// messages that name the flag, the value and what was expected.

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "commands.hpp"
#include "gaitgen/core/controller.hpp"

namespace gaitgen::app {

CpgKind ParseCpgFlag(const std::string& value, const std::string& flag = "--cpg");
Gait ParseGaitFlag(const std::string& value, const std::string& flag = "--gait");
/// "tripod, transition, wave": the named gaits `n_legs` legs have, for messages.
std::string GaitNamesFor(int n_legs);
OrderingForm ParseOrderingFlag(const std::string& value, const std::string& flag = "--ordering");
Preset ParsePresetFlag(const std::string& value, const std::string& flag = "--preset");

/// Parses `--set NAME=VALUE` flags for a controller of `kind`, checking each name and value
/// against the registry (parameters.hpp, which the suite parser and SetParameter use too); throws
/// UsageError with the flag and the registry's message (the name, the value, the range).
std::vector<std::pair<std::string, double>> ParseSetFlags(CpgKind kind, const std::vector<std::string>& sets);

/// Applies `--set NAME=VALUE` flags to `c`; throws UsageError for an unknown name or bad value.
void ApplySetFlags(AnyController& c, const std::vector<std::string>& sets);
/// Applies `--set NAME=VALUE` flags to the configuration of a `kind` controller (so the JSON's
/// `config` records them); throws UsageError for an unknown name or bad value.
void ApplySetFlags(ControllerConfig& config, CpgKind kind, const std::vector<std::string>& sets);

/// The help of `--preset`: each preset's name and what it is.
std::string PresetHelp();

/// A seed flag's value: decimal digits only, in [0, 2^64 - 1] (no sign, no space, no wrap).
std::uint64_t ParseSeedFlag(const std::string& text, const std::string& flag = "--seed");

/// Checks the output flags of a command before it runs (gaitgen::io::CheckOutputPath for each
/// non-empty one), that no two name the same destination and that none is one of the `inputs`
/// (flag and path of each file the command reads); throws UsageError naming the flag.
void CheckOutputFlags(const std::vector<std::pair<std::string, std::string>>& flag_and_path,
                      const std::vector<std::pair<std::string, std::string>>& inputs = {});

/// Whether `path` ("-", /dev/stdout, ...) is this process's standard output.
bool IsStandardOutput(const std::string& path);

/// The gait pattern of `--legs N`, `--gait NAME` or `--duty β` (not both), `--legs-lost I,J,...`
/// (leg indices as the suite's `disable_leg`: 0..N−1, each at most once, at least one leg left).
/// Neither --gait nor --duty: β = 1/2 (tripod for six legs, trot for four). Throws UsageError
/// naming the flag, the value and what was expected.
GaitPattern ParseGaitPatternFlags(int n_legs, const std::optional<std::string>& gait, const std::optional<double>& duty,
                                  const std::optional<std::string>& legs_lost);

/// A CLI11 check that rejects NaN and infinities.
CLI::Validator FiniteNumber();
/// A CLI11 check that accepts only finite numbers >= 0.
CLI::Validator NonNegativeFinite();
/// A CLI11 check that accepts only finite numbers > 0 (rejects NaN, which CLI::PositiveNumber lets through).
CLI::Validator PositiveFinite();
/// A CLI11 check that accepts only finite numbers in [low, high] ((low, high] when `low_open`).
CLI::Validator FiniteInRange(double low, double high, bool low_open = false);
/// A CLI11 check of a path flag: refuses an empty value (which would otherwise mean "not given").
CLI::Validator NonEmptyPath();
/// A CLI11 check of an integer flag: decimal digits only, in [low, high]; the message says the range
/// (or `expected`, when given, e.g. "an even number of legs from 4 to 8").
CLI::Validator IntegerInRange(long long low, long long high, const std::string& expected = {});

}  // namespace gaitgen::app
