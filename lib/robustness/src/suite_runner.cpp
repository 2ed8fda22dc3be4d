#include "gaitgen/robustness/suite_runner.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <stdio.h>
#include <sys/ioctl.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <thread>

#include "gaitgen/core/simd.hpp"
#include "gaitgen/git_commit.hpp"
#include "gaitgen/io/files.hpp"
#include "gaitgen/robustness/report.hpp"
#include "gaitgen/robustness/run.hpp"
#include "results_fields.hpp"

#ifndef GAITGEN_VERSION
#define GAITGEN_VERSION "unknown"
#endif

namespace gaitgen::robustness {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::vector<PlannedRun> PlanRuns(const Suite& suite) {
  std::vector<PlannedRun> runs;
  int index = 0;
  for (std::size_t s = 0; s < suite.scenarios.size(); ++s) {
    const Scenario& sc = suite.scenarios[s];
    for (std::size_t k = 0; k < sc.seeds.size(); ++k)
      runs.push_back({index++, static_cast<int>(s), sc.seeds[k], static_cast<int>(k) < sc.traced_seeds});
  }
  return runs;
}

namespace {

int ParseIndex(const std::string& text, const std::string& what) {
  std::size_t used = 0;
  long v = -1;
  try {
    v = std::stol(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty() || v < 0 || v > 1000000)
    throw std::invalid_argument(fmt::format("{} '{}': expected an integer in [0, 1000000]", what, text));
  return static_cast<int>(v);
}

Shard Checked(Shard s, const std::string& what) {
  if (s.count < 1 || s.index < 0 || s.index >= s.count)
    throw std::invalid_argument(
        fmt::format("{}: shard {}/{} is out of range (expected 0 <= I < N, N >= 1)", what, s.index, s.count));
  return s;
}

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot read", p.string()));
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

std::string SignalName(int sig) {
  const char* d = strsignal(sig);
  return fmt::format("signal {} ({})", sig, d ? d : "unknown");
}

io::Json SuiteJson(const Suite& suite) {
  io::Json scenarios = io::Json::array();
  for (const Scenario& s : suite.scenarios) scenarios.push_back(ToJson(s));
  io::Json j = {{"name", suite.name},     {"description", suite.description},
                {"source", suite.source}, {"time_limit_s", suite.time_limit_s},
                {"text", suite.text},     {"scenarios", scenarios}};
  if (!suite.only.empty()) j["only"] = suite.only;  // chosen with --only: a part of the suite
  return j;
}

/// The child's side: run, write the result file, exit without running the parent's destructors.
[[noreturn]] void ChildRun(const Suite& suite, const PlannedRun& p, const fs::path& out, pid_t parent) {
  // Its own process group (the parent kills the group), dead with the parent even when the
  // parent is killed with SIGKILL, and the default reaction to the signals the parent catches.
  setpgid(0, 0);
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (getppid() != parent) _exit(3);  // the parent died before prctl took effect
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  std::signal(SIGPIPE, SIG_DFL);
  int code = 0;
  try {
    const Scenario& sc = suite.scenarios[static_cast<std::size_t>(p.scenario)];
    const std::string trace_name = p.traced ? fmt::format("traces/{}-seed{}.csv", sc.name, p.seed) : "";
    RunResult r = RunScenario(sc, p.seed, p.index, p.traced ? (out / trace_name).string() : "", trace_name);
    io::WriteFileAtomically(out / ".runs" / fmt::format("run-{}.json", p.index), ToJson(r).dump() + "\n");
  } catch (const std::exception& e) {
    // An exception is a failed run with its message as the reason.
    try {
      const Scenario& sc = suite.scenarios[static_cast<std::size_t>(p.scenario)];
      io::WriteFileAtomically(out / ".runs" / fmt::format("run-{}.json", p.index),
                              ToJson(FailedRun(sc, p.seed, p.index, fmt::format("exception: {}", e.what()))).dump() + "\n");
    } catch (...) {
      code = 3;
    }
  }
  std::fflush(nullptr);
  _exit(code);
}

struct Child {
  pid_t pid;
  PlannedRun run;
  Clock::time_point start;
  bool killed = false;
};

/// Prints progress in the chosen style: kLines a line when a tenth of the runs finished or 30 s
/// passed (also while a run is still going), kTerminal one line rewritten at most once a second.
/// Progress is a diagnostic: when standard error cannot be written (a closed pipe, a full disk)
/// it stops, and the suite goes on.
class ProgressLine {
 public:
  ProgressLine(ProgressStyle style, double lines_every_s, Clock::time_point start)
      : style_(style), lines_every_s_(lines_every_s), start_(start), last_(start) {}

  /// A run finished (or the suite ended, `final`): prints when the style's rule says so.
  void Show(std::size_t done, std::size_t total, int failing, bool final) {
    if (style_ == ProgressStyle::kNone) return;
    const Clock::time_point now = Clock::now();
    if (style_ == ProgressStyle::kLines && !final) {
      const bool tenth = (done - last_done_) * 10 >= total;
      const bool late = std::chrono::duration<double>(now - last_).count() >= lines_every_s_;
      if (printed_ && !tenth && !late) return;
    }
    if (style_ == ProgressStyle::kLines && final && printed_ && done == last_done_) return;  // said already
    Print(done, total, failing, final, now);
  }

  /// No run finished: a line when the style's interval passed since the last (RunnerOptions::progress_every_s for kLines,
  /// 1 s for kTerminal, whose elapsed time then keeps moving).
  void Tick(std::size_t done, std::size_t total, int failing) {
    if (style_ == ProgressStyle::kNone || !printed_) return;
    const Clock::time_point now = Clock::now();
    const double every = style_ == ProgressStyle::kLines ? lines_every_s_ : kTerminalEveryS;
    if (std::chrono::duration<double>(now - last_).count() >= every) Print(done, total, failing, false, now);
  }

 private:
  void Print(std::size_t done, std::size_t total, int failing, bool final, Clock::time_point now) {
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    // No estimate before a run finished: "~0 s left" would read as nearly done.
    const std::string left =
        done > 0 ? fmt::format(", ~{:.0f} s left", elapsed / static_cast<double>(done) * static_cast<double>(total - done))
                 : std::string();
    std::string line =
        fmt::format("robustness: {}/{} runs done, {} failing, {:.0f} s elapsed{}", done, total, failing, elapsed, left);
    if (style_ == ProgressStyle::kTerminal) {
      // One terminal row: a line wider than the terminal would wrap, and "\r" returns only to
      // its last row, leaving the others stale. Cut to the width less one; "\x1b[K" clears what
      // a longer previous line left.
      if (const std::size_t cols = TerminalColumns(); cols > 1 && line.size() > cols - 1) {
        // The short form first (the same figures), then a cut.
        line = fmt::format("{}/{} runs, {} failing, {:.0f} s{}", done, total, failing, elapsed, left);
        if (line.size() > cols - 1) line.resize(cols - 1);
      }
      Write("\r" + line + (final ? "\x1b[K\n" : "\x1b[K"));
    } else {
      Write(line + "\n");
    }
    printed_ = true;
    last_done_ = done;
    last_ = now;
  }

  /// The width of the terminal on stderr: $COLUMNS when set (as other tools let it override),
  /// else its window size; 0 when unknown.
  static std::size_t TerminalColumns() {
    if (const char* c = std::getenv("COLUMNS"); c != nullptr && *c != '\0') {
      char* end = nullptr;
      const long v = std::strtol(c, &end, 10);
      if (*end == '\0' && v > 0 && v < 100000) return static_cast<std::size_t>(v);
    }
    struct winsize ws {};
    if (::ioctl(STDERR_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 0) return ws.ws_col;
    return 0;
  }

  /// One write of `text` to stderr; on failure progress ends for the rest of the suite.
  void Write(const std::string& text) {
    if (style_ == ProgressStyle::kNone) return;
    const bool ok = std::fwrite(text.data(), 1, text.size(), stderr) == text.size() && std::fflush(stderr) == 0;
    if (!ok) {
      std::clearerr(stderr);
      style_ = ProgressStyle::kNone;
    }
  }

  static constexpr double kTerminalEveryS = 1.0;
  ProgressStyle style_;
  double lines_every_s_;
  Clock::time_point start_;
  Clock::time_point last_;
  std::size_t last_done_ = 0;
  bool printed_ = false;
};

volatile std::sig_atomic_t g_signal = 0;
extern "C" void OnStopSignal(int sig) { g_signal = sig; }
extern "C" void OnBrokenPipe(int /*sig*/) {}

/// SIGINT and SIGTERM set g_signal while it lives (no SA_RESTART: sleeps and waits return early);
/// SIGPIPE is caught and does nothing, so a closed progress pipe makes that write fail (EPIPE)
/// instead of killing the process and leaving the staging folder behind (a handler, not SIG_IGN,
/// so programs started meanwhile, gnuplot, get the default back). The previous handlers come
/// back when it ends.
class StopSignals {
 public:
  StopSignals() {
    g_signal = 0;
    struct sigaction sa {};
    sa.sa_handler = OnStopSignal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
    struct sigaction pipe {};
    pipe.sa_handler = OnBrokenPipe;
    sigemptyset(&pipe.sa_mask);
    sigaction(SIGPIPE, &pipe, &old_pipe_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
    sigaction(SIGPIPE, &old_pipe_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
  static int Pending() { return g_signal; }

 private:
  struct sigaction old_int_ {
  }, old_term_{}, old_pipe_{};
};

/// Where `out` really is: a symbolic link to a folder is followed, so the link stays a link.
fs::path RealOut(const fs::path& out) {
  std::error_code ec;
  if (fs::is_symlink(out, ec)) {
    const fs::path target = fs::canonical(out, ec);
    if (!ec) return target;
  }
  return fs::absolute(out);
}

/// A folder beside the output folder in which a report is assembled; removed unless Commit()
/// moved it into place.
class Staging {
 public:
  explicit Staging(const fs::path& out) : out_(RealOut(out)) {
    static int counter = 0;
    const fs::path parent = out_.parent_path();
    for (int attempt = 0; attempt < 100; ++attempt) {
      const fs::path p = parent / fmt::format(".{}.staging-{}-{}", out_.filename().string(), getpid(), counter++);
      if (::mkdir(p.c_str(), 0777) == 0) {
        path_ = p;
        return;
      }
      if (errno != EEXIST)
        throw std::runtime_error(
            fmt::format("cannot create a staging folder beside '{}': {}", out.string(), std::strerror(errno)));
    }
    throw std::runtime_error(fmt::format("cannot create a staging folder beside '{}'", out.string()));
  }
  ~Staging() {
    std::error_code ec;
    if (!path_.empty()) fs::remove_all(path_, ec);
  }
  Staging(const Staging&) = delete;
  Staging& operator=(const Staging&) = delete;
  const fs::path& path() const { return path_; }

  /// Moves the complete report into place: atomically exchanged with an existing folder (whose
  /// old content is then removed), or renamed to a new one.
  void Commit(const fs::path& flag_path, bool force, const std::optional<Shard>& shard) {
    CheckOutFolder(flag_path, force, shard);  // again: another process may have written it meanwhile
    std::error_code ec;
    if (!fs::exists(out_, ec)) {
      if (renameat2(AT_FDCWD, path_.c_str(), AT_FDCWD, out_.c_str(), RENAME_NOREPLACE) != 0)
        throw std::runtime_error(fmt::format("cannot move the report into '{}': {}", flag_path.string(), std::strerror(errno)));
      path_.clear();
      return;
    }
    if (renameat2(AT_FDCWD, path_.c_str(), AT_FDCWD, out_.c_str(), RENAME_EXCHANGE) != 0) {
      // A file system without exchange: move the old folder aside first.
      const fs::path aside = path_.string() + ".old";
      if (::rename(out_.c_str(), aside.c_str()) != 0 || ::rename(path_.c_str(), out_.c_str()) != 0)
        throw std::runtime_error(fmt::format("cannot move the report into '{}': {}", flag_path.string(), std::strerror(errno)));
      fs::remove_all(aside, ec);
      path_.clear();
      return;
    }
    // path_ now holds the old report; the destructor removes it.
  }

 private:
  fs::path out_;
  fs::path path_;
};

/// Kills the process group of every running child and reaps them.
void KillAll(std::vector<Child>& running) {
  for (const Child& c : running) kill(-c.pid, SIGKILL);
  for (const Child& c : running) {
    int status = 0;
    while (waitpid(c.pid, &status, 0) < 0 && errno == EINTR) {
    }
  }
  running.clear();
}

/// The results of a shard's runs as they come back, in index order.
struct Collected {
  std::map<int, io::Json> results;
  /// Each run's wall time from fork to reaping, s.
  std::map<int, double> wall;
  /// Runs whose status is not "ok".
  int failing = 0;
};

/// Reads the result file child `c` wrote into `work`/.runs (or makes a failed result with
/// `failure`, or with why the file is missing or unreadable) and removes the file.
void Collect(const Suite& suite, const fs::path& work, const Child& c, const std::string& failure, Collected& out) {
  const Scenario& sc = suite.scenarios[static_cast<std::size_t>(c.run.scenario)];
  const fs::path file = work / ".runs" / fmt::format("run-{}.json", c.run.index);
  io::Json j;
  std::string why = failure;
  if (why.empty() && fs::exists(file)) {
    try {
      j = io::Json::parse(ReadFile(file));
    } catch (const std::exception& e) {
      why = fmt::format("the run's result file is unreadable ({})", e.what());
    }
  }
  if (!why.empty() || j.is_null())
    j = ToJson(FailedRun(sc, c.run.seed, c.run.index, why.empty() ? "the run exited without a result" : why));
  if (j["status"] != "ok") ++out.failing;
  out.results[c.run.index] = std::move(j);
  out.wall[c.run.index] = std::chrono::duration<double>(Clock::now() - c.start).count();
  std::error_code ec;
  fs::remove(file, ec);
}

/// Why a reaped child failed ("" when it exited with 0): killed at the limit, a signal, an exit code.
std::string ChildFailure(const Child& c, int status, double limit) {
  if (c.killed) return fmt::format("timeout: still running after the {} s limit (killed)", limit);
  if (WIFSIGNALED(status)) return fmt::format("crashed: {}", SignalName(WTERMSIG(status)));
  if (WIFEXITED(status) && WEXITSTATUS(status) != 0) return fmt::format("exited with code {}", WEXITSTATUS(status));
  return "";
}

/// Reaps the children of `running` that ended, into `out` (with a progress line each, of `total`
/// runs); kills the group of any past the time limit. Returns whether any was reaped.
bool ReapChildren(const Suite& suite, const fs::path& work, double limit, std::size_t total, ProgressLine& progress,
                  std::vector<Child>& running, Collected& out) {
  bool reaped = false;
  for (auto it = running.begin(); it != running.end();) {
    int status = 0;
    if (waitpid(it->pid, &status, WNOHANG) == it->pid) {
      Collect(suite, work, *it, ChildFailure(*it, status, limit), out);
      it = running.erase(it);
      reaped = true;
      progress.Show(out.results.size(), total, out.failing, false);
      continue;
    }
    if (!it->killed && std::chrono::duration<double>(Clock::now() - it->start).count() > limit) {
      kill(-it->pid, SIGKILL);  // the whole group: nothing the run started outlives it
      it->killed = true;
    }
    ++it;
  }
  return reaped;
}

/// Runs `mine` in child processes, up to o.jobs at once, each under `limit`; a stop signal kills
/// every child and throws Interrupted.
Collected RunChildren(const Suite& suite, const std::vector<PlannedRun>& mine, const fs::path& work, const RunnerOptions& o,
                      double limit, Clock::time_point start) {
  Collected out;
  std::vector<Child> running;
  std::size_t next = 0;
  std::fflush(nullptr);  // nothing buffered may be written twice by a child
  ProgressLine progress(o.progress, o.progress_every_s, start);
  progress.Show(0, mine.size(), 0, false);
  const pid_t self = getpid();
  while (next < mine.size() || !running.empty()) {
    if (const int sig = StopSignals::Pending()) {
      KillAll(running);
      progress.Show(out.results.size(), mine.size(), out.failing, true);
      throw Interrupted(sig);
    }
    while (next < mine.size() && static_cast<int>(running.size()) < o.jobs) {
      const PlannedRun p = mine[next++];
      const pid_t pid = fork();
      if (pid < 0) {
        KillAll(running);
        throw std::runtime_error(fmt::format("fork failed: {}", std::strerror(errno)));
      }
      if (pid == 0) ChildRun(suite, p, work, self);
      setpgid(pid, pid);  // also here, so a kill of the group never races the child's own call
      running.push_back({pid, p, Clock::now()});
    }
    if (!ReapChildren(suite, work, limit, mine.size(), progress, running, out)) {
      progress.Tick(out.results.size(), mine.size(), out.failing);
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  progress.Show(out.results.size(), mine.size(), out.failing, true);
  return out;
}

}  // namespace

Interrupted::Interrupted(int sig)
    : std::runtime_error(fmt::format("interrupted by {}; every run was stopped and the output folder left as it was",
                                     sig == SIGINT ? "SIGINT" : (sig == SIGTERM ? "SIGTERM" : SignalName(sig)))),
      signal(sig) {}

void CheckOutFolder(const fs::path& out, bool force, const std::optional<Shard>& shard, const std::string& flag) {
  auto fail = [&](const std::string& problem) { throw OutFolderError(fmt::format("{} '{}': {}", flag, out.string(), problem)); };
  if (out.empty()) fail("empty path");
  std::error_code ec;
  const fs::path real = RealOut(out);
  const fs::path parent = real.parent_path();
  if (!fs::is_directory(parent, ec)) fail(fmt::format("folder '{}' does not exist", parent.string()));
  if (::access(parent.c_str(), W_OK | X_OK) != 0)
    fail(fmt::format("folder '{}' is not writable (the report is staged beside it)", parent.string()));
  const auto status = fs::symlink_status(real, ec);
  if (status.type() == fs::file_type::not_found) return;
  if (status.type() != fs::file_type::directory) fail("exists and is not a folder");
  if (fs::is_empty(real, ec)) return;
  // A gaitgen report: results.json, a regular file, whose format field says so.
  io::Json existing;
  const fs::path results = real / "results.json";
  if (fs::symlink_status(results, ec).type() == fs::file_type::regular) {
    try {
      existing = io::Json::parse(ReadFile(results));
    } catch (const std::exception&) {
      existing = nullptr;
    }
  }
  const bool report = existing.is_object() && existing.contains("format") && existing["format"] == kResultsFormat;
  if (!report) {
    if (force) return;
    fail("is neither empty nor a gaitgen report (no results.json with format " + std::string(kResultsFormat) +
         "); refusing to replace it (give --force to replace it whole)");
  }
  // One shard of a sharded run: another shard must not replace it.
  if (!shard) return;
  const io::Json ex = existing.value("execution", io::Json::object());
  const io::Json shards = ex.is_object() ? ex.value("shards", io::Json::array()) : io::Json::array();
  if (shards.is_array() && shards.size() == 1 && shards[0].is_object()) {
    const io::Json& s = shards[0];
    const int index = s.value("index", -1), count = s.value("count", -1);
    if (count > 1 && (index != shard->index || count != shard->count))
      fail(fmt::format(
          "holds shard {}/{} of a sharded run; this is shard {}/{}. Write each shard to its own folder, then merge them", index,
          count, shard->index, shard->count));
  }
}

Shard ParseShard(const std::string& text) {
  const auto slash = text.find('/');
  if (slash == std::string::npos) throw std::invalid_argument(fmt::format("--shard '{}': expected I/N, e.g. 0/4", text));
  return Checked({ParseIndex(text.substr(0, slash), "--shard index"), ParseIndex(text.substr(slash + 1), "--shard count")},
                 fmt::format("--shard '{}'", text));
}

std::optional<Shard> ShardFromEnvironment() {
  const char* slurm_id = std::getenv("SLURM_ARRAY_TASK_ID");
  const char* slurm_count = std::getenv("SLURM_ARRAY_TASK_COUNT");
  if (slurm_id != nullptr && *slurm_id != '\0') {
    if (slurm_count == nullptr || *slurm_count == '\0')
      throw std::invalid_argument("SLURM_ARRAY_TASK_ID is set but SLURM_ARRAY_TASK_COUNT is not (expected both)");
    // Arrays that do not start at 0 are rebased by SLURM_ARRAY_TASK_MIN when Slurm sets it.
    int id = ParseIndex(slurm_id, "SLURM_ARRAY_TASK_ID");
    if (const char* min = std::getenv("SLURM_ARRAY_TASK_MIN")) {
      const int lowest = ParseIndex(min, "SLURM_ARRAY_TASK_MIN");
      if (id < lowest)
        throw std::invalid_argument(
            fmt::format("SLURM_ARRAY_TASK_ID {} is below SLURM_ARRAY_TASK_MIN {} (expected MIN <= ID)", id, lowest));
      id -= lowest;
    }
    return Checked({id, ParseIndex(slurm_count, "SLURM_ARRAY_TASK_COUNT")}, "SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT");
  }
  const char* k8s = std::getenv("JOB_COMPLETION_INDEX");
  if (k8s != nullptr && *k8s != '\0') {
    const char* count = std::getenv("GAITGEN_SHARD_COUNT");
    if (count == nullptr || *count == '\0')
      throw std::invalid_argument("JOB_COMPLETION_INDEX is set but GAITGEN_SHARD_COUNT is not (set it to the Job's completions)");
    return Checked({ParseIndex(k8s, "JOB_COMPLETION_INDEX"), ParseIndex(count, "GAITGEN_SHARD_COUNT")},
                   "JOB_COMPLETION_INDEX/GAITGEN_SHARD_COUNT");
  }
  return std::nullopt;
}

io::Json RunSuite(const Suite& suite, const RunnerOptions& o) {
  if (o.jobs < 1) throw std::invalid_argument(fmt::format("--jobs {}: expected >= 1", o.jobs));
  const double limit = o.time_limit_s > 0 ? o.time_limit_s : suite.time_limit_s;
  const std::vector<PlannedRun> all = PlanRuns(suite);
  std::vector<PlannedRun> mine;
  for (const PlannedRun& p : all)
    if (p.index % o.shard.count == o.shard.index) mine.push_back(p);

  CheckOutFolder(o.out, o.force, o.shard);
  const StopSignals signals;
  Staging staging(o.out);
  const fs::path work = staging.path();
  fs::create_directories(work / ".runs");
  fs::create_directories(work / "traces");
  const auto start = Clock::now();
  const Collected collected = RunChildren(suite, mine, work, o, limit, start);
  std::error_code ec;
  fs::remove_all(work / ".runs", ec);

  io::Json runs = io::Json::array();
  io::Json walls = io::Json::object();
  for (const auto& [index, j] : collected.results) {
    runs.push_back(j);
    walls[std::to_string(index)] = collected.wall.at(index);
  }
  io::Json doc{{"format", "gaitgen-robustness/1"},
               {"version", GAITGEN_VERSION},
               {"commit", GAITGEN_GIT_COMMIT},
               {"suite", SuiteJson(suite)},
               {"total_runs", all.size()},
               {"runs", runs},
               {"execution",
                {{"jobs", o.jobs},
                 {"isa", SimdIsaName(ControllerIsa())},
                 {"shards", io::Json::array({{{"index", o.shard.index}, {"count", o.shard.count}}})},
                 {"time_limit_s", limit},
                 {"wall_time_s", std::chrono::duration<double>(Clock::now() - start).count()},
                 {"run_wall_time_s", walls}}}};
  if (o.progress != ProgressStyle::kNone) {
    // A diagnostic like the progress lines: a failed write (closed pipe, full disk) is not an error.
    constexpr std::string_view note = "robustness: writing results.json, summary.md and report.html (plots by gnuplot)\n";
    if (std::fwrite(note.data(), 1, note.size(), stderr) != note.size() || std::fflush(stderr) != 0) std::clearerr(stderr);
  }
  WriteOutputs(doc, work);
  if (const int sig = StopSignals::Pending()) throw Interrupted(sig);
  staging.Commit(o.out, o.force, o.shard);
  return doc;
}

io::Json ComparableResults(const io::Json& results) {
  io::Json j = results;
  j.erase("execution");
  return j;
}

namespace {

/// `out` must not be an input folder, nor hold one: it is replaced whole.
void RefuseOutAmongInputs(const std::vector<fs::path>& dirs, const fs::path& out) {
  const fs::path real_out = fs::weakly_canonical(RealOut(out));
  for (const fs::path& d : dirs) {
    std::error_code ec;
    const fs::path real_in = fs::weakly_canonical(fs::absolute(d), ec);
    const auto [o_end, i_it] = std::mismatch(real_out.begin(), real_out.end(), real_in.begin(), real_in.end());
    if (o_end == real_out.end())
      throw OutFolderError(
          fmt::format("--out '{}': is the input folder '{}' or contains it (merge into a new folder)", out.string(), d.string()));
  }
}

/// A scenario record without its line numbers (a comment added to the suite file moves them).
io::Json WithoutLines(io::Json sc) {
  sc.erase("line");
  if (sc.contains("events") && sc["events"].is_array())
    for (io::Json& e : sc["events"])
      if (e.is_object()) e.erase("line");
  return sc;
}

/// Whether two recorded suites are the same suite for merge: the same name, description and
/// time limit, the same scenarios (by name, in any order) with the same records except line
/// numbers, and the same compare: thresholds. Which --only patterns chose the scenarios, the
/// file's path and its comments do not matter. "" when the same, else what differs, naming the
/// field and both values (`file` against `first`).
std::string SuiteDifference(const io::Json& a, const io::Json& b, const std::string& file, const std::string& first) {
  for (const char* k : {"name", "description", "time_limit_s"})
    if (a[k] != b[k]) return fmt::format("suite.{}: {} here, {} in {}", k, a[k].dump(), b[k].dump(), first);
  std::map<std::string, const io::Json*> mine, theirs;
  for (const io::Json& sc : a["scenarios"]) mine[sc["name"].get<std::string>()] = &sc;
  for (const io::Json& sc : b["scenarios"]) theirs[sc["name"].get<std::string>()] = &sc;
  auto only_note = [](const io::Json& suite) {
    if (!suite.contains("only")) return std::string(" (the whole suite)");
    std::string list;
    for (const io::Json& p : suite["only"]) list += fmt::format("{}--only {}", list.empty() ? "" : " ", p.dump());
    return fmt::format(" ({})", list);
  };
  for (const auto& [name, sc] : mine) {
    const auto it = theirs.find(name);
    if (it == theirs.end())
      return fmt::format("suite.scenarios: '{}' is here{} but not in {}{}", name, only_note(a), first, only_note(b));
    const io::Json x = WithoutLines(*sc), y = WithoutLines(*it->second);
    if (x != y) {
      const std::string f = fields::FirstDifferentField(x, y);
      return fmt::format("suite.scenarios '{}': {} is {} here, {} in {}", name, f, x.value(f, io::Json()).dump(),
                         y.value(f, io::Json()).dump(), first);
    }
  }
  for (const auto& [name, sc] : theirs)
    if (!mine.contains(name))
      return fmt::format("suite.scenarios: '{}' is in {}{} but not here{}", name, first, only_note(b), only_note(a));
  const CompareThresholds ta = ParseCompareThresholds(a["text"].get<std::string>(), file + ": suite.text");
  const CompareThresholds tb = ParseCompareThresholds(b["text"].get<std::string>(), first + ": suite.text");
  const auto key = [](const CompareThresholds& t) {
    return std::array{t.alpha,
                      t.fraction_drop,
                      t.periods_increase_pct,
                      t.periods_increase,
                      t.distance_increase_pct,
                      t.distance_increase_m,
                      t.cycles_increase_pct,
                      t.cycles_increase};
  };
  if (key(ta) != key(tb)) return fmt::format("suite.text: its compare: thresholds differ from those of {}", first);
  return "";
}

/// Results `j` (from `file`) come from the same suite (SuiteDifference), version and plan as
/// `merged` (from `first`).
void CheckSameSuite(const io::Json& j, const io::Json& merged, const std::string& file, const fs::path& first) {
  std::string why;
  try {
    why = SuiteDifference(j["suite"], merged["suite"], file, first.string());
  } catch (const ScenarioError& e) {
    throw ResultsError(e.what());
  }
  if (!why.empty()) throw ResultsError(fmt::format("{}: comes from a different suite: {}", file, why));
  if (j["version"] != merged["version"] || j["commit"] != merged["commit"])
    throw ResultsError(fmt::format("{}: version: comes from gaitgen {} ({}), {} from {} ({})", file, j["version"].dump(),
                                   j["commit"].dump(), first.string(), merged["version"].dump(), merged["commit"].dump()));
  if (j["total_runs"] != merged["total_runs"])
    throw ResultsError(fmt::format("{}: total_runs: {}, but {} has {}", file, j["total_runs"].dump(), first.string(),
                                   merged["total_runs"].dump()));
}

/// Every run of the suite's `total` is among `runs`; else the missing ones are named (the first ten).
void RequireEveryRun(const std::map<long, io::Json>& runs, long total) {
  std::string missing;
  long n_missing = 0;
  for (long i = 0; i < total; ++i)
    if (!runs.contains(i)) {
      if (n_missing++ < 10) missing += fmt::format(" {}", i);
    }
  if (n_missing > 0)
    throw ResultsError(fmt::format("merge: {} of {} runs are missing (runs{}{}); merge every shard", n_missing, total, missing,
                                   n_missing > 10 ? " ..." : ""));
}

}  // namespace

io::Json MergeResults(const std::vector<fs::path>& dirs, const fs::path& out, bool force) {
  if (dirs.empty()) throw ResultsError("merge: expected at least one results folder");
  RefuseOutAmongInputs(dirs, out);
  CheckOutFolder(out, force, std::nullopt);
  const StopSignals signals;

  // Every input is read and validated before anything is written.
  std::vector<io::Json> inputs;
  for (const fs::path& d : dirs) inputs.push_back(ReadResultsFolder(d));

  io::Json merged;
  std::map<long, io::Json> runs;
  std::map<long, std::string> from;
  std::map<long, fs::path> trace_source;
  io::Json shards = io::Json::array();
  io::Json walls = io::Json::object();
  double wall = 0.0;
  std::string isa;
  for (std::size_t n = 0; n < dirs.size(); ++n) {
    const fs::path& d = dirs[n];
    const std::string file = (d / "results.json").string();
    const io::Json& j = inputs[n];
    if (merged.is_null()) {
      merged = j;
    } else {
      CheckSameSuite(j, merged, file, dirs.front());
    }
    for (const io::Json& r : j["runs"]) {
      const long index = r["index"].get<long>();
      if (runs.contains(index)) throw ResultsError(fmt::format("{}: runs: run {} is also in {}", file, index, from[index]));
      runs[index] = r;
      from[index] = d.string();
      const std::string trace = r["trace"];
      if (!trace.empty()) trace_source[index] = d / trace;
    }
    for (const io::Json& sh : j["execution"]["shards"]) shards.push_back(sh);
    // Shards run on different machines may have used different instruction sets (results then
    // differ in the last bits): the merged file says which, or "mixed".
    const std::string shard_isa = j["execution"].value("isa", std::string("unknown"));
    isa = isa.empty() || isa == shard_isa ? shard_isa : "mixed";
    for (const auto& [k, v] : j["execution"]["run_wall_time_s"].items()) walls[k] = v;
    wall += j["execution"]["wall_time_s"].get<double>();
  }
  const long total = merged["total_runs"].get<long>();
  RequireEveryRun(runs, total);
  io::Json list = io::Json::array();
  for (auto& [i, r] : runs) list.push_back(r);
  merged["runs"] = list;
  merged["execution"] = {{"jobs", merged["execution"]["jobs"]},
                         {"isa", isa},
                         {"shards", shards},
                         {"time_limit_s", merged["execution"]["time_limit_s"]},
                         {"wall_time_s", wall},
                         {"run_wall_time_s", walls},
                         {"merged_from", dirs.size()}};

  Staging staging(out);
  fs::create_directories(staging.path() / "traces");
  for (const auto& [index, src] : trace_source) {
    const std::string trace = runs[index]["trace"];
    io::WriteFileAtomically(staging.path() / trace, ReadFile(src), io::Links::kRefuse);
  }
  WriteOutputs(merged, staging.path());
  if (const int sig = StopSignals::Pending()) throw Interrupted(sig);
  staging.Commit(out, force, std::nullopt);
  return merged;
}

}  // namespace gaitgen::robustness
