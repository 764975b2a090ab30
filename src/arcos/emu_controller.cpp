#include "p3dx/arcos/emu_controller.hpp"

#include <algorithm>
#include <cmath>

#include "p3dx/arcos/commands.hpp"
#include "p3dx/arcos/emu_packets.hpp"
#include "p3dx/robot/p3dx_params.hpp"

namespace p3dx::arcos {
namespace {

constexpr double kRadToDeg = 180.0 / geometry::kPi;

/// Moves `value` towards `target` under separate acceleration / deceleration limits.
double approach(double value, double target, double accel, double decel, double dt) {
  const bool speeding_up = std::abs(target) > std::abs(value) && target * value >= 0.0;
  const double rate = speeding_up ? accel : decel;
  const double step = rate * dt;
  if (target > value) return std::min(target, value + step);
  return std::max(target, value - step);
}

}  // namespace

EmuController::EmuController(EmulatorParams params, EmuWorld& world)
    : params_(std::move(params)),
      world_(world),
      factors_(factorsForSubclass(params_.identity.subclass).value_or(ConversionFactors{})) {
  pending_sonar_mm_.fill(-1);
  status_.sonar_sequence = params_.sonar_sequence;
  status_.true_pose = world_.truePose();
  last_odom_theta_ = world_.odometry().theta;
  odom_theta_unwrapped_ = last_odom_theta_;
}

void EmuController::onPacket(const Packet& p, double t, std::vector<Packet>& replies) {
  ++status_.packets_rx;
  last_rx_s_ = t;
  status_.watchdog_tripped = false;  // any client packet revives a stopped robot
  if (status_.state == EmuState::kOpen) {
    onSessionCommand(p, replies);
  } else {
    onSyncPacket(p.type, t, replies);
  }
}

void EmuController::onSyncPacket(std::uint8_t c, double t, std::vector<Packet>& replies) {
  const EmuState s = status_.state;
  if (c == cmd::kSync0) {  // always (re)starts the handshake
    replies.push_back(Packet{pkt::kSync0Echo, {}});
    status_.state = EmuState::kSync1;
  } else if (c == cmd::kSync1 && s == EmuState::kSync1) {
    replies.push_back(Packet{pkt::kSync1Echo, {}});
    status_.state = EmuState::kSync2;
  } else if (c == cmd::kSync2 && s == EmuState::kSync2) {
    replies.push_back(makeSync2(params_.identity));
    status_.state = EmuState::kSynced;
    ++status_.syncs_completed;
  } else if (c == cmd::kOpen && s == EmuState::kSynced) {
    status_.state = EmuState::kOpen;
    ++status_.opens;
    status_.motors_enabled = false;  // disabled after connecting, whatever before
    v_set_ = omega_set_ = 0.0;
    sonar_on_ = true;
    next_sip_s_ = t + params_.sip_period_s;
  } else if (s != EmuState::kWait && s != EmuState::kSynced) {
    status_.state = EmuState::kWait;  // out of sequence
  }
}

void EmuController::onSessionCommand(const Packet& p, std::vector<Packet>& replies) {
  const CommandArg arg = decodeArg(p);
  const int value = arg.kind == CommandArg::Kind::kInt ? arg.value : 0;
  switch (p.type) {
    case cmd::kPulse:
    case cmd::kOpen:
      return;
    case cmd::kClose:
      ++status_.closes;
      endSession();
      return;
    case cmd::kEnable:
      ++status_.enable_commands;
      status_.last_enable = value;
      status_.motors_enabled = value != 0 && !status_.stop_button;
      if (!status_.motors_enabled) status_.v = status_.omega = 0.0;
      return;
    case cmd::kConfig:
      replies.push_back(makeConfigPac(configPacFor(params_)));
      return;
    case cmd::kPolling:  // the firing order, from its first disc
      if (arg.kind != CommandArg::Kind::kString && arg.kind != CommandArg::Kind::kNone) return;
      ++status_.polling_commands;
      status_.sonar_sequence = frontSequenceOfPolling(arg.text);
      next_sonar_ = 0;
      return;
    default:
      // Not emulated (MOVE, HEAD, gripper, ...): ignored like unknown commands.
      if (!applyMotion(p.type, value)) applySetting(p.type, value);
  }
}

bool EmuController::applyMotion(std::uint8_t command, int value) {
  switch (command) {
    case cmd::kVel:
      ++status_.vel_commands;
      status_.last_vel_mm_s = value;
      v_set_ = std::clamp(value * 1e-3, -params_.max_v, params_.max_v);
      return true;
    case cmd::kRVel:
    case cmd::kRotate:
      ++status_.rvel_commands;
      status_.last_rvel_deg_s = value;
      omega_set_ = std::clamp(value / kRadToDeg, -params_.max_omega, params_.max_omega);
      return true;
    case cmd::kVel2: {  // high byte left, low byte right, signed, x Vel2Divisor
      const int u = value & 0xFFFF;
      const double right = static_cast<std::int8_t>(u & 0xFF) * factors_.vel2_mm_s_per_unit;
      const double left = static_cast<std::int8_t>((u >> 8) & 0xFF) * factors_.vel2_mm_s_per_unit;
      v_set_ = std::clamp(0.5 * (left + right) * 1e-3, -params_.max_v, params_.max_v);
      omega_set_ = std::clamp(0.5 * (right - left) * factors_.diff_rad_s_per_mm_s,
                              -params_.max_omega, params_.max_omega);
      return true;
    }
    case cmd::kStop:
      ++status_.stop_commands;
      v_set_ = omega_set_ = 0.0;
      return true;
    case cmd::kEStop:
    case cmd::kEStopSim:  // no deceleration ramp
      ++status_.stop_commands;
      v_set_ = omega_set_ = 0.0;
      status_.v = status_.omega = 0.0;
      return true;
    default:
      return false;
  }
}

bool EmuController::applySetting(std::uint8_t command, int value) {
  switch (command) {
    case cmd::kSetA:  // + acceleration, - deceleration
      ++status_.seta_commands;
      status_.last_seta = value;
      if (value > 0) params_.trans_accel = value * 1e-3;
      if (value < 0) params_.trans_decel = -value * 1e-3;
      return true;
    case cmd::kSetRA:
      if (value > 0) params_.rot_accel = value / kRadToDeg;
      if (value < 0) params_.rot_decel = -value / kRadToDeg;
      return true;
    case cmd::kSetV:
      if (value > 0) params_.max_v = value * 1e-3;
      return true;
    case cmd::kSetRV:
      if (value > 0) params_.max_omega = value / kRadToDeg;
      return true;
    case cmd::kSetO:
      odom_origin_ = world_.odometry();
      odom_theta_unwrapped_ = last_odom_theta_ = odom_origin_.theta;
      return true;
    case cmd::kSonar:
      sonar_on_ = value != 0;
      return true;
    case cmd::kHostBaud:
      status_.host_baud_code = value;
      return true;
    default:
      return false;
  }
}

void EmuController::endSession() {
  status_.state = EmuState::kWait;
  status_.motors_enabled = false;
  v_set_ = omega_set_ = 0.0;
  status_.v = status_.omega = 0.0;
  status_.watchdog_tripped = false;
}

void EmuController::setStopButton(bool latched) {
  status_.stop_button = latched;
  if (latched) status_.motors_enabled = false;
}

void EmuController::tick(double t, double dt) {
  if (status_.state == EmuState::kOpen && !status_.watchdog_tripped &&
      t - last_rx_s_ > params_.watchdog_s) {
    status_.watchdog_tripped = true;  // stops; revives on the next client packet
    ++status_.watchdog_trips;
  }
  stepMotion(dt);
  fireSonar(t);
}

void EmuController::stepMotion(double dt) {
  double v_target = v_set_, w_target = omega_set_;
  const bool can_move = status_.motors_enabled && !status_.stop_button &&
                        status_.state == EmuState::kOpen && !status_.watchdog_tripped;
  if (status_.stop_button || !status_.motors_enabled) {
    status_.motors_enabled = status_.motors_enabled && !status_.stop_button;
    status_.v = status_.omega = 0.0;  // no power to the wheels
    v_target = w_target = 0.0;
  } else if (!can_move) {
    v_target = w_target = 0.0;
  }
  status_.v = approach(status_.v, v_target, params_.trans_accel, params_.trans_decel, dt);
  status_.omega = approach(status_.omega, w_target, params_.rot_accel, params_.rot_decel, dt);
  world_.step(status_.v, status_.omega, dt);
  status_.true_pose = world_.truePose();
  const double th = world_.odometry().theta;
  odom_theta_unwrapped_ += geometry::wrapAngle(th - last_odom_theta_);
  last_odom_theta_ = th;
}

void EmuController::fireSonar(double t) {
  const robot::SonarSequence& order = status_.sonar_sequence;
  if (!sonar_on_ || order.empty() || t < next_sonar_s_) return;
  next_sonar_s_ = std::max(next_sonar_s_ + params_.sonar_period_s, t);
  if (next_sonar_ >= order.size()) next_sonar_ = 0;
  const int disc = order[next_sonar_];
  const double r = world_.sonarRange(disc);
  // A disc fired twice between two SIPs reports its latest reading.
  pending_sonar_mm_[static_cast<std::size_t>(disc)] = static_cast<int>(
      std::lround(std::clamp(r, robot::kSonarMinRange, robot::kSonarMaxRange) * 1000.0));
  next_sonar_ = (next_sonar_ + 1) % order.size();
}

bool EmuController::sipDue(double t) {
  if (status_.state != EmuState::kOpen || t < next_sip_s_) return false;
  next_sip_s_ = std::max(next_sip_s_ + params_.sip_period_s, t);
  return true;
}

Packet EmuController::sip() {
  SipInput in;
  // Firmware odometry relative to the last SETO, in the SETO frame.
  in.odometry = geometry::between(odom_origin_, world_.odometry());
  in.theta_unwrapped = odom_theta_unwrapped_ - odom_origin_.theta;
  in.v = status_.v;
  in.omega = status_.omega;
  in.motors_enabled = status_.motors_enabled;
  in.sonar_on = sonar_on_;
  in.stop_button = status_.stop_button;
  in.stall_bumpers = forced_bumpers_;
  if (in.stall_bumpers == 0) in.stall_bumpers = contactStallBumpers(world_.contact());
  in.sonar_mm = pending_sonar_mm_;
  pending_sonar_mm_.fill(-1);
  ++status_.sips_sent;
  return makeSip(encodeSip(in, factors_));
}

}  // namespace p3dx::arcos
