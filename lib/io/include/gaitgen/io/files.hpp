#pragma once
/// \file files.hpp
/// Writing outputs without leaving anything half-written.

#include <filesystem>
#include <string_view>

namespace gaitgen::io {

/// Writes `content` to `path` through a temporary file in the same folder and a rename, so a
/// reader sees either the old file or the whole new one. "-" writes to standard output.
/// Throws std::runtime_error naming the path on failure.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view content);

}  // namespace gaitgen::io
