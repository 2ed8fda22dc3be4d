#include "gaitgen/robustness/suite_runner.hpp"

#include <fmt/format.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "gaitgen/core/simd.hpp"
#include "gaitgen/git_commit.hpp"
#include "gaitgen/io/files.hpp"
#include "gaitgen/robustness/report.hpp"
#include "gaitgen/robustness/run.hpp"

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
  if (s.count < 1 || s.index >= s.count)
    throw std::invalid_argument(fmt::format("{}: shard {}/{} is out of range (expected 0 <= I < N, N >= 1)", what, s.index, s.count));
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
  return {{"name", suite.name},
          {"description", suite.description},
          {"source", suite.source},
          {"time_limit_s", suite.time_limit_s},
          {"text", suite.text},
          {"scenarios", scenarios}};
}

/// The child's side: run, write the result file, exit without running the parent's destructors.
[[noreturn]] void ChildRun(const Suite& suite, const PlannedRun& p, const fs::path& out) {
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

void Progress(bool on, std::size_t done, std::size_t total, int failing, Clock::time_point start, bool final) {
  if (!on) return;
  const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  const double left = done > 0 ? elapsed / static_cast<double>(done) * static_cast<double>(total - done) : 0.0;
  fmt::print(stderr, "\rrobustness: {}/{} runs done, {} failing, {:.0f} s elapsed, ~{:.0f} s left   {}", done, total, failing,
             elapsed, left, final ? "\n" : "");
  std::fflush(stderr);
}

}  // namespace

Shard ParseShard(const std::string& text) {
  const auto slash = text.find('/');
  if (slash == std::string::npos) throw std::invalid_argument(fmt::format("--shard '{}': expected I/N, e.g. 0/4", text));
  return Checked({ParseIndex(text.substr(0, slash), "--shard index"), ParseIndex(text.substr(slash + 1), "--shard count")},
                 fmt::format("--shard '{}'", text));
}

