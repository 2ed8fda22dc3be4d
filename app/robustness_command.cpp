// Placeholder until the robustness suite lands (owned by the robustness work; replace wholesale).
#include "commands.hpp"
namespace gaitgen::app {
std::vector<Command> AddRobustnessCommands(CLI::App& root) {
  Command c;
  c.app = root.add_subcommand("robustness", "Run the robustness suite (not built yet)");
  c.run = [] { throw std::runtime_error("robustness is not built yet"); return 1; };
  return {c};
}
}  // namespace gaitgen::app
