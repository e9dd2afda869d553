#pragma once
/// \file file_access.hpp
/// How every loader reads a file (read_regular_file): opened without blocking (a FIFO never
/// hangs a load), regular files only (no FIFO, device, directory or socket), at most
/// FileLimits::max_bytes, read whole. And where a file named by another file may be
/// (Confinement): inside a few folders only, checked on the name before the file is touched and
/// on the real path of what was opened (a symbolic link inside pointing outside), with one
/// message that says nothing about the file outside. POSIX (Linux: /proc/self/fd).

#include <taskmatrix/core/error.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstddef>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

namespace taskmatrix {

/// Limits on the files a loader reads.
struct FileLimits {
  /// The default size cap: 64 MiB (the largest project file is a few hundred KiB).
  static constexpr std::size_t default_max_bytes = std::size_t{64} << 20;
  /// A file larger than this is refused before it is read.
  std::size_t max_bytes = default_max_bytes;
};

/// Raised when a file named by another file (a posture, a trajectory set, a plugin) is outside
/// the folders it may be read from. Its message is the same whether or not such a file exists.
class ConfinementError : public LoadError {
public:
  using LoadError::LoadError;
};

/// The folders files named by another file may be read from: a name is taken relative to a base
/// folder and must stay inside one of them (absolute names too), by its text first, then by the
/// real path of what was opened. A default-constructed Confinement allows every path.
class Confinement {
public:
  /// Every path allowed (a file the caller names itself).
  Confinement() = default;
  /// Only files inside `folders` (or below them); an empty list allows nothing.
  explicit Confinement(std::vector<std::string> folders) : confined_(true) {
    for (auto& folder : folders)
      if (!folder.empty()) folders_.push_back(normal(folder));
  }

  /// Whether paths are confined at all.
  bool confined() const noexcept { return confined_; }
  /// The folders (absolute, lexically normal).
  const std::vector<std::filesystem::path>& folders() const noexcept { return folders_; }

  /// `name` taken relative to `base` (an absolute `name` as it is), lexically normal; nullopt
  /// when it is empty or lies outside every folder. Touches no file.
  std::optional<std::string> resolve(const std::string& base, const std::string& name) const {
    if (name.empty()) return std::nullopt;
    const std::filesystem::path given(name);
    const std::filesystem::path path =
        given.is_absolute() ? normal(name) : normal((std::filesystem::path(base) / given).string());
    if (!contains_lexically(path)) return std::nullopt;
    return path.string();
  }
  /// Whether `path` (made absolute, lexically normal) lies in a folder. Touches no file.
  bool contains_lexically(const std::filesystem::path& path) const {
    if (!confined_) return true;
    const std::filesystem::path p = normal(path.string());
    for (const auto& folder : folders_)
      if (inside(p, folder)) return true;
    return false;
  }
  /// Whether the real (canonical) path `real` lies in the real path of a folder.
  bool contains_real(const std::filesystem::path& real) const {
    if (!confined_) return true;
    for (const auto& folder : folders_) {
      std::error_code error;
      const auto real_folder = std::filesystem::weakly_canonical(folder, error);
      if (!error && inside(real, real_folder)) return true;
    }
    return false;
  }

private:
  static std::filesystem::path normal(const std::string& path) {
    std::error_code error;
    std::filesystem::path absolute = std::filesystem::absolute(path, error);  // the current folder: no file touched
    if (error) absolute = path;
    return absolute.lexically_normal();
  }
  static bool inside(const std::filesystem::path& path, const std::filesystem::path& folder) {
    const auto relative = path.lexically_relative(folder);
    return !relative.empty() && *relative.begin() != "..";
  }

