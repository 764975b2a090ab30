// The particle filter's searches over a wide region (docs/localization.md, "Relocalization
// sweep" and "Path check"): readings kept in the odometry frame are scored for every pose of a
// coarse grid, the best refined on the full sonar model, and the belief re-initialised on the
// distinct hypotheses found. Part of ParticleFilter (particle_filter.hpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>

#include "p3dx/localization/particle_filter.hpp"
#include "p3dx/robot/p3dx_params.hpp"

namespace p3dx::localization {

using geometry::Pose2;
using geometry::wrapAngle;

namespace {

// 0.5 m or 20 deg from every pose of `from`.
template <typename C>
bool distinct(const Pose2& a, const std::vector<C>& from) {
  for (const C& m : from) {
    if (std::hypot(a.x - m.pose.x, a.y - m.pose.y) <= 0.5 &&
        std::abs(wrapAngle(a.theta - m.pose.theta)) <= 0.35) {
      return false;
    }
  }
  return true;
}

}  // namespace

bool ParticleFilter::startSweep() {
  sweep_active_ = true;
  sweep_turned_ = 0.0;
  sweep_last_theta_ = odom_.theta;
  sweep_center_ = estimate_at_update_;
  sweep_.clear();
  health_.sweeping = true;
  return true;
}

void ParticleFilter::readingPoints(const std::vector<KeptReading>& from, std::size_t begin,
                                   std::size_t keep, bool cone, const Pose2& odom,
                                   std::vector<RayPoint>& out) const {
  out.clear();
  const std::size_t n = from.size() - std::min(begin, from.size());
  keep = std::min(n, keep);
  const Pose2 inv = geometry::inverse(odom);
  for (std::size_t j = 0; j < keep; ++j) {
    const KeptReading& r = from[begin + j * n / keep];  // evenly over the readings
    const Pose2 sensor = geometry::compose(inv, r.sensor_odom);
    const double cs = std::cos(sensor.theta);
    const double ss = std::sin(sensor.theta);
    if (!cone) {
      out.push_back({sensor.x + r.range * cs, sensor.y + r.range * ss, cs, ss, r.range});
      continue;
    }
    for (std::size_t k = 0; k < cone_cos_.size(); ++k) {
      const double ux = cs * cone_cos_[k] - ss * cone_sin_[k];
      const double uy = ss * cone_cos_[k] + cs * cone_sin_[k];
      out.push_back({sensor.x + r.range * ux, sensor.y + r.range * uy, ux, uy, r.range});
    }
  }
}

double ParticleFilter::refine(Pose2& pose, const std::vector<RayPoint>& points) const {
  // Coordinate ascent with shrinking steps (from half the coarse grid's). The points' columns
  // made once for every pose scored (pointsLogLikelihood makes a chunk's for each), and no pose
  // scored twice: a round's last iteration, which moves nowhere, comes back to the neighbours
  // scored after the last move, at the same pose and so with the same bits. A score depends on
  // the pose's bits alone (the readings and the field are fixed here): the same result.
  const std::size_t n_points = points.size();
  std::vector<double> columns(4 * n_points);
  double* const xs = columns.data();
  endPointColumns(points.data(), n_points, xs, xs + n_points, xs + 2 * n_points, xs + 3 * n_points);
  const RayColumns cols{xs, xs + n_points, xs + 2 * n_points, xs + 3 * n_points};
  std::vector<double> p(n_points / cone_cos_.size() + 1);
  std::vector<std::uint8_t> explained(p.size());
  // The poses scored last (the neighbours of one pose and the moves between: 16 reach back
  // past the previous iteration).
  struct Scored {
    Pose2 pose;
    double ll = 0.0;
  };
  static_assert(sizeof(Pose2) == 3 * sizeof(double), "Pose2 compared as its bits");
  std::array<Scored, 16> recent{};
  std::size_t n_scored = 0;
  const auto score = [&](const Pose2& q) {
    for (std::size_t k = 0; k < std::min(n_scored, recent.size()); ++k) {
      if (std::memcmp(&recent[k].pose, &q, sizeof q) == 0) return recent[k].ll;
    }
    const std::size_t beams = beamProbabilities(q, points, &cols, p.data(), explained.data());
    const double ll = combine(q, p.data(), beams, nullptr);
    recent[n_scored++ % recent.size()] = {q, ll};
    return ll;
  };
  double best = score(pose);
  double step_xy = 0.5 * params_.sweep_step;
  double step_theta = 0.5 * params_.sweep_heading_step;
  for (int round = 0; round < 4; ++round) {
    bool moved = true;
    for (int iteration = 0; moved && iteration < 8; ++iteration) {
      moved = false;
      const Pose2 steps[6] = {{step_xy, 0.0, 0.0},    {-step_xy, 0.0, 0.0},
                              {0.0, step_xy, 0.0},    {0.0, -step_xy, 0.0},
                              {0.0, 0.0, step_theta}, {0.0, 0.0, -step_theta}};
      for (const Pose2& d : steps) {
        const Pose2 q{pose.x + d.x, pose.y + d.y, wrapAngle(pose.theta + d.theta)};
        const double ll = score(q);
        if (ll > best) {
          best = ll;
          pose = q;
          moved = true;
        }
      }
    }
    step_xy *= 0.5;
    step_theta *= 0.5;
  }
  return best;
}

bool ParticleFilter::standable(const Pose2& pose) const {
  const int idx = field_.cellIndex(pose.x, pose.y);
  return idx >= 0 && coarse_drivable_[static_cast<std::size_t>(idx)] != 0;
}

std::vector<ParticleFilter::Candidate> ParticleFilter::coarseSearch(
    const std::vector<RayPoint>& axis, const Pose2& center, double radius, double step,
    double heading_tolerance, const std::vector<Pose2>& past) const {
  // The axis end points on a field widened to sweep_sigma, over a grid of positions and
  // headings, in grid coordinates (two additions per reading) on the one-byte cell codes
  // (coarse_code_: small enough to stay in the cache), through one table per lever-arm band.
  const double res = field_.resolution();
  const double p_rand = params_.z_rand / params_.sonar_max_range;
  constexpr int kBands = 6;      // lever-arm bands of the widened Gaussian
  constexpr double kBand = 0.1;  // m of heading-grid error per band
  std::array<std::array<double, 256>, kBands> table{};
  const double max_dist = params_.field.max_dist;
  const double log_outside = std::log(p_rand);
  for (int b = 0; b < kBands; ++b) {
    const double sigma = std::hypot(params_.sweep_sigma, kBand * b);
    for (int q = 0; q <= kCodeFar; ++q) {
      const double d = max_dist * q / kCodeFar;
      const double h = q == kCodeFar ? 0.0 : std::exp(-0.5 * d * d / (sigma * sigma));
      table[b][static_cast<std::size_t>(q)] = std::log(params_.z_hit * h + p_rand);
      table[b][static_cast<std::size_t>(q | kCodeUnknown)] =
          std::log(params_.z_hit * params_.field.unknown_weight * h + p_rand);
    }
    table[b][kCodeInside] = log_outside;
  }
  const double log_best = std::log(params_.z_hit + p_rand);  // no reading scores more
  const int stride = std::max(1, static_cast<int>(std::lround(step / res)));
  const int headings =
      std::max(1, static_cast<int>(std::lround(2.0 * geometry::kPi / params_.sweep_heading_step)));
  const double r2 = radius * radius;
  // The best coarse poses (many: neighbours of one place crowd the top), then the distinct ones.
  const std::size_t keep = 16 * static_cast<std::size_t>(params_.sweep_refine);
  std::vector<Candidate> best;  // sorted, best first
  best.reserve(keep + 1);
  // The candidate positions: free cells on the coarse grid, within the radius, as their index
  // in the padded codes.
  struct Place {
    std::ptrdiff_t index;
    double x, y;
  };
  std::vector<Place> places;
  const int pad = coarse_pad_;
  const std::ptrdiff_t pw = padded_width_;
  for (const std::int32_t cell : free_cells_) {
    const int col = cell % field_.width(), row = cell / field_.width();
    if (col % stride != 0 || row % stride != 0) continue;
    double x = 0.0, y = 0.0;
    field_.cellCenter(cell, x, y);
    const double dx = x - center.x, dy = y - center.y;
    if (radius > 0.0 && dx * dx + dy * dy > r2) continue;
    places.push_back({(row + pad) * pw + col + pad, x, y});
  }
  // The readings and past poses whose offset from the position stays within the border (all,
  // by the border's construction: farther ones would be beyond the window).
  const double reach = (pad - 1) * res;
  std::vector<RayPoint> points;
  points.reserve(axis.size());
  for (const RayPoint& q : axis) {
    if (std::hypot(q.x, q.y) <= reach) points.push_back(q);
  }
  std::vector<Pose2> behind;
  for (const Pose2& q : past) {
    if (std::hypot(q.x, q.y) <= reach) behind.push_back(q);
  }
  const std::size_t n_points = points.size();
  std::vector<std::ptrdiff_t> offset(n_points), past_offset(behind.size());
  std::vector<const double*> row(n_points);  // each reading's table
  for (std::size_t k = 0; k < n_points; ++k) {
    const double lever = std::hypot(points[k].x, points[k].y);
    const int band =
        std::min(kBands - 1, static_cast<int>(std::lround(lever * heading_tolerance / kBand)));
    row[k] = table[static_cast<std::size_t>(band)].data();
  }
  // The cell of a point at (x, y) cells from the position's cell centre: floor(0.5 + x) along.
  const auto cell_offset = [&](double u, double v) {
    return static_cast<std::ptrdiff_t>(std::floor(0.5 + v)) * pw +
           static_cast<std::ptrdiff_t>(std::floor(0.5 + u));
  };
  const std::uint8_t* codes = padded_code_.data();
  const std::uint8_t* drivable_at = padded_drivable_.data();
  // A heading's places are scored together, a block of 16 readings at a time, each reading over
  // all of them: the places' sums are independent additions (one place's sum, reading after
  // reading, is a chain of dependent ones), and a reading's look-ups move along the codes' rows.
  // Every place's sum adds the same readings in the same order as alone, and its bound before
  // each block is the same expression, so a place is kept exactly when scoring the places one
  // by one would keep it (branch and bound below: the kept poses only improve during a heading,
  // so one beaten by the ones kept at the heading's start is beaten where its turn comes).
  std::vector<std::ptrdiff_t> live_index;  // the heading's places still in, in places' order
  std::vector<std::uint32_t> live_place;
  std::vector<double> live_score, live_bound;  // the sum so far; the least bound before a block
  live_index.reserve(places.size());
  live_place.reserve(places.size());
  live_score.reserve(places.size());
  live_bound.reserve(places.size());
  for (int h = 0; h < headings; ++h) {
    const double theta = wrapAngle(2.0 * geometry::kPi * h / headings);
    // The end points and past poses relative to the candidate's cell centre.
    const LikelihoodField::GridPose g = field_.gridPose(0.0, 0.0, std::cos(theta), std::sin(theta));
    for (std::size_t k = 0; k < n_points; ++k) {
      const RayPoint& q = points[k];
      offset[k] = cell_offset(g.uu_x * q.x + g.uu_y * q.y, g.vv_x * q.x + g.vv_y * q.y);
    }
    for (std::size_t k = 0; k < behind.size(); ++k) {
      const Pose2& q = behind[k];
      past_offset[k] = cell_offset(g.uu_x * q.x + g.uu_y * q.y, g.vv_x * q.x + g.vv_y * q.y);
    }
    // The robot drove through its past poses: free space. One past pose at a time over the
    // places still in.
    live_index.resize(places.size());
    live_place.resize(places.size());
    std::size_t n_live = 0;
    {
      const std::uint8_t* first = drivable_at + (behind.empty() ? 0 : past_offset[0]);
      for (std::size_t i = 0; i < places.size(); ++i) {
        live_index[n_live] = places[i].index;
        live_place[n_live] = static_cast<std::uint32_t>(i);
        n_live += behind.empty() || first[places[i].index] != 0 ? 1 : 0;
      }
    }
    for (std::size_t k = 1; k < behind.size(); ++k) {
      const std::uint8_t* at = drivable_at + past_offset[k];
      std::size_t kept_live = 0;
      for (std::size_t j = 0; j < n_live; ++j) {
        live_index[kept_live] = live_index[j];
        live_place[kept_live] = live_place[j];
        kept_live += at[live_index[j]] != 0 ? 1 : 0;
      }
      n_live = kept_live;
    }
    live_score.assign(n_live, 0.0);
    live_bound.assign(n_live, std::numeric_limits<double>::infinity());
    const bool full = best.size() == keep;
    const double worst = full ? best.back().score : -std::numeric_limits<double>::infinity();
    for (std::size_t k0 = 0; k0 < n_points && n_live > 0; k0 += 16) {
      // Once the rest cannot lift it into the kept poses, it is out.
      const double rest = static_cast<double>(n_points - k0) * log_best;
      std::size_t kept_live = 0;
      for (std::size_t j = 0; j < n_live; ++j) {
        const double bound = std::min(live_bound[j], live_score[j] + rest);
        if (full && bound <= worst) continue;
        live_index[kept_live] = live_index[j];
        live_place[kept_live] = live_place[j];
        live_score[kept_live] = live_score[j];
        live_bound[kept_live] = bound;
        ++kept_live;
      }
      n_live = kept_live;
      const std::size_t k1 = std::min(n_points, k0 + 16);
      // Four places a pass over the block's readings: four independent sums in registers.
      std::size_t j = 0;
      for (; j + 4 <= n_live; j += 4) {
        const std::uint8_t* a0 = codes + live_index[j];
        const std::uint8_t* a1 = codes + live_index[j + 1];
        const std::uint8_t* a2 = codes + live_index[j + 2];
        const std::uint8_t* a3 = codes + live_index[j + 3];
        double s0 = live_score[j], s1 = live_score[j + 1];
        double s2 = live_score[j + 2], s3 = live_score[j + 3];
        for (std::size_t k = k0; k < k1; ++k) {
          const std::ptrdiff_t o = offset[k];
          const double* table_k = row[k];
          s0 += table_k[a0[o]];
          s1 += table_k[a1[o]];
          s2 += table_k[a2[o]];
          s3 += table_k[a3[o]];
        }
        live_score[j] = s0;
        live_score[j + 1] = s1;
        live_score[j + 2] = s2;
        live_score[j + 3] = s3;
      }
      for (; j < n_live; ++j) {
        const std::uint8_t* a = codes + live_index[j];
        double sum = live_score[j];
        for (std::size_t k = k0; k < k1; ++k) sum += row[k][a[offset[k]]];
        live_score[j] = sum;
      }
    }
    for (std::size_t j = 0; j < n_live; ++j) {
      if (best.size() == keep &&
          (live_bound[j] <= best.back().score || live_score[j] <= best.back().score)) {
        continue;
      }
      const Place& place = places[live_place[j]];
      const Candidate cand{live_score[j], {place.x, place.y, theta}};
      best.insert(std::upper_bound(
                      best.begin(), best.end(), cand,
                      [](const Candidate& a, const Candidate& b) { return a.score > b.score; }),
                  cand);
      if (best.size() > keep) best.pop_back();
    }
  }
  std::vector<Candidate> kept;
  for (const Candidate& cand : best) {
    if (kept.size() < static_cast<std::size_t>(params_.sweep_refine) && distinct(cand.pose, kept)) {
      kept.push_back(cand);
    }
  }
  return kept;
}

std::vector<ParticleFilter::Candidate> ParticleFilter::rank(
    std::vector<Candidate> candidates, const Candidate& belief,
    const std::vector<RayPoint>& points) const {
  // The full model (cone, specular, through-wall) from each.
  for (Candidate& cand : candidates) cand.score = refine(cand.pose, points);
  candidates.push_back(belief);
  std::sort(candidates.begin(), candidates.end(),
            [](const Candidate& a, const Candidate& c) { return a.score > c.score; });
  return candidates;
}

double ParticleFilter::adoptHypotheses(const std::vector<Candidate>& ranked, const Pose2& from) {
  // Distinct hypotheses (0.5 m or 20 deg from every better one) within sweep_min_weight of the
  // best's tempered likelihood: a floor of regular offices, or a symmetric one, has several
  // places that look the same from one spot, and driving on tells them apart. Each gets an
  // equal share of the particles (global_particles when there are several), weighted by its
  // likelihood.
  path_state_.wins = 0;  // a new belief: what was pending was measured against the old one
  path_state_.scores.clear();
  ++belief_epoch_;
  std::vector<Candidate> modes;
  for (const Candidate& cand : ranked) {
    const double w = std::exp(params_.beam_exponent * (cand.score - ranked.front().score));
    if (w >= params_.sweep_min_weight &&
        modes.size() < static_cast<std::size_t>(params_.sweep_modes) &&
        distinct(cand.pose, modes)) {
      modes.push_back(cand);
    }
  }
  const std::size_t n =
      modes.size() == 1
          ? static_cast<std::size_t>(params_.num_particles)
          : std::min(capacity_, static_cast<std::size_t>(
                                    std::max(params_.global_particles, params_.num_particles)));
  particles_.resize(n);
  std::normal_distribution<double> nx(0.0, std::max(params_.sweep_std_xy, 1e-12));
  std::normal_distribution<double> nt(0.0, std::max(params_.sweep_std_theta, 1e-12));
  double total = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Candidate& m = modes[i * modes.size() / n];
    particles_[i].pose = {m.pose.x + nx(rng_), m.pose.y + nx(rng_),
                          wrapAngle(m.pose.theta + nt(rng_))};
    particles_[i].weight = std::exp(params_.beam_exponent * (m.score - modes.front().score));
    total += particles_[i].weight;
  }
  for (auto& q : particles_) q.weight /= total;
  health_.sweep_modes = static_cast<int>(modes.size());
  health_.w_slow = health_.w_fast = 0.0;  // the averages start again at the next update
  health_.ratio = 1.0;
  estimate_at_update_ = modes.front().pose;
  computeEstimate();
  odom_at_update_ = odom_;
  correction_ = geometry::compose(estimate_at_update_, geometry::inverse(odom_));
  return std::hypot(modes.front().pose.x - from.x, modes.front().pose.y - from.y);
}

