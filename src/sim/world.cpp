#include "p3dx/sim/world.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "p3dx/io/memory.hpp"
#include "p3dx/map/distance_transform.hpp"

namespace p3dx::sim {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Distance (in cells) from point (u, v) to the unit square [c, c+1] x [r, r+1].
inline double pointSquareDistance(double u, double v, int c, int r) {
  const double dx = std::max({c - u, 0.0, u - (c + 1.0)});
  const double dy = std::max({r - v, 0.0, v - (r + 1.0)});
  return std::sqrt(dx * dx + dy * dy);
}

double pointSegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                            const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  double s = len2 > 0.0 ? (p - a).dot(ab) / len2 : 0.0;
  s = std::clamp(s, 0.0, 1.0);
  return (a + s * ab - p).norm();
}

using Quad = std::array<Eigen::Vector2d, 4>;

Quad rectCorners(const geometry::Pose2& pose, double x_min, double x_max, double y_min,
                 double y_max) {
  const double c = std::cos(pose.theta);
  const double s = std::sin(pose.theta);
  auto at = [&](double x, double y) {
    return Eigen::Vector2d(pose.x + c * x - s * y, pose.y + s * x + c * y);
  };
  return {at(x_min, y_min), at(x_max, y_min), at(x_max, y_max), at(x_min, y_max)};
}

// Separating-axis test of two convex quads (rectangles): true when they overlap.
bool quadsOverlap(const Quad& a, const Quad& b) {
  for (const Quad* q : {&a, &b}) {
    for (int i = 0; i < 2; ++i) {
      const Eigen::Vector2d edge = (*q)[i + 1] - (*q)[i];
      const Eigen::Vector2d axis(-edge.y(), edge.x());
      double a_min = kInf, a_max = -kInf, b_min = kInf, b_max = -kInf;
      for (const auto& p : a) {
        const double x = p.dot(axis);
        a_min = std::min(a_min, x);
        a_max = std::max(a_max, x);
      }
      for (const auto& p : b) {
        const double x = p.dot(axis);
        b_min = std::min(b_min, x);
        b_max = std::max(b_max, x);
      }
      if (a_max < b_min || b_max < a_min) return false;
    }
  }
  return true;
}

double quadDistance(const Quad& a, const Quad& b) {
  if (quadsOverlap(a, b)) return 0.0;
  double d = kInf;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      d = std::min(d, pointSegmentDistance(a[i], b[j], b[(j + 1) % 4]));
      d = std::min(d, pointSegmentDistance(b[i], a[j], a[(j + 1) % 4]));
    }
  }
  return d;
}

// Ray against a disc; range and cosine of incidence. False when missed.
bool rayDisc(const Eigen::Vector2d& o, const Eigen::Vector2d& d, const Eigen::Vector2d& c,
             double radius, double& t_hit, double& cos_inc) {
  const Eigen::Vector2d oc = o - c;
  const double b = oc.dot(d);
  const double cc = oc.squaredNorm() - radius * radius;
  if (cc <= 0.0) {
    t_hit = 0.0;
    cos_inc = 1.0;
    return true;
  }
  const double disc = b * b - cc;
  if (disc < 0.0) return false;
  const double t = -b - std::sqrt(disc);
  if (t < 0.0) return false;
  const Eigen::Vector2d n = (o + t * d - c) / radius;
  t_hit = t;
  cos_inc = std::clamp(-d.dot(n), 0.0, 1.0);
  return true;
}

