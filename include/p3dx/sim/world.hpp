#pragma once
/// @file
/// The simulated world: the occupancy grid plus what the map does not show (static boxes and
/// discs from the config, people walking along segments). Answers two geometric questions: the
/// first hit of a ray (sonar), and the clearance of the robot's rectangular footprint
/// (collision detection). The map and the static obstacles are fixed at construction; the only
/// state is where the people are, moved by advancePeople() (people react to the robot and are
/// stopped by it, so their positions are not a function of time alone). Every query is const,
/// allocation-free and real-time safe.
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

/// How a person reacts to the robot.
enum class PersonBehavior {
  kYielding,  ///< slows down and stops when the robot is about 1 m ahead; goes on when clear
  kBlind,     ///< walks its line whatever happens (only the robot's body stops it)
};

/// A person: a disc walking from `a` to `b` at `speed`, starting after `start_delay`; then
/// back and forth for ever (`back_and_forth`) or standing at `b`. Time is the simulator's
/// (s since power-up). Before the start the person stands at `a`. With `speed` 0 (or a == b)
/// the person stands at `a`. A person who stands (arrived, or never walking) leaves the world
/// `duration` s after starting to stand (at start_delay for one who never walks); a negative
/// duration: stays for ever.
struct Person {
  Eigen::Vector2d a{0.0, 0.0};  ///< m, world frame
  Eigen::Vector2d b{1.0, 0.0};  ///< m, world frame
  double radius = 0.25;         ///< m
  double speed = 1.2;           ///< m/s (>= 0; 0: standing)
  double start_delay = 0.0;     ///< s
  bool back_and_forth = true;
  PersonBehavior behavior = PersonBehavior::kYielding;
  double duration = -1.0;  ///< s standing before leaving; < 0: never leaves
};

/// Where a person is after walking `walked` metres along its line (pure function).
Eigen::Vector2d personPathPoint(const Person& person, double walked);

/// Where a person is at time t when nothing holds it up (the blind script; pure function).
Eigen::Vector2d personPosition(const Person& person, double t);

/// Where a person is now in the world.
struct PersonState {
  Eigen::Vector2d position{0.0, 0.0};  ///< m, world frame
  double walked = 0.0;                 ///< m walked along the line so far
  double standing_since = -1.0;        ///< s; time it started to stand (< 0: not yet)
  bool present = true;                 ///< false once it has left
};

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
  /// non-positive size or radius, or a person with speed < 0. People start where
  /// personPosition(person, 0) puts them.
  World(map::OccupancyGrid grid, std::vector<BoxObstacle> boxes, std::vector<DiscObstacle> discs,
        std::vector<Person> people, bool unknown_is_obstacle = true);

  /// The map the world was built from.
  const map::OccupancyGrid& grid() const { return grid_; }
  /// Static boxes not in the map.
  const std::vector<BoxObstacle>& boxes() const { return boxes_; }
  /// Static discs not in the map.
  const std::vector<DiscObstacle>& discs() const { return discs_; }
  /// The people as configured.
  const std::vector<Person>& people() const { return people_; }
  /// Where the people are now (same order as people()).
  const std::vector<PersonState>& peopleState() const { return crowd_; }

  /// Moves the people from time t - dt to t (s) with the robot's footprint at `robot`: each
  /// walks its line at its speed, a yielding one slows down and stops for the robot ahead, and
  /// none walks into the robot's body (a step is cut `skin` m short of it). Real-time safe.
  void advancePeople(double t, double dt, const geometry::Pose2& robot, const Footprint& footprint,
                     double skin);

  /// True when the cell is an obstacle (outside the map counts as one).
  bool cellBlocked(int col, int row) const;

  /// The first obstacle (grid cell, box, disc, person present now) along the ray from `origin`
  /// with `heading` (rad, world), within max_range (m). The grid is traversed cell by cell
  /// (Amanatides and Woo 1987); the grid surface normal comes from a Sobel gradient of the
  /// obstacle mask around the last free cell, primitives' normals from their geometry. An
  /// origin inside an obstacle gives range 0.
  RayHit castRay(const Eigen::Vector2d& origin, double heading, double max_range) const;

  /// Distance (m) from the footprint at `pose` to the nearest obstacle (people where they are
  /// now), capped at
  /// `cap`; <= 0 means contact. Exact within a few cells of the map's obstacles (cells are
  /// squares), within one cell further away; exact for boxes, discs and people.
  double footprintClearance(const geometry::Pose2& pose, const Footprint& footprint,
                            double cap) const;

 private:
  double gridClearance(const Eigen::Vector2d& p_world, double cap) const;
  RayHit castGrid(const Eigen::Vector2d& origin, const Eigen::Vector2d& dir,
                  double max_range) const;

  map::OccupancyGrid grid_;
  std::vector<BoxObstacle> boxes_;
  std::vector<DiscObstacle> discs_;
  std::vector<Person> people_;
  std::vector<PersonState> crowd_;
  bool unknown_is_obstacle_;
  std::vector<std::uint8_t> blocked_;  // padded by one border cell, row-major, 1 = obstacle
  std::vector<std::int32_t> feature_;  // padded row-major index of each padded cell's nearest
                                       // obstacle cell (-1: none)
  double cos_yaw_ = 1.0;               // map origin yaw
  double sin_yaw_ = 0.0;
};

}  // namespace p3dx::sim
