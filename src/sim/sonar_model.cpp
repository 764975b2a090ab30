#include "p3dx/sim/sonar_model.hpp"

#include <algorithm>
#include <cmath>

namespace p3dx::sim {

double sonarRangeExact(const World& world, const geometry::Pose2& pose,
                       const geometry::Pose2& mount, const SonarParams& params) {
  const geometry::Pose2 sensor = geometry::compose(pose, mount);
  const Eigen::Vector2d origin(sensor.x, sensor.y);
  const int n = std::max(1, params.rays);
  double best = params.max_range;
  for (int i = 0; i < n; ++i) {
    const double offset =
        n == 1 ? 0.0 : -params.half_angle + 2.0 * params.half_angle * double(i) / (n - 1);
    const RayHit hit = world.castRay(origin, sensor.theta + offset, best);
    if (!hit.hit || hit.incidence > params.max_incidence) continue;
    best = std::min(best, hit.range);
  }
  return best >= params.max_range ? params.max_range : std::max(best, params.min_range);
}

double sonarRangeNoisy(const World& world, const geometry::Pose2& pose,
                       const geometry::Pose2& mount, const SonarParams& params,
                       std::mt19937_64& rng) {
  // Draw the random numbers unconditionally so the stream does not depend on the geometry.
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double z = normal(rng);
  const double u = uniform(rng);
  const double exact = sonarRangeExact(world, pose, mount, params);
  if (exact >= params.max_range || u < params.dropout) return params.max_range;
  const double sigma = params.noise_sigma + params.noise_relative * exact;
  const double r = exact + sigma * z;
  return std::clamp(r, params.min_range, params.max_range);
}

}  // namespace p3dx::sim
