#include "p3dx/trajectory/time_parameterization.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "p3dx/geometry/pose2.hpp"

namespace p3dx::trajectory {
namespace {

using geometry::wrapAngle;

// The fine grid: curve points with one-sided headings of each interval and its length.
struct Grid {
  std::vector<CurvePoint> pts;
  std::vector<double> th_start;  // continuous heading at the start of interval j
  std::vector<double> th_end;    // ... at its end
  std::vector<double> dsigma;    // arc length of interval j
  std::vector<double> dtheta;    // total heading change inside interval j
  std::vector<double> turn;      // in-place turn before interval j (0 unless a corner)
};

// Heading of motion at u on a piece; at a stationary point (r' = 0) the one-sided limit,
// looking `toward` (+1 later, -1 earlier) into the interval of length h.
double rawHeading(const PathCurve& c, double u, int piece, double toward, double h,
                  const Eigen::Vector2d& chord) {
  Eigen::Vector2d d = c.derivative(u, piece);
  if (d.norm() < 1e-9) d = c.derivative(u + toward * 1e-6 * h, piece);
  if (d.norm() < 1e-15) d = chord;
  return std::atan2(d.y(), d.x());
}

// Net and total heading change along [ua, ub] on a piece, from the raw headings at its ends:
// bisects where the heading turns fast (near-cusps of a spline), so neither is aliased.
void headingChange(const PathCurve& c, int piece, double ua, double ub, double tha, double thb,
                   int depth, double& net, double& var) {
  const double um = 0.5 * (ua + ub);
  const Eigen::Vector2d chord = c.position(ub, piece) - c.position(ua, piece);
  const double thm = rawHeading(c, um, piece, +1.0, ub - ua, chord);
  const double d1 = wrapAngle(thm - tha);
  const double d2 = wrapAngle(thb - thm);
  if (depth == 0 || std::abs(d1) + std::abs(d2) < 0.05) {
    net += d1 + d2;
    var += std::abs(d1) + std::abs(d2);
    return;
  }
  headingChange(c, piece, ua, um, tha, thm, depth - 1, net, var);
  headingChange(c, piece, um, ub, thm, thb, depth - 1, net, var);
}

Grid buildGrid(const PathCurve& curve, double step) {
  if (curve.endParam() / step > static_cast<double>(kMaxGridPoints)) {
    std::ostringstream os;
    os << "time parameterisation: a " << curve.endParam() << " m path at a " << step
       << " m grid step exceeds " << kMaxGridPoints << " grid points";
    throw TrajectoryError(os.str());
  }
  Grid g;
  g.pts = curve.sample(step);
  const std::size_t n = g.pts.size() - 1;  // intervals
  g.th_start.resize(n);
  g.th_end.resize(n);
  g.dsigma.resize(n);
  g.dtheta.resize(n);
  g.turn.assign(n + 1, 0.0);
  for (std::size_t j = 0; j < n; ++j) {
    const CurvePoint& a = g.pts[j];
    const CurvePoint& b = g.pts[j + 1];
    const double h = b.u - a.u;
    const Eigen::Vector2d pm = curve.position(0.5 * (a.u + b.u), a.piece);
    const Eigen::Vector2d chord = b.p - a.p;
    const double raw_start = rawHeading(curve, a.u, a.piece, +1.0, h, chord);
    const double raw_end = rawHeading(curve, b.u, a.piece, -1.0, h, chord);
    double start = raw_start;
    if (j > 0) {
      const double jump = wrapAngle(raw_start - g.th_end[j - 1]);
      start = g.th_end[j - 1] + jump;
      // A tangent discontinuity (pchip's stationary knot): turn in place there.
      if (a.piece != g.pts[j - 1].piece && std::abs(jump) > 1e-4) g.turn[j] = jump;
    }
    double net = 0.0;
    double var = 0.0;
    headingChange(curve, a.piece, a.u, b.u, raw_start, raw_end, 20, net, var);
    g.th_start[j] = start;
    g.th_end[j] = start + net;
    g.dsigma[j] = (pm - a.p).norm() + (b.p - pm).norm();
    g.dtheta[j] = var;
  }
  return g;
}

struct Profile {
  std::vector<double> v;      // node speeds
  std::vector<double> t;      // node times (arrival; an in-place turn follows arrival)
  std::vector<double> sigma;  // node arc lengths
  double t_end = 0.0;
};

Profile speedProfile(const Grid& g, const TimingParams& p, double omega_eff) {
  const std::size_t n = g.dsigma.size();
  std::vector<double> cap(n);
  for (std::size_t j = 0; j < n; ++j) {
    cap[j] = p.speed;
    if (g.dtheta[j] > 0.0) cap[j] = std::min(cap[j], omega_eff * g.dsigma[j] / g.dtheta[j]);
  }
  Profile pr;
  pr.v.assign(n + 1, 0.0);
  for (std::size_t i = 1; i < n; ++i) {
    pr.v[i] = g.turn[i] != 0.0 ? 0.0 : std::min(cap[i - 1], cap[i]);
  }
  for (std::size_t i = 1; i <= n; ++i) {
    pr.v[i] = std::min(pr.v[i],
                       std::sqrt(pr.v[i - 1] * pr.v[i - 1] + 2.0 * p.max_accel * g.dsigma[i - 1]));
  }
  for (std::size_t i = n; i-- > 0;) {
    pr.v[i] =
        std::min(pr.v[i], std::sqrt(pr.v[i + 1] * pr.v[i + 1] + 2.0 * p.max_accel * g.dsigma[i]));
  }
  pr.t.assign(n + 1, 0.0);
  pr.sigma.assign(n + 1, 0.0);
  double t = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    t += std::abs(g.turn[j]) / omega_eff;  // in-place turn at node j (0 elsewhere)
    pr.t[j] = t;                           // departure from node j
    const double vs = pr.v[j] + pr.v[j + 1];
    if (g.dsigma[j] > 0.0) {
      if (!(vs > 0.0)) throw TrajectoryError("time parameterisation: zero speed on the path");
      t += 2.0 * g.dsigma[j] / vs;
    }
    pr.sigma[j + 1] = pr.sigma[j] + g.dsigma[j];
  }
  pr.t[n] = t;
  pr.t_end = t;
  return pr;
}

Trajectory sampleProfile(const PathCurve& curve, const Grid& g, const Profile& pr,
                         const TimingParams& p, double omega_eff) {
  const std::size_t n = g.dsigma.size();
  // Checked before allocating: --dt 1e-6 on a long lap would be billions of samples.
  const double count = pr.t_end / p.dt + 2.0;
  if (!(count <= static_cast<double>(kMaxTrajectorySamples))) {
    std::ostringstream os;
    os << "time parameterisation: " << pr.t_end << " s at dt " << p.dt << " s is "
       << static_cast<double>(count) << " samples, more than the cap of " << kMaxTrajectorySamples;
    throw TrajectoryError(os.str());
  }
  std::vector<double> times;
  times.reserve(static_cast<std::size_t>(count));
  for (long k = 0;; ++k) {
    const double tk = static_cast<double>(k) * p.dt;
    if (k > 0 && tk >= pr.t_end - 2e-6) break;  // distinct at 6 decimals
    times.push_back(tk);
  }
  times.push_back(pr.t_end);

  Trajectory traj;
  traj.reserve(times.size());
  std::vector<double> theta;  // continuous
  theta.reserve(times.size());
  std::size_t j = 0;  // current interval
  for (const double t : times) {
    // Interval j spans [pr.t[j] - turn_j / omega_eff, pr.t[j + 1]): its in-place turn first.
    while (j + 1 < n && t >= pr.t[j + 1] - std::abs(g.turn[j + 1]) / omega_eff) ++j;
    Sample s;
    s.t = t;
    const double turn_time = std::abs(g.turn[j]) / omega_eff;
    const double depart = pr.t[j];
    double th = 0.0;
    if (t < depart && turn_time > 0.0) {
      const double f = std::clamp(1.0 - (depart - t) / turn_time, 0.0, 1.0);
      const Eigen::Vector2d pos = g.pts[j].p;
      s.x = pos.x();
      s.y = pos.y();
      s.v = 0.0;
      s.s = pr.sigma[j];
      th = (g.th_start[j] - g.turn[j]) + g.turn[j] * f;
    } else {
      const double ds = g.dsigma[j];
      const double v0 = pr.v[j];
      const double v1 = pr.v[j + 1];
      const double tau = std::max(0.0, t - depart);
      double sig = 0.0;
      double v = v0;
      if (ds > 0.0) {
        const double a = (v1 * v1 - v0 * v0) / (2.0 * ds);
        sig = std::clamp(v0 * tau + 0.5 * a * tau * tau, 0.0, ds);
        v = std::clamp(v0 + a * tau, 0.0, std::max(v0, v1));
        if (t >= pr.t[j + 1]) {
          sig = ds;
          v = v1;
        }
      }
      const double frac = ds > 0.0 ? sig / ds : 0.0;
      const CurvePoint& a = g.pts[j];
      const CurvePoint& b = g.pts[j + 1];
      const double u = a.u + (b.u - a.u) * frac;
      const Eigen::Vector2d pos = frac >= 1.0 ? b.p : curve.position(u, a.piece);
      s.x = pos.x();
      s.y = pos.y();
      s.v = v;
      s.s = pr.sigma[j] + sig;
      // Linear in arc length inside the (1 cm) grid interval: the heading rate is then at most
      // (dtheta / dsigma) v <= omega_eff, also where a spline nearly cusps.
      th = g.th_start[j] + (g.th_end[j] - g.th_start[j]) * frac;
    }
    if (!theta.empty()) th = theta.back() + wrapAngle(th - theta.back());
    theta.push_back(th);
    traj.push_back(s);
  }
  // The end sample sits exactly on the last knot at rest.
  traj.back().x = g.pts.back().p.x();
  traj.back().y = g.pts.back().p.y();
  traj.back().v = 0.0;
  traj.back().s = pr.sigma.back();

  const std::size_t m = traj.size();
  for (std::size_t i = 0; i < m; ++i) {
    const std::size_t lo = i == 0 ? 0 : i - 1;
    const std::size_t hi = i + 1 == m ? m - 1 : i + 1;
    Sample& s = traj[i];
    s.omega = (theta[hi] - theta[lo]) / (traj[hi].t - traj[lo].t);
    s.theta = wrapAngle(theta[i]);
    s.curvature = s.v > 0.0 ? s.omega / s.v : 0.0;
  }
  return traj;
}

}  // namespace

