// gaitgen: the command line of the gait library, the hexapod world and the robustness suite.

#include <fmt/core.h>

#include <exception>
#include <vector>

#include "commands.hpp"

int main(int argc, char** argv) {
  using namespace gaitgen::app;
  CLI::App root{"gaitgen: self-organizing CPG-RBF gait generation and its hexapod test bench"};
  root.require_subcommand(1);
  root.set_version_flag("--version", std::string(GAITGEN_VERSION));
  std::vector<Command> commands;
  commands.push_back(AddLearnCommand(root));
  commands.push_back(AddWalkCommand(root));
  for (Command& c : AddRobustnessCommands(root)) commands.push_back(std::move(c));
  try {
    root.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every bad flag or value exits 2 with CLI11's message, which
    // names the flag and the value.
    const int code = root.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    // The deepest chosen command runs (so `robustness merge` wins over `robustness`).
    for (auto it = commands.rbegin(); it != commands.rend(); ++it)
      if (it->app->parsed()) return it->run();
  } catch (const UsageError& e) {
    fmt::print(stderr, "gaitgen: error: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "gaitgen: error: {}\n", e.what());
    return 1;
  }
  return 0;
}
