#pragma once
// Helpers shared by the robustness tests: temp folders, files, running the gaitgen binary (through
// tests/common/spawn.hpp: argument vectors, no shell).

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "gaitgen/io/json.hpp"
#include "headless_chromium.hpp"
#include "spawn.hpp"
#include "test_files.hpp"

namespace gaitgen::robustness::testing {

namespace fs = std::filesystem;

using gaitgen::testing::ReadText;
using gaitgen::testing::WriteText;

/// A fresh, empty folder for one test.
inline fs::path FreshDir(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("gaitgen-robustness-" + std::to_string(getpid()) + "-" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

inline io::Json ReadJson(const fs::path& p) { return io::Json::parse(ReadText(p)); }

using gaitgen::testing::FindOnPath;
using gaitgen::testing::HaveChromium;
using gaitgen::testing::HeadlessChromiumArgv;
using gaitgen::testing::Process;
using gaitgen::testing::ProgramOptions;
using gaitgen::testing::RunGaitgen;
using gaitgen::testing::RunProgram;
using gaitgen::testing::StartGaitgen;

/// The gaitgen binary built with these tests.
inline std::string Gaitgen() { return GAITGEN_BINARY; }

/// Standard output and error both into `log`, run in folder `cwd` (empty: this process's).
inline ProgramOptions ToLog(const fs::path& log, const fs::path& cwd = {}) {
  return {.cwd = cwd, .stdout_path = log, .stderr_to_stdout = true};
}

/// Runs `gaitgen ARGS...` (no shell: each argument reaches it verbatim) in folder `cwd`, its
/// standard output and error going to `log`, and waits; its exit code.
inline int RunGaitgenArgs(const std::vector<std::string>& args, const fs::path& cwd, const fs::path& log) {
  return RunGaitgen(args, ToLog(log, cwd)).exit_code;
}

/// The state letter of process `pid` from /proc ('Z' = zombie), or 0 when it does not exist.
inline char ProcessState(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto close = text.rfind(')');
  return close == std::string::npos || close + 2 >= text.size() ? '\0' : text[close + 2];
}

/// Whether `pid` is gone (no such process, or a zombie nobody has reaped yet).
inline bool Dead(pid_t pid) {
  const char s = ProcessState(pid);
  return s == 0 || s == 'Z' || s == 'X';
}

/// The live child processes of `parent`, from /proc.
inline std::vector<pid_t> ChildrenOf(pid_t parent) {
  std::vector<pid_t> out;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream in(e.path() / "stat");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto close = text.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(text.substr(close + 2));
    char state = 0;
    long ppid = 0;
    rest >> state >> ppid;
    if (ppid == parent && state != 'Z') out.push_back(static_cast<pid_t>(std::stol(name)));
  }
  return out;
}

}  // namespace gaitgen::robustness::testing