void validate(const TimingParams& p) {
  auto bad = [](const char* name, double value) {
    std::ostringstream os;
    os << "timing: " << name << " must be finite and > 0, got " << value;
    throw std::invalid_argument(os.str());
  };
  if (!(p.speed > 0.0) || !std::isfinite(p.speed)) bad("speed", p.speed);
  if (!(p.max_omega > 0.0) || !std::isfinite(p.max_omega)) bad("max_omega", p.max_omega);
  if (!(p.max_accel > 0.0) || !std::isfinite(p.max_accel)) bad("max_accel", p.max_accel);
  if (!(p.dt > 0.0) || !std::isfinite(p.dt)) bad("dt", p.dt);
  if (!(p.grid_step > 0.0) || !std::isfinite(p.grid_step)) bad("grid_step", p.grid_step);
}

Trajectory timeParameterize(const PathCurve& curve, const TimingParams& params) {
  validate(params);
  const Grid grid = buildGrid(curve, params.grid_step);
  // The heading is linear in arc length inside each grid interval and the speed there is capped
  // by omega_eff * dsigma / dtheta, so |omega| <= omega_eff by construction; the 5% margin and
  // the bounded retry only absorb rounding.
  double omega_eff = 0.95 * params.max_omega;
  double worst = 0.0;
  for (int attempt = 0; attempt < 3; ++attempt) {
    const Profile pr = speedProfile(grid, params, omega_eff);
    Trajectory traj = sampleProfile(curve, grid, pr, params, omega_eff);
    worst = 0.0;
    for (const Sample& s : traj) worst = std::max(worst, std::abs(s.omega));
    if (worst <= params.max_omega) return traj;
    omega_eff *= 0.9;
  }
  std::ostringstream os;
  os << "time parameterisation: |omega| " << worst << " rad/s exceeds max_omega "
     << params.max_omega;
  throw TrajectoryError(os.str());
}

}  // namespace p3dx::trajectory
