#pragma once
// Runs the gaitgen binary as a user would and captures what it prints. No shell is involved:
// every argument reaches the program verbatim, as one element of its argument vector.

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

extern char** environ;

namespace gaitgen::testing {

struct CliResult {
  int exit_code = -1;  ///< the exit status, or 128 + the signal that ended the program
  std::string out;     ///< standard output (empty when it went to `CliOptions::stdout_path`)
  std::string err;     ///< standard error
};

/// What the program runs with besides its arguments.
struct CliOptions {
  std::filesystem::path cwd;                             ///< working folder; empty: this process's
  std::filesystem::path stdout_path;                     ///< opened for writing as standard output; empty: captured
  std::vector<std::pair<std::string, std::string>> env;  ///< variables set on top of this process's
};

/// The full path of `name` found on PATH, or empty when it is not there.
inline std::filesystem::path FindOnPath(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::string dirs = path != nullptr ? path : "";
  for (std::size_t start = 0; start <= dirs.size();) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::filesystem::path candidate = std::filesystem::path(dirs.substr(start, end - start)) / name;
    if (end > start && ::access(candidate.c_str(), X_OK) == 0) return candidate;
    start = end + 1;
  }
  return {};
}

/// Runs `argv[0]` (a path, not looked up on PATH) with the argument vector `argv` and waits for it.
inline CliResult RunProgram(const std::vector<std::string>& argv, const CliOptions& options = {}) {
  CliResult r;
  if (argv.empty()) return r;
  // Everything the child needs is prepared before fork: after it, only async-signal-safe calls.
  std::vector<std::string> args = argv;
  std::vector<char*> arg_ptrs;
  for (std::string& a : args) arg_ptrs.push_back(a.data());
  arg_ptrs.push_back(nullptr);
  std::vector<std::string> env;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string entry = *e;
    bool overridden = false;
    for (const auto& [name, value] : options.env) overridden = overridden || entry.rfind(name + "=", 0) == 0;
    if (!overridden) env.push_back(entry);
  }
  for (const auto& [name, value] : options.env) env.push_back(name + "=" + value);
  std::vector<char*> env_ptrs;
  for (std::string& e : env) env_ptrs.push_back(e.data());
  env_ptrs.push_back(nullptr);

  // Standard error goes to a file of its own, standard output through a pipe (as a user's shell
  // pipe would), so neither can block the other.
  std::string err_name = (std::filesystem::temp_directory_path() / "gaitgen-cli-err-XXXXXX").string();
  const int err_fd = ::mkostemp(err_name.data(), O_CLOEXEC);
  if (err_fd < 0) return r;
  ::unlink(err_name.c_str());
  std::array<int, 2> out_pipe{-1, -1};
  if (::pipe2(out_pipe.data(), O_CLOEXEC) != 0) {
    ::close(err_fd);
    return r;
  }
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (!options.cwd.empty() && ::chdir(options.cwd.c_str()) != 0) ::_exit(126);
    const int out_fd =
        options.stdout_path.empty() ? out_pipe[1] : ::open(options.stdout_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (out_fd < 0 || ::dup2(out_fd, 1) < 0 || ::dup2(err_fd, 2) < 0) ::_exit(126);
    ::execve(arg_ptrs[0], arg_ptrs.data(), env_ptrs.data());
    ::_exit(127);
  }
  ::close(out_pipe[1]);
  if (pid > 0) {
    std::array<char, 4096> buf{};
    for (;;) {
      const ssize_t n = ::read(out_pipe[0], buf.data(), buf.size());
      if (n > 0) r.out.append(buf.data(), static_cast<std::size_t>(n));
      if (n == 0 || (n < 0 && errno != EINTR)) break;
    }
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    ::lseek(err_fd, 0, SEEK_SET);
    for (;;) {
      const ssize_t n = ::read(err_fd, buf.data(), buf.size());
      if (n <= 0) break;
      r.err.append(buf.data(), static_cast<std::size_t>(n));
    }
  }
  ::close(out_pipe[0]);
  ::close(err_fd);
  return r;
}

/// Runs `gaitgen ARGS...` (each argument reaches it verbatim) and waits for it.
inline CliResult RunGaitgen(const std::vector<std::string>& args, const CliOptions& options = {}) {
  std::vector<std::string> argv = {GAITGEN_BINARY};
  argv.insert(argv.end(), args.begin(), args.end());
  return RunProgram(argv, options);
}

}  // namespace gaitgen::testing
