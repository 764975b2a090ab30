#pragma once
// Test support: small synthetic maps, a sonar ray caster (cone of rays, specular misses, noise,
// sequential firing) and a drifting odometry, independent of the simulator module.

#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "p3dx/geometry/pose2.hpp"
#include "p3dx/localization/localizer.hpp"
#include "p3dx/map/occupancy_grid.hpp"
#include "p3dx/robot/p3dx_params.hpp"
#include "support/grids.hpp"

namespace p3dx::localization::testing {

using geometry::Pose2;
using map::CellState;
using map::OccupancyGrid;

/// Marks the free rectangle [x0, x1] x [y0, y1] (world, origin 0) and keeps the rest.
inline void carve(OccupancyGrid& g, double x0, double y0, double x1, double y1) {
  test_support::fillRect(g, x0, y0, x1, y1, CellState::kFree);
}

/// Occupied walls: every non-free cell next to a free one becomes occupied; the rest unknown.
inline void wallUp(OccupancyGrid& g) {
  OccupancyGrid out = g;
  for (int r = 0; r < g.height(); ++r) {
    for (int c = 0; c < g.width(); ++c) {
      if (g.at(c, r) == CellState::kFree) continue;
      bool near_free = false;
      for (int dr = -1; dr <= 1; ++dr)
        for (int dc = -1; dc <= 1; ++dc)
          near_free =
              near_free || (g.inBounds(c + dc, r + dr) && g.at(c + dc, r + dr) == CellState::kFree);
      out.set(c, r, near_free ? CellState::kOccupied : CellState::kUnknown);
    }
  }
  g = out;
}

/// A straight corridor along x: free [1, 1 + length] x [1, 1 + width], with door recesses
/// (0.9 m wide, 0.3 m deep) at the given x positions on the left wall.
inline OccupancyGrid corridor(double length, double width, const std::vector<double>& doors = {}) {
  OccupancyGrid g(static_cast<int>((length + 2.0) / 0.05), static_cast<int>((width + 2.0) / 0.05),
                  0.05, Pose2{0.0, 0.0, 0.0}, CellState::kUnknown);
  carve(g, 1.0, 1.0, 1.0 + length, 1.0 + width);
  for (const double d : doors) carve(g, d, 1.0 + width, d + 0.9, 1.3 + width);
  wallUp(g);
  return g;
}

/// An L-shaped corridor: along x from (1, 1) for `a` m, then up along y for `b` m.
inline OccupancyGrid lCorridor(double a, double b, double width) {
  OccupancyGrid g(static_cast<int>((a + width + 2.0) / 0.05),
                  static_cast<int>((b + width + 2.0) / 0.05), 0.05, Pose2{0.0, 0.0, 0.0},
                  CellState::kUnknown);
  carve(g, 1.0, 1.0, 1.0 + a + width, 1.0 + width);
  carve(g, 1.0 + a, 1.0, 1.0 + a + width, 1.0 + b + width);
  wallUp(g);
  return g;
}

/// Sonar ray casting with a cone of rays, a specular-miss incidence threshold and noise.
struct SonarCaster {
  double half_angle = 12.5 * geometry::kPi / 180.0;
  int rays = 7;
  double specular_deg = 60.0;  // incidence beyond this: the ray returns no echo
  double noise_std = 0.01;
  double max_range = robot::kSonarMaxRange;

  // Range along one ray (m) or max_range; sets the incidence angle to the wall normal.
  double castRay(const OccupancyGrid& g, double x, double y, double heading) const {
    const double step = g.resolution() * 0.25;
    int pc = -1, pr = -1;
    g.worldToCell({x, y}, pc, pr);
    const double cx = std::cos(heading), cy = std::sin(heading);
    for (double t = step; t < max_range; t += step) {
      int c = 0, r = 0;
      if (!g.worldToCell({x + t * cx, y + t * cy}, c, r)) return max_range;
      if (c == pc && r == pr) continue;
      if (g.at(c, r) == CellState::kOccupied) {
        // Normal of the face crossed (axis-aligned maps).
        const bool crossed_x = c != pc;
        const bool crossed_y = r != pr;
        double inc = 0.0;
        if (crossed_x && !crossed_y)
          inc = std::acos(std::abs(cx));
        else if (crossed_y && !crossed_x)
          inc = std::acos(std::abs(cy));
        else
          inc = std::acos(std::max(std::abs(cx), std::abs(cy)));
        if (inc * 180.0 / geometry::kPi > specular_deg) return max_range;
        return t;
      }
      pc = c;
      pr = r;
    }
    return max_range;
  }

