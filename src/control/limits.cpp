#include "p3dx/control/limits.hpp"

#include <algorithm>
#include <cmath>

namespace p3dx::control {

Twist applyLimits(const Twist& desired, const Twist& previous, double dt,
                  const VelocityLimits& limits) {
  Twist out = desired;
  if (std::abs(out.omega) > limits.omega_max) {
    const double factor = limits.omega_max / std::abs(out.omega);
    out.omega = std::copysign(limits.omega_max, out.omega);
    if (limits.preserve_curvature) out.v *= factor;
  }
  out.v = std::clamp(out.v, -limits.v_max, limits.v_max);
  if (dt > 0.0) {
    const double dv = limits.accel_max * dt;
    const double dw = limits.alpha_max * dt;
    out.v = std::clamp(out.v, previous.v - dv, previous.v + dv);
    out.omega = std::clamp(out.omega, previous.omega - dw, previous.omega + dw);
  }
  return out;
}

}  // namespace p3dx::control
