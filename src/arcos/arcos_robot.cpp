#include "p3dx/arcos/arcos_robot.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <spdlog/spdlog.h>

#include "p3dx/arcos/commands.hpp"
#include "p3dx/arcos/handshake.hpp"

namespace p3dx::arcos {
namespace {

constexpr int kWantSip = 0x100;  // pump(): any SIP type
constexpr double kRadToDeg = 180.0 / geometry::kPi;

std::unique_ptr<Transport> makeTransport(const DriverParams& p) {
  if (p.link == LinkKind::kTcp) return std::make_unique<TcpTransport>(p.tcp_host, p.tcp_port);
  return std::make_unique<SerialTransport>(p.serial_port, p.serial_baud);
}

}  // namespace

ArcosRobot::ArcosRobot(DriverParams params, const robot::Clock& clock)
    : ArcosRobot(params, clock, makeTransport(params)) {}

ArcosRobot::ArcosRobot(DriverParams params, const robot::Clock& clock,
                       std::unique_ptr<Transport> transport)
    : params_((validate(params), std::move(params))),
      clock_(clock),
      transport_(std::move(transport)),
      start_baud_(params_.link == LinkKind::kSerial ? params_.serial_baud : 0) {
  if (!transport_) throw std::invalid_argument("arcos driver: null transport");
  name_ = transport_->describe();
}

ArcosRobot::~ArcosRobot() {
  deactivate();
}

std::string ArcosRobot::name() const {
  return transport_->describe();
}

double ArcosRobot::monotonic() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void ArcosRobot::setError(const std::string& message) {
  std::lock_guard<std::mutex> lock(mutex_);
  diag_.last_error = message;
}

DriverDiagnostics ArcosRobot::diagnostics() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return diag_;
}

LinkStats ArcosRobot::linkStats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return diag_;
}

bool ArcosRobot::connectAborted() const {
  return stopping() || (params_.stop_request != nullptr && params_.stop_request->load());
}

std::string ArcosRobot::lastError() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return diag_.last_error;
}

robot::Status ArcosRobot::configure() {
  if (thread_.joinable()) return robot::Status::kError;
  std::string error;
  if (!transport_->open(error)) {
    setError(error);
    spdlog::error("arcos: {}", error);
    return robot::Status::kError;
  }
  configured_ = true;
  return robot::Status::kOk;
}

robot::Status ArcosRobot::activate() {
  if (!configured_ || thread_.joinable()) return robot::Status::kError;
  stop_ = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    phase_ = Phase::kConnecting;
  }
  thread_ = std::thread([this] { ioThread(); });
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait(lock, [this] { return phase_ != Phase::kConnecting; });
  if (phase_ == Phase::kRunning) return robot::Status::kOk;
  lock.unlock();
  thread_.join();
  return robot::Status::kError;
}

robot::Status ArcosRobot::deactivate() {
  if (!thread_.joinable()) {
    if (transport_->isOpen() && configured_) transport_->close();
    return robot::Status::kOk;
  }
  stop_ = true;
  thread_.join();
  std::lock_guard<std::mutex> lock(mutex_);
  const LinkStats& l = diag_;
  spdlog::info(
      "arcos: {}: {} SIPs, {} checksum failures, {} resyncs ({} bytes skipped), {} connects, "
      "{} link losses, {} stale sessions closed",
      name_, l.sips, l.checksum_failures, l.resyncs, l.bytes_skipped, l.connects, l.link_losses,
      l.stale_sessions_closed);
  phase_ = Phase::kIdle;
  link_up_ = false;
  diag_.connected = false;
  return robot::Status::kOk;
}

robot::Status ArcosRobot::read(robot::RobotState& state) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (phase_ != Phase::kRunning) return robot::Status::kNotReady;
  if (!have_sip_) return link_up_ ? robot::Status::kNotReady : robot::Status::kError;
  state = state_;
  if (!link_up_ || monotonic() - last_sip_mono_s_ > params_.sip_timeout_s) {
    return robot::Status::kError;
  }
  return robot::Status::kOk;
}

robot::Status ArcosRobot::write(const robot::VelocityCommand& command) {
  std::lock_guard<std::mutex> lock(mutex_);
  const double v = std::isfinite(command.v) ? command.v : 0.0;
  const double w = std::isfinite(command.omega) ? command.omega : 0.0;
  command_.v = std::clamp(v, -params_.max_v, params_.max_v);
  command_.omega = std::clamp(w, -params_.max_omega, params_.max_omega);
  command_.decel = std::isfinite(command.decel) ? std::max(0.0, command.decel) : 0.0;
  command_mono_s_ = monotonic();
  if (phase_ != Phase::kRunning || !link_up_) return robot::Status::kError;
  return robot::Status::kOk;
}

