#pragma once
/// @file
/// The sine and cosine of an angle together, inline, for the hot loops that need them once per
/// particle (localization): glibc's sincos takes a slow, exact path check on every call that
/// costs several times this. The kernels are fdlibm's (Sun Microsystems, 1993: k_sin.c,
/// k_cos.c, minimax polynomials on [-pi/4, pi/4], error below 1 ulp there) after a two-part
/// Cody-Waite reduction by pi/2; within 2e-16 of std::sin / std::cos for |angle| <= 1e5 rad
/// (headings, turns), which is all they are used for; beyond that, std::sin and std::cos.

#include <cmath>

namespace p3dx::geometry {

/// Sets s = sin(angle), c = cos(angle) (angle in rad). Real-time safe.
inline void sinCos(double angle, double& s, double& c) {
  if (!(std::abs(angle) <= 1e5)) {  // also NaN
    s = std::sin(angle);
    c = std::cos(angle);
    return;
  }
  constexpr double kTwoOverPi = 6.36619772367581382433e-01;
  constexpr double kPio2Hi = 1.57079632673412561417e+00;  // the first 33 bits of pi/2
  constexpr double kPio2Lo = 6.07710050650619224932e-11;  // pi/2 - kPio2Hi
  // The nearest integer, in the default rounding mode, without a libm call (the baseline x86-64
  // instruction set has no rounding instruction).
  constexpr double kRound = 6755399441055744.0;  // 1.5 * 2^52
  const double k = (angle * kTwoOverPi + kRound) - kRound;
  const double r = (angle - k * kPio2Hi) - k * kPio2Lo;
  const double z = r * r;
  const double sr =
      r + r * z *
              (-1.66666666666666324348e-01 +
               z * (8.33333333332248946124e-03 +
                    z * (-1.98412698298579493134e-04 +
                         z * (2.75573137070700676789e-06 + z * (-2.50507602534068634195e-08 +
                                                                z * 1.58969099521155010221e-10)))));
  const double cr =
      1.0 - 0.5 * z +
      z * z *
          (4.16666666666666019037e-02 +
           z * (-1.38888888888741095749e-03 +
                z * (2.48015872894767294178e-05 +
                     z * (-2.75573143513906633035e-07 +
                          z * (2.08757232129817482790e-09 + z * -1.13596475577881948265e-11)))));
  switch (static_cast<long>(k) & 3) {
    case 0:
      s = sr;
      c = cr;
      break;
    case 1:
      s = cr;
      c = -sr;
      break;
    case 2:
      s = -sr;
      c = -cr;
      break;
    default:
      s = -cr;
      c = sr;
      break;
  }
}

}  // namespace p3dx::geometry
