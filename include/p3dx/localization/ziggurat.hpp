#pragma once
/// @file
/// Standard normal draws by the ziggurat method (Marsaglia and Tsang, "The Ziggurat Method for
/// Generating Random Variables", J. Stat. Software 5(8), 2000), in Doornik's form ("An Improved
/// Ziggurat Method to Generate Normal Random Samples", 2005: 128 blocks, the block index and the
/// uniform from separate bits of the draw). About 99 % of draws cost one 64-bit output of the
/// generator and one comparison; std::normal_distribution's polar method costs a logarithm, a
/// square root and about 2.5 outputs per pair. The particle filter's motion model makes three
/// draws per particle and update.

#include <array>
#include <cmath>
#include <cstdint>

namespace p3dx::localization {

/// A standard normal generator over any 64-bit uniform random bit generator (std::mt19937_64).
/// The tables are its own (2 KiB), computed at construction; draws are real-time safe.
class ZigguratNormal {
 public:
  ZigguratNormal() {
    double f = std::exp(-0.5 * kR * kR);
    x_[0] = kV / f;  // the bottom block, with the tail: V / f(R)
    x_[1] = kR;
    x_[kBlocks] = 0.0;
    for (int i = 2; i < kBlocks; ++i) {
      x_[static_cast<std::size_t>(i)] = std::sqrt(-2.0 * std::log(kV / x_[i - 1] + f));
      f = std::exp(-0.5 * x_[static_cast<std::size_t>(i)] * x_[static_cast<std::size_t>(i)]);
    }
    for (std::size_t i = 0; i < static_cast<std::size_t>(kBlocks); ++i) r_[i] = x_[i + 1] / x_[i];
  }

  /// One draw of N(0, 1).
  template <typename Rng>
  double operator()(Rng& rng) const {
    while (true) {
      const std::uint64_t bits = rng();
      // Bits 11..63: a uniform in [-1, 1); bits 0..6: the block (disjoint bits: independent).
      const double u = static_cast<double>(bits >> 11) * 0x1.0p-52 - 1.0;
      const std::size_t i = bits & (kBlocks - 1);
      if (std::abs(u) < r_[i]) return u * x_[i];  // inside the block's rectangle
      if (i == 0) return tail(rng, u < 0.0);
      const double x = u * x_[i];  // in the wedge between the rectangle and the curve?
      const double f0 = std::exp(-0.5 * (x_[i] * x_[i] - x * x));
      const double f1 = std::exp(-0.5 * (x_[i + 1] * x_[i + 1] - x * x));
      if (f1 + open01(rng) * (f0 - f1) < 1.0) return x;
    }
  }

 private:
  static constexpr int kBlocks = 128;
  static constexpr double kR = 3.442619855899;       // start of the tail
  static constexpr double kV = 9.91256303526217e-3;  // area of each block

  // A uniform in (0, 1), never 0 (its logarithm is taken).
  template <typename Rng>
  static double open01(Rng& rng) {
    return (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53;
  }
  // The tail beyond kR (Marsaglia 1964), on the side `negative` says.
  template <typename Rng>
  static double tail(Rng& rng, bool negative) {
    double x = 0.0, y = 0.0;
    do {
      x = std::log(open01(rng)) / kR;
      y = std::log(open01(rng));
    } while (-2.0 * y < x * x);
    return negative ? x - kR : kR - x;
  }

  std::array<double, kBlocks + 1> x_{};  // the blocks' right edges
  std::array<double, kBlocks> r_{};      // x_[i + 1] / x_[i]: the part of block i under the curve
};

}  // namespace p3dx::localization
