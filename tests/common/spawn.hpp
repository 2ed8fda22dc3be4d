#pragma once
// Starts programs for the tests from an argument vector, never through a shell: every argument
// reaches the program verbatim, as one element of its argv. One header for every test folder
// (tests/cli, tests/ci, tests/robustness): run and wait, or start in the background to signal;
// standard streams from or to files, captured, or on a new pseudo-terminal.

#include <fcntl.h>
#include <signal.h>
#include <sys/ioctl.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace gaitgen::testing {

/// What a program runs with besides its arguments. A path that is relative is taken from `cwd`.
struct ProgramOptions {
  std::filesystem::path cwd{};                             ///< working folder; empty: this process's
  std::vector<std::pair<std::string, std::string>> env{};  ///< variables set on top of this process's (replacing any of the name)
  std::filesystem::path stdin_path{};                      ///< read as standard input; empty: this process's (or the terminal)
  std::filesystem::path stdout_path{};                     ///< written (truncated) as standard output; empty: captured in `out`
  std::filesystem::path stderr_path{};                     ///< written (truncated) as standard error; empty: captured in `err`
  bool stderr_to_stdout = false;  ///< standard error goes where standard output goes (`stderr_path` unused), as `2>&1`
  /// The streams that have no path are one new pseudo-terminal, the program's controlling
  /// terminal; what the terminal shows is captured in `out`.
  bool terminal = false;
};

/// How a program ended and what it printed.
struct ProgramResult {
  /// Its exit status, or 128 + the signal that ended it; 126: its folder or a stream could not
  /// be set up, 127: it could not be executed (not found); -1: no process could be started.
  int exit_code = -1;
  std::string out;  ///< standard output (or the terminal's text) when captured
  std::string err;  ///< standard error when captured
};

/// The full path of `name` found on PATH, or empty when it is not there.
inline std::filesystem::path FindOnPath(const std::string& name) {
  const char* path = std::getenv("PATH");
  const std::string dirs = path != nullptr ? path : "";
  for (std::size_t start = 0; start <= dirs.size();) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::filesystem::path candidate = std::filesystem::path(dirs.substr(start, end - start)) / name;
    if (end > start && ::access(candidate.c_str(), X_OK) == 0) return candidate;
    start = end + 1;
  }
  return {};
}

/// A program started by `StartProgram`. It owns the process: one not waited for is killed
/// (SIGKILL) and reaped when this goes away, so a test that stops early leaves nothing running.
class Process {
 public:
  Process() = default;
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;
  Process(Process&& other) noexcept { *this = std::move(other); }
  Process& operator=(Process&& other) noexcept {
    if (this != &other) {
      Release();
      pid_ = std::exchange(other.pid_, -1);
      out_fd_ = std::exchange(other.out_fd_, -1);
      err_fd_ = std::exchange(other.err_fd_, -1);
      early_ = std::move(other.early_);
    }
    return *this;
  }
  ~Process() { Release(); }

  /// Its process id (to signal it, or to look at its children); -1 when none was started.
  pid_t pid() const { return pid_; }

  /// Reads what it prints until its captured streams close, then waits for it to end. A program
  /// whose output is captured blocks once it has printed a pipe's worth (64 KiB) that nobody
  /// reads: a program left running in the background should write to files.
  ProgramResult Wait() {
    ProgramResult r = std::move(early_);
    if (pid_ <= 0) return r;
    std::array<char, 4096> buf{};
    while (out_fd_ >= 0) {
      const ssize_t n = ::read(out_fd_, buf.data(), buf.size());
      if (n > 0) r.out.append(buf.data(), static_cast<std::size_t>(n));
      if (n == 0 || (n < 0 && errno != EINTR)) break;  // a terminal's side reads EIO once the program's side closes
    }
    int status = 0;
    pid_t waited = -1;
    while ((waited = ::waitpid(pid_, &status, 0)) < 0 && errno == EINTR) {
    }
    if (waited == pid_) r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    pid_ = -1;
    if (err_fd_ >= 0 && ::lseek(err_fd_, 0, SEEK_SET) == 0) {
      for (ssize_t n = 0; (n = ::read(err_fd_, buf.data(), buf.size())) > 0;)
        r.err.append(buf.data(), static_cast<std::size_t>(n));
    }
    Close();
    return r;
  }

