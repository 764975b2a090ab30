#pragma once
/// @file
/// Resampling of a weighted particle set.

#include <cstddef>
#include <random>
#include <vector>

namespace p3dx::localization {

/// Effective sample size 1 / sum(w_i^2) of normalised weights (Kong, Liu, Wong 1994); 0 for an
/// empty set.
double effectiveSampleSize(const std::vector<double>& normalized_weights);

/// Low-variance (systematic) resampling (Thrun, Burgard, Fox 2005, table 4.4): `count` indices
/// into `weights` (non-negative, any positive sum), particle i drawn floor or ceil of
/// count * w_i / sum(w) times. One random number. Output sorted ascending. Empty when the sum
/// is not positive. Writes into `indices` (reused: no allocation once it has the capacity).
void lowVarianceResample(const std::vector<double>& weights, std::size_t count,
                         std::mt19937_64& rng, std::vector<std::size_t>& indices);

/// The KLD-sampling bound (Fox 2003): the number of particles so that, with probability
/// 1 - delta, the K-L divergence between the sample-based and the true posterior is below
/// epsilon, for k occupied histogram bins. `z` is the upper 1 - delta quantile of N(0, 1).
/// Returns 1 for k <= 1.
std::size_t kldBound(std::size_t k, double epsilon, double z);

}  // namespace p3dx::localization
