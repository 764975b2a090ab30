#include "p3dx/trajectory/interpolation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace p3dx::trajectory {
namespace {

void checkKnots(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() < 2) throw std::invalid_argument("interpolation needs at least two knots");
  if (x.size() != y.size()) {
    throw std::invalid_argument("interpolation: " + std::to_string(x.size()) + " abscissae but " +
                                std::to_string(y.size()) + " values");
  }
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) {
      throw std::invalid_argument("interpolation: non-finite knot " + std::to_string(i));
    }
    if (i > 0 && !(x[i] > x[i - 1])) {
      throw std::invalid_argument("interpolation: abscissae not strictly increasing at knot " +
                                  std::to_string(i));
    }
  }
}

double sign(double v) {
  return (v > 0.0) - (v < 0.0);
}

// MATLAB's pchipend: one-sided three-point estimate, shape-preserving.
double pchipEnd(double h1, double h2, double del1, double del2) {
  double d = ((2.0 * h1 + h2) * del1 - h1 * del2) / (h1 + h2);
  if (sign(d) != sign(del1)) {
    d = 0.0;
  } else if (sign(del1) != sign(del2) && std::abs(d) > std::abs(3.0 * del1)) {
    d = 3.0 * del1;
  }
  return d;
}

}  // namespace

PiecewiseCubic::PiecewiseCubic(std::vector<double> breaks, std::vector<Coefs> coefs)
    : breaks_(std::move(breaks)), coefs_(std::move(coefs)) {
  if (breaks_.size() < 2 || coefs_.size() + 1 != breaks_.size()) {
    throw std::invalid_argument("PiecewiseCubic: need n >= 2 breaks and n - 1 pieces");
  }
  for (std::size_t i = 0; i < breaks_.size(); ++i) {
    if (!std::isfinite(breaks_[i]) || (i > 0 && !(breaks_[i] > breaks_[i - 1]))) {
      throw std::invalid_argument("PiecewiseCubic: breaks not finite and strictly increasing");
    }
  }
}

int PiecewiseCubic::pieceIndex(double x) const {
  const auto it = std::upper_bound(breaks_.begin(), breaks_.end(), x);
  const int k = static_cast<int>(it - breaks_.begin()) - 1;
  return std::clamp(k, 0, pieces() - 1);
}

double PiecewiseCubic::value(double x, int piece) const {
  const Coefs& c = coefs_[static_cast<std::size_t>(piece)];
  const double h = x - breaks_[static_cast<std::size_t>(piece)];
  return c[0] + h * (c[1] + h * (c[2] + h * c[3]));
}

double PiecewiseCubic::derivative(double x, int piece) const {
  const Coefs& c = coefs_[static_cast<std::size_t>(piece)];
  const double h = x - breaks_[static_cast<std::size_t>(piece)];
  return c[1] + h * (2.0 * c[2] + h * 3.0 * c[3]);
}

double PiecewiseCubic::secondDerivative(double x, int piece) const {
  const Coefs& c = coefs_[static_cast<std::size_t>(piece)];
  const double h = x - breaks_[static_cast<std::size_t>(piece)];
  return 2.0 * c[2] + 6.0 * c[3] * h;
}

PiecewiseCubic hermite(const std::vector<double>& x, const std::vector<double>& y,
                       const std::vector<double>& d) {
  checkKnots(x, y);
  if (d.size() != x.size()) throw std::invalid_argument("hermite: slopes size mismatch");
  std::vector<PiecewiseCubic::Coefs> coefs(x.size() - 1);
  for (std::size_t k = 0; k + 1 < x.size(); ++k) {
    const double h = x[k + 1] - x[k];
    const double del = (y[k + 1] - y[k]) / h;
    coefs[k] = {y[k], d[k], (3.0 * del - 2.0 * d[k] - d[k + 1]) / h,
                (d[k] - 2.0 * del + d[k + 1]) / (h * h)};
  }
  return PiecewiseCubic(x, std::move(coefs));
}

