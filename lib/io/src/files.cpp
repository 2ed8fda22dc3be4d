#include "gaitgen/io/files.hpp"

#include <errno.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstring>
#include <optional>
#include <system_error>
#include <utility>
#include <vector>

namespace gaitgen::io {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void Fail(const fs::path& path, std::string_view flag, const std::string& problem) {
  if (flag.empty()) throw OutputError(fmt::format("cannot write '{}': {}", path.string(), problem));
  throw OutputError(fmt::format("{} '{}': {}", flag, path.string(), problem));
}

/// When `text` names one of this process's file descriptors ("/proc/self/fd/N", "/dev/fd/N"), N.
std::optional<int> FdPath(const std::string& text) {
  for (std::string_view prefix : {"/proc/self/fd/", "/dev/fd/"}) {
    if (text.rfind(prefix, 0) != 0) continue;
    const std::string digits = text.substr(prefix.size());
    if (digits.empty() || digits.size() > 6 || digits.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
    return std::stoi(digits);
  }
  return std::nullopt;
}

/// Follows `path`'s links (at most a few hops) and returns the descriptor when one of them is an
/// inherited descriptor of this process: `/dev/stdout` is a link to /proc/self/fd/1. Writing to
/// the descriptor itself keeps a shell's redirection (`> file`, `>> file`, a pipe) as it was;
/// opening or replacing the file behind it would not.
std::optional<int> InheritedFd(const fs::path& path) {
  fs::path p = path;
  for (int hop = 0; hop < 8; ++hop) {
    if (auto fd = FdPath(p.string())) return fd;
    std::error_code ec;
    if (!fs::is_symlink(p, ec)) return std::nullopt;
    const fs::path next = fs::read_symlink(p, ec);
    if (ec) return std::nullopt;
    p = next.is_absolute() ? next : p.parent_path() / next;
  }
  return std::nullopt;
}

struct Destination {
  OutputKind kind = OutputKind::kReplace;
  /// For kReplace: the file to replace (a link's target); for kStream: the path to open.
  fs::path file;
  /// For kStandardOutput and inherited descriptors: the descriptor to write.
  int fd = -1;
  /// For kReplace of an existing file: its permission bits, kept by the new file.
  std::optional<mode_t> mode;
};

Destination Resolve(const fs::path& path, std::string_view flag, Links links) {
  if (path.empty()) Fail(path, flag, "empty path");
  if (path == "-") return {OutputKind::kStandardOutput, {}, STDOUT_FILENO, {}};
  if (auto fd = InheritedFd(path)) {
    if (fcntl(*fd, F_GETFD) == -1) Fail(path, flag, fmt::format("file descriptor {} is not open", *fd));
    return {*fd == STDOUT_FILENO ? OutputKind::kStandardOutput : OutputKind::kStream, {}, *fd, {}};
  }
  struct stat ls {};
  if (::lstat(path.c_str(), &ls) != 0) {
    if (errno != ENOENT) Fail(path, flag, std::strerror(errno));
    // A new file: its folder must exist and be writable.
    const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
    struct stat ds {};
    if (::stat(dir.c_str(), &ds) != 0) Fail(path, flag, fmt::format("folder '{}' does not exist", dir.string()));
    if (!S_ISDIR(ds.st_mode)) Fail(path, flag, fmt::format("'{}' is not a folder", dir.string()));
    if (::access(dir.c_str(), W_OK | X_OK) != 0) Fail(path, flag, fmt::format("folder '{}' is not writable", dir.string()));
    return {OutputKind::kReplace, path, -1, {}};
  }
  fs::path file = path;
  struct stat st = ls;
  if (S_ISLNK(ls.st_mode) && links == Links::kRefuse)
    Fail(path, flag, "is a symbolic link (refused: this output is never written through a link; remove it)");
  if (S_ISLNK(ls.st_mode)) {
    // Followed, never replaced: what it points to is judged below.
    if (::stat(path.c_str(), &st) != 0)
      Fail(path, flag, "is a symbolic link to something that does not exist (refused: it could create a file anywhere)");
    std::error_code ec;
    file = fs::canonical(path, ec);
    if (ec) Fail(path, flag, fmt::format("cannot follow the symbolic link: {}", ec.message()));
  }
  if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)) return {OutputKind::kStream, file, -1, {}};
  if (S_ISDIR(st.st_mode)) Fail(path, flag, "is a folder (expected a file name)");
  if (!S_ISREG(st.st_mode)) Fail(path, flag, "is neither a regular file, a character device nor a FIFO (refused)");
  if (st.st_uid != ::geteuid()) Fail(path, flag, fmt::format("is owned by another user (uid {}); not replacing it", st.st_uid));
  const fs::path dir = file.has_parent_path() ? file.parent_path() : fs::path(".");
  if (::access(dir.c_str(), W_OK | X_OK) != 0) Fail(path, flag, fmt::format("folder '{}' is not writable", dir.string()));
  return {OutputKind::kReplace, file, -1, st.st_mode & 07777};
}

/// Writes all of `content` to `fd`; false (errno set) on a short write or an error.
bool WriteAll(int fd, std::string_view content) {
  const char* p = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  return true;
}

