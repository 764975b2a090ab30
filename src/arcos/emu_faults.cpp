#include "p3dx/arcos/emu_faults.hpp"

namespace p3dx::arcos {

void FaultInjector::configure(const FaultConfig& faults) {
  faults_ = faults;
  rng_.seed(faults.seed);
}

bool FaultInjector::draw(double fraction) {
  if (fraction <= 0.0) return false;  // no draw: a fault-free link uses no randomness
  std::uniform_real_distribution<double> u(0.0, 1.0);
  return u(rng_) < fraction;
}

bool FaultInjector::mangleOutgoing(std::vector<std::uint8_t>& bytes) {
  if (draw(faults_.drop_fraction)) return false;
  if (draw(faults_.corrupt_fraction)) {
    const std::size_t byte = rng_() % bytes.size();
    bytes[byte] ^= static_cast<std::uint8_t>(1u << (rng_() % 8));
  }
  if (draw(faults_.garbage_fraction)) {
    const std::vector<std::uint8_t> prefix = junk(1 + rng_() % 16);
    bytes.insert(bytes.begin(), prefix.begin(), prefix.end());
  }
  return true;
}

bool FaultInjector::discardIncoming() {
  return draw(faults_.input_corrupt_fraction);
}

std::vector<std::uint8_t> FaultInjector::junk(std::size_t n) {
  std::vector<std::uint8_t> bytes(n);
  for (auto& b : bytes) b = static_cast<std::uint8_t>(rng_() & 0xFF);
  return bytes;
}

}  // namespace p3dx::arcos
