#pragma once
/// @file
/// A planar curve through knots: x(u) and y(u) interpolated over the cumulative chord length u
/// (pchip or not-a-knot spline), with derivatives, curvature and dense sampling.

#include <vector>

#include <Eigen/Core>

#include "p3dx/trajectory/interpolation.hpp"

namespace p3dx::trajectory {

/// Which 1-D interpolant to use for x(u) and y(u).
enum class InterpMethod { kPchip, kSpline };

/// One point of a densely sampled curve.
struct CurvePoint {
  double u = 0.0;     ///< curve parameter (chord length), m
  int piece = 0;      ///< knot interval holding the point (knots piece and piece + 1)
  Eigen::Vector2d p;  ///< position, m
};

/// x(u), y(u) through the knots, u = cumulative chord length (u_0 = 0). Immutable value.
class PathCurve {
 public:
  /// Consecutive duplicate knots (closer than 1e-9 m) are dropped.
  /// @throws std::invalid_argument for fewer than two distinct knots or non-finite knots.
  PathCurve(const std::vector<Eigen::Vector2d>& knots, InterpMethod method);

  InterpMethod method() const { return method_; }
  /// The knots after dropping duplicates, and their parameters (chord length, m).
  const std::vector<Eigen::Vector2d>& knots() const { return knots_; }
  const std::vector<double>& knotParams() const { return u_; }
  /// Number of knot intervals.
  int pieces() const { return static_cast<int>(knots_.size()) - 1; }
  /// Parameter of the last knot (total chord length), m.
  double endParam() const { return u_.back(); }

  /// Position, first and second derivative with respect to u, evaluated on the given piece
  /// (one-sided at knots). Precondition: 0 <= piece < pieces().
  Eigen::Vector2d position(double u, int piece) const;
  Eigen::Vector2d derivative(double u, int piece) const;
  Eigen::Vector2d secondDerivative(double u, int piece) const;
  /// The same with the piece chosen from u.
  Eigen::Vector2d position(double u) const { return position(u, pieceIndex(u)); }
  int pieceIndex(double u) const { return x_.pieceIndex(u); }

  /// Signed curvature (1/m, positive turning left) at u on a piece; 0 where r'(u) = 0.
  double curvature(double u, int piece) const;

  /// Samples every piece with steps of at most max_step in u (>= 2 steps per piece); knots are
  /// included (a knot between two pieces appears once, as the start of the later piece).
  /// @throws std::invalid_argument for max_step <= 0.
  std::vector<CurvePoint> sample(double max_step) const;

 private:
  InterpMethod method_;
  std::vector<Eigen::Vector2d> knots_;
  std::vector<double> u_;
  PiecewiseCubic x_;
  PiecewiseCubic y_;
};

}  // namespace p3dx::trajectory
