#include "p3dx/sim/sim_robot.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "p3dx/sim/kinematics.hpp"
#include "p3dx/sim/sonar_model.hpp"

namespace p3dx::sim {

namespace {

// SplitMix64 (Steele, Lea, Flood 2014): independent seeds for the random sources.
std::uint64_t splitmix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

std::string bad(const std::string& key, const std::string& want, double got) {
  std::ostringstream os;
  os << "sim." << key << " must be " << want << ", got " << got;
  return os.str();
}

int wholeMultiple(double period, double step, const std::string& key) {
  const double n = period / step;
  const long rounded = std::lround(n);
  if (rounded < 1 || std::abs(n - rounded) > 1e-6) {
    throw std::invalid_argument(
        bad(key, "a whole multiple of sim.step (" + std::to_string(step) + " s)", period));
  }
  return static_cast<int>(rounded);
}

}  // namespace

void validate(const SimParams& p) {
  auto require = [](bool ok, const std::string& key, const std::string& want, double got) {
    if (!ok) throw std::invalid_argument(bad(key, want, got));
  };
  require(p.step > 0.0 && p.step <= 0.01 + 1e-12, "step", "in (0, 0.01] s", p.step);
  require(p.wheelbase > 0.0, "wheelbase", "> 0 m", p.wheelbase);
  require(p.footprint.front + p.footprint.rear > 0.0, "footprint", "of positive length",
          p.footprint.front + p.footprint.rear);
  require(p.footprint.width > 0.0, "footprint.width", "> 0 m", p.footprint.width);
  require(p.clearance_cap > 0.0, "clearance_cap", "> 0 m", p.clearance_cap);
  require(p.limits.max_v >= 0.0, "limits.max_v", ">= 0 m/s", p.limits.max_v);
  require(p.limits.max_omega >= 0.0, "limits.max_omega", ">= 0 rad/s", p.limits.max_omega);
  require(p.limits.accel > 0.0, "limits.accel", "> 0 m/s^2", p.limits.accel);
  require(p.limits.decel > 0.0, "limits.decel", "> 0 m/s^2", p.limits.decel);
  require(p.limits.rot_accel > 0.0, "limits.rot_accel", "> 0 rad/s^2", p.limits.rot_accel);
  require(p.limits.rot_decel > 0.0, "limits.rot_decel", "> 0 rad/s^2", p.limits.rot_decel);
  require(p.sonar.rays >= 1, "sonar.rays", ">= 1", p.sonar.rays);
  require(p.sonar.half_angle >= 0.0 && p.sonar.half_angle < geometry::kPi / 2.0, "sonar.half_angle",
          "in [0, pi/2) rad", p.sonar.half_angle);
  require(p.sonar.min_range >= 0.0 && p.sonar.min_range < p.sonar.max_range, "sonar.min_range",
          "in [0, sonar.max_range) m", p.sonar.min_range);
  require(p.sonar.noise_sigma >= 0.0, "sonar.noise_sigma", ">= 0 m", p.sonar.noise_sigma);
  require(p.sonar.noise_relative >= 0.0, "sonar.noise_relative", ">= 0", p.sonar.noise_relative);
  require(p.sonar.max_incidence >= 0.0, "sonar.max_incidence", ">= 0 rad", p.sonar.max_incidence);
  require(p.sonar.dropout >= 0.0 && p.sonar.dropout <= 1.0, "sonar.dropout", "in [0, 1]",
          p.sonar.dropout);
  const std::string sequence = robot::sonarSequenceError(p.sonar.sequence);
  if (!sequence.empty()) {
    throw std::invalid_argument("sim.sonar.sequence " +
                                robot::formatSonarSequence(p.sonar.sequence) + " " + sequence);
  }
  require(p.odometry.wheel_noise >= 0.0, "odometry.wheel_noise", ">= 0", p.odometry.wheel_noise);
  require(p.odometry.wheelbase_error > -1.0, "odometry.wheelbase_error", "> -1",
          p.odometry.wheelbase_error);
  require(p.odometry.turn_slip >= 0.0, "odometry.turn_slip", ">= 0", p.odometry.turn_slip);
  wholeMultiple(p.odometry_period, p.step, "odometry_period");
  wholeMultiple(p.sonar.period, p.step, "sonar.period");
  const geometry::Pose2& k = p.kidnap.to;
  require(std::isfinite(k.x) && std::isfinite(k.y) && std::isfinite(k.theta), "kidnap.to",
          "a finite pose", std::isfinite(k.x) && std::isfinite(k.y) ? k.theta : k.x);
}

SimRobot::SimRobot(World world, const SimParams& params, double start_time)
    : world_(std::move(world)),
      params_((validate(params), params)),
      start_time_(start_time),
      odom_every_(wholeMultiple(params.odometry_period, params.step, "odometry_period")),
      sonar_every_(wholeMultiple(params.sonar.period, params.step, "sonar.period")),
      sonar_rng_(splitmix(params.seed ^ 0x50AA5EEDULL)),
      odometer_(params.wheelbase, params.odometry, splitmix(params.seed)),
      true_pose_(params.initial_pose),
      min_clearance_(params.clearance_cap) {
  odom_sample_.stamp_s = start_time_;
  fireSonar();
  const double c = world_.footprintClearance(true_pose_, params_.footprint, params_.clearance_cap);
  min_clearance_ = std::max(0.0, c);
  clearance_ = c;
  in_contact_ = c <= kContactDistance;
  collisions_ = in_contact_ ? 1 : 0;
  if (params_.kidnap.at_s >= 0.0 &&
      !(world_.footprintClearance(params_.kidnap.to, params_.footprint, params_.clearance_cap) >
        kContactDistance)) {
    throw std::invalid_argument("kidnap.to (" + std::to_string(params_.kidnap.to.x) + ", " +
                                std::to_string(params_.kidnap.to.y) +
                                "): the robot's footprint there is not clear");
  }
}

double SimRobot::clearance(const geometry::Pose2& pose, double cap) const {
  return world_.footprintClearance(pose, params_.footprint, cap);
}

void SimRobot::setCommand(const robot::VelocityCommand& command) {
  command_.v = std::isfinite(command.v) ? command.v : 0.0;
  command_.omega = std::isfinite(command.omega) ? command.omega : 0.0;
  command_.decel = std::isfinite(command.decel) ? command.decel : 0.0;
}

void SimRobot::emergencyStop() {
  command_ = {};
  velocity_ = {};
}

geometry::Pose2 SimRobot::odometryInWorld() const {
  return geometry::compose(params_.initial_pose, odom_sample_.pose);
}

void SimRobot::advanceTo(double t) {
  const double dt = params_.step;
  while (start_time_ + (steps_ + 1) * dt <= t + 1e-9) step();
}

void SimRobot::step() {
  const double dt = params_.step;
  ++steps_;
  const double sim_t = steps_ * dt;  // world time: s since power-up
  if (!kidnapped_ && params_.kidnap.at_s >= 0.0 && sim_t >= params_.kidnap.at_s) {
    kidnapped_ = true;  // carried away: put down at rest, the encoders saw nothing
    true_pose_ = params_.kidnap.to;
    velocity_ = {};
  }
  world_.advancePeople(sim_t, dt, true_pose_, params_.footprint, kContactSkin);

  // Clearances are exact below the cap; a cap just above the smallest clearance so far (and the
  // contact distance) keeps the query cheap.
  const double cap = std::max(min_clearance_, 2.0 * kContactDistance);
  const double c_now = clearance(true_pose_, cap);  // people have moved
  velocity_ = limitVelocity(velocity_, command_, params_.limits, dt);
  const geometry::Pose2 full = integrateTwist(true_pose_, velocity_.v, velocity_.omega, dt);
  double c_full = clearance(full, cap);
  // A motion is free when it keeps the skin, or does not bring the robot closer (sliding along
  // or leaving what it touches).
  auto allowed = [&](double c) { return c > 0.0 && (c >= kContactSkin || c >= c_now - 1e-9); };
  geometry::Pose2 next = full;
  double c_next = c_full;
  bool cut = false;
  if (!allowed(c_full)) {
    // Cut at contact: the largest fraction of the step's arc that is allowed.
    double lo = 0.0, hi = 1.0;
    c_next = c_now;
    for (int k = 0; k < 12; ++k) {
      const double f = 0.5 * (lo + hi);
      const double c =
          clearance(integrateTwist(true_pose_, velocity_.v, velocity_.omega, f * dt), cap);
      if (allowed(c)) {
        lo = f;
        c_next = c;
      } else {
        hi = f;
      }
    }
    next = integrateTwist(true_pose_, velocity_.v, velocity_.omega, lo * dt);
    if (lo == 0.0) next = true_pose_;
    cut = true;
  }
  // The approach speed along the contact normal: how fast the intended motion closes the gap.
  const double approach = (c_now - c_full) / dt;
  const double ds = (next.x - true_pose_.x) * std::cos(true_pose_.theta) +
                    (next.y - true_pose_.y) * std::sin(true_pose_.theta);
  const double dth = geometry::wrapAngle(next.theta - true_pose_.theta);
  true_pose_ = next;
  if (cut) {
    // The encoders see what the wheels really turned; the wheels stop against the obstacle.
    odometer_.step(ds / dt, dth / dt, dt);
    velocity_ = {};
  } else {
    odometer_.step(velocity_.v, velocity_.omega, dt);
  }
  clearance_ = c_next;

  const bool contact = c_next <= kContactDistance;
  if (contact && !in_contact_) {
    ++collisions_;
    event_moving_ = false;
  }
  if (contact && !event_moving_ && approach > kMovingContactSpeed) {
    ++collisions_moving_;
    event_moving_ = true;
  }
  in_contact_ = contact;
  min_clearance_ = std::min(min_clearance_, std::max(0.0, c_next));
  if (contact) {
    // Which bumper: the half of the footprint that touches.
    Footprint front_half = params_.footprint;
    front_half.rear = 0.0;
    Footprint rear_half = params_.footprint;
    rear_half.front = 0.0;
    const double cf = world_.footprintClearance(true_pose_, front_half, 2.0 * kContactDistance);
    const double cr = world_.footprintClearance(true_pose_, rear_half, 2.0 * kContactDistance);
    flags_now_.bump_front = flags_now_.bump_front || cf <= kContactDistance;
    flags_now_.bump_rear = flags_now_.bump_rear || cr <= kContactDistance;
  }
  flags_now_.stalled = flags_now_.stalled || cut;

  if (steps_ % odom_every_ == 0) {
    odom_sample_.stamp_s = time();
    odom_sample_.pose = odometer_.pose();
    odom_sample_.v = odometer_.v();
    odom_sample_.omega = odometer_.omega();
    odom_sample_.left_travel = odometer_.leftTravel();
    odom_sample_.right_travel = odometer_.rightTravel();
    flags_sample_ = flags_now_;
    flags_now_ = {};
  }
  if (steps_ % sonar_every_ == 0) fireSonar();
}

void SimRobot::fireSonar() {
  const robot::SonarSequence& order = params_.sonar.sequence;
  const int index = order[static_cast<std::size_t>(firings_) % order.size()];
  sonar_[index].range_m = sonarRangeNoisy(world_, true_pose_, robot::kFrontSonarMounts[index],
                                          params_.sonar, sonar_rng_);
  sonar_[index].stamp_s = time();
  ++firings_;
}

}  // namespace p3dx::sim
