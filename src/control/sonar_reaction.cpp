#include "p3dx/control/sonar_reaction.hpp"

#include <cmath>
#include <cstdlib>

namespace p3dx::control {
namespace {

bool isSide(int i) {
  const int a = robot::kFrontSonarAnglesDeg[static_cast<std::size_t>(i)];
  return a == 90 || a == -90;
}

}  // namespace

double level2DistanceMm(int sonar_index, const SonarParams& params) {
  return isSide(sonar_index) ? params.level2_side_mm : params.level2_front_mm;
}

SonarReaction sonarReaction(const SonarRanges& ranges_m, const SonarParams& params) {
  SonarReaction out;
  double adjust_sum = 0.0;
  bool front_warning = false;  // any level 1 or 2 on a sonar other than +-90 deg
  bool side_level2 = false;
  bool left_level1 = false;
  bool right_level1 = false;
  for (int i = 0; i < robot::kNumFrontSonars; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double r = ranges_m[k];
    if (!std::isfinite(r) || r <= 0.0) continue;  // no echo
    const double reading_mm = r * 1000.0;
    const double level2_mm = level2DistanceMm(i, params);
    const int angle = robot::kFrontSonarAnglesDeg[k];
    std::int8_t level = 0;
    if (reading_mm < level2_mm) {
      level = 2;
      const double side = angle > 0 ? 1.0 : -1.0;
      adjust_sum += side * (135.0 - std::abs(angle)) * (level2_mm - reading_mm);
      ++out.contributing;
    } else if (reading_mm < params.level1_mm) {
      level = 1;
    }
    out.level[k] = level;
    if (level > out.overall) out.overall = level;
    if (level > 0) {
      if (!isSide(i)) {
        front_warning = true;
      } else if (level == 2) {
        side_level2 = true;
      } else if (angle > 0) {
        left_level1 = true;
      } else {
        right_level1 = true;
      }
    }
  }
  if (out.overall == 2) {
    out.v_scale = params.level2_v_factor;
  } else if (out.overall == 1) {
    out.v_scale = params.level1_v_factor;
  }
  if (out.contributing > 0) {
    out.sonar_adjust = adjust_sum / out.contributing;
    out.omega_correction = -params.gain * out.sonar_adjust;
  }
  if (!front_warning && !side_level2 && (left_level1 || right_level1)) {
    out.hold_heading = true;
    out.inhibit.no_left = left_level1;
    out.inhibit.no_right = right_level1;
  }
  return out;
}

}  // namespace p3dx::control
