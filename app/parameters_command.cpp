// gaitgen parameters: every registered parameter with its range, unit, the paper's value and each
// preset's, as the Markdown table the README carries (tests/core/parameters_test.cpp compares the
// two).

#include <fmt/core.h>

#include "commands.hpp"
#include "gaitgen/core/parameters.hpp"

namespace gaitgen::app {

Command AddParametersCommand(CLI::App& root) {
  CLI::App* app = root.add_subcommand(
      "parameters", "Print every parameter --set accepts (name, range, unit, paper value, presets) as a Markdown table");
  return Command{app, [] {
                   fmt::print("{}", ParameterTableMarkdown());
                   return 0;
                 }};
}

}  // namespace gaitgen::app
