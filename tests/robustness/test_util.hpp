#pragma once
// Helpers shared by the robustness tests: temp folders, files, running the gaitgen binary.

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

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

}  // namespace gaitgen::robustness::testing