std::vector<double> pchipSlopes(const std::vector<double>& x, const std::vector<double>& y) {
  checkKnots(x, y);
  const std::size_t n = x.size();
  std::vector<double> h(n - 1);
  std::vector<double> del(n - 1);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    h[k] = x[k + 1] - x[k];
    del[k] = (y[k + 1] - y[k]) / h[k];
  }
  std::vector<double> d(n, 0.0);
  if (n == 2) {
    d[0] = d[1] = del[0];
    return d;
  }
  for (std::size_t k = 0; k + 2 < n; ++k) {
    if (sign(del[k]) * sign(del[k + 1]) > 0.0) {
      // Brodlie's weighted harmonic mean, as MATLAB's pchip.
      const double hs = h[k] + h[k + 1];
      const double w1 = (h[k] + hs) / (3.0 * hs);
      const double w2 = (hs + h[k + 1]) / (3.0 * hs);
      const double dmax = std::max(std::abs(del[k]), std::abs(del[k + 1]));
      const double dmin = std::min(std::abs(del[k]), std::abs(del[k + 1]));
      d[k + 1] = dmin / (w1 * (del[k] / dmax) + w2 * (del[k + 1] / dmax));
    }
  }
  d[0] = pchipEnd(h[0], h[1], del[0], del[1]);
  d[n - 1] = pchipEnd(h[n - 2], h[n - 3], del[n - 2], del[n - 3]);
  return d;
}

PiecewiseCubic pchip(const std::vector<double>& x, const std::vector<double>& y) {
  return hermite(x, y, pchipSlopes(x, y));
}

PiecewiseCubic notAKnotSpline(const std::vector<double>& x, const std::vector<double>& y) {
  checkKnots(x, y);
  const std::size_t n = x.size();
  if (n == 2) return pchip(x, y);  // the straight line
  std::vector<double> dx(n - 1);
  std::vector<double> del(n - 1);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    dx[k] = x[k + 1] - x[k];
    del[k] = (y[k + 1] - y[k]) / dx[k];
  }
  if (n == 3) {
    // The parabola through the three points (MATLAB), kept as two pieces so the knots stay
    // breaks: p(t) = y0 + del0 (t - x0) + c (t - x0)(t - x1).
    const double c = (del[1] - del[0]) / (x[2] - x[0]);
    const double d0 = del[0] - c * dx[0];
    const double d1 = del[0] + c * dx[0];
    const double d2 = d1 + 2.0 * c * dx[1];
    return hermite(x, y, {d0, d1, d2});
  }
  // Slopes s: interior rows enforce C2; rows 0 and n-1 are not-a-knot (C3 at x1 and x[n-2]).
  // Subtracting row 0 from row 1 and row n-1 from row n-2 leaves a diagonally dominant
  // tridiagonal system in s[1..n-2] (solved by the Thomas algorithm without pivoting).
  std::vector<double> b(n, 0.0);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    b[i] = 3.0 * (dx[i] * del[i - 1] + dx[i - 1] * del[i]);
  }
  const double x31 = x[2] - x[0];
  const double xn = x[n - 1] - x[n - 3];
  b[0] = ((dx[0] + 2.0 * x31) * dx[1] * del[0] + dx[0] * dx[0] * del[1]) / x31;
  b[n - 1] =
      (dx[n - 2] * dx[n - 2] * del[n - 3] + (2.0 * xn + dx[n - 2]) * dx[n - 3] * del[n - 2]) / xn;
  const std::size_t m = n - 2;  // unknowns s[1..n-2]
  std::vector<double> lo(m, 0.0);
  std::vector<double> di(m, 0.0);
  std::vector<double> up(m, 0.0);
  std::vector<double> r(m, 0.0);
  for (std::size_t j = 0; j < m; ++j) {
    const std::size_t i = j + 1;
    lo[j] = dx[i];
    di[j] = 2.0 * (dx[i - 1] + dx[i]);
    up[j] = dx[i - 1];
    r[j] = b[i];
  }
  // Row 1 minus row 0 (both have dx[1] * s[0]).
  di[0] -= x31;
  r[0] -= b[0];
  lo[0] = 0.0;
  // Row n-2 minus row n-1 (both have dx[n-3] * s[n-1]).
  di[m - 1] -= xn;
  r[m - 1] -= b[n - 1];
  up[m - 1] = 0.0;
  for (std::size_t j = 1; j < m; ++j) {
    const double w = lo[j] / di[j - 1];
    di[j] -= w * up[j - 1];
    r[j] -= w * r[j - 1];
  }
  std::vector<double> s(n, 0.0);
  s[m] = r[m - 1] / di[m - 1];
  for (std::size_t j = m - 1; j-- > 0;) {
    s[j + 1] = (r[j] - up[j] * s[j + 2]) / di[j];
  }
  s[0] = (b[0] - x31 * s[1]) / dx[1];
  s[n - 1] = (b[n - 1] - xn * s[n - 2]) / dx[n - 3];
  return hermite(x, y, s);
}

}  // namespace p3dx::trajectory
