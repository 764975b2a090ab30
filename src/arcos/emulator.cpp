#include "p3dx/arcos/emulator.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "p3dx/arcos/commands.hpp"
#include "p3dx/arcos/transport.hpp"
#include "p3dx/robot/p3dx_params.hpp"

namespace p3dx::arcos {
namespace {

constexpr double kRadToDeg = 180.0 / geometry::kPi;
constexpr double kAngleConv = 0.001534;  // same factor as the driver (reference §5)
constexpr double kDiffConv = 0.0056;
constexpr double kVel2Divisor = 20.0;

/// Moves `value` towards `target` under separate acceleration / deceleration limits.
double approach(double value, double target, double accel, double decel, double dt) {
  const bool speeding_up = std::abs(target) > std::abs(value) && target * value >= 0.0;
  const double rate = speeding_up ? accel : decel;
  const double step = rate * dt;
  if (target > value) return std::min(target, value + step);
  return std::max(target, value - step);
}

/// Distance along a ray to a segment, or +inf.
double rayToSegment(double ox, double oy, double dx, double dy, const UnicycleWorld::Segment& s) {
  const double ex = s.x1 - s.x0, ey = s.y1 - s.y0;
  const double den = dx * ey - dy * ex;
  if (std::abs(den) < 1e-12) return INFINITY;
  const double wx = s.x0 - ox, wy = s.y0 - oy;
  const double t = (wx * ey - wy * ex) / den;
  const double u = (wx * dy - wy * dx) / den;
  if (t < 0.0 || u < 0.0 || u > 1.0) return INFINITY;
  return t;
}

}  // namespace

UnicycleWorld::UnicycleWorld(const geometry::Pose2& start, std::vector<Segment> walls)
    : pose_(start), walls_(std::move(walls)) {}

void UnicycleWorld::step(double v, double omega, double dt) {
  auto integrate = [&](geometry::Pose2& p) {
    // Exact arc (midpoint heading is exact for constant v, omega).
    const double th_mid = p.theta + 0.5 * omega * dt;
    const double chord = std::abs(omega * dt) > 1e-9
                             ? v * dt * std::sin(0.5 * omega * dt) / (0.5 * omega * dt)
                             : v * dt;
    p.x += chord * std::cos(th_mid);
    p.y += chord * std::sin(th_mid);
    p.theta += omega * dt;
  };
  integrate(pose_);
  pose_.theta = geometry::wrapAngle(pose_.theta);
  integrate(odom_);
}

double UnicycleWorld::sonarRange(int i) const {
  if (i < 0 || i >= robot::kNumFrontSonars) return robot::kSonarMaxRange;
  const geometry::Pose2 s = geometry::compose(pose_, robot::kFrontSonarMounts[i]);
  double best = robot::kSonarMaxRange;
  // A 30 degree cone as three rays (Sim: 30 deg FOV).
  for (double off : {-0.26, 0.0, 0.26}) {
    const double dx = std::cos(s.theta + off), dy = std::sin(s.theta + off);
    for (const Segment& w : walls_) best = std::min(best, rayToSegment(s.x, s.y, dx, dy, w));
  }
  return std::max(best, robot::kSonarMinRange);
}

Emulator::Emulator(EmulatorParams params, std::unique_ptr<EmuWorld> world)
    : params_(std::move(params)), world_(std::move(world)) {
  if (!world_) world_ = std::make_unique<UnicycleWorld>();
  pending_sonar_mm_.fill(-1);
  status_.true_pose = world_->truePose();
  last_odom_theta_ = world_->odometry().theta;
  odom_theta_unwrapped_ = last_odom_theta_;
}

Emulator::~Emulator() {
  stop();
}

double Emulator::now() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string Emulator::openPty() {
  master_fd_ = posix_openpt(O_RDWR | O_NOCTTY);
  if (master_fd_ < 0 || grantpt(master_fd_) != 0 || unlockpt(master_fd_) != 0) {
    throw std::runtime_error(std::string("p3dx-emu: cannot create a pseudo-terminal: ") +
                             std::strerror(errno));
  }
  const char* name = ptsname(master_fd_);
  if (!name) throw std::runtime_error("p3dx-emu: ptsname failed");
  pty_path_ = name;
  // Keep a slave fd open: the master then never sees EIO between clients, and the slave's
  // line discipline is raw (no echo) before any client opens it.
  slave_keep_fd_ = ::open(pty_path_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (slave_keep_fd_ < 0 || !configureRawTerminal(slave_keep_fd_, 9600)) {
    throw std::runtime_error("p3dx-emu: cannot configure " + pty_path_);
  }
  configureRawTerminal(master_fd_, 9600);
  fcntl(master_fd_, F_SETFL, fcntl(master_fd_, F_GETFL) | O_NONBLOCK);
  status_.client_connected = true;
  return pty_path_;
}

int Emulator::listenTcp(int port) {
  listen_fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (listen_fd_ < 0) throw std::runtime_error("p3dx-emu: socket failed");
  int one = 1;
  setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::bind(listen_fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0 ||
      ::listen(listen_fd_, 1) != 0) {
    throw std::runtime_error("p3dx-emu: cannot listen on 127.0.0.1:" + std::to_string(port) + ": " +
                             std::strerror(errno));
  }
  socklen_t len = sizeof(addr);
  getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&addr), &len);
  fcntl(listen_fd_, F_SETFL, fcntl(listen_fd_, F_GETFL) | O_NONBLOCK);
  return ntohs(addr.sin_port);
}

