#pragma once
/// @file
/// Polylines: a path as its vertices, metres.

#include <vector>

#include <Eigen/Core>

namespace p3dx::geometry {

/// Sum of the segment lengths, metres (0 for fewer than two points).
double polylineLength(const std::vector<Eigen::Vector2d>& points);

}  // namespace p3dx::geometry