  double read(const OccupancyGrid& g, const Pose2& robot_world, int sonar,
              std::mt19937_64& rng) const {
    const Pose2 s = geometry::compose(robot_world, robot::kFrontSonarMounts[sonar]);
    double best = max_range;
    for (int k = 0; k < rays; ++k) {
      const double a = -half_angle + 2.0 * half_angle * k / (rays - 1);
      best = std::min(best, castRay(g, s.x, s.y, s.theta + a));
    }
    if (best >= max_range) return max_range;
    std::normal_distribution<double> n(0.0, noise_std);
    return std::clamp(best + n(rng), robot::kSonarMinRange, max_range);
  }
};

/// Systematic odometry error: distance scale, rotation scale, heading drift per metre.
struct OdometryError {
  double scale = 1.0;
  double rot_scale = 1.0;
  double drift_per_m = 0.0;  // rad/m
  double noise_trans = 0.0;  // m/sqrt(m)
  double noise_rot = 0.0;    // rad/sqrt(m)
};

/// Drives the truth along waypoints (pure pursuit on the truth), integrates a drifting odometry,
/// fires the sonars one every 40 ms, and feeds a localizer every 100 ms.
class Drive {
 public:
  Drive(const OccupancyGrid& g, Pose2 start, OdometryError err, std::uint64_t seed)
      : g_(g), truth_(start), err_(err), rng_(seed) {
    for (auto& s : sonar_) s = robot::SonarReading{};
  }

  /// Extra short readings (people) with this probability per firing.
  double clutter_probability = 0.0;
  SonarCaster caster;
  double v = 0.5;

  /// Drives to `goal` (world); calls feed(odom, sonar, t) every 100 ms and on_cycle(truth)
  /// after each feed. Returns when within 0.1 m.
  template <typename Feed, typename OnCycle>
  void driveTo(double gx, double gy, Feed&& feed, OnCycle&& on_cycle) {
    for (int guard = 0; guard < 100000; ++guard) {
      if (std::hypot(gx - truth_.x, gy - truth_.y) < 0.1) return;
      const double bearing = std::atan2(gy - truth_.y, gx - truth_.x);
      const double e = geometry::wrapAngle(bearing - truth_.theta);
      const double omega = std::clamp(2.5 * e, -1.5, 1.5);
      const double vel = std::abs(e) > 0.6 ? 0.05 : v;
      for (int k = 0; k < 10; ++k) step(vel, omega, 0.01);
      feed(odom_, sonar_, t_);
      on_cycle(truth_);
    }
  }

  /// Turns on the spot by `angle` rad (sign: direction) at `omega` rad/s, feeding as driveTo.
  template <typename Feed>
  void turn(double angle, double omega, Feed&& feed) {
    const double rate = angle < 0.0 ? -std::abs(omega) : std::abs(omega);
    const int cycles = static_cast<int>(std::ceil(std::abs(angle / omega) / 0.1));
    for (int cycle = 0; cycle < cycles; ++cycle) {
      for (int k = 0; k < 10; ++k) step(0.0, rate, 0.01);
      feed(odom_, sonar_, t_);
    }
  }

  /// The robot carried (kidnapped): the truth moves, the odometry does not see it.
  void carry(const Pose2& to) { truth_ = to; }

  const Pose2& truth() const { return truth_; }
  const Pose2& odom() const { return odom_; }
  double time() const { return t_; }
  double travelled() const { return travelled_; }

 private:
  void step(double vel, double omega, double dt) {
    const double ds = vel * dt;
    const double dth = omega * dt;
    truth_.x += ds * std::cos(truth_.theta + 0.5 * dth);
    truth_.y += ds * std::sin(truth_.theta + 0.5 * dth);
    truth_.theta = geometry::wrapAngle(truth_.theta + dth);
    std::normal_distribution<double> n(0.0, 1.0);
    const double ods = ds * err_.scale + err_.noise_trans * std::sqrt(ds) * n(rng_);
    const double odth =
        dth * err_.rot_scale + err_.drift_per_m * ds + err_.noise_rot * std::sqrt(ds) * n(rng_);
    odom_.x += ods * std::cos(odom_.theta + 0.5 * odth);
    odom_.y += ods * std::sin(odom_.theta + 0.5 * odth);
    odom_.theta = geometry::wrapAngle(odom_.theta + odth);
    travelled_ += ds;
    t_ += dt;
    if (t_ >= next_fire_) {
      next_fire_ += robot::kSonarFiringPeriod;
      double r = caster.read(g_, truth_, next_sonar_, rng_);
      std::uniform_real_distribution<double> u(0.0, 1.0);
      if (u(rng_) < clutter_probability) r = 0.3 + 1.2 * u(rng_);
      sonar_[next_sonar_] = {r, t_};
      next_sonar_ = (next_sonar_ + 1) % robot::kNumFrontSonars;
    }
  }

  const OccupancyGrid& g_;
  Pose2 truth_;
  Pose2 odom_;
  OdometryError err_;
  std::mt19937_64 rng_;
  SonarArray sonar_{};
  double t_ = 0.0;
  double next_fire_ = 0.0;
  int next_sonar_ = 0;
  double travelled_ = 0.0;
};

}  // namespace p3dx::localization::testing