bool rayBox(const Eigen::Vector2d& o, const Eigen::Vector2d& d, const BoxObstacle& box,
            double& t_hit, double& cos_inc) {
  const double c = std::cos(box.pose.theta);
  const double s = std::sin(box.pose.theta);
  const Eigen::Vector2d rel = o - Eigen::Vector2d(box.pose.x, box.pose.y);
  const double ol[2] = {c * rel.x() + s * rel.y(), -s * rel.x() + c * rel.y()};
  const double dl[2] = {c * d.x() + s * d.y(), -s * d.x() + c * d.y()};
  const double half[2] = {0.5 * box.length, 0.5 * box.width};
  double t_near = -kInf, t_far = kInf;
  int axis = 0;
  for (int i = 0; i < 2; ++i) {
    if (std::abs(dl[i]) < 1e-12) {
      if (std::abs(ol[i]) > half[i]) return false;
      continue;
    }
    double t1 = (-half[i] - ol[i]) / dl[i];
    double t2 = (half[i] - ol[i]) / dl[i];
    if (t1 > t2) std::swap(t1, t2);
    if (t1 > t_near) {
      t_near = t1;
      axis = i;
    }
    t_far = std::min(t_far, t2);
  }
  if (t_near > t_far || t_far < 0.0) return false;
  if (t_near < 0.0) {
    t_hit = 0.0;
    cos_inc = 1.0;
    return true;
  }
  t_hit = t_near;
  cos_inc = std::abs(dl[axis]);
  return true;
}

}  // namespace

Eigen::Vector2d personPathPoint(const Person& person, double walked) {
  const double len = (person.b - person.a).norm();
  if (len <= 0.0 || person.speed <= 0.0) return person.a;
  walked = std::max(0.0, walked);
  double s;
  if (person.back_and_forth) {
    const double phase = std::fmod(walked, 2.0 * len);
    s = phase <= len ? phase : 2.0 * len - phase;
  } else {
    s = std::min(walked, len);
  }
  return person.a + (person.b - person.a) * (s / len);
}

Eigen::Vector2d personPosition(const Person& person, double t) {
  return personPathPoint(person, std::max(0.0, t - person.start_delay) * person.speed);
}

namespace {

// Distance from point p to the robot's footprint rectangle at `pose`, and the nearest point of
// the rectangle (p itself when inside).
double pointFootprintDistance(const Eigen::Vector2d& p, const geometry::Pose2& pose,
                              const Footprint& fp, Eigen::Vector2d& nearest) {
  const double c = std::cos(pose.theta);
  const double s = std::sin(pose.theta);
  const Eigen::Vector2d rel(p.x() - pose.x, p.y() - pose.y);
  const double x = c * rel.x() + s * rel.y();
  const double y = -s * rel.x() + c * rel.y();
  const double half_w = 0.5 * fp.width;
  const double nx = std::clamp(x, -fp.rear, fp.front);
  const double ny = std::clamp(y, -half_w, half_w);
  nearest = Eigen::Vector2d(pose.x + c * nx - s * ny, pose.y + s * nx + c * ny);
  return std::hypot(x - nx, y - ny);
}

// A yielding person's speed factor: full speed with the robot 1 m or more ahead (gap between
// the bodies), stopped at 0.4 m.
constexpr double kYieldFullGap = 1.0;
constexpr double kYieldStopGap = 0.4;
constexpr double kYieldLateral = 0.3;  // m beyond the person's radius counts as "ahead"

}  // namespace

void World::advancePeople(double t, double dt, const geometry::Pose2& robot,
                          const Footprint& footprint, double skin) {
  for (std::size_t i = 0; i < people_.size(); ++i) {
    const Person& p = people_[i];
    PersonState& st = crowd_[i];
    if (!st.present) continue;
    const double len = (p.b - p.a).norm();
    const bool walker = p.speed > 0.0 && len > 0.0;
    const bool arrived = !walker || (!p.back_and_forth && st.walked >= len);
    if (arrived || t < p.start_delay) {
      if (arrived && st.standing_since < 0.0 && t >= p.start_delay) st.standing_since = t;
      if (st.standing_since >= 0.0 && p.duration >= 0.0 && t - st.standing_since >= p.duration) {
        st.present = false;
      }
      continue;
    }
    // Heading of the current leg.
    const double phase = p.back_and_forth ? std::fmod(st.walked, 2.0 * len) : st.walked;
    const Eigen::Vector2d dir = (phase < len ? (p.b - p.a) : (p.a - p.b)) / len;
    Eigen::Vector2d nearest;
    const double gap = pointFootprintDistance(st.position, robot, footprint, nearest) - p.radius;
    const Eigen::Vector2d rel = nearest - st.position;
    const double along = rel.dot(dir);
    const double lateral = std::abs(rel.x() * dir.y() - rel.y() * dir.x());
    double step = p.speed * dt;
    if (along > 0.0) {
      if (p.behavior == PersonBehavior::kYielding && lateral < p.radius + kYieldLateral) {
        step *= std::clamp((gap - kYieldStopGap) / (kYieldFullGap - kYieldStopGap), 0.0, 1.0);
      }
      // Nobody walks through the robot: stop `skin` short of its body.
      step = std::min(step, std::max(0.0, gap - skin));
    }
    st.walked += step;
    st.position = personPathPoint(p, st.walked);
  }
}

