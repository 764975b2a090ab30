#include <cstddef>

#include "p3dx/planning/path_planner.hpp"

namespace p3dx::planning {

std::vector<Eigen::Vector2d> shortenPath(const map::ConfigSpace& cspace,
                                         const std::vector<Eigen::Vector2d>& path) {
  if (path.size() <= 2) return path;
  std::vector<Eigen::Vector2d> out;
  out.push_back(path.front());
  const std::size_t last = path.size() - 1;
  std::size_t i = 0;
  while (i < last) {
    // Farthest visible point; the next point is kept even if its segment is not free (the
    // input's own segment), so the output never does worse than the input.
    std::size_t j = last;
    while (j > i + 1 && !cspace.segmentFree(path[i], path[j])) --j;
    out.push_back(path[j]);
    i = j;
  }
  return out;
}

}  // namespace p3dx::planning
