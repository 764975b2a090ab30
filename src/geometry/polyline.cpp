#include "p3dx/geometry/polyline.hpp"

namespace p3dx::geometry {

double polylineLength(const std::vector<Eigen::Vector2d>& points) {
  double l = 0.0;
  for (std::size_t i = 1; i < points.size(); ++i) l += (points[i] - points[i - 1]).norm();
  return l;
}

}  // namespace p3dx::geometry