void ParticleFilter::finishSweep() {
  sweep_active_ = false;
  health_.sweeping = false;
  ++health_.sweeps;
  health_.sweep_moved = 0.0;
  if (sweep_.empty() || free_cells_.empty()) return;  // heard nothing: keep the belief
  readingPoints(sweep_, 0, static_cast<std::size_t>(params_.sweep_readings), false, odom_,
                sweep_points_);
  std::vector<Candidate> found =
      coarseSearch(sweep_points_, sweep_center_, params_.sweep_radius, params_.sweep_step, 0.0, {});
  if (found.empty()) return;
  readingPoints(sweep_, 0, static_cast<std::size_t>(params_.sweep_readings), true, odom_,
                sweep_points_);
  Candidate belief{0.0, estimate_at_update_};
  belief.score = refine(belief.pose, sweep_points_);
  const std::vector<Candidate> ranked = rank(std::move(found), belief, sweep_points_);
  health_.sweep_moved = adoptHypotheses(ranked, sweep_center_);
}

void ParticleFilter::keepPathReadings(const int* sonars, int n, const SonarArray& sonar) {
  if (!params_.path_check) return;
  // Drop what fell out of the window; compact in blocks (no allocation: erase keeps capacity).
  while (path_begin_ < path_.size() && path_[path_begin_].travel < travel_ - params_.path_window) {
    ++path_begin_;
  }
  if (path_.size() + static_cast<std::size_t>(n) > kPathCapacity) {
    path_begin_ = std::max(path_begin_, kPathCapacity / 2);  // full: the oldest half goes
    path_.erase(path_.begin(), path_.begin() + static_cast<std::ptrdiff_t>(path_begin_));
    path_begin_ = 0;
  }
  for (int ci = 0; ci < n; ++ci) {
    const auto i = static_cast<std::size_t>(sonars[ci]);
    path_.push_back({geometry::compose(odomAt(sonar[i].stamp_s), robot::kFrontSonarMounts[i]),
                     sonar[i].range_m, travel_});
  }
  if (path_poses_.empty() || travel_ - path_poses_.back().second >= 1.0) {
    // At most path_poses_max_ (not the vector's capacity: a copy of the filter has other).
    if (path_poses_.size() == path_poses_max_) path_poses_.erase(path_poses_.begin());
    path_poses_.emplace_back(odom_, travel_);
  }
}

