#pragma once
/// @file
/// Pioneer P3-DX facts (ARIA params/p3dx-sh.p; ../shared/reference/arcos-protocol.md §5), SI.

#include <array>

#include "p3dx/geometry/pose2.hpp"

namespace p3dx::robot {

inline constexpr double kRobotRadius = 0.25;   ///< m, bounding radius used for planning
inline constexpr double kRobotWidth = 0.425;   ///< m
inline constexpr double kRobotLength = 0.511;  ///< m
inline constexpr double kFrontOfAxle = 0.210;  ///< m, front edge ahead of the wheel axle
inline constexpr double kRearOfAxle = 0.301;   ///< m, rear edge behind the wheel axle
inline constexpr double kMaxVelocity = 2.2;    ///< m/s, absolute limit of the platform
inline constexpr double kMaxOmega = 500.0 * geometry::kPi / 180.0;  ///< rad/s
inline constexpr double kCyclePeriod = 0.1;                         ///< s, the robot's SIP cycle
inline constexpr double kSonarMaxRange = 5.0;                       ///< m, "no echo"
inline constexpr double kSonarMinRange = 0.1;                       ///< m
inline constexpr double kSonarFiringPeriod = 0.040;                 ///< s between successive sonars
inline constexpr int kNumFrontSonars = 8;

/// m/s^2: the controller's own deceleration (ARCOS TransDecel of p3dx-sh, 300 mm/s^2) and the
/// most a client may set with SETA (TransAccTop of a P3-DX-SH's CONFIGpac, 2000 mm/s^2;
/// docs/arcos.md, "Using the driver").
inline constexpr double kTransDecel = 0.3;
inline constexpr double kTransAccTop = 2.0;

/// Mounting pose of each front sonar in the robot frame (x forward, y left), sonar 0..7,
/// headings +90, +50, +30, +10, -10, -30, -50, -90 degrees.
inline constexpr std::array<geometry::Pose2, kNumFrontSonars> kFrontSonarMounts{{
    {0.069, 0.136, 90.0 * geometry::kPi / 180.0},
    {0.114, 0.119, 50.0 * geometry::kPi / 180.0},
    {0.148, 0.078, 30.0 * geometry::kPi / 180.0},
    {0.166, 0.027, 10.0 * geometry::kPi / 180.0},
    {0.166, -0.027, -10.0 * geometry::kPi / 180.0},
    {0.148, -0.078, -30.0 * geometry::kPi / 180.0},
    {0.114, -0.119, -50.0 * geometry::kPi / 180.0},
    {0.069, -0.136, -90.0 * geometry::kPi / 180.0},
}};

/// Sonar headings in whole degrees, as the original's table 1 uses them.
inline constexpr std::array<int, kNumFrontSonars> kFrontSonarAnglesDeg{90,  50,  30,  10,
                                                                       -10, -30, -50, -90};

}  // namespace p3dx::robot