void Emulator::start() {
  if (master_fd_ < 0 && listen_fd_ < 0) {
    throw std::logic_error("p3dx-emu: openPty() or listenTcp() before start()");
  }
  if (running_.exchange(true)) return;
  last_step_s_ = now();
  thread_ = std::thread([this] { run(); });
}

void Emulator::stop() {
  running_ = false;
  if (thread_.joinable()) thread_.join();
  for (int* fd : {&client_fd_, &listen_fd_, &slave_keep_fd_, &master_fd_}) {
    if (*fd >= 0) ::close(*fd);
    *fd = -1;
  }
}

void Emulator::setFaults(const FaultConfig& faults) {
  std::lock_guard<std::mutex> lock(mutex_);
  faults_ = faults;
  rng_.seed(faults.seed);
}

void Emulator::stallSips(double duration_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  sip_stall_until_ = now() + duration_s;
}

void Emulator::dropLink(double duration_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  link_down_until_ = now() + duration_s;
  drop_client_ = listen_fd_ >= 0;  // the controller thread closes the TCP client
}

void Emulator::injectGarbage(std::size_t n) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::uint8_t> junk(n);
  for (auto& b : junk) b = static_cast<std::uint8_t>(rng_() & 0xFF);
  sendRaw(junk);
}

void Emulator::setStopButton(bool latched) {
  std::lock_guard<std::mutex> lock(mutex_);
  status_.stop_button = latched;
  if (latched) status_.motors_enabled = false;
}

void Emulator::setStallBumpers(std::uint16_t bits) {
  std::lock_guard<std::mutex> lock(mutex_);
  forced_bumpers_ = bits;
}

EmulatorStatus Emulator::status() const {
  std::lock_guard<std::mutex> lock(mutex_);
  EmulatorStatus s = status_;
  s.checksum_failures += receiver_.stats().checksum_failures;
  return s;
}

void Emulator::sendRaw(const std::vector<std::uint8_t>& bytes) {
  const int fd = master_fd_ >= 0 ? master_fd_ : client_fd_;
  if (fd < 0 || now() < link_down_until_) return;
  if (!writeAll(fd, bytes.data(), bytes.size(), 0.01)) ++status_.packets_dropped;
}

void Emulator::sendPacket(const Packet& packet) {
  std::vector<std::uint8_t> bytes = encodePacket(packet);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  if (faults_.drop_fraction > 0.0 && u(rng_) < faults_.drop_fraction) {
    ++status_.packets_dropped;
    return;
  }
  if (faults_.corrupt_fraction > 0.0 && u(rng_) < faults_.corrupt_fraction) {
    const std::size_t byte = rng_() % bytes.size();
    bytes[byte] ^= static_cast<std::uint8_t>(1u << (rng_() % 8));
  }
  if (faults_.garbage_fraction > 0.0 && u(rng_) < faults_.garbage_fraction) {
    std::vector<std::uint8_t> junk(1 + rng_() % 16);
    for (auto& b : junk) b = static_cast<std::uint8_t>(rng_() & 0xFF);
    bytes.insert(bytes.begin(), junk.begin(), junk.end());
  }
  sendRaw(bytes);
}

