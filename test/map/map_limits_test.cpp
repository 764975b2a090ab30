// Hostile map files: refused with a one-line message naming the file, before any large
// allocation and without blocking (docs/robustness.md).

#include <sys/resource.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "support/temp_dir.hpp"

#include "p3dx/map/occupancy_grid.hpp"

namespace p3dx::map {
namespace {

namespace fs = std::filesystem;

class MapLimits : public test::TempDirTest {
 protected:
  MapLimits() : TempDirTest("p3dx_map_limits_") {}
};

std::string messageOf(const std::string& path) {
  try {
    loadMap(path);
  } catch (const MapError& e) {
    return e.what();
  }
  return "";
}

// A 1 KB PGM declaring 20000 x 20000 px was allocated (0.4 GB, 0.83 GB with the raw copy)
// before the short read was noticed. With the address space limited to 256 MB, such an
// allocation fails with bad_alloc, not the MapError asked for.
TEST_F(MapLimits, DeclaredSizeIsCheckedAgainstTheFileBeforeAllocating) {
  const auto p5 = write("huge.pgm", "P5\n20000 20000\n255\n" + std::string(1000, '\xfe'));
  const auto p2 = write("huge_ascii.pgm", "P2\n20000 20000\n255\n" + std::string(1000, '1'));
  rlimit saved{};
  ASSERT_EQ(::getrlimit(RLIMIT_AS, &saved), 0);
  [[maybe_unused]] rlimit small = saved;
  small.rlim_cur = 256u << 20;
  // Skip the limit under AddressSanitizer (it reserves terabytes of address space).
#if !defined(__SANITIZE_ADDRESS__)
  ASSERT_EQ(::setrlimit(RLIMIT_AS, &small), 0);
#endif
  std::string e5, e2;
  EXPECT_NO_THROW(e5 = messageOf(p5));
  EXPECT_NO_THROW(e2 = messageOf(p2));
  ::setrlimit(RLIMIT_AS, &saved);
  EXPECT_NE(e5.find("huge.pgm: truncated PGM: 20000 x 20000 px need 400000000 pixel bytes, "
                    "the file has 1000"),
            std::string::npos)
      << e5;
  EXPECT_NE(e2.find("huge_ascii.pgm: truncated PGM"), std::string::npos) << e2;
}

TEST_F(MapLimits, APngDeclaringMoreThanItsBytesCanHoldIsRefused) {
  // A PNG signature and an IHDR of 20000 x 20000, then nothing.
  std::string png = "\x89PNG\r\n\x1a\n";
  png += std::string("\0\0\0\x0dIHDR", 8);
  png += std::string("\0\0\x4e\x20\0\0\x4e\x20\x08\0\0\0\0", 13);
  const auto p = write("huge.png", png + std::string(100, '\0'));
  const std::string e = messageOf(p);
  EXPECT_NE(e.find("huge.png: PNG of 20000 x 20000 px cannot be held in"), std::string::npos) << e;
}

TEST_F(MapLimits, FifosAndDevicesAreRefusedWithoutBlocking) {
  const std::string fifo = (dir_ / "map.pgm").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_NE(messageOf(fifo).find("map.pgm: is a FIFO"), std::string::npos) << messageOf(fifo);
  const std::string yfifo = (dir_ / "map.yaml").string();
  ASSERT_EQ(::mkfifo(yfifo.c_str(), 0600), 0);
  EXPECT_NE(messageOf(yfifo).find("map.yaml: is a FIFO"), std::string::npos);
  EXPECT_NE(messageOf("/dev/zero").find("/dev/zero: is a character device"), std::string::npos);
  // A YAML whose image is a FIFO.
  const std::string ififo = (dir_ / "img.pgm").string();
  ASSERT_EQ(::mkfifo(ififo.c_str(), 0600), 0);
  const auto y = write("m.yaml",
                       "image: img.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\n"
                       "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  EXPECT_NE(messageOf(y).find("img.pgm: is a FIFO"), std::string::npos) << messageOf(y);
  const auto yz = write("z.yaml",
                        "image: /dev/zero\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\n"
                        "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  EXPECT_NE(messageOf(yz).find("/dev/zero: is a character device"), std::string::npos);
}

TEST_F(MapLimits, DuplicateKeysAndSecondDocumentsAreRefused) {
  write("m.pgm", "P5\n2 1\n255\n\xfe\xfe");
  const auto dup = write("dup.yaml",
                         "image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\n"
                         "occupied_thresh: 0.65\nfree_thresh: 0.196\nresolution: 0.05\n");
  EXPECT_NE(messageOf(dup).find("dup.yaml: duplicate key 'resolution' (line 7)"), std::string::npos)
      << messageOf(dup);
  const auto two = write("two.yaml",
                         "image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\n"
                         "occupied_thresh: 0.65\nfree_thresh: 0.196\n---\nresolution: 0.05\n");
  EXPECT_NE(messageOf(two).find("two.yaml: a second YAML document at line 7"), std::string::npos)
      << messageOf(two);
}

TEST_F(MapLimits, AnOversizedYamlIsRefused) {
  const auto big = write("big.yaml", "image: m.pgm\n#" + std::string(2u << 20, 'x') + "\n");
  EXPECT_NE(messageOf(big).find("big.yaml: larger than the limit of 1048576 bytes"),
            std::string::npos)
      << messageOf(big);
}

}  // namespace
}  // namespace p3dx::map