World::World(map::OccupancyGrid grid, std::vector<BoxObstacle> boxes,
             std::vector<DiscObstacle> discs, std::vector<Person> people, bool unknown_is_obstacle)
    : grid_(std::move(grid)),
      boxes_(std::move(boxes)),
      discs_(std::move(discs)),
      people_(std::move(people)),
      unknown_is_obstacle_(unknown_is_obstacle) {
  if (grid_.width() <= 0 || grid_.height() <= 0 || !(grid_.resolution() > 0.0)) {
    throw std::invalid_argument("sim::World: empty grid (" + std::to_string(grid_.width()) + " x " +
                                std::to_string(grid_.height()) + ")");
  }
  for (std::size_t i = 0; i < boxes_.size(); ++i) {
    if (!(boxes_[i].length > 0.0) || !(boxes_[i].width > 0.0)) {
      throw std::invalid_argument("sim::World: box " + std::to_string(i) +
                                  " needs length and width > 0");
    }
  }
  for (std::size_t i = 0; i < discs_.size(); ++i) {
    if (!(discs_[i].radius > 0.0)) {
      throw std::invalid_argument("sim::World: disc " + std::to_string(i) +
                                  " needs radius > 0, got " + std::to_string(discs_[i].radius));
    }
  }
  for (std::size_t i = 0; i < people_.size(); ++i) {
    if (!(people_[i].radius > 0.0) || !(people_[i].speed >= 0.0)) {
      throw std::invalid_argument("sim::World: person " + std::to_string(i) +
                                  " needs radius > 0 and speed >= 0");
    }
  }
  crowd_.resize(people_.size());
  for (std::size_t i = 0; i < people_.size(); ++i) {
    crowd_[i].position = personPosition(people_[i], 0.0);
  }
  cos_yaw_ = std::cos(grid_.origin().theta);
  sin_yaw_ = std::sin(grid_.origin().theta);

  // Padded obstacle mask: a border of obstacle cells stands for the outside of the map.
  const int w = grid_.width() + 2;
  const int h = grid_.height() + 2;
  blocked_.assign(static_cast<std::size_t>(w) * h, 1);
  for (int r = 0; r < grid_.height(); ++r) {
    for (int c = 0; c < grid_.width(); ++c) {
      const map::CellState s = grid_.at(c, r);
      const bool b =
          s == map::CellState::kOccupied || (unknown_is_obstacle_ && s == map::CellState::kUnknown);
      blocked_[static_cast<std::size_t>(r + 1) * w + c + 1] = b ? 1 : 0;
    }
  }

  // Feature transform: nearest obstacle cell of every padded cell.
  io::reserveHuge(feature_, static_cast<std::size_t>(w) * h);
  feature_.resize(static_cast<std::size_t>(w) * h);
  map::nearestSites(blocked_.data(), w, h, feature_.data());
}

bool World::cellBlocked(int col, int row) const {
  if (!grid_.inBounds(col, row)) return true;
  return blocked_[static_cast<std::size_t>(row + 1) * (grid_.width() + 2) + col + 1] != 0;
}

