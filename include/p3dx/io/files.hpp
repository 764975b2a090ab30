#pragma once
/// @file
/// Reading and writing files the way every p3dx program must (docs/robustness.md):
/// - a reader opens only regular files, and never blocks doing so: a FIFO, a device such as
///   /dev/zero, a directory or a socket is refused with a clear message before any byte is read;
/// - a whole-file reader is bounded: a file larger than the caller's limit is refused before it
///   is read into memory;
/// - a writer checks every write, fsyncs, and replaces the target only by renaming a complete
///   temporary file of the same directory onto it, so a full disk (ENOSPC), a closed pipe or a
///   crash never leaves a half-written file where a good one was. A target that exists and is
///   not a regular file (/dev/stdout, /dev/full, a FIFO with a reader) is written in place,
///   every write checked.

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace p3dx::io {

/// A file cannot be read or written; what() is one line "<path>: <what went wrong>".
class FileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Default limit of the text inputs (configuration, waypoints, map YAML), bytes.
inline constexpr std::size_t kMaxTextFileBytes = 1u << 20;

/// "a FIFO", "a directory", "a character device", ... for a file that is not regular; empty for
/// a regular file or one that does not exist. Never opens the file.
std::string nonRegularKind(const std::string& path);

/// An open file descriptor, closed on destruction.
class Fd {
 public:
  Fd() = default;
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd();
  Fd(Fd&& other) noexcept : fd_(other.release()) {}
  Fd& operator=(Fd&& other) noexcept;
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }
  /// Gives up ownership (the caller closes it).
  int release() {
    const int fd = fd_;
    fd_ = -1;
    return fd;
  }

 private:
  int fd_ = -1;
};

/// Opens @p path for reading. Refuses, without blocking, anything but a regular file (open with
/// O_NONBLOCK, then fstat; the descriptor returned is blocking again).
/// @throws FileError "<path>: is a FIFO, not a regular file" / "<path>: No such file or directory".
Fd openRegularFile(const std::string& path);

/// Size in bytes of the regular file open at @p fd. @throws FileError naming @p path.
std::size_t fileSize(const Fd& fd, const std::string& path);

/// Reads the whole regular file @p path. @throws FileError when it is not a regular file,
/// cannot be read, or holds more than @p max_bytes bytes (checked before reading it).
std::string readFile(const std::string& path, std::size_t max_bytes = kMaxTextFileBytes);

/// Writes a file so that the target is either its old self or the complete new content (see
/// the file comment). Usage: write() any number of times, then commit(); destroying an
/// uncommitted writer removes the temporary and leaves the target untouched.
class AtomicWriter {
 public:
  /// Creates the temporary beside @p path. @throws FileError naming @p path.
  explicit AtomicWriter(std::string path);
  ~AtomicWriter();
  AtomicWriter(const AtomicWriter&) = delete;
  AtomicWriter& operator=(const AtomicWriter&) = delete;

  /// Appends bytes (buffered). Returns false once any write has failed; the first error stays
  /// (error()) and later writes are ignored.
  bool write(const void* data, std::size_t size) noexcept;
  bool write(std::string_view text) noexcept { return write(text.data(), text.size()); }
  /// Writes the buffered bytes out. Returns false on a write error.
  bool flush() noexcept;
  /// Flushes, fsyncs and renames the temporary onto the target.
  /// @throws FileError "<path>: <strerror>" on any error so far; the target is then unchanged.
  void commit();
  /// The first error, "<path>: <what>"; empty while every write succeeded.
  const std::string& error() const noexcept { return error_; }
  /// The target path.
  const std::string& path() const noexcept { return path_; }

 private:
  bool fail(const char* what, int err) noexcept;

  std::string path_;
  std::string target_;  // path_ with symbolic links resolved
  std::string temp_;    // empty: writing in place (the target is not a regular file)
  Fd fd_;
  std::string buffer_;
  std::string error_;
  bool committed_ = false;
};

/// Writes @p bytes to @p path through an AtomicWriter. @throws FileError naming the path.
void writeFileAtomic(const std::string& path, std::string_view bytes);

/// Writes @p bytes to the file descriptor @p fd (e.g. 1, stdout), retrying short writes and
/// EINTR. Returns 0, or the errno of the failure (ENOSPC, EPIPE with SIGPIPE ignored, ...).
int writeAll(int fd, const void* bytes, std::size_t size) noexcept;

}  // namespace p3dx::io
