#pragma once
/// \file options.hpp
/// Parsing of the flags every subcommand shares (CPG, gait, ordering, preset, --set), with
/// messages that name the flag, the value and what was expected.

#include <string>
#include <vector>

#include "commands.hpp"
#include "gaitgen/core/controller.hpp"

namespace gaitgen::app {

CpgKind ParseCpgFlag(const std::string& value, const std::string& flag = "--cpg");
Gait ParseGaitFlag(const std::string& value, const std::string& flag = "--gait");
OrderingForm ParseOrderingFlag(const std::string& value, const std::string& flag = "--ordering");
Preset ParsePresetFlag(const std::string& value, const std::string& flag = "--preset");

/// Applies `--set NAME=VALUE` flags to `c`; throws UsageError for an unknown name or bad value.
void ApplySetFlags(AnyController& c, const std::vector<std::string>& sets);

/// A CLI11 check that rejects NaN and infinities.
CLI::Validator FiniteNumber();
/// A CLI11 check that accepts only finite numbers > 0 (rejects NaN, which CLI::PositiveNumber lets through).
CLI::Validator PositiveFinite();

}  // namespace gaitgen::app
