// The shared file helpers: readers refuse what is not a regular file without blocking and
// bound what they read; writers check every write and never leave a half-written file where a
// good one was.

#include "p3dx/io/files.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace {

namespace fs = std::filesystem;
using p3dx::io::AtomicWriter;
using p3dx::io::FileError;
using p3dx::io::readFile;
using p3dx::io::writeFileAtomic;

class IoFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("io_files_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  static std::string slurp(const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  // Names in the directory, to check that no temporary is left behind.
  std::size_t entries() const {
    return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir_), {}));
  }
  fs::path dir_;
};

// The message of the FileError thrown by f(); empty when nothing was thrown.
template <class F>
std::string errorOf(F f) {
  try {
    f();
  } catch (const FileError& e) {
    return e.what();
  }
  return {};
}

TEST_F(IoFiles, ReadsARegularFile) {
  std::ofstream(path("a.txt")) << "hello\n";
  EXPECT_EQ(readFile(path("a.txt")), "hello\n");
}

// The ctest TIMEOUT catches a reader that blocks on open (it did: std::ifstream on a FIFO
// waits for a writer forever).
TEST_F(IoFiles, RefusesAFifoWithoutBlocking) {
  ASSERT_EQ(::mkfifo(path("fifo").c_str(), 0600), 0);
  const std::string e = errorOf([&] { readFile(path("fifo")); });
  EXPECT_NE(e.find("fifo: is a FIFO, not a regular file"), std::string::npos) << e;
}

TEST_F(IoFiles, RefusesDevicesAndDirectories) {
  EXPECT_NE(errorOf([] { readFile("/dev/zero"); }).find("/dev/zero: is a character device"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { readFile(dir_.string()); }).find("is a directory"), std::string::npos);
  EXPECT_NE(errorOf([&] { readFile(path("missing")); }).find("No such file"), std::string::npos);
  EXPECT_EQ(p3dx::io::nonRegularKind("/dev/zero"), "a character device");
  EXPECT_EQ(p3dx::io::nonRegularKind(path("missing")), "");
}

TEST_F(IoFiles, BoundsTheSize) {
  std::ofstream(path("big")) << std::string(1001, 'x');
  const std::string e = errorOf([&] { readFile(path("big"), 1000); });
  EXPECT_NE(e.find("big: larger than the limit of 1000 bytes"), std::string::npos) << e;
  EXPECT_EQ(readFile(path("big"), 1001).size(), 1001u);
}

TEST_F(IoFiles, WritesAtomically) {
  writeFileAtomic(path("out.csv"), "old\n");
  writeFileAtomic(path("out.csv"), "new\n");
  EXPECT_EQ(slurp(path("out.csv")), "new\n");
  EXPECT_EQ(entries(), 1u);  // no temporary left
}

TEST_F(IoFiles, AnUncommittedWriterLeavesTheOldFile) {
  writeFileAtomic(path("out.csv"), "good\n");
  {
    AtomicWriter w(path("out.csv"));
    EXPECT_TRUE(w.write("half a fi"));
    EXPECT_TRUE(w.flush());
  }
  EXPECT_EQ(slurp(path("out.csv")), "good\n");
  EXPECT_EQ(entries(), 1u);
}

TEST_F(IoFiles, AFullDeviceIsAnError) {
  const std::string e = errorOf([] { writeFileAtomic("/dev/full", "x"); });
  EXPECT_NE(e.find("/dev/full: write failed: No space left on device"), std::string::npos) << e;
  AtomicWriter w("/dev/full");
  w.write("y");
  EXPECT_FALSE(w.flush());
  EXPECT_FALSE(w.write("z"));
  EXPECT_NE(w.error().find("No space left"), std::string::npos);
}

// A write that fails half way (here the file size limit, as a full disk would) keeps the good
// file and removes the temporary.
TEST_F(IoFiles, AFailedWriteNeverReplacesTheGoodFile) {
  writeFileAtomic(path("out.csv"), "good\n");
  struct sigaction ignore {
  }, old{};
  ignore.sa_handler = SIG_IGN;
  ASSERT_EQ(::sigaction(SIGXFSZ, &ignore, &old), 0);
  rlimit saved{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
  rlimit small = saved;
  small.rlim_cur = 100000;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  const std::string e =
      errorOf([&] { writeFileAtomic(path("out.csv"), std::string(200000, 'x')); });
  ::setrlimit(RLIMIT_FSIZE, &saved);
  ::sigaction(SIGXFSZ, &old, nullptr);
  EXPECT_NE(e.find("out.csv: write failed: File too large"), std::string::npos) << e;
  EXPECT_EQ(slurp(path("out.csv")), "good\n");
  EXPECT_EQ(entries(), 1u);
}

TEST_F(IoFiles, AFifoWithoutReaderIsAnErrorNotAHang) {
  ASSERT_EQ(::mkfifo(path("fifo").c_str(), 0600), 0);
  const std::string e = errorOf([&] { AtomicWriter w(path("fifo")); });
  EXPECT_NE(e.find("fifo: No such device or address"), std::string::npos) << e;
}

TEST_F(IoFiles, ThroughASymlinkTheTargetIsReplaced) {
  writeFileAtomic(path("real.csv"), "old\n");
  fs::create_symlink(path("real.csv"), path("link.csv"));
  writeFileAtomic(path("link.csv"), "new\n");
  EXPECT_TRUE(fs::is_symlink(path("link.csv")));
  EXPECT_EQ(slurp(path("real.csv")), "new\n");
}

TEST_F(IoFiles, WriteAllReportsTheErrno) {
  const int fd = ::open("/dev/full", O_WRONLY);
  ASSERT_GE(fd, 0);
  EXPECT_EQ(p3dx::io::writeAll(fd, "abc", 3), ENOSPC);
  ::close(fd);
}

}  // namespace
