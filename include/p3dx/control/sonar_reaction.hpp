#pragma once
/// @file
/// The sonar reactions of table 1 of the original work, on the 8 front sonars (index 0 = +90
/// deg, robot::kFrontSonarAnglesDeg). Distances are millimetres, as in the original; the input
/// ranges are metres (robot::RobotState). Pure function; real-time safe.
///
/// Table 1 (a reading strictly below a level's distance is in that level):
/// | level | distance                                   | reaction                              |
/// |-------|--------------------------------------------|---------------------------------------|
/// | 1     | 450 mm, every front sonar                  | v_ref x 0.5                           |
/// | 2     | 250 mm at +-90 deg, 350 mm for the others  | v_ref x 0.25 and turn away            |
/// | hold  | a +-90 deg sonar in level 1, no other      | hold the heading: no correction       |
/// |       | sonar in level 1 or 2                      | towards that wall                     |
///
/// Turn away: sonar_adjust = (1 / n) sum over the n sonars in level 2 of
/// side_i (135 - |angle_i|) (level2_i - reading_i), side = +1 for the left sonars (angle > 0),
/// -1 for the right ones; the omega correction is -gain * sonar_adjust, so an obstacle on the
/// left (sonar_adjust > 0) turns the robot right (negative omega).

#include <array>
#include <cstdint>

#include "p3dx/control/tracking_law.hpp"
#include "p3dx/robot/p3dx_params.hpp"

namespace p3dx::control {

/// Thresholds and gains of the sonar reactions.
struct SonarParams {
  double level1_mm = 450.0;        ///< level 1 for every front sonar
  double level2_side_mm = 250.0;   ///< level 2 for the +-90 deg sonars
  double level2_front_mm = 350.0;  ///< level 2 for the others
  double gain = 2.0e-5;            ///< rad/s per deg*mm of averaged sonar_adjust
  double level1_v_factor = 0.5;    ///< v_ref scale in level 1
  double level2_v_factor = 0.25;   ///< v_ref scale in level 2
};

/// Ranges of the 8 front sonars, metres, index 0 = +90 deg. A non-finite or non-positive
/// reading counts as no echo.
using SonarRanges = std::array<double, robot::kNumFrontSonars>;

/// What the sonars ask of the loop.
struct SonarReaction {
  std::array<std::int8_t, robot::kNumFrontSonars> level{};  ///< 0, 1 or 2 per sonar
  int overall = 0;                                          ///< max of the levels
  double v_scale = 1.0;           ///< 1, level1_v_factor or level2_v_factor
  double sonar_adjust = 0.0;      ///< deg*mm, + = obstacle on the left (averaged)
  int contributing = 0;           ///< sonars in level 2
  double omega_correction = 0.0;  ///< rad/s to add to omega: -gain * sonar_adjust
  bool hold_heading = false;      ///< the +-90 deg rule fired
  TurnInhibit inhibit;            ///< which side's correction the law must drop (hold heading)
};

/// Level-2 distance of sonar i, mm.
double level2DistanceMm(int sonar_index, const SonarParams& params);

/// Table 1 applied to one set of readings.
SonarReaction sonarReaction(const SonarRanges& ranges_m, const SonarParams& params);

}  // namespace p3dx::control
