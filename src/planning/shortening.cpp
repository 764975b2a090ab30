#include "p3dx/planning/shortening.hpp"

#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>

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

std::vector<Eigen::Vector2d> densifyPath(const std::vector<Eigen::Vector2d>& path,
                                         double max_spacing) {
  if (!(max_spacing > 0.0)) {
    throw std::invalid_argument("densifyPath: max_spacing must be > 0, got " +
                                std::to_string(max_spacing));
  }
  if (path.empty()) return path;
  std::vector<Eigen::Vector2d> out{path.front()};
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Eigen::Vector2d& a = path[i - 1];
    const Eigen::Vector2d& b = path[i];
    const int n = static_cast<int>(std::ceil((b - a).norm() / max_spacing));
    for (int k = 1; k < n; ++k) out.push_back(a + (b - a) * (static_cast<double>(k) / n));
    out.push_back(b);
  }
  return out;
}

std::vector<Eigen::Vector2d> shortenPathDense(const map::ConfigSpace& cspace,
                                              const std::vector<Eigen::Vector2d>& path,
                                              double max_spacing) {
  return shortenPath(cspace, densifyPath(path, max_spacing));
}

}  // namespace p3dx::planning
