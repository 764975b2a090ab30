// readWaypoints and startPose (include/p3dx/mission/waypoints.hpp): the waypoints file format.

#include "p3dx/mission/waypoints.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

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
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open waypoints file");
  std::vector<Eigen::Vector2d> out;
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
    out.emplace_back(x, y);
  }
  if (in.bad()) throw std::runtime_error(path + ": read error");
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
