#pragma once
/// @file
/// One-dimensional piecewise cubic interpolation: MATLAB-compatible pchip (Fritsch and Carlson
/// 1980, with MATLAB's end-slope rule) and the cubic spline with not-a-knot end conditions
/// (de Boor; MATLAB's `spline(x, y)`). Pure functions; the results are immutable values.

#include <array>
#include <vector>

namespace p3dx::trajectory {

/// A piecewise cubic in MATLAB's `mkpp` form: on piece k, [breaks[k], breaks[k+1]],
/// p(x) = c0 + c1 h + c2 h^2 + c3 h^3 with h = x - breaks[k]. Outside the breaks the end pieces
/// extrapolate (as MATLAB's `ppval`). Thread-safe to read; real-time safe evaluation.
class PiecewiseCubic {
 public:
  using Coefs = std::array<double, 4>;  ///< c0, c1, c2, c3

  PiecewiseCubic() = default;
  /// @throws std::invalid_argument unless breaks are finite, strictly increasing, at least two,
  /// and coefs.size() == breaks.size() - 1.
  PiecewiseCubic(std::vector<double> breaks, std::vector<Coefs> coefs);

  /// Number of pieces (breaks().size() - 1).
  int pieces() const { return static_cast<int>(coefs_.size()); }
  const std::vector<double>& breaks() const { return breaks_; }
  const std::vector<Coefs>& coefs() const { return coefs_; }

  /// The piece holding x: the last k with breaks[k] <= x, clamped to [0, pieces() - 1].
  int pieceIndex(double x) const;

  /// Value, first and second derivative at x (piece chosen by pieceIndex).
  double value(double x) const { return value(x, pieceIndex(x)); }
  double derivative(double x) const { return derivative(x, pieceIndex(x)); }
  double secondDerivative(double x) const { return secondDerivative(x, pieceIndex(x)); }

  /// The same, evaluating the polynomial of a given piece (one-sided values at a break).
  /// Precondition: 0 <= piece < pieces().
  double value(double x, int piece) const;
  double derivative(double x, int piece) const;
  double secondDerivative(double x, int piece) const;

 private:
  std::vector<double> breaks_;
  std::vector<Coefs> coefs_;
};

/// The cubic Hermite interpolant with values y and slopes d at the knots x.
/// @throws std::invalid_argument for fewer than two knots, mismatched sizes, non-finite values
/// or x not strictly increasing.
PiecewiseCubic hermite(const std::vector<double>& x, const std::vector<double>& y,
                       const std::vector<double>& d);

/// The knot slopes of MATLAB's pchip: zero at local extrema and flat stretches, the weighted
/// harmonic mean of the neighbouring secants elsewhere (Fritsch and Carlson 1980, as in
/// Fritsch and Butland 1984), and MATLAB's three-point end rule (zero when its sign disagrees
/// with the end secant, limited to three times the end secant when the data turns).
/// Two knots give the straight line. @throws std::invalid_argument as hermite().
std::vector<double> pchipSlopes(const std::vector<double>& x, const std::vector<double>& y);

/// MATLAB's `pchip(x, y)`: shape-preserving, monotone on every interval where the data are,
/// never overshoots the knot values. @throws std::invalid_argument as hermite().
PiecewiseCubic pchip(const std::vector<double>& x, const std::vector<double>& y);

/// MATLAB's `spline(x, y)`: the C2 cubic spline with not-a-knot end conditions (the first two
/// and the last two pieces are one cubic each). It reproduces any cubic exactly for four or
/// more knots. Three knots give the parabola through them, two the straight line (as MATLAB).
/// @throws std::invalid_argument as hermite().
PiecewiseCubic notAKnotSpline(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace p3dx::trajectory
