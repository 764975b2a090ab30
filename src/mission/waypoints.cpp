// readWaypoints and startPose (include/p3dx/mission/waypoints.hpp): the waypoints file format.

#include "p3dx/mission/waypoints.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "p3dx/io/files.hpp"

namespace p3dx::mission {
namespace {

// Parses a whole token as a finite double.
bool parseNumber(const std::string& token, double& value) {
  char* end = nullptr;
  errno = 0;
  value = std::strtod(token.c_str(), &end);
  return !token.empty() && end == token.c_str() + token.size() && errno != ERANGE &&
         std::isfinite(value);
}

}  // namespace

std::vector<Eigen::Vector2d> readWaypoints(const std::string& path) {
  // A regular file of at most 1 MiB (a FIFO or /dev/zero is refused without blocking), at most
  // kMaxWaypoints points (docs/robustness.md).
  std::string text;
  try {
    text = io::readFile(path, io::kMaxTextFileBytes);
  } catch (const io::FileError& e) {
    throw std::runtime_error(std::string(e.what()) + " (cannot open the waypoints file)");
  }
  std::istringstream in(text);
  std::vector<Eigen::Vector2d> out;
  int previous_line = 0;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    std::string content = line.substr(0, line.find('#'));
    if (!content.empty() && content.back() == '\r') content.pop_back();
    std::istringstream is(content);
    std::vector<std::string> tokens;
    for (std::string t; is >> t;) tokens.push_back(t);
    if (tokens.empty()) continue;
    double x = 0.0;
    double y = 0.0;
    if (tokens.size() != 2 || !parseNumber(tokens[0], x) || !parseNumber(tokens[1], y)) {
      std::string shown = content;
      const auto b = shown.find_first_not_of(" \t");
      const auto e = shown.find_last_not_of(" \t");
      shown = shown.substr(b, e - b + 1);
      throw std::runtime_error(path + ":" + std::to_string(line_no) +
                               ": expected 'x y' (two numbers, metres), got '" + shown + "'");
    }
    const Eigen::Vector2d p(x, y);
    if (out.size() == kMaxWaypoints) {
      throw std::runtime_error(path + ":" + std::to_string(line_no) + ": more than " +
                               std::to_string(kMaxWaypoints) + " waypoints");
    }
    // A leg of zero length cannot be interpolated ("fewer than two distinct knots").
    if (!out.empty() && (p - out.back()).norm() < kMinWaypointSpacing) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "(%.2f, %.2f)", x, y);
      throw std::runtime_error(path + ":" + std::to_string(line_no) + ": waypoint " + buf +
                               " repeats the one on line " + std::to_string(previous_line) +
                               " (consecutive waypoints must differ)");
    }
    out.push_back(p);
    previous_line = line_no;
  }
  if (out.size() < 2) {
    throw std::runtime_error(path + ": " + std::to_string(out.size()) +
                             " waypoint(s), a mission needs at least 2");
  }
  return out;
}

geometry::Pose2 startPose(const std::vector<Eigen::Vector2d>& waypoints) {
  if (waypoints.size() < 2) {
    throw std::invalid_argument("a start pose needs at least 2 waypoints, got " +
                                std::to_string(waypoints.size()));
  }
  const Eigen::Vector2d d = waypoints[1] - waypoints[0];
  return {waypoints[0].x(), waypoints[0].y(), std::atan2(d.y(), d.x())};
}

}  // namespace p3dx::mission