double ParticleFilter::mappedWindow(const PathCheckInput& in, PathScratch& scratch) const {
  std::vector<KeptReading>& mapped = scratch.mapped;
  mapped.assign(in.window.begin(), in.window.end());
  if (!params_.path_unmapped || mapped.empty()) return -1.0;
  // Every reading of the window at the belief (the full model), then those it cannot explain
  // that do not go through a wall there left out, in place. Within the reserved capacity: no
  // allocation.
  readingPoints(mapped, 0, mapped.size(), true, in.odom, scratch.points);
  const std::size_t n = mapped.size();
  scratch.p.resize(n);
  scratch.ok.resize(n);
  scratch.through.resize(n);
  beamProbabilities(in.belief, scratch.points, nullptr, scratch.p.data(), scratch.ok.data(),
                    scratch.through.data());
  std::size_t kept = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (scratch.ok[i] != 0 || scratch.through[i] != 0) mapped[kept++] = mapped[i];
  }
  mapped.resize(kept);
  return static_cast<double>(n - kept) / static_cast<double>(n);
}

void ParticleFilter::checkPath(double now_s) {
  last_check_travel_ = travel_;
  if (path_.size() - path_begin_ < 30 || free_cells_.empty()) return;
  // What the check reads, copied (within the reserved capacity: no allocation), so that the
  // updates may go on meanwhile.
  PathCheckInput& in = path_in_;
  in.belief = estimate_at_update_;
  in.odom = odom_;
  in.travel = travel_;
  in.window.assign(path_.begin() + static_cast<std::ptrdiff_t>(path_begin_), path_.end());
  in.poses.assign(path_poses_.begin(), path_poses_.end());
  in.state = path_state_;  // the scores into in.state's reserved capacity
  path_launch_epoch_ = belief_epoch_;
  if (params_.path_check_delay <= 0.0) {
    runPathCheck(path_in_, path_scratch_, path_out_);
    applyPathCheck();
    return;
  }
  path_in_flight_ = true;
  path_apply_s_ = now_s + params_.path_check_delay;
  path_job_.start([this] { runPathCheck(path_in_, path_scratch_, path_out_); });
}

