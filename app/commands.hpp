#pragma once
/// \file commands.hpp
/// The subcommands of the one `gaitgen` command line. Each Add*Command registers its subcommand
/// (and its flags) on `root` and returns what to run when it was chosen.

#include <CLI/CLI.hpp>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace gaitgen::app {

/// A registered subcommand: its CLI11 node and the action that runs it (returns the exit code).
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

/// Bad user input found after parsing (a value out of range, a file that does not parse): the
/// message names the flag or field, the value and what was expected. Exit code 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

Command AddLearnCommand(CLI::App& root);
/// `gaitgen parameters`: the registry as the README's table.
Command AddParametersCommand(CLI::App& root);
Command AddWalkCommand(CLI::App& root);
/// `world-accuracy`: the world's physics settings against a fine reference (needs the world).
Command AddWorldAccuracyCommand(CLI::App& root);
/// Registers `robustness` and its `merge` subcommand; may return several commands.
std::vector<Command> AddRobustnessCommands(CLI::App& root);

}  // namespace gaitgen::app
