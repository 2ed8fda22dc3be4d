#pragma once
/// \file data_dir.hpp
/// Where gaitgen's data (share/gaitgen: suites/, models/) is found at run time, relative to the
/// running program, so an installed prefix keeps working when moved and after the source tree it
/// was built from is gone. Nothing here names the source tree.

#include <filesystem>
#include <vector>

namespace gaitgen::io {

/// The folders DataDir looks in, in order: the program's own prefix (the directory of
/// /proc/self/exe, then the path from the install's bin directory to its data directory,
/// "../share/gaitgen" by default; the build tree mirrors that layout), then the data directory of
/// the prefix the library was configured to install to (for programs that link the library but
/// live elsewhere).
std::vector<std::filesystem::path> DataDirCandidates();

/// The first of DataDirCandidates that is a directory, else the first candidate (so a message
/// about a missing file names where it was looked for).
std::filesystem::path DataDir();

}  // namespace gaitgen::io
