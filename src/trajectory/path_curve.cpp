#include "p3dx/trajectory/path_curve.hpp"

#include <cmath>
#include <stdexcept>

namespace p3dx::trajectory {

PathCurve::PathCurve(const std::vector<Eigen::Vector2d>& knots, InterpMethod method)
    : method_(method) {
  for (const Eigen::Vector2d& k : knots) {
    if (!k.allFinite()) throw std::invalid_argument("PathCurve: non-finite knot");
    if (!knots_.empty() && (k - knots_.back()).norm() < 1e-9) continue;
    knots_.push_back(k);
  }
  if (knots_.size() < 2) throw std::invalid_argument("PathCurve: fewer than two distinct knots");
  u_.assign(knots_.size(), 0.0);
  std::vector<double> xs(knots_.size());
  std::vector<double> ys(knots_.size());
  for (std::size_t i = 0; i < knots_.size(); ++i) {
    if (i > 0) u_[i] = u_[i - 1] + (knots_[i] - knots_[i - 1]).norm();
    xs[i] = knots_[i].x();
    ys[i] = knots_[i].y();
  }
  if (method == InterpMethod::kPchip) {
    x_ = pchip(u_, xs);
    y_ = pchip(u_, ys);
  } else {
    x_ = notAKnotSpline(u_, xs);
    y_ = notAKnotSpline(u_, ys);
  }
}

Eigen::Vector2d PathCurve::position(double u, int piece) const {
  return {x_.value(u, piece), y_.value(u, piece)};
}

Eigen::Vector2d PathCurve::derivative(double u, int piece) const {
  return {x_.derivative(u, piece), y_.derivative(u, piece)};
}

Eigen::Vector2d PathCurve::secondDerivative(double u, int piece) const {
  return {x_.secondDerivative(u, piece), y_.secondDerivative(u, piece)};
}

double PathCurve::curvature(double u, int piece) const {
  const Eigen::Vector2d d1 = derivative(u, piece);
  const Eigen::Vector2d d2 = secondDerivative(u, piece);
  const double speed = d1.norm();
  if (speed < 1e-12) return 0.0;
  return (d1.x() * d2.y() - d1.y() * d2.x()) / (speed * speed * speed);
}

std::vector<CurvePoint> PathCurve::sample(double max_step) const {
  if (!(max_step > 0.0)) throw std::invalid_argument("PathCurve::sample: max_step must be > 0");
  auto stepsOf = [&](int k) {
    const double h = u_[static_cast<std::size_t>(k) + 1] - u_[static_cast<std::size_t>(k)];
    return std::max(2, static_cast<int>(std::ceil(h / max_step)));
  };
  std::size_t count = 1;
  for (int k = 0; k < pieces(); ++k) count += static_cast<std::size_t>(stepsOf(k));
  std::vector<CurvePoint> out;
  out.reserve(count);  // a long mission has 10^5 points: no copies while growing
  for (int k = 0; k < pieces(); ++k) {
    const double u0 = u_[static_cast<std::size_t>(k)];
    const double h = u_[static_cast<std::size_t>(k) + 1] - u0;
    const int steps = stepsOf(k);
    for (int j = 0; j < steps; ++j) {
      const double u = u0 + h * j / steps;
      out.push_back({u, k, position(u, k)});
    }
  }
  const int last = pieces() - 1;
  out.push_back({u_.back(), last, knots_.back()});
  return out;
}

}  // namespace p3dx::trajectory
