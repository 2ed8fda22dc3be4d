#pragma once
/// \file bench_context.hpp
/// What a benchmark record was measured on, added to Google Benchmark's "context" of every run so
/// a record kept in the history folder (ci/perf-gate --history) says where it came from:
/// gaitgen_commit, gaitgen_build_type, gaitgen_isa (the controller step's instruction set),
/// gaitgen_cpu_best_isa and gaitgen_machine (host name and CPU model); and the main every benchmark
/// binary shares.

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <fstream>
#include <string>

#include "gaitgen/core/simd.hpp"
#include "gaitgen/git_commit.hpp"

#ifndef GAITGEN_BUILD_TYPE
#define GAITGEN_BUILD_TYPE "unknown"
#endif

namespace gaitgen::bench {

/// "model name" of /proc/cpuinfo, or "unknown".
inline std::string CpuModel() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("model name", 0) != 0) continue;
    const auto colon = line.find(':');
    if (colon != std::string::npos) return line.substr(line.find_first_not_of(' ', colon + 1));
  }
  return "unknown";
}

/// Adds the gaitgen_* keys; call after benchmark::Initialize.
inline void AddGaitgenContext() {
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) != 0) host[0] = '\0';
  benchmark::AddCustomContext("gaitgen_commit", GAITGEN_GIT_COMMIT);
  benchmark::AddCustomContext("gaitgen_build_type", GAITGEN_BUILD_TYPE);
  benchmark::AddCustomContext("gaitgen_isa", SimdIsaName(ControllerIsa()));
  benchmark::AddCustomContext("gaitgen_cpu_best_isa", SimdIsaName(BestSimdIsa()));
  benchmark::AddCustomContext("gaitgen_machine", std::string(host[0] != '\0' ? host : "unknown") + " (" + CpuModel() + ")");
}

/// The main of every benchmark binary, once its benchmarks are registered: parses Google
/// Benchmark's flags (an unknown one exits 1), adds the gaitgen_* context and runs them.
inline int RunRegisteredBenchmarks(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  AddGaitgenContext();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace gaitgen::bench