void Emulator::endSession() {
  status_.state = EmuState::kWait;
  status_.motors_enabled = false;
  v_set_ = omega_set_ = 0.0;
  status_.v = status_.omega = 0.0;
  status_.watchdog_tripped = false;
}

void Emulator::handle(const Packet& p, double t) {
  ++status_.packets_rx;
  last_rx_s_ = t;
  if (status_.watchdog_tripped) status_.watchdog_tripped = false;  // revives on any packet
  const std::uint8_t c = p.type;
  switch (status_.state) {
    case EmuState::kWait:
    case EmuState::kSync1:
    case EmuState::kSync2:
    case EmuState::kSynced:
      if (c == cmd::kSync0) {  // always (re)starts the handshake
        sendPacket(Packet{pkt::kSync0Echo, {}});
        status_.state = EmuState::kSync1;
      } else if (c == cmd::kSync1 && status_.state == EmuState::kSync1) {
        sendPacket(Packet{pkt::kSync1Echo, {}});
        status_.state = EmuState::kSync2;
      } else if (c == cmd::kSync2 && status_.state == EmuState::kSync2) {
        sendPacket(makeSync2(params_.identity));
        status_.state = EmuState::kSynced;
        ++status_.syncs_completed;
      } else if (c == cmd::kOpen && status_.state == EmuState::kSynced) {
        status_.state = EmuState::kOpen;
        ++status_.opens;
        status_.motors_enabled = false;  // disabled after connecting, whatever before
        v_set_ = omega_set_ = 0.0;
        sonar_on_ = true;
        next_sip_s_ = t + params_.sip_period_s;
      } else if (status_.state != EmuState::kWait && status_.state != EmuState::kSynced) {
        status_.state = EmuState::kWait;  // out of sequence
      }
      return;
    case EmuState::kOpen:
      handleOpen(p, t);
      return;
  }
}

