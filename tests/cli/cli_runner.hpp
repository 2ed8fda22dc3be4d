#pragma once
// Runs the gaitgen binary as a user would and captures what it prints.

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

namespace gaitgen::testing {

struct CliResult {
  int exit_code = -1;
  std::string out;  ///< standard output
  std::string err;  ///< standard error
};

/// Runs `gaitgen <args>` through the shell (args are passed verbatim).
inline CliResult RunGaitgen(const std::string& args) {
  const std::filesystem::path err_file =
      std::filesystem::temp_directory_path() / ("gaitgen-cli-" + std::to_string(::getpid()) + ".err");
  const std::string cmd = std::string(GAITGEN_BINARY) + " " + args + " 2>" + err_file.string();
  CliResult r;
  if (FILE* p = ::popen(cmd.c_str(), "r")) {
    std::array<char, 4096> buf{};
    std::size_t n = 0;
    while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
    const int status = ::pclose(p);
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  if (FILE* f = std::fopen(err_file.c_str(), "r")) {
    std::array<char, 4096> buf{};
    std::size_t n = 0;
    while ((n = std::fread(buf.data(), 1, buf.size(), f)) > 0) r.err.append(buf.data(), n);
    std::fclose(f);
  }
  std::filesystem::remove(err_file);
  return r;
}

}  // namespace gaitgen::testing
