#include "gaitgen/io/data_dir.hpp"

#include <system_error>

// Set by lib/io/CMakeLists.txt from the install layout (GNUInstallDirs).
#ifndef GAITGEN_DATA_DIR_FROM_BIN
#define GAITGEN_DATA_DIR_FROM_BIN "../share/gaitgen"
#endif

namespace gaitgen::io {

std::vector<std::filesystem::path> DataDirCandidates() {
  namespace fs = std::filesystem;
  std::vector<fs::path> dirs;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec && !exe.empty()) dirs.push_back((exe.parent_path() / GAITGEN_DATA_DIR_FROM_BIN).lexically_normal());
#ifdef GAITGEN_INSTALL_DATA_DIR
  dirs.emplace_back(GAITGEN_INSTALL_DATA_DIR);
#endif
  if (dirs.empty()) dirs.emplace_back("share/gaitgen");
  return dirs;
}

std::filesystem::path DataDir() {
  const auto dirs = DataDirCandidates();
  for (const auto& d : dirs) {
    std::error_code ec;
    if (std::filesystem::is_directory(d, ec)) return d;
  }
  return dirs.front();
}

}  // namespace gaitgen::io
