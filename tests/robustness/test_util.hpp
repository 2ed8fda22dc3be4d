#pragma once
// Helpers shared by the robustness tests: temp folders, files, running the gaitgen binary.

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <iterator>
#include <string>
#include <vector>

#include "gaitgen/io/json.hpp"

namespace gaitgen::robustness::testing {

namespace fs = std::filesystem;

/// A fresh, empty folder for one test.
inline fs::path FreshDir(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("gaitgen-robustness-" + std::to_string(getpid()) + "-" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

inline void WriteText(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

inline std::string ReadText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

inline io::Json ReadJson(const fs::path& p) { return io::Json::parse(ReadText(p)); }

/// Runs a shell command; returns its exit code (or 128 + signal).
inline int Shell(const std::string& cmd) {
  const int status = std::system(cmd.c_str());
  if (status == -1) return -1;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + WTERMSIG(status);
}

/// The gaitgen binary built with these tests.
inline std::string Gaitgen() { return GAITGEN_BINARY; }

/// Starts `gaitgen ARGS...` without a shell (arguments reach it verbatim), in folder `cwd`, its
/// standard output and error going to `log`; returns its pid.
inline pid_t SpawnGaitgen(const std::vector<std::string>& args, const fs::path& cwd, const fs::path& log) {
  std::vector<std::string> all = {Gaitgen()};
  all.insert(all.end(), args.begin(), args.end());
  const pid_t pid = fork();
  if (pid == 0) {
    if (chdir(cwd.c_str()) != 0) _exit(126);
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
    }
    std::vector<char*> argv;
    for (std::string& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

/// Waits for `pid`; its exit code, or 128 + the signal that killed it.
inline int WaitExit(pid_t pid) {
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/// Runs `gaitgen ARGS...` without a shell and waits; its exit code.
inline int RunGaitgenArgs(const std::vector<std::string>& args, const fs::path& cwd, const fs::path& log) {
  return WaitExit(SpawnGaitgen(args, cwd, log));
}

/// The state letter of process `pid` from /proc ('Z' = zombie), or 0 when it does not exist.
inline char ProcessState(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto close = text.rfind(')');
  return close == std::string::npos || close + 2 >= text.size() ? 0 : text[close + 2];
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
