#pragma once
/// @file
/// The simulated world: the occupancy grid plus what the map does not show (static boxes and
/// discs from the config, people walking along segments). Answers two geometric questions: the
/// first hit of a ray (sonar), and the clearance of the robot's rectangular footprint
/// (collision detection). Immutable after construction; every query is const, allocation-free
/// and real-time safe.
///
/// Obstacles: occupied cells, and — with `unknown_is_obstacle` (default) — unknown cells; the
/// outside of the map is always an obstacle (rays stop at the map border; a footprint leaving
/// the map is in collision).

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "p3dx/geometry/pose2.hpp"
#include "p3dx/map/occupancy_grid.hpp"

namespace p3dx::sim {

/// A rectangular obstacle (possibly rotated): centre and yaw in the world frame, sizes in m.
struct BoxObstacle {
  geometry::Pose2 pose;  ///< centre (x, y) and yaw, world frame
  double length = 1.0;   ///< m, along the box's own x axis
  double width = 0.5;    ///< m, along the box's own y axis
};

/// A disc obstacle (a bin, a pillar), world frame.
struct DiscObstacle {
  Eigen::Vector2d center{0.0, 0.0};  ///< m
  double radius = 0.25;              ///< m
};

/// A person: a disc walking from `a` to `b` at `speed`, starting after `start_delay`; then
/// back and forth for ever (`back_and_forth`) or standing at `b`. Time is the simulator's
/// (s since power-up). Before the start the person stands at `a`.
struct Person {
  Eigen::Vector2d a{0.0, 0.0};  ///< m, world frame
  Eigen::Vector2d b{1.0, 0.0};  ///< m, world frame
  double radius = 0.25;         ///< m
  double speed = 1.2;           ///< m/s (> 0)
  double start_delay = 0.0;     ///< s
  bool back_and_forth = true;
};

/// Where a person is at time t (pure function).
Eigen::Vector2d personPosition(const Person& person, double t);

/// Footprint of the robot in its own frame (x forward from the wheel axle, y left), m.
struct Footprint {
  double front = 0.210;  ///< front edge ahead of the axle
  double rear = 0.301;   ///< rear edge behind the axle
  double width = 0.425;  ///< full width
};

/// The first thing a ray meets.
struct RayHit {
  bool hit = false;        ///< false: nothing within max_range
  double range = 0.0;      ///< m from the ray origin (max_range when !hit)
  double incidence = 0.0;  ///< rad, between the reversed ray and the surface normal, [0, pi/2]
};

/// The static map, static obstacles and moving people.
class World {
 public:
  /// Builds the world and precomputes the map's distance transform (Felzenszwalb and
  /// Huttenlocher 2012, exact Euclidean). @throws std::invalid_argument for an empty grid, a
  /// non-positive size or radius, or a person with speed <= 0.
  World(map::OccupancyGrid grid, std::vector<BoxObstacle> boxes, std::vector<DiscObstacle> discs,
        std::vector<Person> people, bool unknown_is_obstacle = true);

  /// The map the world was built from.
  const map::OccupancyGrid& grid() const { return grid_; }
  /// Static boxes not in the map.
  const std::vector<BoxObstacle>& boxes() const { return boxes_; }
  /// Static discs not in the map.
  const std::vector<DiscObstacle>& discs() const { return discs_; }
  /// The people (positions at time t: personPosition()).
  const std::vector<Person>& people() const { return people_; }

  /// True when the cell is an obstacle (outside the map counts as one).
  bool cellBlocked(int col, int row) const;

  /// The first obstacle (grid cell, box, disc, person at time t) along the ray from `origin`
  /// with `heading` (rad, world), within max_range (m). The grid is traversed cell by cell
  /// (Amanatides and Woo 1987); the grid surface normal comes from a Sobel gradient of the
  /// obstacle mask around the last free cell, primitives' normals from their geometry. An
  /// origin inside an obstacle gives range 0.
  RayHit castRay(const Eigen::Vector2d& origin, double heading, double max_range, double t) const;

  /// Distance (m) from the footprint at `pose` to the nearest obstacle at time t, capped at
  /// `cap`; <= 0 means contact. Exact within a few cells of the map's obstacles (cells are
  /// squares), within one cell further away; exact for boxes, discs and people.
  double footprintClearance(const geometry::Pose2& pose, const Footprint& footprint, double t,
                            double cap) const;

 private:
  double gridClearance(const Eigen::Vector2d& p_world, double cap) const;
  RayHit castGrid(const Eigen::Vector2d& origin, const Eigen::Vector2d& dir,
                  double max_range) const;

  map::OccupancyGrid grid_;
  std::vector<BoxObstacle> boxes_;
  std::vector<DiscObstacle> discs_;
  std::vector<Person> people_;
  bool unknown_is_obstacle_;
  std::vector<std::uint8_t> blocked_;  // padded by one border cell, row-major, 1 = obstacle
  std::vector<int> feature_;           // padded row-major index of each padded cell's nearest
                                       // obstacle cell (-1: none)
  double cos_yaw_ = 1.0;               // map origin yaw
  double sin_yaw_ = 0.0;
};

}  // namespace p3dx::sim