void Emulator::handleOpen(const Packet& p, double t) {
  const CommandArg arg = decodeArg(p);
  const int value = arg.kind == CommandArg::Kind::kInt ? arg.value : 0;
  switch (p.type) {
    case cmd::kPulse:
    case cmd::kOpen:
      break;
    case cmd::kClose:
      ++status_.closes;
      endSession();
      break;
    case cmd::kEnable:
      ++status_.enable_commands;
      status_.last_enable = value;
      status_.motors_enabled = value != 0 && !status_.stop_button;
      if (!status_.motors_enabled) status_.v = status_.omega = 0.0;
      break;
    case cmd::kVel:
      ++status_.vel_commands;
      status_.last_vel_mm_s = value;
      v_set_ = std::clamp(value * 1e-3, -params_.max_v, params_.max_v);
      break;
    case cmd::kRVel:
    case cmd::kRotate:
      ++status_.rvel_commands;
      status_.last_rvel_deg_s = value;
      omega_set_ = std::clamp(value / kRadToDeg, -params_.max_omega, params_.max_omega);
      break;
    case cmd::kVel2: {
      const int u = value & 0xFFFF;
      const double right = static_cast<std::int8_t>(u & 0xFF) * kVel2Divisor;
      const double left = static_cast<std::int8_t>((u >> 8) & 0xFF) * kVel2Divisor;
      v_set_ = std::clamp(0.5 * (left + right) * 1e-3, -params_.max_v, params_.max_v);
      omega_set_ =
          std::clamp(0.5 * (right - left) * kDiffConv, -params_.max_omega, params_.max_omega);
      break;
    }
    case cmd::kStop:
      ++status_.stop_commands;
      v_set_ = omega_set_ = 0.0;
      break;
    case cmd::kEStop:
    case cmd::kEStopSim:
      ++status_.stop_commands;
      v_set_ = omega_set_ = 0.0;
      status_.v = status_.omega = 0.0;
      break;
    case cmd::kSetA:
      if (value > 0) params_.trans_accel = value * 1e-3;
      if (value < 0) params_.trans_decel = -value * 1e-3;
      break;
    case cmd::kSetRA:
      if (value > 0) params_.rot_accel = value / kRadToDeg;
      if (value < 0) params_.rot_decel = -value / kRadToDeg;
      break;
    case cmd::kSetV:
      if (value > 0) params_.max_v = value * 1e-3;
      break;
    case cmd::kSetRV:
      if (value > 0) params_.max_omega = value / kRadToDeg;
      break;
    case cmd::kSetO:
      odom_origin_ = world_->odometry();
      odom_theta_unwrapped_ = last_odom_theta_ = odom_origin_.theta;
      break;
    case cmd::kSonar:
      sonar_on_ = value != 0;
      break;
    case cmd::kConfig: {
      ConfigPac c;
      c.robot_type = params_.identity.robot_class;
      c.subtype = params_.identity.subclass;
      c.serial = "EMU0001";
      c.rot_vel_top = 360;
      c.trans_vel_top = 1500;
      c.rot_acc_top = 300;
      c.trans_acc_top = 2000;
      c.pwm_max = 500;
      c.name = params_.identity.name;
      c.sip_cycle_ms = static_cast<std::uint8_t>(std::lround(params_.sip_period_s * 1000.0));
      c.low_battery = 110;
      c.rev_count = 16570;
      c.watchdog_ms = static_cast<std::uint16_t>(std::lround(params_.watchdog_s * 1000.0));
      c.motion = {0,
                  0,
                  0,
                  0,
                  static_cast<std::uint16_t>(params_.max_omega * kRadToDeg),
                  static_cast<std::uint16_t>(params_.max_v * 1000.0),
                  static_cast<std::uint16_t>(params_.rot_accel * kRadToDeg),
                  static_cast<std::uint16_t>(params_.rot_decel * kRadToDeg),
                  40,
                  20,
                  0,
                  static_cast<std::uint16_t>(params_.trans_accel * 1000.0),
                  static_cast<std::uint16_t>(params_.trans_decel * 1000.0),
                  40,
                  30,
                  0};
      c.front_bumps = 5;
      c.sonar_cycle_ms = static_cast<std::uint8_t>(std::lround(params_.sonar_period_s * 1000));
      c.autobaud = params_.autobaud;
      c.ticks_mm = 128;
      c.firmware_version = "p3dx-emu ARCOS 2.0 emulation";
      sendPacket(makeConfigPac(c));
      break;
    }
    case cmd::kHostBaud:
      status_.host_baud_code = value;
      break;
    default:
      break;  // not emulated (MOVE, HEAD, gripper, ...): ignored like unknown commands
  }
  (void)t;
}

void Emulator::stepPhysics(double dt) {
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
  world_->step(status_.v, status_.omega, dt);
  status_.true_pose = world_->truePose();
  const double th = world_->odometry().theta;
  odom_theta_unwrapped_ += geometry::wrapAngle(th - last_odom_theta_);
  last_odom_theta_ = th;
}

void Emulator::sendSip(double t) {
  (void)t;
  Sip s;
  const double moving = std::abs(status_.v) > 1e-4 || std::abs(status_.omega) > 1e-4;
  s.type = moving ? pkt::kSipMoving : pkt::kSipStopped;
  // Firmware odometry relative to the last SETO, in the SETO frame.
  const geometry::Pose2 od = geometry::between(odom_origin_, world_->odometry());
  const double dist_conv =
      factorsForSubclass(params_.identity.subclass).value_or(ConversionFactors{}).dist_mm_per_unit;
  s.xpos = static_cast<std::uint16_t>(std::lround(od.x * 1000.0 / dist_conv) & 0x7FFF);
  s.ypos = static_cast<std::uint16_t>(std::lround(od.y * 1000.0 / dist_conv) & 0x7FFF);
  const long th_units = std::lround((odom_theta_unwrapped_ - odom_origin_.theta) / kAngleConv);
  long th = th_units % 4096;
  if (th < -2048) th += 4096;
  if (th >= 2048) th -= 4096;
  s.thpos = static_cast<std::int16_t>(th);
  s.control = s.thpos;
  const double half_diff_mm = status_.omega / kDiffConv;
  s.left_vel = static_cast<std::int16_t>(std::lround(status_.v * 1000.0 - half_diff_mm));
  s.right_vel = static_cast<std::int16_t>(std::lround(status_.v * 1000.0 + half_diff_mm));
  s.battery = 130;
  s.battery_x10 = 130;
  std::uint16_t bumpers = forced_bumpers_;
  if (bumpers == 0 && world_->inContact()) bumpers = status_.v >= 0.0 ? 0x0301 : 0x0103;
  s.stall_bumpers = bumpers;
  s.flags = static_cast<std::uint16_t>((status_.motors_enabled ? 0x01 : 0) |
                                       (sonar_on_ ? 0x02 : 0) | (status_.stop_button ? 0x20 : 0));
  s.digin = 0xFF;
  s.digout = 0xFF;
  s.rotvel = static_cast<std::int16_t>(std::lround(status_.omega * kRadToDeg * 10.0));
  for (int i = 0; i < 8; ++i) {
    if (pending_sonar_mm_[i] >= 0 && s.sonar_count < Sip::kMaxSonar) {
      s.sonar[s.sonar_count++] = {static_cast<std::uint8_t>(i),
                                  static_cast<std::uint16_t>(pending_sonar_mm_[i])};
    }
  }
  pending_sonar_mm_.fill(-1);
  sendPacket(makeSip(s));
  ++status_.sips_sent;
}