void ParticleFilter::finishPathCheck() {
  path_in_flight_ = false;
  const double waited = path_job_.wait();
  if (waited > 0.0) {
    ++health_.path_check_waits;
    health_.path_check_max_wait_s = std::max(health_.path_check_max_wait_s, waited);
  }
  applyPathCheck();
}

void ParticleFilter::applyPathCheck() {
  PathCheckOutcome& out = path_out_;
  if (out.has_unmapped) health_.path_unmapped = out.unmapped;
  if (!out.checked) return;
  ++health_.path_checks;
  if (out.searched) ++health_.path_searches;
  if (out.has_margin) health_.path_margin = out.margin;
  // A belief given or found since the launch (a reset, a sweep): what the check decided was
  // about the old one.
  if (belief_epoch_ != path_launch_epoch_) return;
  path_state_ = out.state;
  if (!out.relocalize) return;
  ++health_.path_relocalizations;
  Pose2 from = path_in_.belief;
  if (params_.path_check_delay > 0.0) {
    // The hypotheses are world poses at the launch's odometry: carried on by the odometry since,
    // as the pending alternative is.
    const Pose2 since = geometry::compose(geometry::inverse(path_in_.odom), odom_);
    for (Candidate& cand : out.ranked) cand.pose = geometry::compose(cand.pose, since);
    from = geometry::compose(from, since);
  }
  health_.sweep_moved = adoptHypotheses(out.ranked, from);
}