  bool confined_ = false;
  std::vector<std::filesystem::path> folders_;
};

namespace detail {

/// An open file descriptor, closed when it goes.
class FileDescriptor {
public:
  /// Owns `fd` (-1: none).
  explicit FileDescriptor(int fd) noexcept : fd_(fd) {}
  FileDescriptor(FileDescriptor&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}
  FileDescriptor& operator=(FileDescriptor&&) = delete;
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  ~FileDescriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  /// The descriptor.
  int get() const noexcept { return fd_; }

private:
  int fd_;
};

/// What a file that is not a regular one is, in words.
inline const char* file_kind(mode_t mode) {
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

/// The refusal of a file that is not a regular one.
[[noreturn]] inline void refuse_kind(const std::string& path, mode_t mode) {
  throw LoadError(path, 0, "",
                  std::string("the file is ") + file_kind(mode) +
                      ", not a regular file: loaders read regular files only; name the file itself");
}

/// The real path of the file open as `fd` (from /proc/self/fd), or empty when it is unknown.
inline std::string real_path_of(int fd) {
  char buffer[PATH_MAX + 1];
  const std::string link = "/proc/self/fd/" + std::to_string(fd);
  const ssize_t size = ::readlink(link.c_str(), buffer, PATH_MAX);
  if (size <= 0) return std::string();
  return std::string(buffer, static_cast<std::size_t>(size));
}

/// Where `path` leads, following symbolic links even when what they point to does not exist
/// (a dangling link outside is outside too). Touches no file but the links.
inline std::filesystem::path resolved_target(const std::string& path) {
  std::error_code error;
  std::filesystem::path target = std::filesystem::weakly_canonical(path, error);
  if (error) return std::filesystem::path();
  for (int hop = 0; hop < 40 && std::filesystem::is_symlink(std::filesystem::symlink_status(target, error)); ++hop) {
    const std::filesystem::path link = std::filesystem::read_symlink(target, error);
    if (error) return std::filesystem::path();
    target = std::filesystem::weakly_canonical(link.is_absolute() ? link : target.parent_path() / link, error);
    if (error) return std::filesystem::path();
  }
  return target;
}

}  // namespace detail

/// An open regular file, checked: what open_regular_file() gives.
struct OpenFile {
  detail::FileDescriptor fd;  ///< open read-only, non-blocking, close-on-exec
  std::size_t size = 0;       ///< its size when opened
  std::string real_path;      ///< its real path (empty when /proc is not mounted)
};

/// Opens `path` for reading without blocking (O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY), after
/// checking it is a regular file and no larger than `limits.max_bytes` (and again on the open
/// descriptor); with a confining `confinement`, the real path of what was opened (and of what a
/// path that cannot be opened points to) must be inside it, or a ConfinementError is thrown.
/// Throws LoadError naming the file and saying what to do.
inline OpenFile open_regular_file(const std::string& path, const FileLimits& limits = {},
                                  const Confinement& confinement = {}) {
  auto outside = [&]() -> ConfinementError {
    return ConfinementError(path, 0, "", "outside the folders it may be read from");
  };
  auto check_real = [&](const std::filesystem::path& real) {
    if (confinement.confined() && !confinement.contains_real(real)) throw outside();
  };
  if (confinement.confined() && !confinement.contains_lexically(path)) throw outside();
  struct stat status {};
  const bool exists = ::stat(path.c_str(), &status) == 0;
  const int stat_error = errno;
  if (confinement.confined()) {  // what the name points to, existing or not: the same refusal
    check_real(detail::resolved_target(path));
  }
  if (!exists) throw LoadError(path, 0, "", "cannot open file: " + std::string(std::strerror(stat_error)));
  if (!S_ISREG(status.st_mode)) detail::refuse_kind(path, status.st_mode);  // never opened
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) throw LoadError(path, 0, "", "cannot open file: " + std::string(std::strerror(errno)));
  OpenFile file{detail::FileDescriptor(fd), 0, detail::real_path_of(fd)};
  if (confinement.confined()) {  // what was opened (the name may have changed since)
    std::error_code error;
    const std::filesystem::path real =
        file.real_path.empty() ? std::filesystem::canonical(path, error) : std::filesystem::path(file.real_path);
    if (error) throw outside();
    check_real(real);
  }
  if (::fstat(fd, &status) != 0)
    throw LoadError(path, 0, "", "cannot read file status: " + std::string(std::strerror(errno)));
  if (!S_ISREG(status.st_mode)) detail::refuse_kind(path, status.st_mode);
  const auto size = static_cast<unsigned long long>(status.st_size);
  if (size > limits.max_bytes)
    throw LoadError(path, 0, "",
                    "the file is " + std::to_string(size) + " bytes, more than the limit of " +
                        std::to_string(limits.max_bytes) +
                        " bytes (FileLimits::max_bytes): name a smaller file, or raise the limit");
  file.size = static_cast<std::size_t>(size);
  return file;
}

/// Reads the regular file `path` whole, opened by open_regular_file() (same checks, same errors);
/// a file that grows past the limit while it is read is refused too.
inline std::string read_regular_file(const std::string& path, const FileLimits& limits = {},
                                     const Confinement& confinement = {}) {
  const OpenFile file = open_regular_file(path, limits, confinement);
  std::string text;
  text.resize(file.size);
  std::size_t done = 0;
  for (;;) {
    if (done > limits.max_bytes) break;
    if (done == text.size()) text.resize(text.size() + 4096);  // it may have grown since fstat
    const ssize_t got = ::read(file.fd.get(), &text[done], text.size() - done);
    if (got < 0) {
      if (errno == EINTR) continue;
      throw LoadError(path, 0, "", "cannot read file: " + std::string(std::strerror(errno)));
    }
    if (got == 0) break;
    done += static_cast<std::size_t>(got);
  }
  if (done > limits.max_bytes)
    throw LoadError(path, 0, "",
                    "the file grew past the limit of " + std::to_string(limits.max_bytes) +
                        " bytes (FileLimits::max_bytes) while it was read: name a smaller file, or raise the limit");
  text.resize(done);
  return text;
}

}  // namespace taskmatrix
