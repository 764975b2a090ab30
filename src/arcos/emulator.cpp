#include "p3dx/arcos/emulator.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>

namespace p3dx::arcos {
namespace {

std::unique_ptr<EmuWorld> orDefault(std::unique_ptr<EmuWorld> world) {
  return world ? std::move(world) : std::make_unique<UnicycleWorld>();
}

}  // namespace

Emulator::Emulator(EmulatorParams params, std::unique_ptr<EmuWorld> world)
    : world_(orDefault(std::move(world))), controller_(std::move(params), *world_) {}

Emulator::~Emulator() {
  stop();
}

double Emulator::now() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string Emulator::openPty() {
  std::string path = endpoint_.openPty();
  std::lock_guard<std::mutex> lock(mutex_);
  client_connected_ = true;
  return path;
}

int Emulator::listenTcp(int port) {
  tcp_ = true;
  return endpoint_.listenTcp(port);
}

void Emulator::start() {
  if (!endpoint_.isOpen()) {
    throw std::logic_error("p3dx-emu: openPty() or listenTcp() before start()");
  }
  if (running_.exchange(true)) return;
  last_step_s_ = now();
  thread_ = std::thread([this] { run(); });
}

void Emulator::stop() {
  running_ = false;
  if (thread_.joinable()) thread_.join();
  endpoint_.close();
}

void Emulator::setFaults(const FaultConfig& faults) {
  std::lock_guard<std::mutex> lock(mutex_);
  faults_.configure(faults);
}

void Emulator::stallSips(double duration_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  sip_stall_until_ = now() + duration_s;
}

void Emulator::dropLink(double duration_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  link_down_until_ = now() + duration_s;
  drop_client_ = tcp_;  // the controller thread closes the TCP client
}

void Emulator::injectGarbage(std::size_t n) {
  std::lock_guard<std::mutex> lock(mutex_);
  sendRaw(faults_.junk(n));
}

void Emulator::setStopButton(bool latched) {
  std::lock_guard<std::mutex> lock(mutex_);
  controller_.setStopButton(latched);
}

void Emulator::setStallBumpers(std::uint16_t bits) {
  std::lock_guard<std::mutex> lock(mutex_);
  controller_.setStallBumpers(bits);
}

EmulatorStatus Emulator::status() const {
  std::lock_guard<std::mutex> lock(mutex_);
  EmulatorStatus s = controller_.status();
  s.client_connected = client_connected_;
  s.checksum_failures = receiver_.stats().checksum_failures + discarded_rx_;
  s.packets_dropped = packets_dropped_;
  return s;
}

void Emulator::sendRaw(const std::vector<std::uint8_t>& bytes) {
  if (!endpoint_.hasPeer() || now() < link_down_until_) return;
  if (!endpoint_.write(bytes)) ++packets_dropped_;
}

void Emulator::sendPacket(const Packet& packet) {
  std::vector<std::uint8_t> bytes = encodePacket(packet);
  if (!faults_.mangleOutgoing(bytes)) {
    ++packets_dropped_;
    return;
  }
  sendRaw(bytes);
}

void Emulator::serviceEndpoint(double t) {
  if (drop_client_) {
    drop_client_ = false;
    if (endpoint_.dropClient()) {
      client_connected_ = false;
      controller_.endSession();
    }
  }
  if (t >= link_down_until_ && endpoint_.acceptPending()) {
    client_connected_ = true;
    receiver_.reset();
    controller_.endSession();  // each TCP client starts a new session, as in MobileSim
  }
  rx_bytes_.clear();
  const bool peer_stayed = endpoint_.readAvailable(rx_bytes_);
  if (t >= link_down_until_) handleReceived(t);  // else the cable is cut: the bytes are lost
  if (!peer_stayed) {                            // the TCP client went away
    client_connected_ = false;
    controller_.endSession();
  }
}

void Emulator::handleReceived(double t) {
  rx_packets_.clear();
  receiver_.feed(rx_bytes_.data(), rx_bytes_.size(), rx_packets_);
  for (const Packet& p : rx_packets_) {
    if (faults_.discardIncoming()) {
      ++discarded_rx_;
      continue;
    }
    replies_.clear();
    controller_.onPacket(p, t, replies_);
    for (const Packet& reply : replies_) sendPacket(reply);
  }
}

void Emulator::run() {
  const double step_s = [this] {
    std::lock_guard<std::mutex> lock(mutex_);
    return controller_.params().step_s;
  }();
  while (running_) {
    endpoint_.wait(step_s);  // only this thread opens and closes the endpoint's fds
    std::lock_guard<std::mutex> lock(mutex_);
    const double t = now();
    serviceEndpoint(t);
    const double dt = std::min(t - last_step_s_, 0.1);
    last_step_s_ = t;
    controller_.tick(t, dt);
    if (controller_.sipDue(t) && t >= sip_stall_until_) sendPacket(controller_.sip());
  }
}

}  // namespace p3dx::arcos
