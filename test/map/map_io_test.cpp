#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "support/temp_dir.hpp"

#include "p3dx/map/occupancy_grid.hpp"

namespace p3dx::map {
namespace {

namespace fs = std::filesystem;

class MapIoTest : public test::TempDirTest {
 protected:
  MapIoTest() : TempDirTest("p3dx_map_io_") {}
  // A 4 x 1 P5 image with the given grey values.
  std::string pgm4(const std::string& name, unsigned char a, unsigned char b, unsigned char c,
                   unsigned char d) {
    std::string s = "P5\n# comment\n4 1\n255\n";
    s += static_cast<char>(a);
    s += static_cast<char>(b);
    s += static_cast<char>(c);
    s += static_cast<char>(d);
    return write(name, s);
  }
  std::string yaml(const std::string& name, const std::string& image, const std::string& extra) {
    return write(name, "image: " + image + "\nresolution: 0.1\norigin: [1.0, 2.0, 0.0]\n" + extra);
  }
};

std::string messageOf(const std::string& path) {
  try {
    loadMap(path);
  } catch (const MapError& e) {
    return e.what();
  }
  return "";
}

TEST_F(MapIoTest, TrinarySemanticsFollowNav2) {
  // p = (255 - v) / 255: 0 -> 1.0 occupied; 254 -> 0.004 free; 205 -> 0.196 unknown (not <
  // free_thresh); 100 -> 0.61 unknown (not > 0.65).
  pgm4("m.pgm", 0, 254, 205, 100);
  const auto y = yaml("m.yaml", "m.pgm", "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const OccupancyGrid g = loadMap(y);
  ASSERT_EQ(g.width(), 4);
  EXPECT_EQ(g.at(0, 0), CellState::kOccupied);
  EXPECT_EQ(g.at(1, 0), CellState::kFree);
  EXPECT_EQ(g.at(2, 0), CellState::kUnknown);
  EXPECT_EQ(g.at(3, 0), CellState::kUnknown);
  EXPECT_DOUBLE_EQ(g.resolution(), 0.1);
  EXPECT_DOUBLE_EQ(g.origin().y, 2.0);
}

TEST_F(MapIoTest, NegateFlipsOccupancy) {
  pgm4("m.pgm", 0, 254, 205, 100);
  const auto y = yaml("m.yaml", "m.pgm", "negate: 1\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const OccupancyGrid g = loadMap(y);
  EXPECT_EQ(g.at(0, 0), CellState::kFree);
  EXPECT_EQ(g.at(1, 0), CellState::kOccupied);
  EXPECT_EQ(g.at(2, 0), CellState::kOccupied);  // 205/255 = 0.80 > 0.65
  EXPECT_EQ(g.at(3, 0), CellState::kUnknown);   // 100/255 = 0.39
}

TEST_F(MapIoTest, ThresholdsMoveTheBands) {
  pgm4("m.pgm", 0, 254, 205, 100);
  const auto y = yaml("m.yaml", "m.pgm", "negate: 0\noccupied_thresh: 0.5\nfree_thresh: 0.25\n");
  const OccupancyGrid g = loadMap(y);
  EXPECT_EQ(g.at(2, 0), CellState::kFree);      // 0.196 < 0.25
  EXPECT_EQ(g.at(3, 0), CellState::kOccupied);  // 0.61 > 0.5
}

TEST_F(MapIoTest, AsciiPgmAndBarePgmDefaults) {
  const auto p = write("bare.pgm", "P2\n2 2\n15\n0 15\n15 0\n");
  const OccupancyGrid g = loadMap(p);
  EXPECT_DOUBLE_EQ(g.resolution(), 0.05);
  EXPECT_EQ(g.at(0, 0), CellState::kOccupied);
  EXPECT_EQ(g.at(1, 0), CellState::kFree);
  LoadOptions opt;
  opt.default_resolution = 0.1;
  EXPECT_DOUBLE_EQ(loadMap(p, opt).resolution(), 0.1);
}

TEST_F(MapIoTest, PgmUsesTheYamlBesideIt) {
  const auto p = pgm4("m.pgm", 0, 254, 205, 100);
  yaml("m.yaml", "m.pgm", "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  EXPECT_DOUBLE_EQ(loadMap(p).resolution(), 0.1);
}

TEST_F(MapIoTest, SaveThenLoadRoundTrips) {
  OccupancyGrid g(3, 2, 0.2, {-1.0, 0.5, 0.0});
  g.set(0, 0, CellState::kOccupied);
  g.set(2, 1, CellState::kUnknown);
  const std::string y = (dir_ / "saved.yaml").string();
  saveMap(g, y);
  const OccupancyGrid back = loadMap(y);
  EXPECT_EQ(back.cells(), g.cells());
  EXPECT_DOUBLE_EQ(back.origin().x, -1.0);
}

TEST_F(MapIoTest, BadInputsNameTheProblem) {
  EXPECT_NE(messageOf((dir_ / "missing.yaml").string()).find("no such file"), std::string::npos);
  const auto notimg = write("text.png", "this is not an image");
  EXPECT_NE(messageOf(notimg).find("not a readable image"), std::string::npos);
  const auto trunc = write("trunc.pgm", "P5\n10 10\n255\nabc");
  EXPECT_NE(messageOf(trunc).find("truncated PGM"), std::string::npos);
  const auto huge = write("huge.pgm", "P5\n100000 10\n255\n");
  EXPECT_NE(messageOf(huge).find("exceeds the limit"), std::string::npos);
  const auto badmagic = write("bad.pgm", "P6\n2 2\n255\n");
  EXPECT_NE(messageOf(badmagic).find("not a PGM"), std::string::npos);
}

TEST_F(MapIoTest, AMissingImageNamesTheYamlThatPointsToIt) {
  // Before: "gone.pgm: no such image file", without the YAML whose image key is wrong.
  const auto y =
      yaml("floor.yaml", "gone.pgm", "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const std::string m = messageOf(y);
  EXPECT_EQ(m.rfind(y + ": image 'gone.pgm'", 0), 0u) << m;
  EXPECT_NE(m.find((dir_ / "gone.pgm").string()), std::string::npos) << m;
  EXPECT_NE(m.find("no such image file"), std::string::npos) << m;
}

TEST_F(MapIoTest, YamlErrorsNameTheKey) {
  pgm4("m.pgm", 0, 254, 205, 100);
  const auto no_res = write("a.yaml",
                            "image: m.pgm\norigin: [0,0,0]\nnegate: 0\n"
                            "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  EXPECT_NE(messageOf(no_res).find("missing key 'resolution'"), std::string::npos);
  const auto bad_res = write("b.yaml",
                             "image: m.pgm\nresolution: fine\norigin: [0,0,0]\n"
                             "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  EXPECT_NE(messageOf(bad_res).find("'resolution'"), std::string::npos);
  const auto bad_origin = write("c.yaml",
                                "image: m.pgm\nresolution: 0.05\norigin: [0,0]\n"
                                "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  EXPECT_NE(messageOf(bad_origin).find("origin"), std::string::npos);
  const auto bad_mode = yaml("d.yaml", "m.pgm",
                             "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: fancy\n");
  EXPECT_NE(messageOf(bad_mode).find("mode 'fancy'"), std::string::npos);
  const auto bad_yaml = write("e.yaml", "image: [unclosed\n");
  EXPECT_NE(messageOf(bad_yaml).find("YAML syntax error"), std::string::npos);
  const auto no_img =
      yaml("f.yaml", "nothere.pgm", "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  EXPECT_NE(messageOf(no_img).find("nothere.pgm"), std::string::npos);
}

}  // namespace
}  // namespace p3dx::map