void ParticleFilter::runPathCheck(const PathCheckInput& in, PathScratch& scratch,
                                  PathCheckOutcome& out) const {
  out.state = in.state;
  out.checked = out.searched = out.has_margin = out.relocalize = false;
  out.ranked.clear();
  PathState& state = out.state;
  const Pose2& belief = in.belief;
  // What the check scores: the window's readings but those an unmapped obstacle would give at
  // the belief (McLParams::path_unmapped).
  out.unmapped = mappedWindow(in, scratch);
  out.has_unmapped = out.unmapped >= 0.0;
  const std::vector<KeptReading>& mapped = scratch.mapped;
  std::vector<RayPoint>& points = scratch.points;
  if (mapped.size() < 30) return;
  out.checked = true;
  const auto keep = static_cast<std::size_t>(params_.path_readings);
  // The belief on the window (the full model: cone, specular, through-wall), refined.
  readingPoints(mapped, 0, keep, true, in.odom, points);
  Candidate refined{0.0, belief};
  refined.score = refine(refined.pose, points);
  const double belief_score = refined.score;
  // Does it fit the window worse than it did (than its best of the last checks)? Per
  // path_readings readings (a short window). A new belief (the start, a reset, a
  // relocalization) has no history to compare with, and one that an alternative beat at the
  // last check is in question: both are searched against.
  const double n = static_cast<double>(points.size() / cone_cos_.size());
  const double scaled = belief_score * static_cast<double>(keep) / std::max(1.0, n);
  const bool dropped =
      state.scores.size() < static_cast<std::size_t>(params_.path_drop_checks) ||
      scaled < *std::max_element(state.scores.begin(), state.scores.end()) - params_.path_drop;
  if (state.scores.size() == static_cast<std::size_t>(params_.path_drop_checks)) {
    state.scores.erase(state.scores.begin());
  }
  state.scores.push_back(scaled);
  // A small tolerance: the checks come at updates, a little more than path_check_every apart.
  const bool search = dropped || state.wins > 0 ||
                      in.travel - state.last_search_travel >=
                          params_.path_search_every - 0.5 * params_.path_check_every;
  if (!search) return;  // it fits as it did: nothing to weigh it against
  std::vector<Candidate> found;
  {  // the search
    out.searched = true;
    state.last_search_travel = in.travel;
    // The robot's past poses within the window, relative to now.
    std::vector<Pose2> past;
    const Pose2 inv = geometry::inverse(in.odom);
    for (const auto& [pose, travel] : in.poses) {
      if (travel >= in.travel - params_.path_window && travel < in.travel - 0.5) {
        past.push_back(geometry::compose(inv, pose));
      }
    }
    // The coarse search on half the readings (axis end points), at twice the sweep's spacing
    // (the past poses leave few headings per place; the readings of the window are many).
    readingPoints(mapped, 0, keep / 2, false, in.odom, scratch.axis);
    found = coarseSearch(scratch.axis, belief, params_.path_radius, 2.0 * params_.sweep_step,
                         0.5 * params_.sweep_heading_step, past);
  }
  if (found.size() > static_cast<std::size_t>(params_.path_refine)) {
    found.resize(static_cast<std::size_t>(params_.path_refine));
  }
  // The alternative pending from the last check, carried on by the odometry, is scored too.
  if (state.wins > 0) found.push_back({0.0, geometry::compose(state.pending, in.odom)});
  std::vector<Candidate> ranked = rank(std::move(found), refined, points);
  // A pose where the robot cannot stand (refined into a wall) is no hypothesis: a replan from
  // it has no start. The belief stays in, whatever it is.
  const std::vector<Candidate> self{{belief_score, belief}};
  const auto drop_unstandable = [&](std::vector<Candidate>& list) {
    list.erase(std::remove_if(list.begin(), list.end(),
                              [&](const Candidate& c) {
                                return distinct(c.pose, self) && !standable(c.pose);
                              }),
               list.end());
  };
  // The best alternative: distinct from the belief.
  const auto best_alternative = [&](const std::vector<Candidate>& list) -> const Candidate* {
    for (const Candidate& cand : list) {
      if (distinct(cand.pose, self)) return &cand;
    }
    return nullptr;
  };
  drop_unstandable(ranked);
  const Candidate* alternative = best_alternative(ranked);
  const double margin = alternative != nullptr ? alternative->score - belief_score : -1e300;
  out.has_margin = true;
  out.margin = margin;
  if (margin < params_.path_margin) {
    state.wins = 0;
    return;
  }
  if (mapped.size() < in.window.size()) {
    // The belief is clearly worse on the readings an unmapped obstacle cannot have given: it is
    // in question. Which place it is instead is asked of everything heard: the short readings
    // were left out for the belief's sake (something unmapped may stand there), and between the
    // other places they are evidence like any other (a wall where the belief has a door).
    readingPoints(in.window, 0, keep, true, in.odom, points);
    for (Candidate& cand : ranked) cand.score = refine(cand.pose, points);
    std::sort(ranked.begin(), ranked.end(),
              [](const Candidate& a, const Candidate& c) { return a.score > c.score; });
    drop_unstandable(ranked);
    alternative = best_alternative(ranked);
    if (alternative == nullptr || alternative != &ranked.front()) {
      state.wins = 0;  // on everything heard, the belief is still the best place
      return;
    }
  }
  // Confirmed when the same alternative (within 0.5 m and 20 deg of where the odometry carried
  // the last one) wins path_confirm checks in a row.
  const std::vector<Candidate> pending{{0.0, geometry::compose(state.pending, in.odom)}};
  state.wins = state.wins > 0 && !distinct(alternative->pose, pending) ? state.wins + 1 : 1;
  state.pending = geometry::compose(alternative->pose, geometry::inverse(in.odom));
  if (state.wins < params_.path_confirm) return;
  state.wins = 0;
  out.relocalize = true;
  out.ranked = std::move(ranked);
}

}  // namespace p3dx::localization
