#pragma once
/// @file
/// Exact Euclidean feature transform of a grid (Felzenszwalb and Huttenlocher, "Distance
/// Transforms of Sampled Functions", Theory of Computing 8, 2012): for every cell, the nearest
/// site cell. One pass down and up the columns, then the lower envelope of parabolas along each
/// row; linear in the cells, one 32-bit index a cell and nothing else of the grid's size.

#include <cstdint>

namespace p3dx::map {

/// For a width x height row-major grid whose site cells are those with `site[i] != 0`, writes to
/// `nearest[i]` the row-major index of a site cell nearest to cell i (Euclidean distance between
/// cell centres), -1 when the grid has no site. Of equally near sites, the one with the smaller
/// row in its column, then the one with the smaller column. `nearest` holds width * height
/// values; the squared distance in cells is (c - c')^2 + (r - r')^2 of the two cells.
void nearestSites(const std::uint8_t* site, int width, int height, std::int32_t* nearest);

/// The same transform's squared distances (cells^2) from each cell's centre to the nearest
/// site's, -1 when the grid has no site.
void siteDistances2(const std::uint8_t* site, int width, int height, std::int32_t* dist2);

}  // namespace p3dx::map