bool ArcosRobot::send(const std::vector<std::uint8_t>& bytes) {
  last_any_sent_s_ = monotonic();
  return transport_->write(bytes.data(), bytes.size());
}

bool ArcosRobot::receive(double timeout_s) {
  std::uint8_t buf[512];
  const long n = transport_->read(buf, sizeof(buf), timeout_s);
  packets_.clear();
  if (n < 0) return false;
  receiver_.feed(buf, static_cast<std::size_t>(n), packets_);
  const ReceiverStats& r = receiver_.stats();
  std::lock_guard<std::mutex> lock(mutex_);
  diag_.checksum_failures = r.checksum_failures;
  diag_.resyncs = r.resyncs;
  diag_.bytes_skipped = r.bytes_skipped;
  return true;
}

bool ArcosRobot::pump(double timeout_s, int want, Packet* match) {
  const double deadline = monotonic() + timeout_s;
  for (;;) {
    const double left = deadline - monotonic();
    if (!receive(std::max(0.0, std::min(left, 0.02)))) return false;
    bool found = false;
    for (const Packet& p : packets_) {
      handlePacket(p);
      if (!found && want >= 0 && (p.type == want || (want == kWantSip && pkt::isSip(p.type)))) {
        if (match) *match = p;
        found = true;
      }
    }
    if (found) return true;
    if (monotonic() >= deadline || connectAborted()) return false;
  }
}

void ArcosRobot::handlePacket(const Packet& packet) {
  if (packet.type == pkt::kConfigPac) {
    ConfigPac config;
    if (parseConfigPac(packet, config)) {
      // motion[12] is TransDecel (STALLVAL .. TransKI in wire order).
      if (config.motion[12] > 0) own_decel_mm_ = config.motion[12];
      if (config.trans_acc_top > 0) decel_top_mm_ = config.trans_acc_top;
      std::lock_guard<std::mutex> lock(mutex_);
      diag_.config = config;
    }
    return;
  }
  Sip sip;
  if (!parseSip(packet, sip)) return;
  const geometry::Pose2 pose = odometry_.update(sip, factors_);
  const double stamp = clock_.now();
  std::lock_guard<std::mutex> lock(mutex_);
  state_ = toRobotState(sip, factors_, stamp, pose, state_);
  have_sip_ = true;
  last_sip_mono_s_ = monotonic();
  ++diag_.sips;
}

void ArcosRobot::sendCommand(double v, double omega) {
  const int v_mm = static_cast<int>(std::lround(v * 1000.0));
  const int rvel = static_cast<int>(std::lround(omega * kRadToDeg));
  send(encodeCommand(cmd::kVel, v_mm));
  send(encodeCommand(cmd::kRVel, rvel));
  last_v_mm_s_ = v_mm;
  last_rvel_deg_s_ = rvel;
  last_sent_s_ = monotonic();
  sent_once_ = true;
}

ArcosRobot::ConnectResult ArcosRobot::handshake() {
  SyncHandshake hs(params_.sync_attempts, params_.sync_timeout_s);
  std::vector<HandshakeAction> actions = hs.start();
  int stale_seen = 0;
  for (;;) {
    for (const HandshakeAction& a : actions) {
      if (connectAborted()) return stoppedDuring("the handshake");
      if (!perform(a)) {
        setError("write failed on " + transport_->describe());
        return ConnectResult::kRetry;
      }
    }
    if (hs.staleSessionsClosed() > stale_seen) {
      ++stale_seen;
      noteStaleSession();
    }
    if (hs.outcome() != SyncHandshake::Outcome::kPending) break;
    const double wait_s = actions.back().seconds;  // a pending step ends with its await
    if (const auto failed = awaitReply(hs, wait_s, actions)) return *failed;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (hs.outcome() != SyncHandshake::Outcome::kGaveUp) diag_.identity = hs.identity();
  }
  switch (hs.outcome()) {
    case SyncHandshake::Outcome::kConnected:
      factors_ = hs.factors();
      return ConnectResult::kOk;
    case SyncHandshake::Outcome::kRefused: {
      const RobotIdentity& id = hs.identity();
      setError("robot '" + id.name + "' reports class '" + id.robot_class + "' subclass '" +
               id.subclass +
               "': not a P3-DX (known subclasses: p3dx-sh, p3dx); refusing to drive it");
      return ConnectResult::kFatal;
    }
    default:
      setError("no answer to the SYNC handshake on " + transport_->describe() + " after " +
               std::to_string(params_.sync_attempts) + " tries");
      return ConnectResult::kRetry;
  }
}

bool ArcosRobot::perform(const HandshakeAction& action) {
  switch (action.kind) {
    case HandshakeAction::Kind::kSend:
      return send(encodeCommand(action.command));
    case HandshakeAction::Kind::kCloseAtEveryBaud:
      closeAtEveryBaud();
      return true;
    case HandshakeAction::Kind::kDrain:
      drain(action.seconds);
      return true;
    case HandshakeAction::Kind::kAwait:
      return true;  // done by awaitReply()
  }
  return true;
}

