// Placeholder until the world lands (owned by the world work; replace wholesale).
#include "commands.hpp"
namespace gaitgen::app {
Command AddWalkCommand(CLI::App& root) {
  Command c;
  c.app = root.add_subcommand("walk", "Walk the simulated hexapod on the learned rhythm (not built yet)");
  c.run = [] { throw std::runtime_error("walk is not built yet"); return 1; };
  return c;
}
}  // namespace gaitgen::app