double World::gridClearance(const Eigen::Vector2d& p_world, double cap) const {
  const int w = grid_.width() + 2;
  const int h = grid_.height() + 2;
  const double inv_res = 1.0 / grid_.resolution();
  const double dx = p_world.x() - grid_.origin().x;
  const double dy = p_world.y() - grid_.origin().y;
  // Padded continuous grid coordinates (v grows downwards, row 0 at the top).
  const double u = (cos_yaw_ * dx + sin_yaw_ * dy) * inv_res + 1.0;
  const double vv = (grid_.height() - (-sin_yaw_ * dx + cos_yaw_ * dy) * inv_res) + 1.0;
  if (!(u >= 0.0 && vv >= 0.0 && u < w && vv < h)) return 0.0;
  const int c = static_cast<int>(u);
  const int r = static_cast<int>(vv);
  if (blocked_[static_cast<std::size_t>(r) * w + c]) return 0.0;
  double best = kInf;
  for (int rr = std::max(0, r - 1); rr <= std::min(h - 1, r + 1); ++rr) {
    for (int cc = std::max(0, c - 1); cc <= std::min(w - 1, c + 1); ++cc) {
      const int k = feature_[static_cast<std::size_t>(rr) * w + cc];
      if (k < 0) continue;
      best = std::min(best, pointSquareDistance(u, vv, k % w, k / w));
    }
  }
  return std::min(cap, best * grid_.resolution());
}

double World::footprintClearance(const geometry::Pose2& pose, const Footprint& fp,
                                 double cap) const {
  const double half_w = 0.5 * fp.width;
  const double circum = std::hypot(std::max(fp.front, fp.rear), half_w);
  double best = cap;
  const Eigen::Vector2d centre(pose.x, pose.y);
  const double c = std::cos(pose.theta);
  const double s = std::sin(pose.theta);

  auto discClearance = [&](const Eigen::Vector2d& q, double radius) {
    const Eigen::Vector2d rel = q - centre;
    const double x = c * rel.x() + s * rel.y();
    const double y = -s * rel.x() + c * rel.y();
    const double ex = std::max({-fp.rear - x, 0.0, x - fp.front});
    const double ey = std::max({-half_w - y, 0.0, y - half_w});
    return std::hypot(ex, ey) - radius;
  };
  for (const auto& disc : discs_) best = std::min(best, discClearance(disc.center, disc.radius));
  for (std::size_t i = 0; i < people_.size(); ++i) {
    if (!crowd_[i].present) continue;
    best = std::min(best, discClearance(crowd_[i].position, people_[i].radius));
  }
  if (!boxes_.empty()) {
    const Quad robot = rectCorners(pose, -fp.rear, fp.front, -half_w, half_w);
    for (const auto& box : boxes_) {
      const Quad q = rectCorners(box.pose, -0.5 * box.length, 0.5 * box.length, -0.5 * box.width,
                                 0.5 * box.width);
      best = std::min(best, quadDistance(robot, q));
    }
  }
  if (best <= 0.0) return std::min(best, 0.0);

  // Grid: a lower bound from the centre first, then the boundary sampled at half a cell.
  const double centre_clear = gridClearance(centre, kInf);
  if (centre_clear - circum >= best) return best;
  if (centre_clear < half_w) return 0.0;  // an obstacle inside the footprint
  const double step = 0.5 * grid_.resolution();
  const Quad corners = rectCorners(pose, -fp.rear, fp.front, -half_w, half_w);
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector2d a = corners[i];
    const Eigen::Vector2d b = corners[(i + 1) % 4];
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector2d p = a + (b - a) * (double(k) / n);
      best = std::min(best, gridClearance(p, best));
      if (best <= 0.0) return 0.0;
    }
  }
  return best;
}