 private:
  friend Process StartProgram(const std::vector<std::string>& argv, const ProgramOptions& options);

  void Close() {
    if (out_fd_ >= 0) ::close(out_fd_);
    if (err_fd_ >= 0) ::close(err_fd_);
    out_fd_ = err_fd_ = -1;
  }
  void Release() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      int status = 0;
      while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
      }
      pid_ = -1;
    }
    Close();
  }

  pid_t pid_ = -1;
  int out_fd_ = -1;        // the read end of standard output's pipe, or the terminal's master side
  int err_fd_ = -1;        // an unlinked file that receives standard error
  ProgramResult early_{};  // the result when no process could be started
};

namespace spawn_detail {

/// The environment for the child: this process's, with `extra` set on top.
inline std::vector<std::string> Environment(const std::vector<std::pair<std::string, std::string>>& extra) {
  std::vector<std::string> env;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string entry = *e;
    const bool replaced =
        std::any_of(extra.begin(), extra.end(), [&](const auto& kv) { return entry.rfind(kv.first + "=", 0) == 0; });
    if (!replaced) env.push_back(entry);
  }
  for (const auto& [name, value] : extra) env.push_back(name + "=" + value);
  return env;
}

/// Pointers into `strings`, ended by a null pointer, as execve wants them.
inline std::vector<char*> Pointers(std::vector<std::string>& strings) {
  std::vector<char*> p;
  for (std::string& s : strings) p.push_back(s.data());
  p.push_back(nullptr);
  return p;
}

/// A new pseudo-terminal of 24 x 80: its master side (kept here) and its program side.
inline bool OpenTerminal(int& master, int& slave) {
  master = ::posix_openpt(O_RDWR | O_NOCTTY);
  if (master < 0) return false;
  std::array<char, 128> name{};
  if (::fcntl(master, F_SETFD, FD_CLOEXEC) != 0 || ::grantpt(master) != 0 || ::unlockpt(master) != 0 ||
      ::ptsname_r(master, name.data(), name.size()) != 0 || (slave = ::open(name.data(), O_RDWR | O_NOCTTY | O_CLOEXEC)) < 0) {
    ::close(master);
    return false;
  }
  winsize size{};
  size.ws_row = 24;
  size.ws_col = 80;
  ::ioctl(slave, TIOCSWINSZ, &size);
  return true;
}

/// The file descriptors and strings the child needs, all made before fork.
struct ChildPlan {
  std::vector<std::string> args, env;
  std::vector<char*> arg_ptrs, env_ptrs;
  std::string cwd, in_path, out_path, err_path;
  int out_pipe_write = -1;  // captured standard output
  int err_file = -1;        // captured standard error
  int terminal = -1;        // the terminal's program side
  bool err_to_out = false;
};

/// In the child, between fork and execve: only async-signal-safe calls, nothing allocated.
[[noreturn]] inline void ExecChild(const ChildPlan& p) {
  if (p.terminal >= 0 && (::setsid() < 0 || ::ioctl(p.terminal, TIOCSCTTY, 0) != 0)) ::_exit(126);
  if (!p.cwd.empty() && ::chdir(p.cwd.c_str()) != 0) ::_exit(126);
  const int in = !p.in_path.empty() ? ::open(p.in_path.c_str(), O_RDONLY | O_CLOEXEC) : p.terminal;
  const int out = !p.out_path.empty() ? ::open(p.out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644)
                  : p.terminal >= 0   ? p.terminal
                                      : p.out_pipe_write;
  const int err = p.err_to_out          ? out
                  : !p.err_path.empty() ? ::open(p.err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644)
                  : p.terminal >= 0     ? p.terminal
                                        : p.err_file;
  if (out < 0 || err < 0 || (!p.in_path.empty() && in < 0)) ::_exit(126);
  if ((in >= 0 && ::dup2(in, 0) < 0) || ::dup2(out, 1) < 0 || ::dup2(err, 2) < 0) ::_exit(126);
  ::execve(p.arg_ptrs[0], p.arg_ptrs.data(), p.env_ptrs.data());
  ::_exit(127);
}

}  // namespace spawn_detail

