#pragma once
/// @file
/// The odometry motion model of a differential-drive robot (Thrun, Burgard, Fox, "Probabilistic
/// Robotics", 2005, table 5.6, sample_motion_model_odometry), with the noise parameters and the
/// conventions of ROS AMCL's "diff" model (alpha1..alpha4; standard deviations, not variances;
/// backward motion handled; no initial rotation for tiny translations).

#include <random>

#include "p3dx/geometry/pose2.hpp"

namespace p3dx::localization {

/// Noise of the odometry motion model (AMCL odom_alpha1..4). Each alpha multiplies a squared
/// motion term inside a standard deviation (AMCL's convention), e.g. a straight move of t
/// metres gets a translation std of sqrt(alpha3) * t.
struct MotionNoise {
  double alpha1 = 0.05;  ///< rotation noise from rotation
  double alpha2 = 0.02;  ///< rotation noise from translation (rad^2/m^2)
  double alpha3 = 0.05;  ///< translation noise from translation
  double alpha4 = 0.02;  ///< translation noise from rotation (m^2/rad^2)
};

/// An odometry increment decomposed as rotate (rot1), translate (trans), rotate (rot2).
struct OdometryDelta {
  double rot1 = 0.0;   ///< rad
  double trans = 0.0;  ///< m, >= 0
  double rot2 = 0.0;   ///< rad
};

/// Decomposes the motion from odometry pose `from` to `to`. For trans < 0.01 m rot1 is 0 (the
/// heading change is all rot2), as AMCL does, so a turn on the spot is not split at random.
OdometryDelta decomposeOdometry(const geometry::Pose2& from, const geometry::Pose2& to);

/// Draws one pose after `delta` applied to `pose` with the given noise (std of each term:
/// rot1: sqrt(a1 r1^2 + a2 t^2), trans: sqrt(a3 t^2 + a4 (r1^2 + r2^2)), rot2: like rot1 with
/// r2). Rotation magnitudes use min(|r|, |pi - |r||) so driving backwards is not a half turn.
/// Real-time safe (no allocation).
geometry::Pose2 sampleMotionOdometry(const geometry::Pose2& pose, const OdometryDelta& delta,
                                     const MotionNoise& noise, std::mt19937_64& rng);

/// The standard deviations of sampleMotionOdometry's three terms for one increment: the same
/// for every particle, so a filter computes them once per update.
struct MotionStd {
  double rot1 = 0.0;   ///< rad
  double trans = 0.0;  ///< m
  double rot2 = 0.0;   ///< rad
};
MotionStd motionStd(const OdometryDelta& delta, const MotionNoise& noise);

/// `delta` applied to `pose` with the terms' errors drawn as std * n (n1, n2, n3 standard
/// normal draws): sampleMotionOdometry without the generator.
geometry::Pose2 applyMotion(const geometry::Pose2& pose, const OdometryDelta& delta,
                            const MotionStd& std, double n1, double n2, double n3);

}  // namespace p3dx::localization
