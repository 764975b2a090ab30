// planning_make_floor KIND WIDTH_PX HEIGHT_PX STEM: writes a generated floor (office, wings or
// hall; bench/planning/office_map.hpp) as STEM.yaml + STEM.pgm at 0.05 m/px and its corner to
// corner mission as STEM_mission.txt, for the whole-process benchmarks of p3plan.

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "office_map.hpp"

int main(int argc, char** argv) {
  using namespace p3dx::planning::bench;
  if (argc != 5) {
    std::fprintf(stderr, "usage: planning_make_floor office|wings|hall WIDTH_PX HEIGHT_PX STEM\n");
    return 2;
  }
  const std::string kind = argv[1];
  const int w = std::atoi(argv[2]);
  const int h = std::atoi(argv[3]);
  const std::string stem = argv[4];
  if (w < 200 || h < 200 || w > 20000 || h > 20000) {
    std::fprintf(stderr, "planning_make_floor: sizes must be 200..20000 px\n");
    return 2;
  }
  OfficeMap m;
  if (kind == "office") {
    m = makeOfficeMap(w, h, 0.05, 1);
  } else if (kind == "wings") {
    m = makeWingsMap(w, h);
  } else if (kind == "hall") {
    m = makeHallMap(w, h);
  } else {
    std::fprintf(stderr, "planning_make_floor: unknown kind '%s'\n", kind.c_str());
    return 2;
  }
  try {
    p3dx::map::saveMap(m.grid, stem + ".yaml");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "planning_make_floor: %s\n", e.what());
    return 1;
  }
  std::ofstream out(stem + "_mission.txt");
  out << "# " << kind << " floor " << w << " x " << h << " px, corner to corner\n";
  for (const Eigen::Vector2d& p : m.mission) out << p.x() << ' ' << p.y() << '\n';
  return out ? 0 : 1;
}