/// Starts `argv` and returns at once. `argv[0]` is a path, or a name looked up on PATH (before
/// the fork); a name not found there gives exit code 127 without starting anything.
inline Process StartProgram(const std::vector<std::string>& argv, const ProgramOptions& options = {}) {
  using namespace spawn_detail;
  Process proc;
  if (argv.empty()) return proc;
  ChildPlan p;
  p.args = argv;
  if (p.args[0].find('/') == std::string::npos) {
    p.args[0] = FindOnPath(argv[0]).string();
    if (p.args[0].empty()) {
      proc.early_ = {127, "", argv[0] + ": not found on PATH\n"};
      return proc;
    }
  }
  p.env = Environment(options.env);
  p.arg_ptrs = Pointers(p.args);
  p.env_ptrs = Pointers(p.env);
  p.cwd = options.cwd.string();
  p.in_path = options.stdin_path.string();
  p.out_path = options.stdout_path.string();
  p.err_path = options.stderr_path.string();
  p.err_to_out = options.stderr_to_stdout;

  // The captured streams: standard output through a pipe (as a user's shell pipe would carry it)
  // or the terminal, standard error into a file of its own, so neither can block the other.
  if (options.terminal) {
    if (!OpenTerminal(proc.out_fd_, p.terminal)) return proc;
  } else if (p.out_path.empty()) {
    std::array<int, 2> fds{-1, -1};
    if (::pipe2(fds.data(), O_CLOEXEC) != 0) return proc;
    proc.out_fd_ = fds[0];
    p.out_pipe_write = fds[1];
  }
  if (!options.terminal && !p.err_to_out && p.err_path.empty()) {
    std::string name = (std::filesystem::temp_directory_path() / "gaitgen-test-err-XXXXXX").string();
    proc.err_fd_ = ::mkostemp(name.data(), O_CLOEXEC);
    if (proc.err_fd_ >= 0) ::unlink(name.c_str());
    p.err_file = proc.err_fd_;
    if (proc.err_fd_ < 0) {
      if (p.out_pipe_write >= 0) ::close(p.out_pipe_write);
      return proc;
    }
  }
  proc.pid_ = ::fork();
  if (proc.pid_ == 0) ExecChild(p);
  // The parent keeps only its own ends: the program's side closes with the program.
  if (p.out_pipe_write >= 0) ::close(p.out_pipe_write);
  if (p.terminal >= 0) ::close(p.terminal);
  return proc;
}

/// Runs `argv` (as `StartProgram` does) and waits for it to end.
inline ProgramResult RunProgram(const std::vector<std::string>& argv, const ProgramOptions& options = {}) {
  return StartProgram(argv, options).Wait();
}

#ifdef GAITGEN_BINARY
/// `gaitgen ARGS...`: the gaitgen binary built with these tests, then `args`.
inline std::vector<std::string> GaitgenArgv(const std::vector<std::string>& args) {
  std::vector<std::string> argv = {GAITGEN_BINARY};
  argv.insert(argv.end(), args.begin(), args.end());
  return argv;
}

/// Runs `gaitgen ARGS...` and waits for it.
inline ProgramResult RunGaitgen(const std::vector<std::string>& args, const ProgramOptions& options = {}) {
  return RunProgram(GaitgenArgv(args), options);
}

/// Starts `gaitgen ARGS...` in the background.
inline Process StartGaitgen(const std::vector<std::string>& args, const ProgramOptions& options = {}) {
  return StartProgram(GaitgenArgv(args), options);
}
#endif

}  // namespace gaitgen::testing