void Emulator::serviceEndpoint(double t) {
  if (drop_client_) {
    drop_client_ = false;
    if (client_fd_ >= 0) {
      ::close(client_fd_);
      client_fd_ = -1;
      status_.client_connected = false;
      endSession();
    }
  }
  // TCP: accept a client when none.
  if (listen_fd_ >= 0 && client_fd_ < 0 && t >= link_down_until_) {
    const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd >= 0) {
      int one = 1;
      setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
      client_fd_ = fd;
      status_.client_connected = true;
      receiver_.reset();
      endSession();  // Sim: each client starts a new session
    }
  }
  const int fd = master_fd_ >= 0 ? master_fd_ : client_fd_;
  if (fd < 0) return;
  std::uint8_t buf[512];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof(buf));
    if (n > 0) {
      if (t < link_down_until_) continue;  // the cable is cut: bytes are lost
      std::vector<Packet> packets;
      receiver_.feed(buf, static_cast<std::size_t>(n), packets);
      std::uniform_real_distribution<double> u(0.0, 1.0);
      for (const Packet& p : packets) {
        if (faults_.input_corrupt_fraction > 0.0 && u(rng_) < faults_.input_corrupt_fraction) {
          ++status_.checksum_failures;
          continue;
        }
        handle(p, t);
      }
      continue;
    }
    if (n == 0 && client_fd_ >= 0) {  // TCP client went away
      ::close(client_fd_);
      client_fd_ = -1;
      status_.client_connected = false;
      endSession();
    }
    return;  // EAGAIN, EIO (pty without client) or closed
  }
}

void Emulator::run() {
  while (running_) {
    // Only this thread opens and closes the endpoint fds, so it may poll without the lock.
    {
      const int fd = master_fd_ >= 0 ? master_fd_ : (client_fd_ >= 0 ? client_fd_ : listen_fd_);
      pollfd p{fd, POLLIN, 0};
      ::poll(&p, 1, static_cast<int>(params_.step_s * 1000.0));
    }
    std::lock_guard<std::mutex> lock(mutex_);
    const double t = now();
    serviceEndpoint(t);
    const double dt = std::min(t - last_step_s_, 0.1);
    last_step_s_ = t;
    if (status_.state == EmuState::kOpen && !status_.watchdog_tripped &&
        t - last_rx_s_ > params_.watchdog_s) {
      status_.watchdog_tripped = true;  // stops; revives on the next client packet
      ++status_.watchdog_trips;
    }
    stepPhysics(dt);
    if (sonar_on_ && t >= next_sonar_s_) {
      next_sonar_s_ = std::max(next_sonar_s_ + params_.sonar_period_s, t);
      const double r = world_->sonarRange(next_sonar_);
      pending_sonar_mm_[next_sonar_] = static_cast<int>(
          std::lround(std::clamp(r, robot::kSonarMinRange, robot::kSonarMaxRange) * 1000.0));
      next_sonar_ = (next_sonar_ + 1) % robot::kNumFrontSonars;
    }
    if (status_.state == EmuState::kOpen && t >= next_sip_s_) {
      next_sip_s_ = std::max(next_sip_s_ + params_.sip_period_s, t);
      if (t >= sip_stall_until_) sendSip(t);
    }
  }
}

}  // namespace p3dx::arcos
