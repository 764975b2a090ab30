#pragma once
/// @file
/// The reference point of the trajectory for the current pose: the original's nearest point,
/// searched in a bounded window forward from the last one, so that it never moves backwards nor
/// jumps to a later pass through the same corridor, in O(window) = O(1) per cycle. The time-
/// indexed alternative is also here. The daemon's loop uses the nearest point (the original's
/// choice); the time index is for tests and for comparisons.

#include <cstddef>

#include "p3dx/geometry/pose2.hpp"
#include "p3dx/trajectory/trajectory.hpp"

namespace p3dx::control {

/// The only state of the search, owned by the loop: the index of the last nearest sample.
struct NearestPointState {
  std::size_t index = 0;
};

/// The search window ahead of the last index. The search stops at whichever bound comes first.
struct NearestPointParams {
  std::size_t window_samples = 40;  ///< samples examined after the last index (>= 1)
  double window_distance = 2.0;     ///< m of arc length ahead of the last index; <= 0: no bound
};

/// Result of one search.
struct NearestPointResult {
  NearestPointState state;  ///< new state: index >= the old one
  double distance = 0.0;    ///< m, pose to that sample
};

/// Forward windowed nearest-point search: among the samples index .. index + window_samples
/// whose arc length s is within window_distance of the last one, the first of minimum distance
/// to `pose`. A later pass through the same place is never chosen when it lies more than
/// window_distance further along the trajectory (or beyond window_samples samples): a lap is
/// tens of metres. The state's index is clamped to the trajectory. An empty trajectory returns
/// index 0 and distance 0. Real-time safe.
NearestPointResult nearestPoint(const NearestPointState& state,
                                const trajectory::Trajectory& trajectory,
                                const geometry::Pose2& pose, const NearestPointParams& params);

/// Time-indexed reference: the last sample with t <= `t` (0 before the start, the last sample
/// after the end), searched forward from `hint` (amortised O(1) for increasing t; falls back to
/// a binary search when t is before the hint's sample).
std::size_t timeIndex(const trajectory::Trajectory& trajectory, double t, std::size_t hint = 0);

}  // namespace p3dx::control
