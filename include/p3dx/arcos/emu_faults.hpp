#pragma once
/// @file
/// Fault injection of the emulator's link: bit flips, drops and junk on what it sends, discarded
/// packets on what it receives. Deterministic for a seed. Not thread-safe.

#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

namespace p3dx::arcos {

/// Fault injection, applied per packet. Randomness from `seed` (deterministic sequence).
struct FaultConfig {
  double corrupt_fraction = 0.0;        ///< outgoing packets with one bit flipped
  double drop_fraction = 0.0;           ///< outgoing packets not sent
  double garbage_fraction = 0.0;        ///< outgoing packets preceded by 1..16 random bytes
  double input_corrupt_fraction = 0.0;  ///< incoming packets discarded as if corrupted
  std::uint32_t seed = 1;
};

/// Draws the faults of a FaultConfig.
class FaultInjector {
 public:
  /// Replaces the configuration and reseeds.
  void configure(const FaultConfig& faults);
  /// Applies the outgoing faults to one encoded packet (a bit flip, junk in front); false when
  /// the packet is to be dropped.
  bool mangleOutgoing(std::vector<std::uint8_t>& bytes);
  /// True when a received packet is to be discarded as if its checksum had failed.
  bool discardIncoming();
  /// n random bytes.
  std::vector<std::uint8_t> junk(std::size_t n);

 private:
  bool draw(double fraction);

  FaultConfig faults_;
  std::mt19937 rng_{1};
};

}  // namespace p3dx::arcos
