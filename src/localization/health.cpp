#include "p3dx/localization/health.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace p3dx::localization {

const char* confidenceName(Confidence confidence) {
  switch (confidence) {
    case Confidence::kLocalized:
      return "localized";
    case Confidence::kUncertain:
      return "uncertain";
    case Confidence::kLost:
      return "lost";
  }
  return "unknown";
}

void validate(const ConfidenceParams& p) {
  auto require = [](bool ok, const char* field, double value, const char* what) {
    if (!ok) {
      throw std::invalid_argument(std::string("ConfidenceParams.") + field + " " + what + ", got " +
                                  std::to_string(value));
    }
  };
  require(p.uncertain_radius > 0.0, "uncertain_radius", p.uncertain_radius, "must be > 0");
  require(p.uncertain_weight >= 0.0 && p.uncertain_weight <= 1.0, "uncertain_weight",
          p.uncertain_weight, "must be in [0, 1]");
  require(p.lost_weight >= 0.0 && p.lost_weight <= p.uncertain_weight, "lost_weight", p.lost_weight,
          "must be in [0, uncertain_weight]");
  require(p.uncertain_ratio >= 0.0 && p.uncertain_ratio <= 1.0, "uncertain_ratio",
          p.uncertain_ratio, "must be in [0, 1]");
  require(p.lost_ratio >= 0.0 && p.lost_ratio <= p.uncertain_ratio, "lost_ratio", p.lost_ratio,
          "must be in [0, uncertain_ratio]");
}

Confidence assessConfidence(double position_radius, double cluster_weight, double ratio,
                            const ConfidenceParams& p) {
  if (cluster_weight < p.lost_weight || ratio < p.lost_ratio) return Confidence::kLost;
  if (!(position_radius <= p.uncertain_radius) || cluster_weight < p.uncertain_weight ||
      ratio < p.uncertain_ratio) {
    return Confidence::kUncertain;
  }
  return Confidence::kLocalized;
}

double speedScale(Confidence confidence, const SpeedScales& scales) {
  switch (confidence) {
    case Confidence::kLocalized:
      return 1.0;
    case Confidence::kUncertain:
      return scales.uncertain;
    case Confidence::kLost:
      return scales.lost;
  }
  return scales.lost;
}

bool validReset(const geometry::Pose2& robot_world, double std_x, double std_y, double std_theta) {
  const auto ok = [](double s) { return std::isfinite(s) && s >= 0.0; };
  return std::isfinite(robot_world.x) && std::isfinite(robot_world.y) &&
         std::isfinite(robot_world.theta) && ok(std_x) && ok(std_y) && ok(std_theta);
}

}  // namespace p3dx::localization
