#pragma once
/// @file
/// Configuration of the simulator: one plain struct with defaults, validated once.

#include <cstdint>
#include <vector>

#include "p3dx/geometry/pose2.hpp"
#include "p3dx/sim/kinematics.hpp"
#include "p3dx/sim/odometry_model.hpp"
#include "p3dx/sim/sonar_model.hpp"
#include "p3dx/sim/world.hpp"

namespace p3dx::sim {

/// The kidnapped robot (a test of global relocalization): at `at_s` after power-up the robot is
/// lifted and put down at `to` (world), at rest. The wheels do not turn: the odometry does not
/// see it, only the sonars do. `at_s` < 0: never.
struct Kidnap {
  double at_s = -1.0;  ///< s after power-up
  geometry::Pose2 to;  ///< world pose it is put down at; its footprint must be clear
};

/// Everything the simulated robot and its world are made of. SI units.
struct SimParams {
  std::uint64_t seed = 1;  ///< seeds every random source (odometry noise, sonar noise)
  /// Odometry error model; set it from a profile with odometryErrorPreset(kind) and adjust
  /// single fields if wanted. Default: the `nominal` profile.
  OdometryErrorParams odometry = odometryErrorPreset(OdometryErrorKind::kNominal);
  SonarParams sonar;                             ///< sonar model and firing period
  VelocityLimits limits;                         ///< speed and acceleration limits of the robot
  double wheelbase = kP3dxWheelbase;             ///< m, true wheelbase
  Footprint footprint;                           ///< the P3-DX rectangle by default
  geometry::Pose2 initial_pose;                  ///< TRUE pose in the world at power-up (m, m, rad)
  std::vector<BoxObstacle> boxes;                ///< static boxes not in the map (a bench, a box)
  std::vector<DiscObstacle> discs;               ///< static discs not in the map
  std::vector<Person> people;                    ///< people walking along segments
  bool unknown_is_obstacle = true;               ///< unknown map cells stop rays and collide
  Kidnap kidnap;                                 ///< none by default
  double step = 0.01;                            ///< s, internal physics step (<= 0.01)
  double odometry_period = robot::kCyclePeriod;  ///< s between odometry samples (robot cycle)
  double clearance_cap = 2.0;  ///< m; clearances beyond this are reported as the cap
};

/// Checks a SimParams. @throws std::invalid_argument naming the field and the bad value
/// (e.g. "sim.step must be in (0, 0.01] s, got 0.02"). The periods must be whole multiples of
/// the step.
void validate(const SimParams& params);

}  // namespace p3dx::sim
