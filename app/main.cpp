// gaitgen: the command line of the gait library, the hexapod world and the robustness suite.

#include <fmt/core.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "commands.hpp"
#include "gaitgen/core/simd.hpp"

namespace {

/// The command line; every exception of a command is caught in it and becomes a message and an
/// exit code (2 for usage).
int Main(int argc, char** argv) {
  using namespace gaitgen::app;
  CLI::App root{"gaitgen: self-organizing CPG-RBF gait generation and its hexapod test bench"};
  root.require_subcommand(1);
  root.set_version_flag("--version", std::string(GAITGEN_VERSION));
  // Before the subcommands are added, so they inherit it: `gaitgen learn --isa generic` works.
  root.fallthrough();
  std::string isa = "best";
  root.add_option("--isa", isa,
                  "Instruction set of each controller step: best (the widest this CPU has) | generic | avx2 | "
                  "avx512. generic gives identical results on every x86-64 machine; the others differ from it in "
                  "the last bits (FMA)")
      ->capture_default_str()
      ->check(CLI::IsMember({"best", "generic", "avx2", "avx512"}));
  std::vector<Command> commands;
  commands.push_back(AddLearnCommand(root));
  commands.push_back(AddParametersCommand(root));
#ifdef GAITGEN_APP_HAVE_WALK
  commands.push_back(AddWalkCommand(root));
  commands.push_back(AddWorldAccuracyCommand(root));
#else
  // A build without the world still knows the word, so that `gaitgen walk` says why it cannot.
  CLI::App* walk = root.add_subcommand("walk", "(not in this build: it has no Bullet world)");
  walk->fallthrough(false);
  walk->prefix_command();  // takes every argument after it unparsed
  commands.push_back({walk, []() -> int {
                        throw UsageError(
                            "walk needs the Bullet world, and this gaitgen was built without it "
                            "(GAITGEN_BUILD_WORLD=OFF); rebuild with the world to walk");
                      }});
#endif
  for (Command& c : AddRobustnessCommands(root)) commands.push_back(std::move(c));
  try {
    root.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every bad flag or value exits 2 with CLI11's message, which
    // names the flag and the value, in the form of the commands' own errors.
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return root.exit(e);
    fmt::print(stderr, "gaitgen: error: {}\nRun with --help for more information.\n", e.what());
    return 2;
  }
  if (isa != "best") {
    const gaitgen::SimdIsa wanted =
        isa == "avx512" ? gaitgen::SimdIsa::kAvx512 : (isa == "avx2" ? gaitgen::SimdIsa::kAvx2 : gaitgen::SimdIsa::kGeneric);
    gaitgen::SetControllerIsa(wanted);
    if (gaitgen::ControllerIsa() != wanted)
      fmt::print(stderr, "gaitgen: note: --isa {}: this CPU lacks it; using {}\n", isa,
                 gaitgen::SimdIsaName(gaitgen::ControllerIsa()));
  }
  try {
    // The deepest chosen command runs (so `robustness merge` wins over `robustness`).
    for (auto it = commands.rbegin(); it != commands.rend(); ++it)
      if (it->app->parsed()) {
        const int code = it->run();
        // Standard output is buffered: a full disk or `> /dev/full` shows only here.
        if (std::fflush(stdout) != 0 || std::ferror(stdout) != 0) {
          fmt::print(stderr, "gaitgen: error: writing standard output failed: {}\n", std::strerror(errno));
          return code == 0 ? 1 : code;
        }
        return code;
      }
  } catch (const UsageError& e) {
    fmt::print(stderr, "gaitgen: error: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "gaitgen: error: {}\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Main(argc, argv);
  } catch (...) {  // only what the messages themselves throw (out of memory)
    std::fputs("gaitgen: error: unexpected failure\n", stderr);
    return 1;
  }
}