std::optional<Shard> ShardFromEnvironment() {
  const char* slurm_id = std::getenv("SLURM_ARRAY_TASK_ID");
  const char* slurm_count = std::getenv("SLURM_ARRAY_TASK_COUNT");
  if (slurm_id && *slurm_id) {
    if (!slurm_count || !*slurm_count)
      throw std::invalid_argument("SLURM_ARRAY_TASK_ID is set but SLURM_ARRAY_TASK_COUNT is not (expected both)");
    // Arrays that do not start at 0 are rebased by SLURM_ARRAY_TASK_MIN when Slurm sets it.
    int id = ParseIndex(slurm_id, "SLURM_ARRAY_TASK_ID");
    if (const char* min = std::getenv("SLURM_ARRAY_TASK_MIN")) id -= ParseIndex(min, "SLURM_ARRAY_TASK_MIN");
    return Checked({id, ParseIndex(slurm_count, "SLURM_ARRAY_TASK_COUNT")}, "SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT");
  }
  const char* k8s = std::getenv("JOB_COMPLETION_INDEX");
  if (k8s && *k8s) {
    const char* count = std::getenv("GAITGEN_SHARD_COUNT");
    if (!count || !*count)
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

  fs::create_directories(o.out / ".runs");
  fs::create_directories(o.out / "traces");
  const auto start = Clock::now();
  std::map<int, io::Json> results;
  std::map<int, double> wall;
  std::vector<Child> running;
  std::size_t next = 0;
  int failing = 0;
  std::fflush(nullptr);  // nothing buffered may be written twice by a child

  auto record = [&](const Child& c, const std::string& failure) {
    const Scenario& sc = suite.scenarios[static_cast<std::size_t>(c.run.scenario)];
    const fs::path file = o.out / ".runs" / fmt::format("run-{}.json", c.run.index);
    io::Json j;
    std::string why = failure;
    if (why.empty() && fs::exists(file)) {
      try {
        j = io::Json::parse(ReadFile(file));
      } catch (const std::exception& e) {
        why = fmt::format("the run's result file is unreadable ({})", e.what());
      }
    }
    if (!why.empty() || j.is_null()) {
      const std::string& failure_reason = why;
      j = ToJson(FailedRun(sc, c.run.seed, c.run.index, failure_reason.empty() ? "the run exited without a result" : failure_reason));
    }
    if (j["status"] != "ok") ++failing;
    results[c.run.index] = std::move(j);
    wall[c.run.index] = std::chrono::duration<double>(Clock::now() - c.start).count();
    std::error_code ec;
    fs::remove(file, ec);
  };

  Progress(o.progress, 0, mine.size(), 0, start, false);
  while (next < mine.size() || !running.empty()) {
    while (next < mine.size() && static_cast<int>(running.size()) < o.jobs) {
      const PlannedRun p = mine[next++];
      const pid_t pid = fork();
      if (pid < 0) throw std::runtime_error(fmt::format("fork failed: {}", std::strerror(errno)));
      if (pid == 0) ChildRun(suite, p, o.out);
      running.push_back({pid, p, Clock::now()});
    }
    bool reaped = false;
    for (auto it = running.begin(); it != running.end();) {
      int status = 0;
      const pid_t r = waitpid(it->pid, &status, WNOHANG);
      if (r == it->pid) {
        std::string failure;
        if (it->killed) failure = fmt::format("timeout: still running after the {} s limit (killed)", limit);
        else if (WIFSIGNALED(status)) failure = fmt::format("crashed: {}", SignalName(WTERMSIG(status)));
        else if (WIFEXITED(status) && WEXITSTATUS(status) != 0) failure = fmt::format("exited with code {}", WEXITSTATUS(status));
        record(*it, failure);
        it = running.erase(it);
        reaped = true;
        Progress(o.progress, results.size(), mine.size(), failing, start, false);
        continue;
      }
      if (!it->killed && std::chrono::duration<double>(Clock::now() - it->start).count() > limit) {
        kill(it->pid, SIGKILL);
        it->killed = true;
      }
      ++it;
    }
    if (!reaped) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  Progress(o.progress, results.size(), mine.size(), failing, start, true);
  std::error_code ec;
  fs::remove_all(o.out / ".runs", ec);

  io::Json runs = io::Json::array();
  io::Json walls = io::Json::object();
  for (auto& [index, j] : results) {
    runs.push_back(j);
    walls[std::to_string(index)] = wall[index];
  }
  io::Json doc{{"format", "gaitgen-robustness/1"},
               {"version", GAITGEN_VERSION},
               {"commit", GAITGEN_GIT_COMMIT},
               {"suite", SuiteJson(suite)},
               {"total_runs", all.size()},
               {"runs", runs},
               {"execution", {{"jobs", o.jobs},
                              {"isa", SimdIsaName(ControllerIsa())},
                              {"shards", io::Json::array({{{"index", o.shard.index}, {"count", o.shard.count}}})},
                              {"time_limit_s", limit},
                              {"wall_time_s", std::chrono::duration<double>(Clock::now() - start).count()},
                              {"run_wall_time_s", walls}}}};
  if (o.progress) fmt::print(stderr, "robustness: writing results.json, summary.md and report.html (plots by gnuplot)\n");
  WriteOutputs(doc, o.out);
  return doc;
}

io::Json ComparableResults(const io::Json& results) {
  io::Json j = results;
  j.erase("execution");
  return j;
}

io::Json MergeResults(const std::vector<fs::path>& dirs, const fs::path& out) {
  if (dirs.empty()) throw std::runtime_error("merge: expected at least one results folder");
  io::Json merged;
  std::map<int, io::Json> runs;
  std::map<int, std::string> from;
  io::Json shards = io::Json::array();
  io::Json walls = io::Json::object();
  double wall = 0.0;
  std::string isa;
  for (const fs::path& d : dirs) {
    const fs::path file = d / "results.json";
    io::Json j;
    try {
      j = io::Json::parse(ReadFile(file));
    } catch (const io::Json::exception& e) {
      throw std::runtime_error(fmt::format("merge: {}: not a results file ({})", file.string(), e.what()));
    }
    if (!j.contains("format") || j["format"] != "gaitgen-robustness/1")
      throw std::runtime_error(fmt::format("merge: {}: not a gaitgen robustness results file (format field)", file.string()));
    if (merged.is_null()) {
      merged = j;
    } else {
      // The same suite may be read from different paths on different machines: compare the rest.
      io::Json a = j["suite"], b = merged["suite"];
      a.erase("source");
      b.erase("source");
      if (a != b)
        throw std::runtime_error(fmt::format("merge: {} comes from a different suite than {}", file.string(), dirs.front().string()));
      if (j["version"] != merged["version"] || j["commit"] != merged["commit"])
        throw std::runtime_error(fmt::format("merge: {} comes from gaitgen {} ({}), {} from {} ({})", file.string(),
                                             j["version"].dump(), j["commit"].dump(), dirs.front().string(),
                                             merged["version"].dump(), merged["commit"].dump()));
    }
    for (const io::Json& r : j["runs"]) {
      const int index = r["index"].get<int>();
      if (runs.count(index))
        throw std::runtime_error(fmt::format("merge: run {} is in both {} and {}", index, from[index], d.string()));
      runs[index] = r;
      from[index] = d.string();
      if (!r["trace"].get<std::string>().empty()) {
        const fs::path src = d / r["trace"].get<std::string>();
        const fs::path dst = out / r["trace"].get<std::string>();
        fs::create_directories(dst.parent_path());
        io::WriteFileAtomically(dst, ReadFile(src));
      }
    }
    for (const io::Json& s : j["execution"]["shards"]) shards.push_back(s);
    // Shards run on different machines may have used different instruction sets (results then
    // differ in the last bits): the merged file says which, or "mixed".
    const std::string shard_isa = j["execution"].value("isa", std::string("unknown"));
    isa = isa.empty() || isa == shard_isa ? shard_isa : "mixed";
    for (const auto& [k, v] : j["execution"]["run_wall_time_s"].items()) walls[k] = v;
    wall += j["execution"]["wall_time_s"].get<double>();
  }
  const int total = merged["total_runs"].get<int>();
  std::string missing;
  int n_missing = 0;
  for (int i = 0; i < total; ++i)
    if (!runs.count(i)) {
      if (n_missing++ < 10) missing += fmt::format(" {}", i);
    }
  if (n_missing > 0)
    throw std::runtime_error(fmt::format("merge: {} of {} runs are missing (runs{}{}); merge every shard", n_missing, total,
                                         missing, n_missing > 10 ? " ..." : ""));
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
  WriteOutputs(merged, out);
  return merged;
}

}  // namespace gaitgen::robustness
