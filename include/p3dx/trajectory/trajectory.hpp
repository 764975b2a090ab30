#pragma once
/// @file
/// A time-stamped reference trajectory, the contract between planner and controller.

#include <cstddef>
#include <iosfwd>
#include <stdexcept>
#include <string>
#include <vector>

namespace p3dx::trajectory {

/// One reference sample. theta is the heading of motion; omega is consistent with the theta
/// samples (d theta / dt); curvature = omega / v where v > 0; s is arc length from the start.
struct Sample {
  double t = 0.0;          ///< s
  double x = 0.0;          ///< m, world frame
  double y = 0.0;          ///< m
  double theta = 0.0;      ///< rad
  double v = 0.0;          ///< m/s
  double omega = 0.0;      ///< rad/s
  double curvature = 0.0;  ///< 1/m
  double s = 0.0;          ///< m
};

using Trajectory = std::vector<Sample>;

class TrajectoryError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Writes the header `t,x,y,theta,v,omega,curvature,s` and one line per sample.
void writeCsv(std::ostream& out, const Trajectory& trajectory);
/// The same CSV as one string.
std::string csvText(const Trajectory& trajectory);

/// Largest trajectory CSV readCsv accepts, bytes: about 800 000 samples, 28 km of path at the
/// planner's sample spacing.
inline constexpr std::size_t kMaxCsvBytes = 64u << 20;

/// Reads a CSV written by writeCsv (or any CSV whose first six columns are t,x,y,theta,v,omega).
/// @throws TrajectoryError naming the file and line for malformed content, non-increasing t,
/// or fewer than two samples; naming the file when it is not a regular file (a FIFO, a device,
/// a directory) or is larger than kMaxCsvBytes.
Trajectory readCsv(const std::string& path);

}  // namespace p3dx::trajectory