RayHit World::castGrid(const Eigen::Vector2d& origin, const Eigen::Vector2d& dir,
                       double max_range) const {
  RayHit out;
  out.range = max_range;
  const int w = grid_.width() + 2;
  const int h = grid_.height() + 2;
  const double res = grid_.resolution();
  const double ox = origin.x() - grid_.origin().x;
  const double oy = origin.y() - grid_.origin().y;
  const double u0 = (cos_yaw_ * ox + sin_yaw_ * oy) / res + 1.0;
  const double v0 = (grid_.height() - (-sin_yaw_ * ox + cos_yaw_ * oy) / res) + 1.0;
  // Direction in grid cells per metre.
  const double du = (cos_yaw_ * dir.x() + sin_yaw_ * dir.y()) / res;
  const double dv = -(-sin_yaw_ * dir.x() + cos_yaw_ * dir.y()) / res;
  if (!(u0 >= 0.0 && v0 >= 0.0 && u0 < w && v0 < h)) {
    out.hit = true;
    out.range = 0.0;
    return out;
  }
  int c = static_cast<int>(u0);
  int r = static_cast<int>(v0);
  auto blocked = [&](int cc, int rr) {
    return blocked_[static_cast<std::size_t>(rr) * w + cc] != 0;
  };
  if (blocked(c, r)) {
    out.hit = true;
    out.range = 0.0;
    return out;
  }
  const int step_c = du > 0.0 ? 1 : -1;
  const int step_r = dv > 0.0 ? 1 : -1;
  const double t_delta_c = du != 0.0 ? std::abs(1.0 / du) : kInf;
  const double t_delta_r = dv != 0.0 ? std::abs(1.0 / dv) : kInf;
  double t_max_c = du > 0.0 ? (c + 1.0 - u0) / du : du < 0.0 ? (u0 - c) / -du : kInf;
  double t_max_r = dv > 0.0 ? (r + 1.0 - v0) / dv : dv < 0.0 ? (v0 - r) / -dv : kInf;
  while (true) {
    const int prev_c = c;
    const int prev_r = r;
    double t;
    bool face_c;
    if (t_max_c < t_max_r) {
      t = t_max_c;
      c += step_c;
      t_max_c += t_delta_c;
      face_c = true;
    } else {
      t = t_max_r;
      r += step_r;
      t_max_r += t_delta_r;
      face_c = false;
    }
    if (t > max_range) return out;
    // The padded border is blocked, so c, r stay inside the padded grid.
    if (!blocked(c, r)) continue;
    out.hit = true;
    out.range = t;
    // Sobel gradient of the obstacle mask around the last free cell (points to obstacles).
    double gu = 0.0, gv = 0.0;
    if (prev_c > 0 && prev_r > 0 && prev_c < w - 1 && prev_r < h - 1) {
      auto b = [&](int dc, int dr) { return blocked(prev_c + dc, prev_r + dr) ? 1.0 : 0.0; };
      gu = (b(1, -1) + 2.0 * b(1, 0) + b(1, 1)) - (b(-1, -1) + 2.0 * b(-1, 0) + b(-1, 1));
      gv = (b(-1, 1) + 2.0 * b(0, 1) + b(1, 1)) - (b(-1, -1) + 2.0 * b(0, -1) + b(1, -1));
    }
    // Outward normal in map-local metric axes (x right, y up): -(gu, -gv).
    double nx = -gu, ny = gv;
    double cos_inc = -1.0;
    const double norm = std::hypot(nx, ny);
    if (norm > 0.0) {
      nx /= norm;
      ny /= norm;
      const double wx = cos_yaw_ * nx - sin_yaw_ * ny;
      const double wy = sin_yaw_ * nx + cos_yaw_ * ny;
      cos_inc = -(dir.x() * wx + dir.y() * wy);
    }
    if (cos_inc <= 0.05) {
      // Degenerate gradient: the normal of the cell face the ray crossed.
      const double dl = face_c ? du : dv;
      cos_inc = std::abs(dl) * res;
    }
    out.incidence = std::acos(std::clamp(cos_inc, 0.0, 1.0));
    return out;
  }
}

RayHit World::castRay(const Eigen::Vector2d& origin, double heading, double max_range) const {
  const Eigen::Vector2d dir(std::cos(heading), std::sin(heading));
  RayHit best = castGrid(origin, dir, max_range);
  double t_hit = 0.0, cos_inc = 1.0;
  auto consider = [&](bool hit) {
    if (hit && t_hit <= max_range && (!best.hit || t_hit < best.range)) {
      best.hit = true;
      best.range = t_hit;
      best.incidence = std::acos(std::clamp(cos_inc, 0.0, 1.0));
    }
  };
  for (const auto& box : boxes_) consider(rayBox(origin, dir, box, t_hit, cos_inc));
  for (const auto& disc : discs_) {
    consider(rayDisc(origin, dir, disc.center, disc.radius, t_hit, cos_inc));
  }
  for (std::size_t i = 0; i < people_.size(); ++i) {
    if (!crowd_[i].present) continue;
    consider(rayDisc(origin, dir, crowd_[i].position, people_[i].radius, t_hit, cos_inc));
  }
  return best;
}

}  // namespace p3dx::sim