std::optional<ArcosRobot::ConnectResult> ArcosRobot::awaitReply(
    SyncHandshake& hs, double timeout_s, std::vector<HandshakeAction>& next) {
  const double deadline = monotonic() + timeout_s;
  while (monotonic() < deadline) {
    if (connectAborted()) return stoppedDuring("the handshake");
    if (!receive(0.02)) {
      setError("link failed during the handshake on " + transport_->describe());
      return ConnectResult::kRetry;
    }
    for (const Packet& p : packets_) {
      next = hs.onPacket(p);
      // The await is over: the rest of this read belongs to no step.
      if (!next.empty() || hs.outcome() != SyncHandshake::Outcome::kPending) return std::nullopt;
    }
  }
  next = hs.onTimeout();
  return std::nullopt;
}

void ArcosRobot::closeAtEveryBaud() {
  if (transport_->baud() <= 0) {  // TCP: one CLOSE
    send(encodeCommand(cmd::kClose));
    return;
  }
  for (int rate : kBaudRates) {
    if (transport_->setBaud(rate)) send(encodeCommand(cmd::kClose));
  }
  transport_->setBaud(start_baud_);
}

void ArcosRobot::drain(double seconds) {
  std::uint8_t buf[512];
  const double until = monotonic() + seconds;
  while (monotonic() < until && transport_->read(buf, sizeof(buf), 0.02) >= 0) {
  }
  receiver_.reset();
}

void ArcosRobot::noteStaleSession() {
  spdlog::warn("arcos: {} was still in an open session; sent CLOSE and resynced",
               transport_->describe());
  std::lock_guard<std::mutex> lock(mutex_);
  ++diag_.stale_sessions_closed;
}

ArcosRobot::ConnectResult ArcosRobot::stoppedDuring(const std::string& phase) {
  setError("stop requested during " + phase + " on " + transport_->describe());
  return ConnectResult::kStopped;
}

void ArcosRobot::maybeSwitchBaud(const ConfigPac& config) {
  const int current = transport_->baud();
  if (current <= 0 || params_.switch_baud <= current || !config.has_autobaud ||
      config.autobaud != 2) {
    return;
  }
  const int code = hostBaudCode(params_.switch_baud);
  if (code < 0) return;
  send(encodeCommand(cmd::kHostBaud, code));
  if (!transport_->setBaud(params_.switch_baud)) return;
  send(encodeCommand(cmd::kPulse));
  if (pump(0.9, kWantSip, nullptr) || connectAborted()) {
    spdlog::info("arcos: switched {} to {} baud", transport_->describe(), params_.switch_baud);
  } else {
    spdlog::warn("arcos: robot silent after HOSTBAUD {}; back to {} baud", params_.switch_baud,
                 current);
    transport_->setBaud(current);
    send(encodeCommand(cmd::kPulse));
  }
  std::lock_guard<std::mutex> lock(mutex_);
  diag_.baud = transport_->baud();
}

ArcosRobot::ConnectResult ArcosRobot::connect() {
  if (transport_->baud() > 0 && transport_->baud() != start_baud_) {
    transport_->setBaud(start_baud_);
  }
  if (!transport_->isOpen()) {
    std::string error;
    if (!transport_->open(error)) {
      setError(error);
      return ConnectResult::kRetry;
    }
  }
  receiver_.reset();
  const ConnectResult hs = handshake();
  if (hs != ConnectResult::kOk) return hs;

  // The session: OPEN (bare, as p2os sends it; ARCOS accepts both), PULSE, first SIP.
  odometry_.rebase(odometry_.pose());
  send(encodeCommand(cmd::kOpen));
  send(encodeCommand(cmd::kPulse));
  if (!pump(params_.sync_timeout_s, kWantSip, nullptr)) {
    setError("robot sent no SIP after OPEN on " + transport_->describe());
    return ConnectResult::kRetry;
  }
  send(encodeCommand(cmd::kEnable, 1));
  if (params_.enable_sonar) {
    send(encodeCommand(cmd::kSonar, 1));
    send(encodeCommandString(cmd::kPolling, pollingArgument(params_.sonar_sequence)));
  }
  send(encodeCommand(cmd::kConfig, 1));
  sent_once_ = false;
  last_decel_mm_ = -1;
  Packet config_packet;
  if (pump(params_.config_timeout_s, pkt::kConfigPac, &config_packet)) {
    ConfigPac config;
    if (parseConfigPac(config_packet, config)) maybeSwitchBaud(config);
  } else {
    spdlog::warn("arcos: no CONFIGpac from {}", transport_->describe());
  }
  if (connectAborted()) return stoppedDuring("the connect");
  std::lock_guard<std::mutex> lock(mutex_);
  link_up_ = true;  // read() / write() report kOk from here on
  ++diag_.connects;
  diag_.connected = true;
  diag_.baud = transport_->baud();
  diag_.last_error.clear();
  if (state_.stop_button) spdlog::warn("arcos: the robot's STOP button is latched");
  return ConnectResult::kOk;
}

