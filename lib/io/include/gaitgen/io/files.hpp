#pragma once
/// \file files.hpp
/// Writing outputs without leaving anything half-written and without damaging what a path points
/// to. The rules, for every output path a command takes (`--json`, `--trace`, the files of a
/// report):
///   - "-" is standard output, written as a stream; a write error (e.g. `> /dev/full`) throws.
///   - An existing character device or FIFO (`/dev/null`, `/dev/stdout`, a pipe) is opened and
///     written as a stream; it is never replaced, removed or created.
///   - A new path, or an existing regular file the user owns, is replaced atomically: the content
///     goes to a temporary file in the same folder, which is renamed over the path, so a reader
///     sees either the old file or the whole new one. A replaced file keeps its permission bits.
///   - A symbolic link is followed: what it points to is judged by the rules above (a regular file
///     target is replaced atomically in the target's folder; the link itself stays). A link whose
///     target does not exist is refused (it could create a file anywhere the link points).
///   - Links::kRefuse (the robustness commands' outputs: results, reports, compare, JUnit,
///     history pages): a symbolic link is refused instead of followed, whatever it points to, so a
///     link planted in an output folder cannot redirect a write outside it. A path that names an
///     inherited descriptor (`/dev/stdout`) is still that descriptor.
///   - Anything else (a folder, a block device, a socket, a regular file owned by another user, a
///     path in a missing or read-only folder) is refused with an OutputError naming the path.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace gaitgen::io {

/// An output path that cannot be written; the message names the path (and the flag when given).
struct OutputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// How an output path is written.
enum class OutputKind {
  /// "-": standard output.
  kStandardOutput,
  /// An existing character device or FIFO, written in place.
  kStream,
  /// A new path or an existing regular file, replaced through a temporary file and a rename.
  kReplace,
};

/// Whether an output path that is a symbolic link is followed (the default for `--json`,
/// `--trace`) or refused.
enum class Links { kFollow, kRefuse };

/// Checks `path` before anything runs, by the rules above, and says how it will be written.
/// Throws OutputError "FLAG 'PATH': problem" (`flag` may be empty). Leaves nothing behind: it
/// creates and removes a probe file beside a file to be replaced, and opens and closes a
/// character device, so that a folder or device that refuses them is reported before the run.
OutputKind CheckOutputPath(const std::filesystem::path& path, std::string_view flag = {}, Links links = Links::kFollow);

/// Whether two output paths name the same destination (after following links; "-" equals "-").
/// Used to refuse, e.g., `--json F --trace F`.
bool SameOutput(const std::filesystem::path& a, const std::filesystem::path& b);

/// Writes `content` to `path` by the rules above. Throws OutputError naming the path on failure;
/// a failed atomic write leaves the old file (or nothing) in place.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view content, Links links = Links::kFollow);

/// Writes several outputs of one command so that a failure leaves none of the files: every
/// replaced file's content goes to its temporary first, then the streams are written, and only
/// then are the temporaries renamed over their paths. (What a stream received stays written.)
/// Throws OutputError naming the path that failed.
void WriteFilesTogether(const std::vector<std::pair<std::filesystem::path, std::string_view>>& outputs,
                        Links links = Links::kFollow);

}  // namespace gaitgen::io
