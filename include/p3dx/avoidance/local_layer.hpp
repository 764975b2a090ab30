#pragma once
/// @file
/// The local obstacle layer: a rolling grid around the robot (world frame, at the localization
/// pose) holding what the sonars see and the map does not explain — people, a box, a bench.
/// After the obstacle and range-sensor layers of Nav2's costmap, with the sonar cone model:
///
/// - a return at range r marks the cells of the cone's central part (`clear_half_angle`) at r,
///   unless some point of the whole arc lies within `map_tolerance` of a map obstacle (the map
///   explains the echo). The echo comes from the nearest surface anywhere in the cone: a
///   surface seen obliquely echoes from the cone's edge nearest to square-on, and marking the
///   whole arc put a bench's edge up to r tan(half_angle) (0.25 m) into the way past it, which
///   shut that way for the detours. Readings from other bearings as the robot drives by fill
///   in the rest;
/// - the cone's central part short of r is free space seen: it clears what was marked there;
///   a reading without echo clears up to `clear_range`;
/// - a cell not hit again within `fade_time` is forgotten (what moves fades within seconds),
///   unless it has been hit over at least `static_time` (what stays, stays while not seen free).
///
/// Allocation-free after construction; a reading costs a few tens of microseconds.

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "p3dx/geometry/pose2.hpp"
#include "p3dx/map/config_space.hpp"

namespace p3dx::avoidance {

/// Parameters of the layer.
struct LocalLayerParams {
  double size = 10.0;                                ///< m, side of the square around the robot
  double resolution = 0.1;                           ///< m per cell
  double fade_time = 2.0;                            ///< s: unseen this long, a cell is forgotten
  double static_time = 2.0;                          ///< s of hits making a cell static
  double clear_range = 2.5;                          ///< m a no-echo reading clears
  double half_angle = 12.5 * geometry::kPi / 180.0;  ///< rad, half-width of a sonar cone
  double clear_half_angle = 6.0 * geometry::kPi / 180.0;  ///< rad, part that clears and marks
  double map_tolerance = 0.2;  ///< m: an echo this close to the map is the map
  double max_range = 4.0;      ///< m: farther echoes are not marked
  double blind_range = 0.2;    ///< m: a sonar sees nothing this close, so it clears nothing there
};

/// The rolling grid.
class LocalLayer {
 public:
  /// @param map the static map whose obstacles explain echoes (null: nothing is explained);
  /// must outlive the layer. @throws std::invalid_argument for non-positive sizes.
  LocalLayer(const LocalLayerParams& params, const map::ConfigSpace* map);

  /// Moves the grid so that `center` (world, m) is near its middle; cells that stay inside
  /// keep their contents.
  void recenter(const Eigen::Vector2d& center);
  /// One sonar reading: the sensor's world pose, its range (m; >= no_echo_range: no echo) and
  /// when it was taken (s).
  void addReading(const geometry::Pose2& sensor, double range_m, double no_echo_range,
                  double stamp_s);
  /// Marks the cell holding `p` (world) as static at stamp_s: something touched there (a bump).
  void markStatic(const Eigen::Vector2d& p, double stamp_s);
  /// True when the cell holding `p` is marked at time now_s.
  bool occupied(const Eigen::Vector2d& p, double now_s) const;
  /// True when the cell holding `p` is marked at now_s and its hits do not yet span
  /// static_time: something seen only briefly there (what moves, or what was just seen).
  bool fresh(const Eigen::Vector2d& p, double now_s) const;
  /// Centres of the cells marked at now_s, appended to `out` (cleared first).
  void occupiedCells(double now_s, std::vector<Eigen::Vector2d>& out) const;
  /// Centres of the cells marked at now_s within `radius` m of `center` (world), written to
  /// `out` (at most `capacity` of them; the nearest are not preferred): their number.
  /// Allocation-free.
  std::size_t cellsNear(const Eigen::Vector2d& center, double radius, double now_s,
                        Eigen::Vector2d* out, std::size_t capacity) const;
  /// Forgets everything.
  void clear();

  const LocalLayerParams& params() const { return params_; }
  /// World coordinates of the grid's lower-left corner.
  const Eigen::Vector2d& origin() const { return origin_; }

 private:
  struct Cell {
    float first_hit = -1.0f;  // s relative to epoch_; < 0: empty
    float last_hit = -1.0f;
  };
  bool cellOf(const Eigen::Vector2d& p, int& col, int& row) const;
  bool marked(const Cell& c, double now_s) const;
  bool explained(const Eigen::Vector2d& p) const;

  LocalLayerParams params_;
  const map::ConfigSpace* map_;
  int n_ = 0;  // cells per side
  Eigen::Vector2d origin_{0.0, 0.0};
  double epoch_ = 0.0;
  bool have_epoch_ = false;
  std::vector<Cell> cells_;
  std::vector<Cell> scratch_;
};

}  // namespace p3dx::avoidance