void ArcosRobot::runSession() {
  for (;;) {
    if (stopping()) return;
    if (!receive(0.01)) {
      setError("link failed on " + transport_->describe());
      break;
    }
    for (const Packet& p : packets_) handlePacket(p);
    const double now = monotonic();
    double since_sip = 0.0;
    const robot::VelocityCommand target = commandTarget(now, since_sip);
    if (since_sip > params_.link_timeout_s) {
      setError("no SIP for " + std::to_string(since_sip) + " s on " + transport_->describe());
      break;
    }
    refreshCommand(now, target);
  }
  // Link lost: stop using it; the caller reconnects.
  spdlog::warn("arcos: link lost: {}", diagnostics().last_error);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    link_up_ = false;
    diag_.connected = false;
    ++diag_.link_losses;
    command_ = {};
  }
  transport_->close();
}

robot::VelocityCommand ArcosRobot::commandTarget(double now, double& since_sip) const {
  std::lock_guard<std::mutex> lock(mutex_);
  since_sip = now - last_sip_mono_s_;
  // Zero on stale data, and while the control loop has not written for command_timeout_s
  // (its heartbeat: a loop that hangs or died must not leave the robot on its last command).
  if (since_sip > params_.sip_timeout_s || now - command_mono_s_ > params_.command_timeout_s) {
    return {};
  }
  return command_;
}

void ArcosRobot::refreshCommand(double now, const robot::VelocityCommand& target) {
  const int v_mm = static_cast<int>(std::lround(target.v * 1000.0));
  const int rvel = static_cast<int>(std::lround(target.omega * kRadToDeg));
  bool changed = !sent_once_ || v_mm != last_v_mm_s_ || rvel != last_rvel_deg_s_;
  // A command that asks to slow down harder than the robot's own deceleration (the stop
  // zone's hard stop) sets it with SETA first, at most TransAccTop; the next command that does
  // not ask sets the robot's own again.
  const int asked = static_cast<int>(std::lround(target.decel * 1000.0));
  const int decel_mm = asked > own_decel_mm_ ? std::min(asked, decel_top_mm_) : -1;
  if (decel_mm != last_decel_mm_) {
    send(encodeCommand(cmd::kSetA, -(decel_mm < 0 ? own_decel_mm_ : decel_mm)));
    last_decel_mm_ = decel_mm;
    changed = true;
  }
  // Changes at most every min_send_period_s; the same command again every refresh_period_s
  // keeps the robot's watchdog fed (docs/arcos.md, "Watchdog").
  if ((changed && now - last_sent_s_ >= params_.min_send_period_s) ||
      now - last_sent_s_ >= params_.refresh_period_s) {
    sendCommand(target.v, target.omega);
  }
}

void ArcosRobot::shutdownSession() {
  if (!transport_->isOpen()) return;
  sendCommand(0.0, 0.0);
  send(encodeCommand(cmd::kStop));
  send(encodeCommand(cmd::kEnable, 0));
  pump(0.1, -1, nullptr);
  send(encodeCommand(cmd::kClose));
  pump(0.05, -1, nullptr);
}

void ArcosRobot::ioThread() {
  bool first = true;
  while (!stopping()) {
    const ConnectResult r = connect();
    if (first) {
      first = false;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        phase_ = r == ConnectResult::kOk ? Phase::kRunning : Phase::kFailed;
      }
      cv_.notify_all();
      if (r != ConnectResult::kOk) {
        spdlog::error("arcos: {}", diagnostics().last_error);
        if (r == ConnectResult::kStopped || r == ConnectResult::kRetry) {
          transport_->close();
        }
        return;
      }
    }
    if (r == ConnectResult::kOk) {
      spdlog::info("arcos: connected to '{}' ({}) on {}", diagnostics().identity.name,
                   diagnostics().identity.subclass, transport_->describe());
      runSession();
      if (stopping()) break;
      if (!params_.auto_reconnect) return;
    } else if (r == ConnectResult::kFatal) {
      spdlog::error("arcos: {}", diagnostics().last_error);
      return;
    } else if (r == ConnectResult::kStopped) {
      break;
    } else {
      transport_->close();
    }
    const double until = monotonic() + params_.reconnect_delay_s;
    while (!connectAborted() && monotonic() < until) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  shutdownSession();  // best effort; harmless to a robot that is not in a session
  transport_->close();
}

}  // namespace p3dx::arcos
