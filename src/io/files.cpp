#include "p3dx/io/files.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include "p3dx/io/memory.hpp"

namespace p3dx::io {
namespace {

constexpr std::size_t kBufferBytes = 64u * 1024u;

std::string kindOf(mode_t mode) {
  if (S_ISREG(mode)) return {};
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a plain file";
}

[[noreturn]] void throwFileError(const std::string& path, const std::string& what) {
  throw FileError(path + ": " + what);
}

// A name for the temporary beside the target, unique within the machine: pid and a counter.
std::string tempName(const std::string& target) {
  static std::atomic<unsigned> counter{0};
  return target + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
}

}  // namespace

Fd::~Fd() {
  if (fd_ >= 0) ::close(fd_);
}

Fd& Fd::operator=(Fd&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = other.release();
  }
  return *this;
}

std::string nonRegularKind(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return {};
  return kindOf(st.st_mode);
}

Fd openRegularFile(const std::string& path) {
  // O_NONBLOCK: opening a FIFO for reading would otherwise wait for a writer forever.
  Fd fd(::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY));
  if (fd.get() < 0) throwFileError(path, std::strerror(errno));
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0) throwFileError(path, std::strerror(errno));
  const std::string kind = kindOf(st.st_mode);
  if (!kind.empty()) throwFileError(path, "is " + kind + ", not a regular file");
  const int flags = ::fcntl(fd.get(), F_GETFL);
  if (flags >= 0) ::fcntl(fd.get(), F_SETFL, flags & ~O_NONBLOCK);
  return fd;
}

std::size_t fileSize(const Fd& fd, const std::string& path) {
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0) throwFileError(path, std::strerror(errno));
  return static_cast<std::size_t>(st.st_size);
}

std::string readFile(const std::string& path, std::size_t max_bytes) {
  const Fd fd = openRegularFile(path);
  const std::size_t size = fileSize(fd, path);
  auto tooLarge = [&] {
    throwFileError(path, "larger than the limit of " + std::to_string(max_bytes) + " bytes");
  };
  if (size > max_bytes) tooLarge();
  std::string out;
  if (size >= (1u << 21)) {
    // A large file (a map image): on huge pages (include/p3dx/io/memory.hpp).
    out.reserve(size);
    adviseHugePages(out.data(), out.capacity());
  }
  out.resize(size);
  std::size_t got = 0;
  for (;;) {
    if (got == out.size()) {
      // As large as fstat said: one more byte read (into a small buffer, not a doubled
      // string) tells the end from a file growing while read.
      char extra[4096];
      const ssize_t n = ::read(fd.get(), extra, sizeof extra);
      if (n < 0) {
        if (errno == EINTR) continue;
        throwFileError(path, std::string("read error: ") + std::strerror(errno));
      }
      if (n == 0) break;
      if (out.size() + static_cast<std::size_t>(n) > max_bytes) tooLarge();
      out.append(extra, static_cast<std::size_t>(n));
      got = out.size();
      // Grown past fstat's size: read on in doubling steps, one byte past the limit at most.
      out.resize(std::min(max_bytes + 1, std::max<std::size_t>(out.size() * 2, 4096)));
      continue;
    }
    const ssize_t n = ::read(fd.get(), out.data() + got, out.size() - got);
    if (n < 0) {
      if (errno == EINTR) continue;
      throwFileError(path, std::string("read error: ") + std::strerror(errno));
    }
    if (n == 0) break;
    got += static_cast<std::size_t>(n);
  }
  if (got > max_bytes) tooLarge();
  out.resize(got);
  return out;
}

int writeAll(int fd, const void* bytes, std::size_t size) noexcept {
  const auto* p = static_cast<const char*>(bytes);
  while (size > 0) {
    const ssize_t n = ::write(fd, p, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    if (n == 0) return EIO;
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return 0;
}

AtomicWriter::AtomicWriter(std::string path) : path_(std::move(path)) {
  if (path_.empty()) throw FileError("empty output file name");
  std::string target = path_;
  struct stat st {};
  if (::stat(target.c_str(), &st) == 0) {
    if (!S_ISREG(st.st_mode)) {
      // A device or FIFO: written in place (renaming onto it would replace the device node).
      // O_NONBLOCK so that a FIFO without a reader is an error (ENXIO), not a hang.
      fd_ = Fd(::open(target.c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY));
      if (fd_.get() < 0) throwFileError(path_, std::strerror(errno));
      const int flags = ::fcntl(fd_.get(), F_GETFL);
      if (flags >= 0) ::fcntl(fd_.get(), F_SETFL, flags & ~O_NONBLOCK);
      buffer_.reserve(kBufferBytes);
      return;
    }
    // Through a symbolic link: replace the file it points to, not the link.
    std::error_code ec;
    const auto real = std::filesystem::canonical(target, ec);
    if (!ec) target = real.string();
  }
  for (int attempt = 0; attempt < 100 && fd_.get() < 0; ++attempt) {
    temp_ = tempName(target);
    // 0666 less the umask, as a plain open of the target would create it.
    fd_ = Fd(::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666));
    if (fd_.get() < 0 && errno != EEXIST) {
      const int err = errno;
      temp_.clear();
      throwFileError(path_, std::string("cannot create: ") + std::strerror(err));
    }
  }
  if (fd_.get() < 0) throwFileError(path_, "cannot create a temporary file beside it");
  target_ = target;
  buffer_.reserve(kBufferBytes);
}

AtomicWriter::~AtomicWriter() {
  if (!committed_ && !temp_.empty()) {
    fd_ = Fd();
    ::unlink(temp_.c_str());
  }
}

bool AtomicWriter::fail(const char* what, int err) noexcept {
  if (error_.empty()) {
    try {
      error_ = path_ + ": " + what + (err != 0 ? std::string(": ") + std::strerror(err) : "");
    } catch (...) {
      error_ = "write failed";
    }
  }
  return false;
}

bool AtomicWriter::write(const void* data, std::size_t size) noexcept {
  if (!error_.empty() || committed_) return false;
  if (buffer_.size() + size > kBufferBytes && !flush()) return false;
  if (size >= kBufferBytes) {
    const int err = writeAll(fd_.get(), data, size);
    return err == 0 || fail("write failed", err);
  }
  buffer_.append(static_cast<const char*>(data), size);
  return true;
}

bool AtomicWriter::flush() noexcept {
  if (!error_.empty()) return false;
  if (buffer_.empty()) return true;
  const int err = writeAll(fd_.get(), buffer_.data(), buffer_.size());
  buffer_.clear();
  return err == 0 || fail("write failed", err);
}

void AtomicWriter::commit() {
  if (committed_) return;
  flush();
  if (error_.empty() && !temp_.empty()) {
    if (::fsync(fd_.get()) != 0) fail("fsync failed", errno);
    const int fd = fd_.release();
    if (::close(fd) != 0 && error_.empty()) fail("close failed", errno);
    if (error_.empty() && ::rename(temp_.c_str(), target_.c_str()) != 0) {
      fail("cannot replace the file", errno);
    }
    if (error_.empty()) {
      // The rename itself durable: fsync the directory (best effort).
      const std::string dir = std::filesystem::path(target_).parent_path().string();
      Fd d(::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
      if (d.get() >= 0) ::fsync(d.get());
    }
  }
  if (!error_.empty()) throw FileError(error_);  // the destructor removes the temporary
  committed_ = true;
}

void writeFileAtomic(const std::string& path, std::string_view bytes) {
  AtomicWriter w(path);
  w.write(bytes);
  w.commit();
}

}  // namespace p3dx::io