void WriteStream(const fs::path& path, const Destination& d, std::string_view content) {
  if (d.fd >= 0) {
    std::fflush(nullptr);  // what was printed before stays before
    if (!WriteAll(d.fd, content)) Fail(path, {}, fmt::format("write failed: {}", std::strerror(errno)));
    return;
  }
  const int fd = ::open(d.file.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) Fail(path, {}, fmt::format("cannot open: {}", std::strerror(errno)));
  const bool ok = WriteAll(fd, content);
  const int saved = errno;
  if (::close(fd) != 0 && ok) Fail(path, {}, fmt::format("write failed: {}", std::strerror(errno)));
  if (!ok) Fail(path, {}, fmt::format("write failed: {}", std::strerror(saved)));
}

/// Writes `content` to a new temporary file beside `d.file` and returns its path (removed again
/// when writing fails).
fs::path WriteTemporary(const fs::path& path, const Destination& d, std::string_view content) {
  static std::atomic<unsigned> counter{0};
  const fs::path dir = d.file.has_parent_path() ? d.file.parent_path() : fs::path(".");
  const fs::path tmp = dir / fmt::format(".{}.tmp.{}.{}", d.file.filename().string(), ::getpid(), counter++);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, d.mode.value_or(0666));
  if (fd < 0) Fail(path, {}, fmt::format("cannot create a temporary file in '{}': {}", dir.string(), std::strerror(errno)));
  bool ok = WriteAll(fd, content);
  int saved = errno;
  if (ok && d.mode && ::fchmod(fd, *d.mode) != 0) {
    ok = false;
    saved = errno;
  }
  if (::close(fd) != 0 && ok) {
    ok = false;
    saved = errno;
  }
  if (!ok) {
    ::unlink(tmp.c_str());
    Fail(path, {}, fmt::format("write failed ({}); the old content is unchanged", std::strerror(saved)));
  }
  return tmp;
}

}  // namespace

OutputKind CheckOutputPath(const fs::path& path, std::string_view flag, Links links) {
  const Destination d = Resolve(path, flag, links);
  if (d.kind == OutputKind::kReplace) {
    // The rules above hold for root too (who passes every access check): only creating the
    // temporary file shows that the folder takes one (/proc does not).
    const fs::path dir = d.file.has_parent_path() ? d.file.parent_path() : fs::path(".");
    const fs::path probe = dir / fmt::format(".{}.probe.{}", d.file.filename().string(), ::getpid());
    const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0600);
    if (fd < 0) Fail(path, flag, fmt::format("cannot create a file in folder '{}': {}", dir.string(), std::strerror(errno)));
    ::close(fd);
    ::unlink(probe.c_str());
  } else if (d.kind == OutputKind::kStream && d.fd < 0) {
    // A device that cannot be opened (/dev/tty without a terminal) is refused now, not after the
    // run. FIFOs are not opened: that would wait for their reader.
    struct stat st {};
    if (::stat(d.file.c_str(), &st) == 0 && S_ISCHR(st.st_mode)) {
      const int fd = ::open(d.file.c_str(), O_WRONLY | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
      if (fd < 0) Fail(path, flag, fmt::format("cannot open: {}", std::strerror(errno)));
      ::close(fd);
    }
  }
  return d.kind;
}

bool SameOutput(const fs::path& a, const fs::path& b) {
  auto is_stdout = [](const fs::path& p) {
    if (p == "-") return true;
    const auto fd = InheritedFd(p);
    return fd && *fd == STDOUT_FILENO;
  };
  if (is_stdout(a) || is_stdout(b)) return is_stdout(a) && is_stdout(b);
  std::error_code ec1, ec2;
  if (fs::exists(a, ec1) && fs::exists(b, ec2)) {
    std::error_code ec;
    return fs::equivalent(a, b, ec);
  }
  return fs::weakly_canonical(fs::absolute(a), ec1) == fs::weakly_canonical(fs::absolute(b), ec2);
}

void WriteFileAtomically(const fs::path& path, std::string_view content, Links links) {
  WriteFilesTogether({{path, content}}, links);
}

void WriteFilesTogether(const std::vector<std::pair<fs::path, std::string_view>>& outputs, Links links) {
  struct Staged {
    fs::path path;
    Destination d;
    fs::path tmp;  // for kReplace, once written
  };
  std::vector<Staged> staged;
  staged.reserve(outputs.size());
  for (const auto& [path, content] : outputs) staged.push_back({path, Resolve(path, {}, links), {}});
  auto discard = [&staged] {
    for (Staged& s : staged)
      if (!s.tmp.empty()) ::unlink(s.tmp.c_str());
  };
  try {
    // Every file's content first, into its temporary; then the streams; the renames last, so
    // that a failure before them leaves none of the files.
    for (std::size_t i = 0; i < staged.size(); ++i)
      if (staged[i].d.kind == OutputKind::kReplace)
        staged[i].tmp = WriteTemporary(staged[i].path, staged[i].d, outputs[i].second);
    for (std::size_t i = 0; i < staged.size(); ++i)
      if (staged[i].d.kind != OutputKind::kReplace) WriteStream(staged[i].path, staged[i].d, outputs[i].second);
  } catch (...) {
    discard();
    throw;
  }
  for (Staged& s : staged) {
    if (s.tmp.empty()) continue;
    if (::rename(s.tmp.c_str(), s.d.file.c_str()) != 0) {
      const int saved = errno;
      discard();
      Fail(s.path, {}, std::strerror(saved));
    }
    s.tmp.clear();
  }
}

}  // namespace gaitgen::io
